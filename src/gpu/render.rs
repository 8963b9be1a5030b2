//! The render pipelines (unlit, Phong, artsy, the two outlines) and headless frames.
//!
//! GL state follows the course apps: back-face culling for the mesh (counter-clockwise front
//! faces). The edge-mesh outline culls nothing, and its depth is pushed back by a polygon
//! offset of (1, 1) so the outline loses depth fights against the surface it lies on. The
//! inflated outline follows the WebGL2 app's `OutlineMaterial.ts`: the surface writes 1 to the
//! stencil (cleared to 0) wherever it passes the depth test, then the inflated mesh is drawn
//! with back faces culled, depth `LessEqual`, where the stencil is still 0.

use wgpu::util::DeviceExt;

use crate::error::{Error, Result};
use crate::gpu::maps::upload_maps;
pub use crate::gpu::maps::GpuMaps;
use crate::gpu::parts::{edge_quad_ranges, surface_parts};
use crate::gpu::program::{Program, ShaderSet, Stages};
pub(crate) use crate::gpu::resources::{cleared_depth, target};
pub use crate::gpu::resources::{
    ramp_bind_group, ramp_layout, ramp_sampler, ramp_texture, read_texture,
};
use crate::gpu::shaders::ShaderSources;
use crate::gpu::Gpu;
use crate::reference::edge_mesh::{EdgeMesh, EdgeVertex};
use crate::reference::mesh::Mesh;
use crate::reference::normal_map::mesh_tangents;
use crate::reference::ramp::Ramp;
use crate::reference::scene::Scene;

/// The colour target format: 8-bit unorm without sRGB encoding, as the course's framebuffer.
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// How the mesh surface is shaded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Style {
    /// Solid black: the course's starting point (stage 1).
    Unlit,
    /// Per-pixel Blinn-Phong.
    Phong,
    /// Toon shading through the diffuse and specular ramps.
    Artsy,
}

/// Which outline a frame draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum OutlineStyle {
    /// The C++ course's (and Spring 2022's) Card & Mitchell edge mesh: every edge a quad, the
    /// silhouette's pushed out by the vertex shader.
    Edges,
    /// The WebGL2 course's from Fall 2022: the mesh drawn again, each vertex moved across the
    /// screen in view space, shown where the surface left the stencil at 0.
    Inflated,
}

/// One drawable part: its own vertex and index buffers.
#[derive(Debug)]
pub(crate) struct DrawPart {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) index_count: u32,
}

impl DrawPart {
    /// Binds this part's buffers and draws its triangles with the pass's pipeline.
    pub(crate) fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        if self.index_count == 0 {
            return;
        }
        pass.set_vertex_buffer(0, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..self.index_count, 0, 0..1);
    }
}

/// A part of the edge mesh: quads whose vertices are `first_vertex..first_vertex + count` of
/// the whole edge mesh.
#[derive(Debug)]
pub(crate) struct EdgePart {
    pub(crate) draw: DrawPart,
    pub(crate) first_vertex: u32,
    pub(crate) vertex_count: u32,
}

/// A mesh and its edge mesh in GPU buffers, split into parts where one buffer would be larger
/// than the device allows (see [`crate::gpu::parts`]).
#[derive(Debug)]
pub struct GpuModel {
    pub(crate) surface: Vec<DrawPart>,
    pub(crate) edges: Vec<EdgePart>,
    pub(crate) edge_vertex_count: u32,
    /// The surface with tangents and texture coordinates (position, normal, tangent, uv), for
    /// normal mapping; `None` where the mesh has no texture coordinates (or, with them, would
    /// not fit one buffer).
    pub(crate) tangent_surface: Option<DrawPart>,
}

impl GpuModel {
    /// Whether the surface can be normal-mapped: the mesh had texture coordinates (and its
    /// vertices with them fit one buffer).
    pub fn has_texture_coordinates(&self) -> bool {
        self.tangent_surface.is_some()
    }

    /// How many parts the surface and the edge mesh were split into.
    pub fn parts(&self) -> (usize, usize) {
        (self.surface.len(), self.edges.len())
    }
}

/// The two ramp textures, bound for the artsy pipeline.
#[derive(Debug)]
pub struct GpuRamps {
    pub(crate) bind_group: wgpu::BindGroup,
}

/// What one frame shows.
#[derive(Clone, Copy, Debug)]
pub struct FrameRequest<'a> {
    /// The surface shading.
    pub style: Style,
    /// The outline pass, if one runs.
    pub outline: Option<OutlineStyle>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Light, material, camera and outline thickness.
    pub scene: &'a Scene,
    /// A normal map and a surface texture (Phong in a WebGL2 term's scene only), if the
    /// surface is normal-mapped.
    pub maps: Option<&'a GpuMaps>,
}

/// The compiled pipelines on one device.
#[derive(Debug)]
pub struct Renderer {
    pub(crate) gpu: Gpu,
    pub(crate) surface_layout: wgpu::BindGroupLayout,
    pub(crate) outline_layout: wgpu::BindGroupLayout,
    pub(crate) ramp_layout: wgpu::BindGroupLayout,
    pub(crate) sampler: wgpu::Sampler,
    /// The largest buffer a model part may use.
    max_part_bytes: u64,
    unlit: wgpu::RenderPipeline,
    phong: wgpu::RenderPipeline,
    artsy: wgpu::RenderPipeline,
    outline: wgpu::RenderPipeline,
    /// `None` where the shader set has no inflated outline (the C++ course's GLSL files) or
    /// the device no stencil.
    inflated: Option<wgpu::RenderPipeline>,
    pub(crate) world_layout: wgpu::BindGroupLayout,
    /// Phong and toon in the WebGL2 course's scene; `None` where the shader set has none
    /// (the C++ course's GLSL files).
    world: Option<[wgpu::RenderPipeline; 2]>,
    normal_layout: wgpu::BindGroupLayout,
    maps_layout: wgpu::BindGroupLayout,
    /// The normal-mapped surface; `None` as `world` is.
    normal_mapped: Option<wgpu::RenderPipeline>,
}

fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

pub(crate) const MESH_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
/// The normal-mapped surface's vertex: position, normal, tangent, texture coordinate.
pub(crate) const TANGENT_ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
    0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x2
];
/// Its size in bytes.
const TANGENT_STRIDE: u64 = 44;

pub(crate) const EDGE_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3, 3 => Float32x3];

impl Renderer {
    /// Compiles the pipelines from the WGSL `sources` on `gpu`.
    pub fn new(gpu: &Gpu, sources: &ShaderSources) -> Result<Renderer> {
        Renderer::from_set(gpu, &ShaderSet::Wgsl(sources.clone()))
    }

    /// Compiles the pipelines from `shaders` (WGSL or the course's GLSL) on `gpu`.
    pub fn from_set(gpu: &Gpu, shaders: &ShaderSet) -> Result<Renderer> {
        let device = &gpu.device;
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let surface_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("surface"),
            entries: &[uniform_entry(0, vf), uniform_entry(1, vf)],
        });
        let outline_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("outline"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::VERTEX),
                uniform_entry(1, wgpu::ShaderStages::VERTEX),
            ],
        });
        let world_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("world"),
            entries: &[
                uniform_entry(0, vf),
                uniform_entry(1, wgpu::ShaderStages::FRAGMENT),
            ],
        });
        let normal_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("normal mapped"),
            entries: &[
                uniform_entry(0, vf),
                uniform_entry(1, vf),
                uniform_entry(2, wgpu::ShaderStages::FRAGMENT),
            ],
        });
        let ramp_layout = ramp_layout(device);
        // The maps bind as the ramps do: two textures and a sampler.
        let maps_layout = ramp_layout.clone();
        let layout = |groups: &[&wgpu::BindGroupLayout]| {
            let groups: Vec<_> = groups.iter().map(|g| Some(*g)).collect();
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: None,
                bind_group_layouts: &groups,
                immediate_size: 0,
            })
        };
        let surface_pl = layout(&[&surface_layout]);
        let artsy_pl = layout(&[&surface_layout, &ramp_layout]);
        let outline_pl = layout(&[&outline_layout]);
        let world_pl = layout(&[&world_layout, &ramp_layout]);
        let normal_pl = layout(&[&normal_layout, &maps_layout]);

        let surface = |program: Program, pl: &wgpu::PipelineLayout| -> Result<_> {
            let stages = shaders.stages(gpu, program)?;
            Ok(pipeline(
                gpu,
                &stages,
                pl,
                &MESH_ATTRIBUTES,
                24,
                Pass::Surface,
                &COLOR_TARGET,
            ))
        };
        let unlit = surface(Program::Unlit, &surface_pl)?;
        let phong = surface(Program::Phong, &surface_pl)?;
        let artsy = surface(Program::Artsy, &artsy_pl)?;
        let om = shaders.stages(gpu, Program::Outline)?;
        let stride = std::mem::size_of::<EdgeVertex>() as u64;
        let outline = pipeline(
            gpu,
            &om,
            &outline_pl,
            &EDGE_ATTRIBUTES,
            stride,
            Pass::EdgeOutline,
            &COLOR_TARGET,
        );
        let world = match shaders {
            ShaderSet::Wgsl(_) => Some([
                surface(Program::WorldPhong, &world_pl)?,
                surface(Program::WorldArtsy, &world_pl)?,
            ]),
            ShaderSet::Glsl(_) => None,
        };
        let normal_mapped = match shaders {
            ShaderSet::Wgsl(_) => Some(pipeline(
                gpu,
                &shaders.stages(gpu, Program::NormalMapped)?,
                &normal_pl,
                &TANGENT_ATTRIBUTES,
                TANGENT_STRIDE,
                Pass::Surface,
                &COLOR_TARGET,
            )),
            ShaderSet::Glsl(_) => None,
        };
        let inflated = match shaders {
            ShaderSet::Wgsl(_) if gpu.has_stencil() => Some(pipeline(
                gpu,
                &shaders.stages(gpu, Program::Inflated)?,
                &outline_pl,
                &MESH_ATTRIBUTES,
                24,
                Pass::InflatedOutline,
                &COLOR_TARGET,
            )),
            _ => None,
        };
        gpu.take_error()?;
        Ok(Renderer {
            gpu: gpu.clone(),
            surface_layout,
            outline_layout,
            ramp_layout,
            sampler: ramp_sampler(device),
            max_part_bytes: device.limits().max_buffer_size,
            unlit,
            phong,
            artsy,
            outline,
            inflated,
            world_layout,
            world,
            normal_layout,
            maps_layout,
            normal_mapped,
        })
    }

    /// Uploads a normal map and a surface texture (each on where given), for
    /// [`FrameRequest::maps`].
    pub fn upload_maps(
        &self,
        normal_map: Option<&image::RgbaImage>,
        texture: Option<&image::RgbaImage>,
    ) -> GpuMaps {
        upload_maps(&self.gpu, &self.maps_layout, normal_map, texture)
    }

    /// Why this renderer cannot draw a scene of the WebGL2 course (lit in world space), where
    /// it cannot: the shader set has no such pipelines.
    pub fn cannot_draw_world(&self) -> Option<String> {
        self.world.is_none().then(|| {
            "the C++ course's GLSL files draw the C++ course's scene only (one light in eye space), not a WebGL2 term's".to_string()
        })
    }

    /// Why this renderer cannot draw `outline`, where it cannot: the shader set has no
    /// inflated outline, or the device no stencil.
    pub fn cannot_draw(&self, outline: OutlineStyle) -> Option<String> {
        if outline == OutlineStyle::Edges || self.inflated.is_some() {
            return None;
        }
        Some(if self.gpu.has_stencil() {
            "the C++ course's GLSL files have no inflated outline (it is the WebGL2 course's, from Fall 2022): use --outline edges".into()
        } else {
            format!(
                "the adapter {} offers no 32-bit depth with a stencil (DEPTH32FLOAT_STENCIL8), which the inflated outline draws with: use --outline edges",
                self.gpu.info.name
            )
        })
    }

    /// Uploads a mesh and builds and uploads its edge mesh.
    pub fn upload_model(&self, mesh: &Mesh) -> GpuModel {
        self.upload_model_with_edges(mesh, &EdgeMesh::build(mesh))
    }

    /// Uploads a mesh and an edge mesh already built from it.
    pub fn upload_model_with_edges(&self, mesh: &Mesh, edges: &EdgeMesh) -> GpuModel {
        let device = &self.gpu.device;
        let buffer = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                // wgpu rejects empty buffers; a mesh without edges draws nothing from them.
                contents: if contents.is_empty() {
                    &[0; 4]
                } else {
                    contents
                },
                usage,
            })
        };
        let part = |vertices: &[u8], triangles: &[[u32; 3]], usage| DrawPart {
            vertices: buffer("vertices", vertices, usage),
            indices: buffer(
                "indices",
                bytemuck::cast_slice(triangles),
                wgpu::BufferUsages::INDEX,
            ),
            index_count: (triangles.len() * 3) as u32,
        };
        let surface = surface_parts(mesh, self.max_part_bytes)
            .iter()
            .map(|p| {
                let usage = wgpu::BufferUsages::VERTEX;
                part(bytemuck::cast_slice(&p.vertices), &p.triangles, usage)
            })
            .collect();
        let edge_parts = edge_quad_ranges(edges.edge_count(), self.max_part_bytes)
            .into_iter()
            .map(|quads| {
                let first = quads.start * 4;
                let vertices = &edges.vertices[first..quads.end * 4];
                let triangles: Vec<[u32; 3]> = edges.triangles[quads.start * 2..quads.end * 2]
                    .iter()
                    .map(|t| t.map(|v| v - first as u32))
                    .collect();
                // Storage too: the outline kernel reads the same vertices.
                let usage = wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE;
                EdgePart {
                    draw: part(bytemuck::cast_slice(vertices), &triangles, usage),
                    first_vertex: first as u32,
                    vertex_count: vertices.len() as u32,
                }
            })
            .collect();
        let tangent_surface = mesh_tangents(mesh).and_then(|tangents| {
            let vertices: Vec<f32> = (0..mesh.positions.len())
                .flat_map(|i| {
                    let (p, n, t, uv) =
                        (mesh.positions[i], mesh.normals[i], tangents[i], mesh.uvs[i]);
                    [p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y, t.z, uv.x, uv.y]
                })
                .collect();
            let bytes = (vertices.len() * 4) as u64;
            (bytes <= self.max_part_bytes).then(|| {
                part(
                    bytemuck::cast_slice(&vertices),
                    &mesh.triangles,
                    wgpu::BufferUsages::VERTEX,
                )
            })
        });
        GpuModel {
            surface,
            edges: edge_parts,
            edge_vertex_count: edges.vertices.len() as u32,
            tangent_surface,
        }
    }

    /// Splits every model uploaded from now on into parts of at most `bytes` per buffer (the
    /// default is the device's largest buffer); tests use it to check split meshes.
    pub fn set_max_part_bytes(&mut self, bytes: u64) {
        self.max_part_bytes = bytes;
    }

    /// Uploads the diffuse and specular ramps as W × 1 textures.
    pub fn upload_ramps(&self, diffuse: &Ramp, specular: &Ramp) -> GpuRamps {
        let d = ramp_texture(&self.gpu, diffuse);
        let s = ramp_texture(&self.gpu, specular);
        GpuRamps {
            bind_group: ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler),
        }
    }

    /// The bind groups of the surface pipelines (group 0: frame and shading) and of the outline
    /// pipelines (group 0: frame and inflate frame) for a scene and aspect ratio.
    pub(crate) fn uniform_groups(
        &self,
        scene: &Scene,
        aspect: f32,
    ) -> (wgpu::BindGroup, wgpu::BindGroup) {
        let frame = self.uniform("frame", bytemuck::bytes_of(&scene.frame(aspect)));
        let world = scene.world_frame(aspect);
        let world = self.uniform("world frame", bytemuck::bytes_of(&world));
        let shading = self.uniform("shading", bytemuck::bytes_of(&scene.shading()));
        (
            self.uniform_group("surface", &self.surface_layout, &[&frame, &shading]),
            self.uniform_group("outline", &self.outline_layout, &[&frame, &world]),
        )
    }

    /// The bind group of the world pipelines (group 0: world frame and lighting) for a scene of
    /// the WebGL2 course and an aspect ratio; `None` for a scene of the C++ course.
    pub(crate) fn world_group(&self, scene: &Scene, aspect: f32) -> Option<wgpu::BindGroup> {
        let [frame, lighting] = self.world_buffers(scene, aspect)?;
        Some(self.uniform_group("world", &self.world_layout, &[&frame, &lighting]))
    }

    /// The uniform buffers of a scene of the WebGL2 course: its world frame and its lighting;
    /// `None` for a scene of the C++ course.
    fn world_buffers(&self, scene: &Scene, aspect: f32) -> Option<[wgpu::Buffer; 2]> {
        let lighting = scene.lighting_words()?;
        let frame = scene.world_frame(aspect);
        Some([
            self.uniform("world frame", bytemuck::bytes_of(&frame)),
            self.uniform("lighting", bytemuck::cast_slice(&lighting)),
        ])
    }

    /// A uniform buffer holding `bytes`.
    fn uniform(&self, label: &str, bytes: &[u8]) -> wgpu::Buffer {
        self.gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents: bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            })
    }

    /// A bind group of `layout` with `buffers` at bindings 0, 1, ...
    fn uniform_group(
        &self,
        label: &str,
        layout: &wgpu::BindGroupLayout,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(binding, buffer)| wgpu::BindGroupEntry {
                binding: binding as u32,
                resource: buffer.as_entire_binding(),
            })
            .collect();
        self.gpu
            .device
            .create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(label),
                layout,
                entries: &entries,
            })
    }

    /// The normal-mapped surface's pipeline, group 0 (world frame, lighting, the maps' flags)
    /// and vertices for `req`, or why it cannot be drawn: the scene is not a WebGL2 term's, the
    /// shading not Phong, the shader set has no such pipeline, or the model no texture
    /// coordinates.
    fn normal_mapped_draw<'m>(
        &'m self,
        model: &'m GpuModel,
        req: &FrameRequest,
        aspect: f32,
        maps: &GpuMaps,
    ) -> Result<(&'m wgpu::RenderPipeline, wgpu::BindGroup, &'m DrawPart)> {
        let refuse = |why: &str| Err(Error::Usage(why.to_string()));
        let Some(pipeline) = &self.normal_mapped else {
            return refuse("the C++ course's GLSL files have no normal mapping (it is the WebGL2 course's, from Fall 2022)");
        };
        if let Some(why) = normal_map_refusal(req.style, req.scene) {
            return refuse(why);
        }
        let (Some([frame, lighting]), Some(part)) = (
            self.world_buffers(req.scene, aspect),
            &model.tangent_surface,
        ) else {
            return refuse(NO_TEXTURE_COORDINATES);
        };
        let buffers = [&frame, &lighting, &maps.flags];
        let group = self.uniform_group("normal mapped", &self.normal_layout, &buffers);
        Ok((pipeline, group, part))
    }

    /// Renders one frame and reads it back as an RGBA8 image; an error where the renderer
    /// cannot draw the outline asked for ([`Renderer::cannot_draw`]).
    pub fn render(
        &self,
        model: &GpuModel,
        ramps: &GpuRamps,
        req: &FrameRequest,
    ) -> Result<image::RgbaImage> {
        self.gpu.check_alive()?;
        let device = &self.gpu.device;
        let size = wgpu::Extent3d {
            width: req.width,
            height: req.height,
            depth_or_array_layers: 1,
        };
        let color = target(
            device,
            size,
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = target(
            device,
            size,
            self.gpu.depth_format(),
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&Default::default());
        self.draw(&mut encoder, &color_view, &depth_view, model, ramps, req)?;
        let pixels = read_texture(&self.gpu, &mut encoder, &color, size, 4)?;
        image::RgbaImage::from_raw(req.width, req.height, pixels)
            .ok_or_else(|| Error::Gpu("readback size mismatch".into()))
    }

    /// Records one frame into `encoder`: clears `color_view` (a [`COLOR_FORMAT`] target) and
    /// `depth_view` (a target of the device's [`Gpu::depth_format`]), both `req.width` ×
    /// `req.height`, then draws the surface and, if asked, the outline; an error (and nothing
    /// recorded) where the renderer cannot draw that outline ([`Renderer::cannot_draw`]).
    ///
    /// [`Renderer::render`] and the interactive viewer both draw through here, so a window shows
    /// exactly what the headless frames (and so the tests) see.
    pub fn draw(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        color_view: &wgpu::TextureView,
        depth_view: &wgpu::TextureView,
        model: &GpuModel,
        ramps: &GpuRamps,
        req: &FrameRequest,
    ) -> Result<()> {
        // The outline's pipeline, and whether it draws the edge mesh (else the mesh inflated).
        let outline = match (req.outline, &self.inflated) {
            (None, _) => None,
            (Some(OutlineStyle::Edges), _) => Some((&self.outline, true)),
            (Some(OutlineStyle::Inflated), Some(inflated)) => Some((inflated, false)),
            (Some(o), None) => {
                return Err(Error::Usage(self.cannot_draw(o).unwrap_or_default()));
            }
        };
        let aspect = req.width as f32 / req.height as f32;
        // The surface's pipeline and group 0: the WebGL2 course's lit in world space where the
        // scene has its lighting, else the C++ course's (unlit draws black either way).
        let normal_mapped = match req.maps {
            Some(maps) => Some(self.normal_mapped_draw(model, req, aspect, maps)?),
            None => None,
        };
        let world = match (self.world_group(req.scene, aspect), &self.world) {
            (Some(group), Some([phong, artsy])) => match req.style {
                Style::Unlit => None,
                Style::Phong => Some((phong, group)),
                Style::Artsy => Some((artsy, group)),
            },
            (Some(_), None) => {
                return Err(Error::Usage(self.cannot_draw_world().unwrap_or_default()));
            }
            (None, _) => None,
        };
        let (surface_group, outline_group) = self.uniform_groups(req.scene, aspect);
        let [r, g, b, a] = req.scene.clear_color.map(f64::from);
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(cleared_depth(depth_view, self.gpu.depth_format())),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            match (&normal_mapped, &world) {
                (Some((pipeline, group, part)), _) => {
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, group, &[]);
                    pass.set_bind_group(1, &req.maps.expect("maps").textures, &[]);
                    pass.set_stencil_reference(1);
                    part.draw(&mut pass);
                }
                (None, Some((pipeline, group))) => {
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, group, &[]);
                }
                (None, None) => {
                    pass.set_pipeline(match req.style {
                        Style::Unlit => &self.unlit,
                        Style::Phong => &self.phong,
                        Style::Artsy => &self.artsy,
                    });
                    pass.set_bind_group(0, &surface_group, &[]);
                }
            }
            if normal_mapped.is_none() {
                pass.set_bind_group(1, &ramps.bind_group, &[]);
                // Where the depth test passes, the surface replaces the stencil with 1.
                pass.set_stencil_reference(1);
                for part in &model.surface {
                    part.draw(&mut pass);
                }
            }
            if let Some((pipeline, edges)) = outline {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &outline_group, &[]);
                if edges {
                    for part in &model.edges {
                        part.draw.draw(&mut pass);
                    }
                } else {
                    // Drawn where the stencil is still 0: outside the surface's pixels.
                    pass.set_stencil_reference(0);
                    for part in &model.surface {
                        part.draw(&mut pass);
                    }
                }
            }
        }
        Ok(())
    }
}

/// Why a surface of `style` in `scene` cannot be normal-mapped, where it cannot: the course
/// normal-maps Phong in its WebGL2 scenes only.
pub fn normal_map_refusal(style: Style, scene: &Scene) -> Option<&'static str> {
    if style != Style::Phong {
        return Some("a normal map is drawn with Phong shading (--shading phong), as the course's NormalMapMaterial does");
    }
    scene.world_lighting.is_none().then_some(
        "a normal map is drawn in a WebGL2 term's scene (--scene TERM): the C++ course's has no normal mapping",
    )
}

/// Why a model cannot be normal-mapped: it has no texture coordinates.
pub const NO_TEXTURE_COORDINATES: &str = "the model has no texture coordinates (a vt in every face corner), which a normal map and a texture are read at";

/// The colour target of the rendered frames.
pub(crate) const COLOR_TARGET: [Option<wgpu::ColorTargetState>; 1] =
    [Some(wgpu::ColorTargetState {
        format: COLOR_FORMAT,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    })];

/// The passes of a frame, each with the course apps' GL state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Pass {
    /// The mesh: back faces culled, depth `Less`, the stencil replaced by the reference (1)
    /// where the depth test passes.
    Surface,
    /// The edge mesh: nothing culled, depth `Less` with the polygon offset (1, 1).
    EdgeOutline,
    /// The inflated mesh (`OutlineMaterial.ts`): back faces culled, depth `LessEqual`, drawn
    /// where the stencil equals the reference (0).
    InflatedOutline,
}

/// A render pipeline for `pass` with the course's GL state.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pipeline(
    gpu: &Gpu,
    stages: &Stages,
    layout: &wgpu::PipelineLayout,
    attributes: &[wgpu::VertexAttribute],
    stride: u64,
    pass: Pass,
    targets: &[Option<wgpu::ColorTargetState>],
) -> wgpu::RenderPipeline {
    let face = |compare, pass_op| wgpu::StencilFaceState {
        compare,
        fail_op: wgpu::StencilOperation::Keep,
        depth_fail_op: wgpu::StencilOperation::Keep,
        pass_op,
    };
    let stencil_faces = match pass {
        Pass::Surface => face(
            wgpu::CompareFunction::Always,
            wgpu::StencilOperation::Replace,
        ),
        Pass::EdgeOutline => wgpu::StencilFaceState::IGNORE,
        Pass::InflatedOutline => face(wgpu::CompareFunction::Equal, wgpu::StencilOperation::Keep),
    };
    let stencil = if gpu.has_stencil() {
        wgpu::StencilState {
            front: stencil_faces,
            back: stencil_faces,
            read_mask: 0xff,
            write_mask: 0xff,
        }
    } else {
        Default::default()
    };
    gpu.device
        .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(stages.fs),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &stages.vertex,
                entry_point: Some(stages.vs),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: stride,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: wgpu::FrontFace::Ccw,
                cull_mode: if pass == Pass::EdgeOutline {
                    None
                } else {
                    Some(wgpu::Face::Back)
                },
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: gpu.depth_format(),
                depth_write_enabled: Some(true),
                depth_compare: Some(if pass == Pass::InflatedOutline {
                    wgpu::CompareFunction::LessEqual
                } else {
                    wgpu::CompareFunction::Less
                }),
                stencil,
                bias: if pass == Pass::EdgeOutline {
                    // glPolygonOffset(1, 1) of the course app.
                    wgpu::DepthBiasState {
                        constant: 1,
                        slope_scale: 1.0,
                        clamp: 0.0,
                    }
                } else {
                    Default::default()
                },
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &stages.fragment,
                entry_point: Some(stages.fs),
                compilation_options: Default::default(),
                targets,
            }),
            multiview_mask: None,
            cache: None,
        })
}
