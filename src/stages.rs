//! The handout's five reference stages of the sphere.

use crate::assets::ramps::{resolve_ramp, RampRole};
use crate::error::Result;
use crate::gpu::render::{FrameRequest, GpuModel, OutlineStyle, Renderer, Style};
use crate::reference::scene::Scene;

/// One stage of the handout's reference picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stage {
    /// Output file name.
    pub file: &'static str,
    /// Surface shading.
    pub style: Style,
    /// The outline drawn, if any.
    pub outline: Option<OutlineStyle>,
    /// Built-in diffuse ramp (artsy only).
    pub diffuse: &'static str,
    /// Built-in specular ramp (artsy only).
    pub specular: &'static str,
}

/// The five stages, left to right in the handout: unlit, Blinn-Phong, the standard ramps
/// (identical to Blinn-Phong), the toon ramps, and the toon ramps with outlines.
pub const STAGES: [Stage; 5] = [
    Stage {
        file: "stage1-unlit.png",
        style: Style::Unlit,
        outline: None,
        diffuse: "standard",
        specular: "standard",
    },
    Stage {
        file: "stage2-phong.png",
        style: Style::Phong,
        outline: None,
        diffuse: "standard",
        specular: "standard",
    },
    Stage {
        file: "stage3-standard-ramps.png",
        style: Style::Artsy,
        outline: None,
        diffuse: "standard",
        specular: "standard",
    },
    Stage {
        file: "stage4-toon.png",
        style: Style::Artsy,
        outline: None,
        diffuse: "toon",
        specular: "toon",
    },
    Stage {
        file: "stage5-toon-outline.png",
        style: Style::Artsy,
        outline: Some(OutlineStyle::Edges),
        diffuse: "toon",
        specular: "toon",
    },
];

/// Stage 5 with the WebGL2 course's outline (from Fall 2022) in place of the edge mesh: the
/// toon ramps, the mesh inflated behind the stencil. Not the handout's; `verify`'s frames check
/// draws it beside the five where the shaders have an inflated outline.
pub const INFLATED_OUTLINE_STAGE: Stage = Stage {
    file: "toon-inflated-outline.png",
    style: Style::Artsy,
    outline: Some(OutlineStyle::Inflated),
    diffuse: "toon",
    specular: "toon",
};

/// Phong and the toon ramps in a WebGL2 term's scene (lit in world space by several lights,
/// `world.wgsl`), the first with the inflated outline. Not the handout's; `verify`'s frames check
/// draws them with random lights beside the five where the shaders have the pipelines.
pub const WORLD_LIT_STAGES: [Stage; 2] = [
    Stage {
        file: "world-phong-inflated-outline.png",
        style: Style::Phong,
        outline: Some(OutlineStyle::Inflated),
        diffuse: "toon",
        specular: "toon",
    },
    Stage {
        file: "world-toon.png",
        style: Style::Artsy,
        outline: None,
        diffuse: "toon",
        specular: "toon",
    },
];

/// Renders one stage.
pub fn render_stage(
    renderer: &Renderer,
    model: &GpuModel,
    scene: &Scene,
    stage: &Stage,
    width: u32,
    height: u32,
) -> Result<image::RgbaImage> {
    let ramps = renderer.upload_ramps(
        &resolve_ramp(RampRole::Diffuse, stage.diffuse)?,
        &resolve_ramp(RampRole::Specular, stage.specular)?,
    );
    renderer.render(
        model,
        &ramps,
        &FrameRequest {
            maps: None,
            style: stage.style,
            outline: stage.outline,
            width,
            height,
            scene,
        },
    )
}
