//! Whole frames of a WebGL2 term's app scene drawn with the student's vertex and fragment
//! shaders, beside the same frames drawn with artrender's solution of the pair (with the
//! student's specular model), for each of the app's three lights: "Point Light",
//! "Directional Light" and "Ambient Only".
//!
//! The fragment stage alone is held to the reference's bounds by the shading kernel; a frame
//! checks what the kernel cannot: the vertex shader, and the varyings between the two. The
//! solution's frame is the expected picture, and the tolerance is that of two programs of the
//! same maths compiled by the same compiler on the same triangles: they may order or fuse the
//! operations differently, which moves a colour by a few ulps before it is rounded to 8 bits
//! (relative 1e-6; `pow(x, s)` multiplies a relative error by `s`, at most 100 here, so 1e-4),
//! far below one step of 1/255, so a channel may differ by one step where the exact value lies
//! that close to a rounding boundary; and the same few ulps in a clip position can move a pixel
//! centre across the model's outline only where it lies within that distance of it, so a pixel
//! covered in one frame and not the other must lie on both outlines: a background pixel beside
//! it in the frame that covers it, and a covered one beside it in the other.

use std::path::Path;

use glam::{Mat4, Vec3};

use crate::error::Result;
use crate::glsl::es::{compile_program, solution_with};
use crate::glsl::terms::Term;
use crate::gpu::Gpu;
use crate::harness::es_render::{course_scene, draw, CourseScene};
use crate::harness::failures::{write_images_in, PixelVerdict};
use crate::reference::lights::SpecularModel;
use crate::reference::mesh::Mesh;
use crate::reference::ramp::Ramp;

/// The size of the frames: the app's 16:9.
pub const SIZE: (u32, u32) = (640, 360);

/// The app's background, (0.7, 0.7, 0.7), as the 8-bit value nearest it (179/255), which every
/// GPU stores exactly: a pixel of that colour in both frames is background.
const CLEAR: [f32; 4] = [179.0 / 255.0, 179.0 / 255.0, 179.0 / 255.0, 1.0];

/// The app's three lights, as its panel names them, and the point light with the model moved,
/// turned and stretched, the light and the material in colours of their own: the app's model
/// matrix is the identity and its green equals its blue, where a vertex shader that leaves out
/// the model or the normal matrix, or exchanges green and blue, draws the right picture; but
/// every model matrix and colour is legal input.
pub const SETTINGS: [&str; 4] = [
    "Point Light",
    "Directional Light",
    "Ambient Only",
    "Point Light, the model moved, turned and stretched, in colours",
];

/// The model matrix of the last of [`SETTINGS`].
fn moved() -> Mat4 {
    Mat4::from_translation(Vec3::new(0.2, -0.1, 0.3))
        * Mat4::from_rotation_y(40f32.to_radians())
        * Mat4::from_rotation_x(-25f32.to_radians())
        * Mat4::from_scale(Vec3::new(1.4, 0.8, 1.0))
}

/// The scene with one of [`SETTINGS`]: the point light, the directional light or neither
/// visible (a hidden light keeps its entry with zero intensities, as the app's do).
pub fn scene_with(term: &Term, setting: &str) -> Option<CourseScene> {
    let mut scene = course_scene(&term.scene?, SIZE.0 as f32 / SIZE.1 as f32);
    let coloured = setting.contains("moved");
    if coloured {
        scene.model = moved();
        scene.normal = scene.model.inverse().transpose();
        let m = &mut scene.uniforms.material;
        m.ambient = [0.3, 0.6, 0.9];
        m.diffuse = [0.9, 0.5, 0.2];
        m.specular = [0.6, 0.8, 1.0];
    }
    let (point, directional) = (scene.uniforms.lights[1], scene.uniforms.lights[2]);
    let colour = if coloured { [1.0, 0.85, 0.6] } else { [1.0; 3] };
    let lit = |l: crate::reference::lights::Light| crate::reference::lights::Light {
        diffuse: colour,
        specular: colour,
        ..l
    };
    let (p, d) = match setting {
        "Point Light" | "Point Light, the model moved, turned and stretched, in colours" => {
            (lit(point), directional.hidden())
        }
        "Directional Light" => (point.hidden(), lit(directional)),
        _ => (point.hidden(), directional.hidden()),
    };
    scene.uniforms.lights[1] = p;
    scene.uniforms.lights[2] = d;
    Some(scene)
}

/// What the frames of one pair showed.
#[derive(Clone, Debug, PartialEq)]
pub struct FramesOutcome {
    /// Pixels compared, over every frame.
    pub pixels: u64,
    /// The first frame that differs: its light, the difference in words, and the stem of its
    /// pictures in the report's `failures` folder.
    pub failure: Option<(String, String, String)>,
}

/// What [`compare_frames`] found.
#[derive(Clone, Debug)]
pub struct FrameComparison {
    /// Pixels covered in both frames, compared.
    pub compared: u64,
    /// Of those, pixels one step of 1/255 apart.
    pub one_step: u64,
    /// Pixels covered in one frame only, on both outlines.
    pub outline: u64,
    /// Each pixel's verdict, row by row.
    pub verdicts: Vec<PixelVerdict>,
    /// The first pixel outside the tolerance, in words.
    pub first: Option<String>,
}

/// Compares two RGBA8 frames of `size` on the background `background` by the tolerance of the
/// module's comment.
pub fn compare_frames(
    a: &[u8],
    b: &[u8],
    size: (u32, u32),
    background: [u8; 4],
) -> FrameComparison {
    let (w, h) = (size.0 as usize, size.1 as usize);
    let px = |img: &[u8], x: usize, y: usize| -> [u8; 4] {
        let i = (y * w + x) * 4;
        [img[i], img[i + 1], img[i + 2], img[i + 3]]
    };
    let covered = |img: &[u8], x: usize, y: usize| px(img, x, y) != background;
    let mut verdicts = vec![PixelVerdict::Skipped; w * h];
    let (mut compared, mut one_step, mut outline, mut first) = (0u64, 0u64, 0u64, None);
    for y in 0..h {
        for x in 0..w {
            let (ca, cb) = (covered(a, x, y), covered(b, x, y));
            let verdict = if !ca && !cb {
                PixelVerdict::Skipped
            } else if ca != cb {
                // Both outlines pass here: in the frame that covers the pixel a neighbour is
                // background, and in the other a neighbour is covered.
                let near = |img: &[u8], want: bool| {
                    [(0i64, 1i64), (0, -1), (1, 0), (-1, 0)]
                        .iter()
                        .any(|(dx, dy)| {
                            let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                            (0..w as i64).contains(&nx)
                                && (0..h as i64).contains(&ny)
                                && covered(img, nx as usize, ny as usize) == want
                        })
                };
                let (on, off) = if ca { (a, b) } else { (b, a) };
                let beside = near(on, false) && near(off, true);
                if beside {
                    outline += 1;
                    PixelVerdict::Ambiguous
                } else {
                    first.get_or_insert_with(|| {
                        format!("pixel ({x}, {y}) is drawn in one frame only, inside the model")
                    });
                    PixelVerdict::Fail
                }
            } else {
                compared += 1;
                let (pa, pb) = (px(a, x, y), px(b, x, y));
                let most = pa
                    .iter()
                    .zip(&pb)
                    .map(|(p, q)| p.abs_diff(*q))
                    .max()
                    .unwrap_or(0);
                if most > 1 {
                    first.get_or_insert_with(|| {
                        format!("pixel ({x}, {y}) is {pa:?}, and the expected frame has {pb:?}")
                    });
                    PixelVerdict::Fail
                } else {
                    one_step += u64::from(most == 1);
                    PixelVerdict::Pass
                }
            };
            verdicts[y * w + x] = verdict;
        }
    }
    FrameComparison {
        compared,
        one_step,
        outline,
        verdicts,
        first,
    }
}

/// Draws `mesh` in each of [`SETTINGS`] with the student's pair and with artrender's solution
/// of it (specular by `model`), compares them, and writes the pictures of the first frame that
/// differs into `failures` where given (`course-FILE-LIGHT-gpu.png`, `-reference.png`,
/// `-mask.png`, `-heat.png`).
#[allow(clippy::too_many_arguments)]
pub fn check_frames(
    gpu: &Gpu,
    term: &Term,
    vertex: (&str, &str, &str),
    fragment: (&str, &str, &str),
    model: SpecularModel,
    mesh: &Mesh,
    ramps: (&Ramp, &Ramp),
    failures: Option<&Path>,
) -> Result<FramesOutcome> {
    let yours = compile_program(term, vertex, fragment)?;
    let solution = |file: &str| solution_with(term, file, model).unwrap_or_default();
    let (sv, sf) = (solution(vertex.0), solution(fragment.0));
    let expected = compile_program(
        term,
        (vertex.0, "artrender's solution", &sv),
        (fragment.0, "artrender's solution", &sf),
    )?;
    let background = [179, 179, 179, 255];
    let mut pixels = 0;
    for setting in SETTINGS {
        let Some(scene) = scene_with(term, setting) else {
            continue;
        };
        let a = draw(gpu, &yours, mesh, &scene, ramps, SIZE, CLEAR)?;
        let b = draw(gpu, &expected, mesh, &scene, ramps, SIZE, CLEAR)?;
        let FrameComparison {
            compared,
            verdicts,
            first,
            ..
        } = compare_frames(&a, &b, SIZE, background);
        pixels += compared;
        if let Some(what) = first {
            let stem = format!(
                "course-{}-{}",
                fragment.0.trim_end_matches(".frag"),
                setting
                    .split(',')
                    .next()
                    .unwrap_or(setting)
                    .to_lowercase()
                    .replace(' ', "-")
                    + if setting.contains("moved") {
                        "-moved"
                    } else {
                        ""
                    }
            );
            let image = |bytes: Vec<u8>| {
                image::RgbaImage::from_raw(SIZE.0, SIZE.1, bytes).expect("a frame's size")
            };
            if let Some(dir) = failures {
                write_images_in(dir, &stem, &image(a), &image(b), &verdicts)?;
            }
            return Ok(FramesOutcome {
                pixels,
                failure: Some((setting.to_string(), what, stem)),
            });
        }
    }
    Ok(FramesOutcome {
        pixels,
        failure: None,
    })
}
