//! `artrender view`: the course app as an interactive window.
//!
//! A winit window titled "Art Render" with an egui side panel ("Rendering Style", "Model",
//! ramps, light, outline), a trackball camera ([`crate::reference::trackball`]), screenshots,
//! and hot reload of shader and ramp files. The 3D view is drawn by
//! [`crate::gpu::render::Renderer::draw`], the very code of the headless frames, into an
//! offscreen RGBA8 target the size of the window, which is copied texel for texel into the
//! window under egui's panel; screenshots and script captures read that target back.
//!
//! Modules: [`state`] (what the viewer shows and how input changes it, no window or GPU),
//! [`catalog`] (the model list),
//! [`ui`] (the egui panel), [`script`] and [`runner`] (the `--script` format and its
//! frame-by-frame execution), [`watch`] (file
//! polling), [`display`] (surface, egui renderer, offscreen target), [`blit`] (frame to
//! surface), [`app`] (the event loop; opening the window and device, reloading files).

pub mod app;
pub mod blit;
pub mod catalog;
pub mod display;
mod gfx;
pub mod runner;
pub mod script;
pub mod setup;
pub mod state;
pub mod ui;
pub mod watch;
pub mod xput;

use crate::assets::ramps::{resolve_ramp, RampRole};
use crate::error::{Error, Result};
use crate::gpu::render::Style;
use setup::{load_shaders, Setup};
pub use setup::{Present, ViewerArgs};

/// Opens the viewer and runs it until the window closes or the script quits.
///
/// Every file named on the command line is read first, so a bad model, ramp, shader or script
/// fails alone, before a window opens. Returns `Ok(false)` when a script step failed.
pub fn run(args: &ViewerArgs, verbose: bool) -> Result<bool> {
    let catalog = catalog::Catalog::new(&args.models, args.models_dir.as_deref())?;
    // The first model is loaded now so that a malformed file is reported before any window.
    let first = catalog.load(catalog.initial())?;
    let diffuse = resolve_ramp(RampRole::Diffuse, &args.diffuse_ramp)?;
    let specular = resolve_ramp(RampRole::Specular, &args.specular_ramp)?;
    let shaders = load_shaders(args)?;
    let scene = crate::harness::es_render::scene_named(&args.scene).map_err(Error::Usage)?;
    let map = |path: &Option<std::path::PathBuf>, role| {
        path.as_deref()
            .map(|p| crate::assets::maps::load_map(p, role))
            .transpose()
    };
    use crate::assets::maps::MapRole;
    let maps = (
        map(&args.normal_map, MapRole::NormalMap)?,
        map(&args.texture, MapRole::Texture)?,
    );
    if maps.0.is_some() || maps.1.is_some() {
        if let Some(why) = crate::gpu::render::normal_map_refusal(Style::Phong, &scene.scene) {
            return Err(Error::Usage(why.to_string()));
        }
    }
    let script = match &args.script {
        Some(path) => Some(script::Script::load(path)?),
        None => None,
    };
    crate::files::ensure_dir(&args.screenshot_dir)?;
    let setup = Setup {
        args: args.clone(),
        verbose,
        catalog,
        first,
        diffuse,
        specular,
        shaders,
        script,
        scene,
        maps,
    };
    app::run(setup)
}
