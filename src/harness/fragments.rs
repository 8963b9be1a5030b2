//! Per-pixel fragment checks: every covered pixel's colour recomputed from the inputs the GPU
//! shaded it from, and judged against its interval.

use crate::gpu::render::Style;
use crate::harness::capture::CapturedFrame;
use crate::harness::failures::{to_rgba8, PixelVerdict};
use crate::harness::shading::{Observed, ShadingJudge, ShadingMismatch};
use crate::reference::cases::{ShadingCase, ShadingResult};
use crate::reference::ramp::Ramp;
use crate::reference::scene::Scene;

/// A pixel that failed.
#[derive(Clone, Debug, PartialEq)]
pub struct PixelMismatch {
    /// Column.
    pub x: u32,
    /// Row.
    pub y: u32,
    /// The failing output.
    pub mismatch: ShadingMismatch,
}

/// The result of checking one captured frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameCheck {
    /// Pixels a fragment was written to.
    pub covered: usize,
    /// The first failing pixel (in row order), if any: a failing frame is shrunk, and each
    /// step needs only whether it still fails and where first.
    pub mismatches: Vec<PixelMismatch>,
}

/// Checks every covered pixel of a captured frame up to the first that fails. Only the colour
/// of `style` is judged: the captured frame has no intermediates.
pub fn check_frame(
    frame: &CapturedFrame,
    style: Style,
    scene: &Scene,
    diffuse: &Ramp,
    specular: &Ramp,
    sub_texel_bits: u32,
) -> FrameCheck {
    let shading = scene.shading();
    let observed = match style {
        Style::Artsy => Observed::Artsy,
        _ => Observed::Phong,
    };
    // The covered pixels as shading samples, the GPU's colour in the style's place.
    let mut pixels = Vec::new();
    let mut cases = Vec::new();
    let mut results = Vec::new();
    for (i, ((c, p), n)) in frame
        .color
        .iter()
        .zip(&frame.position_eye)
        .zip(&frame.normal_eye)
        .enumerate()
    {
        if p[3] == 0.0 {
            continue;
        }
        pixels.push(i as u32);
        cases.push(ShadingCase {
            position_eye: *p,
            normal_eye: *n,
            shading,
        });
        results.push(ShadingResult {
            phong: *c,
            artsy: *c,
            ..bytemuck::Zeroable::zeroed()
        });
    }
    let judge = ShadingJudge::new(diffuse, specular, sub_texel_bits).observing(observed);
    // The first failure of each thread's share; the lowest of them is the frame's first.
    let failures = super::par_chunks(&cases, 4, 4096, |offset, chunk| {
        judge
            .first_failure(chunk, &results[offset..offset + chunk.len()])
            .map(|(i, m)| (offset + i, m))
    });
    FrameCheck {
        covered: cases.len(),
        mismatches: failures
            .into_iter()
            .flatten()
            .take(1)
            .map(|(k, mismatch)| PixelMismatch {
                x: pixels[k] % frame.width,
                y: pixels[k] / frame.width,
                mismatch,
            })
            .collect(),
    }
}

/// The pictures of a checked frame: the GPU's colours, the reference's colours recomputed from
/// the captured inputs, and each pixel's verdict (for [`crate::harness::failures::write_images`]).
pub fn frame_images(
    frame: &CapturedFrame,
    style: Style,
    scene: &Scene,
    diffuse: &Ramp,
    specular: &Ramp,
    sub_texel_bits: u32,
) -> (image::RgbaImage, image::RgbaImage, Vec<PixelVerdict>) {
    let shading = scene.shading();
    let judge = ShadingJudge::new(diffuse, specular, sub_texel_bits).observing(match style {
        Style::Artsy => Observed::Artsy,
        _ => Observed::Phong,
    });
    let (w, h) = (frame.width, frame.height);
    let mut gpu = image::RgbaImage::new(w, h);
    let mut reference = image::RgbaImage::new(w, h);
    let mut verdicts = vec![PixelVerdict::Skipped; (w * h) as usize];
    for (i, verdict) in verdicts.iter_mut().enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        if frame.position_eye[i][3] == 0.0 {
            continue;
        }
        let case = ShadingCase {
            position_eye: frame.position_eye[i],
            normal_eye: frame.normal_eye[i],
            shading,
        };
        let r = crate::harness::shading::reference_result(&case, diffuse, specular);
        let expected = if style == Style::Phong {
            r.phong
        } else {
            r.artsy
        };
        gpu.put_pixel(x, y, to_rgba8(frame.color[i]));
        reference.put_pixel(x, y, to_rgba8(expected));
        let observed = ShadingResult {
            phong: frame.color[i],
            artsy: frame.color[i],
            ..r
        };
        *verdict = match judge.check(&case, &observed) {
            Ok(()) => PixelVerdict::Pass,
            Err(_) => PixelVerdict::Fail,
        };
    }
    (gpu, reference, verdicts)
}
