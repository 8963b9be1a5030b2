//! Whole-frame verification: a frame of the real pipeline (`Renderer::render`) judged pixel by
//! pixel against the reference rasterizer ([`crate::reference::raster`]).
//!
//! Every pixel is allowed the colours of whatever may show there: the clear colour where the
//! background may, black where the outline may, and for each surface triangle that may be the
//! visible one the shading interval of its style computed from that triangle's varying
//! intervals (unlit: black; Phong: [`bounds::blinn_phong`]; artsy: [`bounds::artsy`] with
//! [`bounds::sample_ramp`]). Colours become bytes as the colour target does (see
//! [`unorm8_range`]). A pixel passes when the GPU's bytes lie in one allowed range in all three
//! channels and alpha is 255. Ambiguous pixels (more than one kind of thing may show) are
//! judged the same way, against all of their candidates, and counted, so that a frame cannot
//! pass by being ambiguous everywhere.

use std::path::PathBuf;

use image::RgbaImage;
use serde_json::json;

use crate::error::Result;
use crate::gpu::render::{FrameRequest, GpuModel, GpuRamps, OutlineStyle, Renderer, Style};
use crate::harness::failures::{self, to_rgba8, PixelVerdict};
use crate::harness::{par_chunks, sub_pixel_bits, sub_texel_bits};
use crate::reference::blinn_phong as bp;
use crate::reference::bounds;
use crate::reference::edge_mesh::EdgeMesh;
use crate::reference::filter;
use crate::reference::interval::{self as iv, Interval};
use crate::reference::lights;
use crate::reference::lights_bounds;
use crate::reference::mesh::Mesh;
use crate::reference::ramp::{self, Ramp};
use crate::reference::raster::{
    Band, Candidate, Outline, OutlinePass, Pixel, PixelClass, Rasterizer, Viewport,
};
use crate::reference::scene::{Frame, Scene, Shading};

/// Everything a frame is made of.
#[derive(Clone, Copy, Debug)]
pub struct FrameSpec<'a> {
    /// The mesh.
    pub mesh: &'a Mesh,
    /// Its edge mesh (drawn when `outline` is the edge mesh's).
    pub edges: &'a EdgeMesh,
    /// Light, material, camera, model transform, thickness, clear colour.
    pub scene: &'a Scene,
    /// The surface shading.
    pub style: Style,
    /// The outline pass, if one runs.
    pub outline: Option<OutlineStyle>,
    /// The diffuse ramp (artsy).
    pub diffuse: &'a Ramp,
    /// The specular ramp (artsy).
    pub specular: &'a Ramp,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// The adapter's precisions the check assumes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Precision {
    /// Rasterizer sub-pixel precision, bits.
    pub sub_pixel_bits: u32,
    /// Sampler sub-texel precision, bits.
    pub sub_texel_bits: u32,
}

impl Precision {
    /// What [`sub_pixel_bits`] and [`sub_texel_bits`] assume for an adapter.
    pub fn of(info: &wgpu::AdapterInfo) -> Precision {
        Precision {
            sub_pixel_bits: sub_pixel_bits(info),
            sub_texel_bits: sub_texel_bits(info),
        }
    }
}

/// How the pixels of a frame came out.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameCounts {
    /// All pixels.
    pub pixels: usize,
    /// Pixels where one thing shows: a surface triangle (or overlapping ones) or the outline.
    pub covered: usize,
    /// Pixels where only the background shows.
    pub background: usize,
    /// Pixels where more than one kind of thing may show (judged against all of them).
    pub ambiguous: usize,
    /// Pixels outside every allowed colour.
    pub failures: usize,
    /// Of the covered pixels, those the outline certainly covers.
    pub outline: usize,
}

impl FrameCounts {
    fn add(&mut self, o: FrameCounts) {
        self.pixels += o.pixels;
        self.covered += o.covered;
        self.background += o.background;
        self.ambiguous += o.ambiguous;
        self.failures += o.failures;
        self.outline += o.outline;
    }
}

/// What may show at a pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// A surface triangle (index into the mesh's triangles).
    Triangle(u32),
    /// The outline.
    Outline,
    /// The clear colour.
    Background,
}

/// One allowed colour range: inclusive byte bounds per channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Allowed {
    /// Where it comes from.
    pub source: Source,
    /// Lowest byte per channel.
    pub lo: [u8; 3],
    /// Highest byte per channel.
    pub hi: [u8; 3],
}

impl Allowed {
    fn contains(&self, p: [u8; 4]) -> bool {
        (0..3).all(|c| (self.lo[c]..=self.hi[c]).contains(&p[c]))
    }
}

/// A pixel outside every allowed colour.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PixelFailure {
    /// Column.
    pub x: u32,
    /// Row (0 at the top).
    pub y: u32,
    /// The GPU's RGBA bytes.
    pub gpu: [u8; 4],
    /// The nominal reference colour.
    pub reference: [u8; 4],
    /// The pixel's class.
    pub class: PixelClass,
    /// Every range the pixel was allowed.
    pub allowed: Vec<Allowed>,
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Source::Triangle(t) => write!(f, "triangle {t}"),
            Source::Outline => write!(f, "the outline"),
            Source::Background => write!(f, "the background"),
        }
    }
}

/// An RGB byte triple as people write it.
fn bytes(c: [u8; 3]) -> String {
    format!("({}, {}, {})", c[0], c[1], c[2])
}

impl std::fmt::Display for PixelFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [r, g, b, _] = self.gpu;
        let [rr, rg, rb, _] = self.reference;
        let where_ = match self.class {
            PixelClass::Covered => "covered by the model",
            PixelClass::NotCovered => "background",
            PixelClass::Ambiguous => "on an edge",
        };
        let alpha = self.gpu[3];
        if alpha != 255 && self.allowed.iter().any(|a| a.contains(self.gpu)) {
            // Only the alpha is wrong: name that channel, not colours that are right.
            return write!(
                f,
                "pixel ({}, {}), {where_}: the GPU drew alpha {alpha} where it must be 255 (1.0); its red, green and blue {} are allowed",
                self.x,
                self.y,
                bytes([r, g, b]),
            );
        }
        let alpha = if alpha == 255 {
            String::new()
        } else {
            format!(" with alpha {alpha} (255 is right)")
        };
        write!(
            f,
            "pixel ({}, {}), {where_}: the GPU drew {}{alpha}, the reference {}; allowed",
            self.x,
            self.y,
            bytes([r, g, b]),
            bytes([rr, rg, rb])
        )?;
        for (k, a) in self.allowed.iter().enumerate() {
            let sep = if k == 0 { " " } else { " or " };
            if a.lo == a.hi {
                write!(f, "{sep}{} from {}", bytes(a.lo), a.source)?;
            } else {
                write!(
                    f,
                    "{sep}{} to {} from {}",
                    bytes(a.lo),
                    bytes(a.hi),
                    a.source
                )?;
            }
        }
        Ok(())
    }
}

/// The failures listed in full; the rest are counted ("omitted N"), as dEQP does.
pub const MAX_LISTED_FAILURES: usize = 20;

/// The result of checking one frame.
#[derive(Clone, Debug)]
pub struct FrameCheck {
    /// The counts.
    pub counts: FrameCounts,
    /// The first failures, row by row, at most [`MAX_LISTED_FAILURES`].
    pub failures: Vec<PixelFailure>,
    /// Failures not listed.
    pub omitted: usize,
    /// The nominal reference picture.
    pub reference: RgbaImage,
    /// Every pixel's verdict, row-major (for [`failures::write_images`]).
    pub verdicts: Vec<PixelVerdict>,
}

impl FrameCheck {
    /// Whether every pixel passed.
    pub fn passed(&self) -> bool {
        self.counts.failures == 0
    }

    /// The ambiguous pixels' share of the frame.
    pub fn ambiguous_share(&self) -> f64 {
        self.counts.ambiguous as f64 / self.counts.pixels.max(1) as f64
    }

    /// One paragraph: the counts, the listed failures, and how many were omitted.
    pub fn summary(&self) -> String {
        let c = &self.counts;
        let mut s = format!(
            "{} pixels: {} covered, {} background, {} ambiguous ({:.3} %), {} failed",
            c.pixels,
            c.covered,
            c.background,
            c.ambiguous,
            100.0 * self.ambiguous_share(),
            c.failures
        );
        if let Some(first) = self.failures.first() {
            s.push_str(&format!("; the first: {first}"));
        }
        s
    }

    /// Every listed failure, one a line, and how many more there are.
    pub fn failure_lines(&self) -> Vec<String> {
        let mut lines: Vec<String> = self.failures.iter().map(|f| f.to_string()).collect();
        if self.omitted > 0 {
            lines.push(format!("and {} more", self.omitted));
        }
        lines
    }

    /// Writes the GPU, reference, mask and heat pictures and a JSON record under the failure
    /// folder; returns the record's path.
    pub fn write_failure(
        &self,
        name: &str,
        gpu: &RgbaImage,
        info: &wgpu::AdapterInfo,
        context: serde_json::Value,
    ) -> Result<PathBuf> {
        self.write_failure_in(&failures::failures_dir(), name, gpu, info, context)
    }

    /// [`FrameCheck::write_failure`] into the folder `dir`.
    pub fn write_failure_in(
        &self,
        dir: &std::path::Path,
        name: &str,
        gpu: &RgbaImage,
        info: &wgpu::AdapterInfo,
        context: serde_json::Value,
    ) -> Result<PathBuf> {
        let dir = failures::write_images_in(dir, name, gpu, &self.reference, &self.verdicts)?;
        failures::write_record_in(
            &dir,
            name,
            &json!({
                "check": name,
                "adapter": failures::adapter(info),
                "precision": { "sub_pixel_bits": sub_pixel_bits(info), "sub_texel_bits": sub_texel_bits(info) },
                "context": context,
                "counts": {
                    "pixels": self.counts.pixels,
                    "covered": self.counts.covered,
                    "background": self.counts.background,
                    "ambiguous": self.counts.ambiguous,
                    "failed": self.counts.failures,
                },
                "failures": self.failure_lines(),
                "omitted": self.omitted,
                "images": dir.display().to_string(),
            }),
        )
    }
}

/// Renders `spec` on the GPU and checks the frame. Returns the GPU's frame with the check.
pub fn check_frame(
    renderer: &Renderer,
    model: &GpuModel,
    ramps: &GpuRamps,
    spec: &FrameSpec,
) -> Result<(RgbaImage, FrameCheck)> {
    let gpu = renderer.render(
        model,
        ramps,
        &FrameRequest {
            maps: None,
            style: spec.style,
            outline: spec.outline,
            width: spec.width,
            height: spec.height,
            scene: spec.scene,
        },
    )?;
    let check = verify_frame(&gpu, spec, Precision::of(&renderer.gpu.info));
    Ok((gpu, check))
}

/// Renders one of the handout's stages of `mesh` (its ramps, shading and outline) at `scene`
/// and checks the frame: [`check_frame`] for a [`crate::stages::Stage`].
#[allow(clippy::too_many_arguments)]
pub fn check_stage_frame(
    renderer: &Renderer,
    model: &GpuModel,
    mesh: &Mesh,
    edges: &EdgeMesh,
    scene: &Scene,
    stage: &crate::stages::Stage,
    width: u32,
    height: u32,
) -> Result<(RgbaImage, FrameCheck)> {
    use crate::assets::ramps::{resolve_ramp, RampRole};
    let d = resolve_ramp(RampRole::Diffuse, stage.diffuse)?;
    let s = resolve_ramp(RampRole::Specular, stage.specular)?;
    let ramps = renderer.upload_ramps(&d, &s);
    let spec = FrameSpec {
        mesh,
        edges,
        scene,
        style: stage.style,
        outline: stage.outline,
        diffuse: &d,
        specular: &s,
        width,
        height,
    };
    check_frame(renderer, model, &ramps, &spec)
}

/// The bytes an 8-bit unorm target may hold for any colour in `i`, clamped to [0, 1] first.
///
/// Vulkan converts a float f to b bits as "one of the two unsigned integers closest to
/// f·(2^b − 1)", the exact integer when f·255 is one ("should round to nearest", so rounding
/// either way is allowed); GL and D3D round to nearest, a subset. So byte k is possible for
/// some f in [lo, hi] exactly when floor(255·lo) ≤ k ≤ ceil(255·hi). The f64 product rounds
/// by 2⁻⁵³ relative at most, while the interval's ends already lie outward of every possible
/// value by f32 rounding margins (2⁻²⁴ relative), so no further widening is needed; 0 and 1
/// stay exactly 0 and 255.
pub fn unorm8_range(i: Interval) -> (u8, u8) {
    let lo = i.lo.clamp(0.0, 1.0) * 255.0;
    let hi = i.hi.clamp(0.0, 1.0) * 255.0;
    (lo.floor() as u8, hi.ceil() as u8)
}

fn allowed(source: Source, c: [Interval; 3]) -> Allowed {
    let r = c.map(unorm8_range);
    Allowed {
        source,
        lo: r.map(|x| x.0),
        hi: r.map(|x| x.1),
    }
}

/// What one frame's pixels are checked with.
struct Judge<'a> {
    spec: &'a FrameSpec<'a>,
    shading: Shading,
    light: [Interval; 3],
    bits: u32,
    background: Allowed,
    /// Whether a pixel is first tried against the inner bounds of its nominal colour.
    filtered: bool,
    /// The ramps as the inner test reads them.
    tables: (filter::RampTable, filter::RampTable),
}

impl Judge<'_> {
    /// The colour interval of a surface fragment with these varyings; `None`: unconstrained.
    fn colour(&self, c: &Candidate) -> Option<[Interval; 3]> {
        let black = [Interval::point(0.0); 3];
        if self.spec.style == Style::Unlit {
            return Some(black);
        }
        let v = c.varyings?;
        if let Some(world) = &self.spec.scene.world_lighting {
            // World-space varyings, lit by the WebGL2 course's lights; the vertex colour is
            // white, so the colour is the illumination, rounded once by that product.
            let lighting = world.lighting(self.spec.scene.camera.eye);
            let varyings = (v.position_eye, v.normal_eye);
            let illumination = match self.spec.style {
                Style::Artsy => lights_bounds::toon_illumination_between(
                    &lighting,
                    varyings,
                    (self.spec.diffuse, self.spec.specular),
                    self.bits,
                    lights_bounds::COURSE_COORDINATES,
                ),
                _ => lights_bounds::illumination_between(&lighting, varyings),
            };
            let [r, g, b, _] = lights_bounds::fragment_colour(illumination, [1.0; 4], None);
            return Some([r, g, b]);
        }
        let t = bounds::try_lighting_terms_iv(v.position_eye, v.normal_eye, self.light)?;
        let m = &self.shading;
        let spec = bounds::specular_intensity(t.h_dot_n, m.shininess);
        Some(match self.spec.style {
            Style::Unlit => black,
            Style::Phong => bounds::blinn_phong(t, m, spec),
            Style::Artsy => {
                let u = bounds::diffuse_ramp_coord(t.n_dot_l);
                let d = bounds::sample_ramp(self.spec.diffuse, u, self.bits);
                let s = bounds::sample_ramp(self.spec.specular, spec, self.bits);
                bounds::artsy(m, d, s)
            }
        })
    }

    /// The nominal reference colour of a pixel.
    fn nominal(&self, p: &Pixel) -> [u8; 4] {
        let m = &self.shading;
        let colour = if p.nominal_outline {
            [0.0, 0.0, 0.0, 1.0]
        } else if let (Some(n), Some(world)) = (&p.nominal, &self.spec.scene.world_lighting) {
            let lighting = world.lighting(self.spec.scene.camera.eye);
            let fragment = lights::Fragment {
                position: n.position_eye,
                normal: n.normal_eye,
                colour: [1.0; 4],
            };
            match self.spec.style {
                Style::Unlit => [0.0, 0.0, 0.0, 1.0],
                Style::Phong => lights::phong(&lighting, &fragment, None).to_array(),
                Style::Artsy => {
                    let (d, s) = (self.spec.diffuse, self.spec.specular);
                    lights::toon(&lighting, &fragment, d, s, None).to_array()
                }
            }
        } else if let Some(n) = &p.nominal {
            let t = bp::lighting_terms(n.position_eye.into(), n.normal_eye.into(), m.light());
            match self.spec.style {
                Style::Unlit => [0.0, 0.0, 0.0, 1.0],
                Style::Phong => bp::blinn_phong(t, m).extend(1.0).to_array(),
                Style::Artsy => ramp::artsy(t, m, self.spec.diffuse, self.spec.specular)
                    .extend(1.0)
                    .to_array(),
            }
        } else if p.triangle.is_some() {
            // The nominal triangle is degenerate: no colour to show, magenta stands out.
            [1.0, 0.0, 1.0, 1.0]
        } else {
            self.spec.scene.clear_color
        };
        to_rgba8(colour).0
    }

    /// Whether the pixel's bytes lie within the inner bounds of the colour of its nominal
    /// triangle at the nominal varyings ([`crate::reference::filter`]): a point inside that
    /// candidate's varyings, so its allowed colours are inside the candidate's colour
    /// interval, and the bytes inside the unorm range of those colours are inside the
    /// candidate's allowed range (`unorm8_range` grows with its interval). The full judgement
    /// would pass the pixel too.
    fn inner_accepts(&self, band: &Band, p: &Pixel, gpu: [u8; 4]) -> bool {
        let (Some(triangle), Some(nominal)) = (p.triangle, &p.nominal) else {
            return false;
        };
        if self.spec.scene.world_lighting.is_some() {
            // The inner bounds are the C++ course's lighting's.
            return false;
        }
        let outputs = match self.spec.style {
            Style::Phong => 5..8,
            Style::Artsy => 8..11,
            Style::Unlit => return false,
        };
        let Some(v) = band
            .candidates_of(p)
            .iter()
            .find(|c| c.triangle == triangle)
            .and_then(|c| c.varyings)
        else {
            return false;
        };
        let inside = |iv: &[Interval; 3], x: &[f32; 3]| {
            iv.iter()
                .zip(x)
                .all(|(i, &x)| i.lo <= f64::from(x) && f64::from(x) <= i.hi)
        };
        if gpu[3] != 255
            || !inside(&v.position_eye, &nominal.position_eye)
            || !inside(&v.normal_eye, &nominal.normal_eye)
        {
            return false;
        }
        let inner = filter::shading_inner(
            nominal.position_eye,
            nominal.normal_eye,
            self.shading.light().to_array(),
            &self.shading,
            &self.tables.0,
            &self.tables.1,
        );
        outputs.enumerate().all(|(c, k)| {
            let (x, r) = (inner.point[k], inner.radius[k]);
            r >= 0.0 && {
                let (lo, hi) = unorm8_range(Interval::new(x - r, x + r));
                (lo..=hi).contains(&gpu[c])
            }
        })
    }

    /// The verdict of one pixel, with the allowed ranges where it failed.
    fn judge(&self, band: &Band, p: &Pixel, gpu: [u8; 4]) -> (PixelVerdict, Option<Vec<Allowed>>) {
        let pass = match p.class {
            PixelClass::Covered => PixelVerdict::Pass,
            PixelClass::NotCovered => PixelVerdict::Skipped,
            PixelClass::Ambiguous => PixelVerdict::Ambiguous,
        };
        if p.unresolved || (self.filtered && self.inner_accepts(band, p, gpu)) {
            return (pass, None);
        }
        let black = allowed(Source::Outline, [Interval::point(0.0); 3]);
        let mut list = Vec::new();
        // The cheap sources first; surface intervals only where they are needed.
        if p.outline != Outline::No {
            list.push(black);
        }
        if p.background && p.outline != Outline::Yes {
            list.push(self.background);
        }
        let alpha = gpu[3] == 255;
        if alpha && list.iter().any(|a| a.contains(gpu)) {
            return (pass, None);
        }
        for c in band.candidates_of(p) {
            let a = match self.colour(c) {
                Some(colour) => allowed(Source::Triangle(c.triangle), colour),
                None => return (pass, None),
            };
            if alpha && a.contains(gpu) {
                return (pass, None);
            }
            list.push(a);
        }
        (PixelVerdict::Fail, Some(list))
    }
}

/// What one band contributes.
struct BandResult {
    index: usize,
    counts: FrameCounts,
    failures: Vec<PixelFailure>,
    verdicts: Vec<PixelVerdict>,
    reference: Vec<[u8; 4]>,
}

/// Checks a frame the GPU rendered for `spec` against the reference, on every core.
///
/// # Panics
/// If `gpu` is not `spec.width` × `spec.height`.
pub fn verify_frame(gpu: &RgbaImage, spec: &FrameSpec, precision: Precision) -> FrameCheck {
    let frame = spec.scene.frame(spec.width as f32 / spec.height as f32);
    verify_frame_as(gpu, spec, &frame, precision)
}

/// [`verify_frame`] against a reference that draws with the matrices of `frame` (the scene's
/// own, or those a slip of the surface vertex stage puts in their place, see
/// [`crate::reference::slips::surface_frame`]).
///
/// # Panics
/// If `gpu` is not `spec.width` × `spec.height`.
pub fn verify_frame_as(
    gpu: &RgbaImage,
    spec: &FrameSpec,
    frame: &Frame,
    precision: Precision,
) -> FrameCheck {
    verify_frame_with(gpu, spec, frame, precision, true)
}

/// [`verify_frame`] with every pixel given the full judgement (no inner test first), to test
/// that the filter changes no verdict.
pub fn verify_frame_unfiltered(
    gpu: &RgbaImage,
    spec: &FrameSpec,
    precision: Precision,
) -> FrameCheck {
    let frame = spec.scene.frame(spec.width as f32 / spec.height as f32);
    verify_frame_with(gpu, spec, &frame, precision, false)
}

fn verify_frame_with(
    gpu: &RgbaImage,
    spec: &FrameSpec,
    frame: &Frame,
    precision: Precision,
    filtered: bool,
) -> FrameCheck {
    assert_eq!(gpu.dimensions(), (spec.width, spec.height), "frame size");
    let viewport = Viewport {
        width: spec.width,
        height: spec.height,
        sub_pixel_bits: precision.sub_pixel_bits,
    };
    let world = spec
        .scene
        .world_frame(spec.width as f32 / spec.height as f32);
    let outline = spec.outline.map(|o| match o {
        OutlineStyle::Edges => OutlinePass::Edges(spec.edges),
        OutlineStyle::Inflated => OutlinePass::Inflated(&world),
    });
    let raster = match spec.scene.world_lighting {
        Some(_) => Rasterizer::new_world(spec.mesh, outline, frame, &world, viewport),
        None => Rasterizer::new(spec.mesh, outline, frame, viewport),
    };
    let shading = spec.scene.shading();
    let clear = spec.scene.clear_color.map(Interval::point);
    let judge = Judge {
        spec,
        light: iv::vec(shading.light().to_array()),
        shading,
        bits: precision.sub_texel_bits,
        background: allowed(Source::Background, [clear[0], clear[1], clear[2]]),
        filtered,
        tables: (
            filter::RampTable::new(spec.diffuse),
            filter::RampTable::new(spec.specular),
        ),
    };
    // Interleaved, so that each thread's contiguous chunk mixes the busy middle bands of the
    // frame with the empty ones at the top and bottom.
    let n = raster.band_count();
    let order: Vec<usize> = (0..n).step_by(2).chain((1..n).step_by(2)).collect();
    let mut results: Vec<BandResult> = par_chunks(&order, 1, 1, |_, chunk| {
        chunk
            .iter()
            .map(|&b| check_band(&raster.band(b), b, gpu, &judge))
            .collect::<Vec<_>>()
    })
    .into_iter()
    .flatten()
    .collect();
    results.sort_by_key(|r| r.index);

    let mut counts = FrameCounts::default();
    let mut listed = Vec::new();
    let mut verdicts = Vec::with_capacity((spec.width * spec.height) as usize);
    let mut reference = Vec::with_capacity(verdicts.capacity() * 4);
    for r in results {
        counts.add(r.counts);
        listed.extend(r.failures);
        verdicts.extend(r.verdicts);
        reference.extend(r.reference.into_iter().flatten());
    }
    listed.truncate(MAX_LISTED_FAILURES);
    FrameCheck {
        omitted: counts.failures - listed.len(),
        counts,
        failures: listed,
        reference: RgbaImage::from_raw(spec.width, spec.height, reference)
            .expect("one reference pixel per pixel"),
        verdicts,
    }
}

fn check_band(band: &Band, index: usize, gpu: &RgbaImage, judge: &Judge) -> BandResult {
    let mut counts = FrameCounts {
        pixels: band.pixels.len(),
        ..FrameCounts::default()
    };
    let mut failures = Vec::new();
    let mut verdicts = Vec::with_capacity(band.pixels.len());
    let mut reference = Vec::with_capacity(band.pixels.len());
    for (i, p) in band.pixels.iter().enumerate() {
        let (x, y) = (i as u32 % band.width, band.y0 + i as u32 / band.width);
        match p.class {
            PixelClass::Covered => counts.covered += 1,
            PixelClass::NotCovered => counts.background += 1,
            PixelClass::Ambiguous => counts.ambiguous += 1,
        }
        if p.class == PixelClass::Covered && p.outline == Outline::Yes {
            counts.outline += 1;
        }
        let g = gpu.get_pixel(x, y).0;
        let nominal = judge.nominal(p);
        let (verdict, allowed) = judge.judge(band, p, g);
        if let Some(allowed) = allowed {
            counts.failures += 1;
            if failures.len() < MAX_LISTED_FAILURES {
                failures.push(PixelFailure {
                    x,
                    y,
                    gpu: g,
                    reference: nominal,
                    class: p.class,
                    allowed,
                });
            }
        }
        verdicts.push(verdict);
        reference.push(nominal);
    }
    BandResult {
        index,
        counts,
        failures,
        verdicts,
        reference,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unorm8_ranges_round_either_way_but_keep_exact_values() {
        assert_eq!(unorm8_range(Interval::point(0.0)), (0, 0));
        assert_eq!(unorm8_range(Interval::point(1.0)), (255, 255));
        assert_eq!(unorm8_range(Interval::new(-0.5, 2.0)), (0, 255));
        // The clear colour 0.7 in f32 is 178.4999… × 1/255: 178 or 179.
        assert_eq!(unorm8_range(Interval::point(0.7)), (178, 179));
        assert_eq!(unorm8_range(Interval::new(0.5, 0.51)), (127, 131));
    }

    /// A pixel whose colour is allowed but whose alpha is not is reported by its alpha, the
    /// channel that is wrong; one wrong in both says both.
    #[test]
    fn a_wrong_alpha_is_named() {
        let allowed = vec![allowed(Source::Triangle(3), [Interval::point(0.5); 3])];
        let failure = |gpu| PixelFailure {
            x: 4,
            y: 5,
            gpu,
            reference: [128, 128, 128, 255],
            class: PixelClass::Covered,
            allowed: allowed.clone(),
        };
        let only_alpha = failure([128, 128, 128, 0]).to_string();
        assert!(
            only_alpha.contains("alpha 0 where it must be 255")
                && only_alpha.contains("(128, 128, 128) are allowed"),
            "{only_alpha}"
        );
        let both = failure([10, 128, 128, 0]).to_string();
        assert!(
            both.contains("drew (10, 128, 128) with alpha 0 (255 is right)"),
            "{both}"
        );
        let colour = failure([10, 128, 128, 255]).to_string();
        assert!(!colour.contains("alpha"), "{colour}");
    }
}
