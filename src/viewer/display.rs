//! The window's GPU side: the surface, the egui renderer, and the offscreen frame the 3D view
//! is drawn into.
//!
//! The 3D view goes into an RGBA8 unorm texture (the renderer's [`COLOR_FORMAT`], the course's
//! linear framebuffer) the size of the window, drawn by [`Renderer::draw`]. Each frame it is
//! copied texel for texel ([`Blit`]) into a **non-sRGB** view of the surface, so each window
//! pixel is the frame's byte unchanged, with the egui layer (painted without dithering) over it.
//! egui paints into its own layer only when its output changes: on a software adapter painting
//! the panel costs more than the 3D view of a small model, and while the view turns the panel
//! stays the same. Screenshots and captures read the frame back.

use std::sync::Arc;

use winit::window::Window;

use crate::error::{Error, Result};
use crate::gpu::render::{
    read_texture, target, FrameRequest, GpuModel, GpuRamps, Renderer, COLOR_FORMAT,
};
use crate::gpu::Gpu;
use crate::viewer::blit::Blit;
use crate::viewer::xput::{Copier, COPY_FORMAT};

/// The surface format to configure and the format to draw into it with: a non-sRGB 8-bit
/// format if the surface offers one (RGBA first, then BGRA), else the first format with its
/// sRGB suffix removed as a view format, so the frame's bytes reach the window unconverted.
pub fn choose_format(
    offered: &[wgpu::TextureFormat],
) -> Option<(wgpu::TextureFormat, wgpu::TextureFormat)> {
    use wgpu::TextureFormat as F;
    for wanted in [F::Rgba8Unorm, F::Bgra8Unorm] {
        if offered.contains(&wanted) {
            return Some((wanted, wanted));
        }
    }
    if let Some(f) = offered.iter().find(|f| !f.is_srgb()) {
        return Some((*f, *f));
    }
    offered.first().map(|f| (*f, f.remove_srgb_suffix()))
}

/// The offscreen 3D frame.
#[derive(Debug)]
pub struct Frame {
    /// The colour target (RGBA8 unorm; also read by the blit and copied for captures).
    pub color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    /// egui's layer: its output painted over transparent black.
    ui_view: wgpu::TextureView,
    blit_group: wgpu::BindGroup,
    /// Width and height in pixels.
    pub size: (u32, u32),
}

/// Where composed frames go.
enum Target {
    /// The window's surface, presented by the GPU.
    Surface {
        surface: wgpu::Surface<'static>,
        config: wgpu::SurfaceConfiguration,
    },
    /// A texture read back each frame and put into the window over X11 ([`Copier`]).
    Copy {
        copier: Box<Copier>,
        composed: Option<wgpu::Texture>,
    },
}

/// The surface of the window and what draws into it.
pub struct Display {
    /// The window.
    pub window: Arc<Window>,
    target: Target,
    /// The window's drawable size in pixels.
    size: (u32, u32),
    /// The format egui draws in (a non-sRGB view of the surface).
    pub view_format: wgpu::TextureFormat,
    egui: egui_wgpu::Renderer,
    blit: Blit,
    frame: Option<Frame>,
    /// The egui output the layer holds (shapes, pixels per point), while it is current.
    painted: Option<(Vec<egui::epaint::ClippedShape>, f32)>,
}

impl Display {
    /// Configures `surface` (of `window`) for `gpu`.
    pub fn new(gpu: &Gpu, window: Arc<Window>, surface: wgpu::Surface<'static>) -> Result<Display> {
        let caps = surface.get_capabilities(&gpu.adapter);
        let (format, view_format) = choose_format(&caps.formats).ok_or_else(|| {
            Error::Gpu(format!(
                "the window's surface is not supported by {}",
                gpu.describe()
            ))
        })?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: if view_format == format {
                vec![]
            } else {
                vec![view_format]
            },
            // The course's framebuffer: bytes shown as they are, no HDR or wide gamut.
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        let size = (config.width, config.height);
        Ok(Display::with_target(
            gpu,
            window,
            Target::Surface { surface, config },
            size,
            view_format,
        ))
    }

    /// Draws for `window` without a surface: each frame is composed in a texture, read back
    /// and put into the window over X11 (`view --present copy`).
    pub fn new_copying(gpu: &Gpu, window: Arc<Window>) -> Result<Display> {
        let copier = Copier::new(&window)?;
        let target = Target::Copy {
            copier: Box::new(copier),
            composed: None,
        };
        let inner = window.inner_size();
        let size = (inner.width.max(1), inner.height.max(1));
        Ok(Display::with_target(gpu, window, target, size, COPY_FORMAT))
    }

    fn with_target(
        gpu: &Gpu,
        window: Arc<Window>,
        target: Target,
        size: (u32, u32),
        view_format: wgpu::TextureFormat,
    ) -> Display {
        let options = egui_wgpu::RendererOptions {
            // Dithering adds noise meant for sRGB output; the frame must pass unchanged.
            dithering: false,
            ..Default::default()
        };
        let egui = egui_wgpu::Renderer::new(&gpu.device, view_format, options);
        Display {
            window,
            target,
            size,
            view_format,
            egui,
            blit: Blit::new(&gpu.device, view_format),
            frame: None,
            painted: None,
        }
    }

    /// The format frames reach the window in: the surface's, or [`COPY_FORMAT`] when copied.
    pub fn surface_format(&self) -> wgpu::TextureFormat {
        match &self.target {
            Target::Surface { config, .. } => config.format,
            Target::Copy { .. } => COPY_FORMAT,
        }
    }

    /// Whether frames are copied into the window rather than presented.
    pub fn copies(&self) -> bool {
        matches!(self.target, Target::Copy { .. })
    }

    /// The window's drawable size in pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Follows a window resize.
    pub fn resize(&mut self, gpu: &Gpu, width: u32, height: u32) {
        if width == 0 || height == 0 {
            return;
        }
        self.size = (width, height);
        if let Target::Surface { surface, config } = &mut self.target {
            config.width = width;
            config.height = height;
            surface.configure(&gpu.device, config);
        }
    }

    /// Makes the frame's textures at the window's size, if they are not yet.
    fn ensure_frame(&mut self, gpu: &Gpu) {
        let size = self.size();
        if self.frame.as_ref().is_some_and(|f| f.size == size) {
            return;
        }
        let extent = wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        };
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::TEXTURE_BINDING;
        let color = target(&gpu.device, extent, COLOR_FORMAT, usage);
        let depth = target(
            &gpu.device,
            extent,
            gpu.depth_format(),
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let color_view = color.create_view(&Default::default());
        let ui = target(
            &gpu.device,
            extent,
            self.view_format,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let ui_view = ui.create_view(&Default::default());
        self.painted = None;
        self.frame = Some(Frame {
            blit_group: self.blit.bind(&gpu.device, &color_view, &ui_view),
            ui_view,
            color,
            color_view,
            depth_view: depth.create_view(&Default::default()),
            size,
        });
    }

    /// Records the 3D view of `req` (whose size must be the window's) into the frame; an error,
    /// and nothing recorded, where the renderer cannot draw its outline
    /// ([`Renderer::cannot_draw`]).
    pub fn draw_3d(
        &mut self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        renderer: &Renderer,
        model: &GpuModel,
        ramps: &GpuRamps,
        req: &FrameRequest,
    ) -> Result<()> {
        self.ensure_frame(gpu);
        let frame = self.frame.as_ref().expect("made by ensure_frame");
        renderer.draw(
            encoder,
            &frame.color_view,
            &frame.depth_view,
            model,
            ramps,
            req,
        )
    }

    /// Reads the 3D frame back as RGBA8 (after the work submitted so far).
    pub fn read_frame(&self, gpu: &Gpu) -> Result<image::RgbaImage> {
        let frame = self
            .frame
            .as_ref()
            .ok_or_else(|| Error::Gpu("no frame drawn yet".into()))?;
        let (width, height) = frame.size;
        let extent = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let pixels = read_texture(gpu, &mut encoder, &frame.color, extent, 4)?;
        image::RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| Error::Gpu("readback size mismatch".into()))
    }

    /// Paints egui's output into its layer if it changed, composes the frame and the layer
    /// into the surface, submits `encoder` with it and presents. A surface that is not ready
    /// (hidden, resized meanwhile) skips the present; the 3D work is submitted all the same, so
    /// captures never depend on the window being seen.
    pub fn present(
        &mut self,
        gpu: &Gpu,
        mut encoder: wgpu::CommandEncoder,
        ctx: &egui::Context,
        output: egui::FullOutput,
    ) -> Result<()> {
        self.ensure_frame(gpu);
        let frame = self.frame.as_ref().expect("made by ensure_frame");
        let ppp = output.pixels_per_point;
        let current = output.textures_delta.is_empty()
            && self
                .painted
                .as_ref()
                .is_some_and(|(shapes, p)| *p == ppp && *shapes == output.shapes);
        let mut extra = Vec::new();
        if !current {
            let screen = egui_wgpu::ScreenDescriptor {
                size_in_pixels: [self.size.0, self.size.1],
                pixels_per_point: ppp,
            };
            for (id, deltas) in &output.textures_delta.set {
                for delta in deltas {
                    self.egui
                        .update_texture(&gpu.device, &gpu.queue, *id, delta);
                }
            }
            let shapes = output.shapes.clone();
            let jobs = ctx.tessellate(output.shapes, ppp);
            extra = self
                .egui
                .update_buffers(&gpu.device, &gpu.queue, &mut encoder, &jobs, &screen);
            let mut pass = encoder
                .begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("egui"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &frame.ui_view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                })
                .forget_lifetime();
            self.egui.render(&mut pass, &jobs, &screen);
            drop(pass);
            self.painted = Some((shapes, ppp));
        }
        match &mut self.target {
            Target::Surface { surface, config } => {
                let surface_texture = match surface.get_current_texture() {
                    wgpu::CurrentSurfaceTexture::Success(t) => Some(t),
                    wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                        // Present this one; the next frame gets a fresh configuration.
                        surface.configure(&gpu.device, config);
                        Some(t)
                    }
                    wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                        surface.configure(&gpu.device, config);
                        None
                    }
                    _ => None,
                };
                if let Some(texture) = &surface_texture {
                    let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
                        format: Some(self.view_format),
                        ..Default::default()
                    });
                    compose(&mut encoder, &view, &self.blit, &frame.blit_group);
                }
                gpu.queue
                    .submit(extra.into_iter().chain(std::iter::once(encoder.finish())));
                if let Some(texture) = surface_texture {
                    self.window.pre_present_notify();
                    gpu.queue.present(texture);
                }
            }
            Target::Copy { copier, composed } => {
                let (width, height) = frame.size;
                let extent = wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                };
                if composed.as_ref().is_none_or(|t| t.size() != extent) {
                    let usage =
                        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
                    *composed = Some(target(&gpu.device, extent, COPY_FORMAT, usage));
                }
                let texture = composed.as_ref().expect("made above");
                let view = texture.create_view(&Default::default());
                compose(&mut encoder, &view, &self.blit, &frame.blit_group);
                gpu.queue.submit(extra);
                let pixels = read_texture(gpu, &mut encoder, texture, extent, 4)?;
                copier.put(width, height, &pixels)?;
            }
        }
        for id in &output.textures_delta.free {
            self.egui.free_texture(id);
        }
        gpu.take_error()
    }
}

/// Composes the frame and egui's layer into `view`.
fn compose(
    encoder: &mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    blit: &Blit,
    group: &wgpu::BindGroup,
) {
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("compose"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                // The blit covers every pixel.
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    blit.draw(&mut pass, group);
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::TextureFormat as F;

    #[test]
    fn a_non_srgb_format_is_chosen_when_offered() {
        assert_eq!(
            choose_format(&[F::Bgra8UnormSrgb, F::Bgra8Unorm]),
            Some((F::Bgra8Unorm, F::Bgra8Unorm))
        );
        assert_eq!(
            choose_format(&[F::Bgra8Unorm, F::Rgba8Unorm]),
            Some((F::Rgba8Unorm, F::Rgba8Unorm))
        );
        assert_eq!(
            choose_format(&[F::Rgba8UnormSrgb]),
            Some((F::Rgba8UnormSrgb, F::Rgba8Unorm)),
            "else an sRGB surface through a non-sRGB view"
        );
        assert_eq!(choose_format(&[]), None);
    }
}
