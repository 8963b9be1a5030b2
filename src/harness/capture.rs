//! The real pipelines with their inner values captured: fragment stages that also write their
//! interpolated inputs to float targets, and the outline vertex stage writing its decisions to
//! a storage buffer.

use wgpu::util::DeviceExt;

use crate::error::{Error, Result};
use crate::gpu::program::{Program, ShaderSet};
use crate::gpu::readback::read_buffer;
use crate::gpu::render::{
    cleared_depth, pipeline, read_texture, target, GpuModel, GpuRamps, Pass, Renderer, Style,
    COLOR_TARGET, EDGE_ATTRIBUTES, MESH_ATTRIBUTES,
};
use crate::gpu::shaders::ShaderSources;
use crate::gpu::Gpu;
use crate::reference::cases::{OutlineResult, SENTINEL_WORD};
use crate::reference::edge_mesh::EdgeVertex;
use crate::reference::scene::Scene;

/// The format of the captured targets: f32 bit patterns in unsigned integers (see capture.wgsl).
const FLOAT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// One frame's fragment colours with the inputs each was shaded from.
#[derive(Clone, Debug)]
pub struct CapturedFrame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The fragment stage's colour, unclamped.
    pub color: Vec<[f32; 4]>,
    /// The interpolated eye-space position; w = 1 where a fragment was written, 0 elsewhere.
    pub position_eye: Vec<[f32; 4]>,
    /// The interpolated eye-space normal; w as for `position_eye`.
    pub normal_eye: Vec<[f32; 4]>,
}

/// The capture pipelines beside a [`Renderer`].
#[derive(Debug)]
pub struct Capture<'r> {
    renderer: &'r Renderer,
    phong: wgpu::RenderPipeline,
    artsy: wgpu::RenderPipeline,
    outline: Option<(wgpu::RenderPipeline, wgpu::BindGroupLayout)>,
    outline_decisions: bool,
}

impl<'r> Capture<'r> {
    /// Compiles the capture pipelines from the WGSL `sources` (the same as `renderer`'s).
    pub fn new(renderer: &'r Renderer, sources: &ShaderSources) -> Result<Capture<'r>> {
        Capture::from_set(renderer, &ShaderSet::Wgsl(sources.clone()))
    }

    /// Compiles the capture pipelines from `shaders` (the same as `renderer`'s).
    pub fn from_set(renderer: &'r Renderer, shaders: &ShaderSet) -> Result<Capture<'r>> {
        let gpu = &renderer.gpu;
        let device = &gpu.device;
        let layout = |groups: &[&wgpu::BindGroupLayout]| {
            let groups: Vec<_> = groups.iter().map(|g| Some(*g)).collect();
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: &groups,
                immediate_size: 0,
            })
        };
        let float = Some(wgpu::ColorTargetState {
            format: FLOAT_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        });
        let targets = [float.clone(), float.clone(), float];
        let pl = layout(&[&renderer.surface_layout, &renderer.ramp_layout]);
        let surface = |program| -> Result<_> {
            Ok(pipeline(
                gpu,
                &shaders.stages(gpu, program)?,
                &pl,
                &MESH_ATTRIBUTES,
                24,
                Pass::Surface,
                &targets,
            ))
        };
        let phong = surface(Program::PhongCapture)?;
        let artsy = surface(Program::ArtsyCapture)?;
        let outline = if gpu.has(wgpu::Features::VERTEX_WRITABLE_STORAGE) {
            let m = shaders.stages(gpu, Program::OutlineCapture)?;
            let results = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("outline capture"),
                entries: &[wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: false },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                }],
            });
            let pl = layout(&[&renderer.outline_layout, &results]);
            let stride = size_of::<EdgeVertex>() as u64;
            let p = pipeline(
                gpu,
                &m,
                &pl,
                &EDGE_ATTRIBUTES,
                stride,
                Pass::EdgeOutline,
                &COLOR_TARGET,
            );
            Some((p, results))
        } else {
            None
        };
        gpu.take_error()?;
        Ok(Capture {
            renderer,
            phong,
            artsy,
            outline,
            outline_decisions: shaders.outline_writes_decisions(),
        })
    }

    /// Renders the model with the Phong or artsy fragment stage and reads back colour and inputs.
    pub fn fragments(
        &self,
        model: &GpuModel,
        ramps: &GpuRamps,
        style: Style,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<CapturedFrame> {
        let gpu = &self.renderer.gpu;
        gpu.check_alive()?;
        let device = &gpu.device;
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let targets: Vec<_> = (0..3)
            .map(|_| target(device, size, FLOAT_FORMAT, usage))
            .collect();
        let depth = target(
            device,
            size,
            gpu.depth_format(),
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let views: Vec<_> = targets
            .iter()
            .map(|t| t.create_view(&Default::default()))
            .collect();
        let depth_view = depth.create_view(&Default::default());
        let (surface_group, _) = self
            .renderer
            .uniform_groups(scene, width as f32 / height as f32);
        let pipeline = match style {
            Style::Phong => &self.phong,
            Style::Artsy => &self.artsy,
            Style::Unlit => {
                return Err(Error::Usage(
                    "the unlit stage has no fragment inputs to capture".into(),
                ))
            }
        };
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let attachments: Vec<_> = views
                .iter()
                .map(|view| {
                    Some(wgpu::RenderPassColorAttachment {
                        view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            // Zero bits: w = 0.0 marks pixels no fragment was written to.
                            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                            store: wgpu::StoreOp::Store,
                        },
                    })
                })
                .collect();
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("capture"),
                color_attachments: &attachments,
                depth_stencil_attachment: Some(cleared_depth(&depth_view, gpu.depth_format())),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &surface_group, &[]);
            pass.set_bind_group(1, &ramps.bind_group, &[]);
            for part in &model.surface {
                part.draw(&mut pass);
            }
        }
        let mut read = |t: &wgpu::Texture| -> Result<Vec<[f32; 4]>> {
            let bytes = read_texture(gpu, &mut encoder, t, size, 16)?;
            Ok(bytemuck::pod_collect_to_vec(&bytes))
        };
        let color = read(&targets[0])?;
        let position_eye = read(&targets[1])?;
        let normal_eye = read(&targets[2])?;
        Ok(CapturedFrame {
            width,
            height,
            color,
            position_eye,
            normal_eye,
        })
    }

    /// The device.
    pub fn gpu(&self) -> &Gpu {
        &self.renderer.gpu
    }

    /// Whether the adapter can capture the outline vertex stage (vertex-stage storage writes).
    pub fn can_capture_outline(&self) -> bool {
        self.outline.is_some()
    }

    /// Whether [`Capture::outline`] returns the vertex stage's own silhouette decision and
    /// displaced position (artrender's WGSL interface), or only its clip-space position (the
    /// course's GLSL, whose `outline.vert` exposes nothing else; the rest of each result keeps
    /// the sentinel).
    pub fn outline_decisions(&self) -> bool {
        self.outline_decisions
    }

    /// Draws the edge mesh with the real outline vertex stage and returns what it decided for
    /// each edge-quad vertex. The results buffer starts filled with the sentinel.
    pub fn outline(
        &self,
        model: &GpuModel,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<Vec<OutlineResult>> {
        let Some((pipeline, layout)) = &self.outline else {
            return Err(Error::Gpu(
                "this adapter has no vertex-stage storage writes (VERTEX_WRITABLE_STORAGE)".into(),
            ));
        };
        let gpu = &self.renderer.gpu;
        gpu.check_alive()?;
        let device = &gpu.device;
        let count = model.edge_vertex_count as usize;
        let bytes = (count * size_of::<OutlineResult>()) as u64;
        let sentinel = vec![SENTINEL_WORD; count.max(1) * size_of::<OutlineResult>() / 4];
        let results = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("outline results"),
            contents: bytemuck::cast_slice(&sentinel),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("outline readback"),
            size: bytes.max(4),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // One bind group per edge part, each seeing the part's range of the results: the
        // vertex stage indexes its own vertices from 0 (ranges start 256-byte aligned, see
        // crate::gpu::parts).
        let record = size_of::<OutlineResult>() as u64;
        let groups: Vec<wgpu::BindGroup> = model
            .edges
            .iter()
            .map(|part| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout,
                    entries: &[wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                            buffer: &results,
                            offset: u64::from(part.first_vertex) * record,
                            size: std::num::NonZeroU64::new(
                                u64::from(part.vertex_count.max(1)) * record,
                            ),
                        }),
                    }],
                })
            })
            .collect();
        let (_, outline_group) = self
            .renderer
            .uniform_groups(scene, width as f32 / height as f32);
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = target(
            device,
            size,
            crate::gpu::render::COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let depth = target(
            device,
            size,
            gpu.depth_format(),
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("outline capture"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(cleared_depth(&depth_view, gpu.depth_format())),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &outline_group, &[]);
            for (part, group) in model.edges.iter().zip(&groups) {
                pass.set_bind_group(1, group, &[]);
                part.draw.draw(&mut pass);
            }
        }
        if count > 0 {
            encoder.copy_buffer_to_buffer(&results, 0, &readback, 0, bytes);
        }
        gpu.submit([encoder.finish()]);
        if count == 0 {
            return Ok(Vec::new());
        }
        Ok(bytemuck::pod_collect_to_vec(&read_buffer(gpu, &readback)?))
    }
}
