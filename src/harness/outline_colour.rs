//! The diagnosis of `outline.frag`, the course's opaque black: judged on its own pixels, so a
//! wrong `phong.frag` or `outline.vert` elsewhere does not leave it unjudged.
//!
//! The course app draws two pipelines with `outline.frag`: stage 1's unlit surface (with
//! `phong.vert`) and the outline quads (with `outline.vert`). Each view is drawn with both,
//! twice, over two different background colours: a pixel the same in both pictures was drawn
//! by `outline.frag` (nothing blends), and must be stored as opaque black, (0, 0, 0, 255), as the
//! RGBA8 framebuffer keeps it; a pixel that differs is background. Where no pixel was drawn the
//! file cannot be judged, and the diagnosis says so.

use crate::error::Result;
use crate::gpu::render::{FrameRequest, OutlineStyle, Renderer, Style};
use crate::harness::diagnose::FileDiagnosis;
use crate::harness::properties::{Models, View};

/// Two background colours no stored black equals.
const BACKGROUNDS: [[f32; 4]; 2] = [[1.0, 1.0, 1.0, 1.0], [1.0, 0.0, 1.0, 0.0]];

/// The pictures' size: enough pixels to see the outline, few enough to cost nothing.
const SIZE: (u32, u32) = (96, 72);

/// Diagnoses `file` (the user's name for outline.frag) on `views` of `models`.
pub fn diagnose_outline_colour(
    renderer: &Renderer,
    models: &Models,
    views: &[View],
    file: &str,
) -> Result<FileDiagnosis> {
    let d =
        crate::assets::ramps::resolve_ramp(crate::assets::ramps::RampRole::Diffuse, "standard")?;
    let s =
        crate::assets::ramps::resolve_ramp(crate::assets::ramps::RampRole::Specular, "standard")?;
    let ramps = renderer.upload_ramps(&d, &s);
    let (mut drawn, mut wrong) = (0usize, None);
    for view in views {
        let (_, _, gpu_model) = models.get(view.model % models.len());
        let pictures = BACKGROUNDS
            .iter()
            .map(|background| {
                let mut scene = view.scene();
                scene.clear_color = *background;
                renderer.render(
                    gpu_model,
                    &ramps,
                    &FrameRequest {
                        maps: None,
                        style: Style::Unlit,
                        outline: Some(OutlineStyle::Edges),
                        width: SIZE.0,
                        height: SIZE.1,
                        scene: &scene,
                    },
                )
            })
            .collect::<Result<Vec<_>>>()?;
        for (a, b) in pictures[0].pixels().zip(pictures[1].pixels()) {
            if a != b {
                continue;
            }
            drawn += 1;
            if a.0 != [0, 0, 0, 255] && wrong.is_none() {
                wrong = Some(a.0);
            }
        }
    }
    let (verdict, sentence) = match (drawn, wrong) {
        (0, _) => (
            "unjudged",
            format!("{file} is not judged: the pictures drawn with it show none of its pixels (phong.vert and outline.vert put nothing on the screen)"),
        ),
        (_, None) => (
            "pass",
            format!("{file}: opaque black on each of the {drawn} pixels it draws"),
        ),
        (_, Some([r, g, b, a])) => (
            "fail",
            format!("{file} writes ({r}, {g}, {b}, {a}) where the course's outline colour is opaque black, (0, 0, 0, 255) as the framebuffer stores it: write color = vec4(0.0, 0.0, 0.0, 1.0)"),
        ),
    };
    Ok(FileDiagnosis {
        file: file.to_string(),
        verdict,
        slips: Vec::new(),
        alternatives: Vec::new(),
        sentence,
        terms: match verdict {
            "pass" => Vec::new(),
            _ => vec![format!(
                "{drawn} pixels drawn by {file} in {} views of stage 1's unlit surface and its outline",
                views.len()
            )],
        },
        pictures: None,
    })
}
