//! Opening the window and a device that can draw into it.

use std::collections::HashMap;
use std::sync::Arc;

use winit::event_loop::{ActiveEventLoop, OwnedDisplayHandle};
use winit::window::Window;

use crate::error::{Error, Result};
use crate::gpu::render::{GpuMaps, GpuModel, GpuRamps, Renderer};
use crate::gpu::{BackendChoice, Gpu};
use crate::viewer::display::Display;
use crate::viewer::setup::{Present, Setup};

/// The window's GPU side, made when the event loop starts.
pub(crate) struct Gfx {
    pub(crate) gpu: Gpu,
    pub(crate) display: Display,
    pub(crate) renderer: Renderer,
    pub(crate) models: HashMap<usize, GpuModel>,
    pub(crate) ramps: GpuRamps,
    /// The normal map and texture of `--normal-map` and `--texture`, where one is given.
    pub(crate) maps: Option<GpuMaps>,
    pub(crate) egui_state: egui_winit::State,
    // Surfaces must not outlive their instance (none when frames are copied).
    _instance: Option<wgpu::Instance>,
}

/// Opens the window and a device that can draw into it, trying the backends in order.
pub(crate) fn open(
    setup: &Setup,
    handle: &OwnedDisplayHandle,
    event_loop: &ActiveEventLoop,
    ctx: &egui::Context,
) -> Result<Gfx> {
    let attributes = Window::default_attributes()
        .with_title("Art Render")
        .with_inner_size(winit::dpi::LogicalSize::new(1024.0, 768.0));
    let window = Arc::new(event_loop.create_window(attributes).map_err(|e| {
        Error::Usage(format!(
            "cannot open a window: {}",
            without_source_location(&e.to_string())
        ))
    })?);
    if setup.args.present == Present::Copy {
        // No surface is made: the adapter is chosen as for headless work.
        let gpu = Gpu::new(setup.args.backend)?;
        let display = Display::new_copying(&gpu, window)?;
        return finish(setup, ctx, gpu, display, None);
    }
    let tries: &[BackendChoice] = match setup.args.backend {
        BackendChoice::Auto => &[BackendChoice::Vulkan, BackendChoice::Gl],
        BackendChoice::Vulkan => &[BackendChoice::Vulkan],
        BackendChoice::Gl => &[BackendChoice::Gl],
    };
    let mut why = Vec::new();
    for backend in tries {
        // GL (EGL) needs the display connection to make surfaces; Vulkan ignores it.
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle(Box::new(handle.clone()));
        desc.backends = backend.backends();
        let instance = wgpu::Instance::new(desc);
        let surface = match instance.create_surface(window.clone()) {
            Ok(s) => s,
            Err(e) => {
                why.push(format!("{backend:?}: {e}"));
                continue;
            }
        };
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: Some(&surface),
            apply_limit_buckets: false,
        };
        let adapter = match pollster::block_on(instance.request_adapter(&options)) {
            Ok(a) => a,
            Err(e) => {
                why.push(format!("{backend:?}: {e}"));
                continue;
            }
        };
        let gpu = Gpu::from_adapter(adapter)?;
        let display = Display::new(&gpu, window.clone(), surface)?;
        return finish(setup, ctx, gpu, display, Some(instance));
    }
    Err(Error::NoAdapter {
        detail: format!(" that can draw into the window ({})", why.join("; ")),
    })
}

/// The rest of the window's GPU side once it has a device and a display.
fn finish(
    setup: &Setup,
    ctx: &egui::Context,
    gpu: Gpu,
    display: Display,
    instance: Option<wgpu::Instance>,
) -> Result<Gfx> {
    if setup.verbose {
        eprintln!("adapter: {}", gpu.describe());
        if display.copies() {
            eprintln!(
                "frames copied into the window over X11 as {:?}",
                display.surface_format()
            );
        } else {
            eprintln!(
                "surface: {:?}, drawn through a {:?} view",
                display.surface_format(),
                display.view_format
            );
        }
    }
    let renderer = Renderer::from_set(&gpu, &setup.shaders)?;
    let mut models = HashMap::new();
    models.insert(setup.catalog.initial(), renderer.upload_model(&setup.first));
    let ramps = renderer.upload_ramps(&setup.diffuse, &setup.specular);
    let (normal_map, texture) = &setup.maps;
    let maps = (normal_map.is_some() || texture.is_some())
        .then(|| renderer.upload_maps(normal_map.as_ref(), texture.as_ref()));
    let max_side = gpu.device.limits().max_texture_dimension_2d as usize;
    let egui_state = egui_winit::State::new(
        ctx.clone(),
        egui::ViewportId::ROOT,
        &display.window,
        Some(display.window.scale_factor() as f32),
        None,
        Some(max_side),
    );
    Ok(Gfx {
        gpu,
        display,
        renderer,
        models,
        ramps,
        maps,
        egui_state,
        _instance: instance,
    })
}

/// winit's operating-system errors without the place in winit's source they were raised at
/// (`os error at …/winit-0.30.13/src/platform_impl/linux/mod.rs:765: `), a path of the machine
/// artrender was built on that means nothing to its user.
pub(crate) fn without_source_location(text: &str) -> String {
    let Some(rest) = text.strip_prefix("os error at ") else {
        return text.to_string();
    };
    let Some(at) = rest.find(".rs:") else {
        return text.to_string();
    };
    let after = rest[at + 4..].trim_start_matches(|c: char| c.is_ascii_digit());
    after.strip_prefix(": ").unwrap_or(after).to_string()
}
