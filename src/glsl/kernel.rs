//! The shading check of a student's fragment shaders on arbitrary inputs, with no function
//! boundary to call: each case is one pixel of a full-screen draw of the student's own
//! `phong.frag` or `artsy.frag`, translated in [`crate::glsl::Mode::Kernel`] so that its inputs and uniforms
//! are set from a buffer of cases at the pixel's index. The colour comes back as bit patterns.

use wgpu::util::DeviceExt;

use crate::error::Result;
use crate::glsl::translate::Undefined;
use crate::gpu::program::{naga_shader_module, Precompiled, StageModule};
use crate::gpu::render::{
    ramp_bind_group, ramp_layout, ramp_sampler, ramp_texture, read_texture, target,
};
use crate::gpu::resources::FULL_SCREEN_VS;
use crate::gpu::Gpu;
use crate::reference::cases::{ShadingCase, ShadingResult, SENTINEL_WORD};
use crate::reference::ramp::Ramp;

/// The width of the case grid: case i is pixel (i mod WIDTH, i / WIDTH).
pub const WIDTH: u32 = 256;

/// Its target format: the colour's f32 bit patterns.
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// What a full-screen shading kernel is drawn with: a storage buffer of cases (group 0,
/// binding 0) and the ramps (group 1), the full-screen triangle as the vertex stage (the
/// fragment stage has no inputs in kernel mode), and one colour target of bit patterns.
pub struct KernelLayout {
    /// Group 0: the cases.
    pub cases: wgpu::BindGroupLayout,
    /// Group 1: the ramps and their sampler.
    pub ramps: wgpu::BindGroupLayout,
    layout: wgpu::PipelineLayout,
    vertex: wgpu::ShaderModule,
}

impl KernelLayout {
    /// The layouts and the full-screen vertex stage, labelled `label`.
    pub fn new(device: &wgpu::Device, label: &str) -> KernelLayout {
        let cases = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only: true },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let ramps = ramp_layout(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(&cases), Some(&ramps)],
            immediate_size: 0,
        });
        let vertex = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("full screen"),
            source: wgpu::ShaderSource::Wgsl(FULL_SCREEN_VS.into()),
        });
        KernelLayout {
            cases,
            ramps,
            layout,
            vertex,
        }
    }

    /// The pipeline of the kernel's fragment `stage`, drawing to a target of `format`.
    pub fn pipeline(
        &self,
        gpu: &Gpu,
        stage: &StageModule,
        format: wgpu::TextureFormat,
    ) -> Result<wgpu::RenderPipeline> {
        let fragment = naga_shader_module(gpu, stage)?;
        Ok(gpu
            .device
            .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(&stage.label),
                layout: Some(&self.layout),
                vertex: wgpu::VertexState {
                    module: &self.vertex,
                    entry_point: Some("vs_full_screen"),
                    compilation_options: Default::default(),
                    buffers: &[],
                },
                primitive: Default::default(),
                depth_stencil: None,
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &fragment,
                    entry_point: Some("main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            }))
    }
}

/// Records one full-screen draw of a kernel's `pipeline` into `target`, cleared first to the
/// sentinel (a pixel the student's shader never wrote cannot pass), with the cases (`cases`)
/// and the ramps (`ramps`) bound; only the first `rows` rows where given.
pub fn record_kernel_draw(
    encoder: &mut wgpu::CommandEncoder,
    target: &wgpu::Texture,
    pipeline: &wgpu::RenderPipeline,
    (cases, ramps): (&wgpu::BindGroup, &wgpu::BindGroup),
    rows: Option<u32>,
) {
    let view = target.create_view(&Default::default());
    let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("shading kernel"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: &view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color {
                    r: f64::from(SENTINEL_WORD),
                    g: f64::from(SENTINEL_WORD),
                    b: f64::from(SENTINEL_WORD),
                    a: f64::from(SENTINEL_WORD),
                }),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    });
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, cases, &[]);
    pass.set_bind_group(1, ramps, &[]);
    if let Some(rows) = rows {
        pass.set_scissor_rect(0, 0, target.width(), rows);
    }
    pass.draw(0..3, 0..1);
}

/// The student's Phong and artsy fragment stages as shading kernels, in which what GLSL leaves
/// undefined has one value ([`Undefined`]); [`GlslKernel::with_undefined`] gives the other's.
#[derive(Clone, Debug)]
pub struct GlslKernel {
    gpu: Gpu,
    /// The Phong and artsy pipelines, for each value of [`Undefined::ALL`].
    pipelines: Vec<[wgpu::RenderPipeline; 2]>,
    undefined: Undefined,
    cases_layout: wgpu::BindGroupLayout,
    ramp_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

impl GlslKernel {
    /// The pipelines of the set's Phong and artsy shading kernels.
    pub fn new(gpu: &Gpu, set: &Precompiled) -> Result<GlslKernel> {
        let device = &gpu.device;
        let kernels = KernelLayout::new(device, "glsl kernel");
        let pipeline = |stage: &StageModule| kernels.pipeline(gpu, stage, FORMAT);
        if set.kernels.len() != 2 * Undefined::ALL.len() {
            return Err(crate::error::Error::Shader {
                location: "GLSL".into(),
                message: "the set has no Phong and artsy shading kernels".into(),
            });
        }
        let pipelines = set
            .kernels
            .chunks(2)
            .map(|pair| Ok([pipeline(&pair[0])?, pipeline(&pair[1])?]))
            .collect::<Result<Vec<_>>>()?;
        gpu.take_error()?;
        Ok(GlslKernel {
            gpu: gpu.clone(),
            pipelines,
            undefined: Undefined::Nan,
            cases_layout: kernels.cases,
            ramp_layout: kernels.ramps,
            sampler: ramp_sampler(device),
        })
    }

    /// The device.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The same kernels with what GLSL leaves undefined given `undefined`.
    pub fn with_undefined(&self, undefined: Undefined) -> GlslKernel {
        GlslKernel {
            undefined,
            ..self.clone()
        }
    }

    /// The value these kernels give what GLSL leaves undefined.
    pub fn undefined(&self) -> Undefined {
        self.undefined
    }

    /// The most cases one draw takes: rows of [`WIDTH`] that fit one storage binding and one
    /// texture.
    fn rows_per_draw(&self) -> u32 {
        let limits = self.gpu.device.limits();
        let by_binding = limits.max_storage_buffer_binding_size
            / (WIDTH as u64 * size_of::<ShadingCase>() as u64);
        (by_binding as u32)
            .min(limits.max_texture_dimension_2d)
            .max(1)
    }

    /// Shades every case with the student's `phong.frag` and `artsy.frag`. Only the colours are
    /// observed: the other fields of each result keep the sentinel.
    pub fn run_shading(
        &self,
        cases: &[ShadingCase],
        diffuse: &Ramp,
        specular: &Ramp,
    ) -> Result<Vec<ShadingResult>> {
        let d = ramp_texture(&self.gpu, diffuse);
        let s = ramp_texture(&self.gpu, specular);
        let ramps = ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler);
        let per_draw = (self.rows_per_draw() * WIDTH) as usize;
        let sentinel = f32::from_bits(SENTINEL_WORD);
        let mut out = Vec::with_capacity(cases.len());
        for chunk in cases.chunks(per_draw) {
            let [phong, artsy] = self.draw(chunk, &ramps)?;
            out.extend(phong.iter().zip(&artsy).map(|(p, a)| ShadingResult {
                n_dot_l: sentinel,
                h_dot_n: sentinel,
                specular: sentinel,
                diffuse_coord: sentinel,
                specular_coord: sentinel,
                _pad: [sentinel; 3],
                phong: *p,
                artsy: *a,
            }));
        }
        Ok(out)
    }

    /// One full-screen draw of `phong.frag` and one of `artsy.frag` over `cases`, uploaded once
    /// (padded to whole rows with copies of the first case, whose pixels are not read).
    fn draw(&self, cases: &[ShadingCase], ramps: &wgpu::BindGroup) -> Result<[Vec<[f32; 4]>; 2]> {
        let gpu = &self.gpu;
        gpu.check_alive()?;
        let device = &gpu.device;
        let rows = (cases.len() as u32).div_ceil(WIDTH).max(1);
        let mut padded = cases.to_vec();
        padded.resize((rows * WIDTH) as usize, cases[0]);
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("glsl kernel cases"),
            contents: bytemuck::cast_slice(&padded),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glsl kernel cases"),
            layout: &self.cases_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        let size = wgpu::Extent3d {
            width: WIDTH,
            height: rows,
            depth_or_array_layers: 1,
        };
        let textures = [(); 2].map(|()| {
            target(
                device,
                size,
                FORMAT,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            )
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        let k = Undefined::ALL
            .iter()
            .position(|u| *u == self.undefined)
            .unwrap_or(0);
        for (pipeline, texture) in self.pipelines[k].iter().zip(&textures) {
            record_kernel_draw(&mut encoder, texture, pipeline, (&group, ramps), None);
        }
        // The first readback submits both draws; the second only copies.
        let mut read = |texture: &wgpu::Texture| -> Result<Vec<[f32; 4]>> {
            let bytes = read_texture(gpu, &mut encoder, texture, size, 16)?;
            let mut colours: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes);
            colours.truncate(cases.len());
            Ok(colours)
        };
        Ok([read(&textures[0])?, read(&textures[1])?])
    }
}
