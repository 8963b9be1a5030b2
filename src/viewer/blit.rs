//! Copying the 3D frame into the window's surface texel for texel, with the egui layer over it.
//!
//! The frame is RGBA8 and the surface is usually BGRA8, so a texture copy cannot do it. A
//! full-window triangle whose fragments `textureLoad` the texels under them, with no sampler
//! and no blending, writes each pixel of the frame unchanged where the panel does not cover it
//! (an 8-bit unorm value read as a float and written back to 8-bit unorm is exact, and the
//! layer is 0 there), and the panel, premultiplied as egui paints it, over it elsewhere. On a
//! software adapter this costs about a third of what painting the frame as an egui image did.

use crate::gpu::resources::FULL_SCREEN_VS;

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// The blit pipeline for one target format.
#[derive(Debug)]
pub struct Blit {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

/// The fragment stage, after [`FULL_SCREEN_VS`].
const FRAGMENT: &str = r"
@group(0) @binding(0) var frame: texture_2d<f32>;
// egui's output painted over transparent black: premultiplied colour and coverage.
@group(0) @binding(1) var ui: texture_2d<f32>;

@fragment
fn fs_blit(@builtin(position) p: vec4f) -> @location(0) vec4f {
    let f = textureLoad(frame, vec2i(p.xy), 0);
    let u = textureLoad(ui, vec2i(p.xy), 0);
    return vec4f(u.rgb + f.rgb * (1.0 - u.a), 1.0);
}
";

impl Blit {
    /// The pipeline writing into targets of `format`.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Blit {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("blit"),
            entries: &[texture_entry(0), texture_entry(1)],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("blit"),
            source: wgpu::ShaderSource::Wgsl(format!("{FULL_SCREEN_VS}{FRAGMENT}").into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_full_screen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_blit"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Blit { layout, pipeline }
    }

    /// The bind group reading `frame` and the egui layer `ui` (of the same size).
    pub fn bind(
        &self,
        device: &wgpu::Device,
        frame: &wgpu::TextureView,
        ui: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("blit"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(frame),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(ui),
                },
            ],
        })
    }

    /// Draws the frame and layer bound in `group` into the pass's target (of their size).
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, group: &wgpu::BindGroup) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, group, &[]);
        pass.draw(0..3, 0..1);
    }
}
