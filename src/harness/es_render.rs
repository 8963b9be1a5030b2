//! The course app's scene drawn with a WebGL2 term's own vertex and fragment shaders, through
//! the translation ([`crate::glsl::es::compile_program`]): the camera, lights and material of
//! the term's app, a model, the depth test and back faces culled as GopherGfx draws them.

use glam::{Mat4, Quat, Vec3};
use wgpu::util::DeviceExt;

use crate::error::Result;
use crate::glsl::es::translate::SCENE_VEC4S;
use crate::glsl::es::EsProgram;
use crate::glsl::terms::SceneFacts;
use crate::gpu::program::{naga_shader_module, StageModule};
use crate::gpu::render::{ramp_sampler, ramp_texture, read_texture};
use crate::gpu::Gpu;
use crate::harness::lights::LightsCase;
use crate::reference::camera::Camera;
use crate::reference::lights::{Fragment, Light, Material, SpecularModel, MAX_LIGHTS};
use crate::reference::mesh::Mesh;
use crate::reference::ramp::Ramp;
use crate::reference::scene::{Scene, WorldLighting};

/// The app's uniforms: the lights, material and eye (as a case holds them) and the matrices.
#[derive(Clone, Debug)]
pub struct CourseScene {
    /// The lights, material and eye.
    pub uniforms: LightsCase,
    /// Object to world.
    pub model: Mat4,
    /// World to view.
    pub view: Mat4,
    /// View to clip space, GL's depth range (−w to w).
    pub projection: Mat4,
    /// The model matrix's inverse transpose.
    pub normal: Mat4,
}

/// The term's app scene for a target of `aspect` (width / height): the orbit camera at its
/// distance turned by Ry · Rx, the ambient light, the point light at the light's position and
/// the directional light towards it hidden, so `numLights` is 3.
pub fn course_scene(facts: &SceneFacts, aspect: f32) -> CourseScene {
    let (rotation, eye) = orbit(facts);
    let view = Mat4::from_rotation_translation(rotation, eye).inverse();
    let projection =
        Mat4::perspective_rh_gl(facts.fovy_degrees.to_radians(), aspect, 0.1, facts.far);
    let lit = term_lighting(facts);
    let model = Mat4::IDENTITY;
    CourseScene {
        uniforms: LightsCase {
            lights: lit.lights,
            count: lit.count,
            material: lit.material,
            eye_position: eye.into(),
            specular_model: lit.specular_model,
            fragment: Fragment {
                position: [0.0; 3],
                normal: [0.0, 0.0, 1.0],
                colour: [1.0; 4],
            },
            texture: None,
        },
        model,
        view,
        projection,
        normal: model.inverse().transpose(),
    }
}

/// The orbit camera's turn, Ry · Rx, and its eye at the facts' distance from the origin.
fn orbit(facts: &SceneFacts) -> (Quat, Vec3) {
    let (x, y) = facts.orbit_degrees;
    let rotation = Quat::from_rotation_y(y.to_radians()) * Quat::from_rotation_x(x.to_radians());
    (rotation, rotation * Vec3::new(0.0, 0.0, facts.distance))
}

/// The term's app lights and material: the ambient light, the point light at the light's
/// position and the directional light towards it hidden, so `numLights` is 3; the specular
/// term by reflection, as the course's own shader takes it.
fn term_lighting(facts: &SceneFacts) -> WorldLighting {
    let mut lights = [Light::ambient([0.0; 3]); MAX_LIGHTS];
    lights[0] = Light::ambient([facts.ambient; 3]);
    lights[1] = Light::point(facts.light, [1.0; 3]);
    lights[2] = Light::directional(facts.light, [1.0; 3]).hidden();
    let (ka, kd, ks, shininess) = facts.material;
    WorldLighting {
        lights,
        count: 3,
        material: Material {
            ambient: ka,
            diffuse: kd,
            specular: ks,
            shininess,
        },
        specular_model: SpecularModel::Reflection,
    }
}

/// A scene for artrender's renderer and the outline its app draws.
#[derive(Clone, Copy, Debug)]
pub struct NamedScene {
    /// The scene.
    pub scene: Scene,
    /// Whether its app's outline is the inflated mesh (the WebGL2 course's from Fall 2022),
    /// not the edge mesh (the C++ course's and Spring 2022's).
    pub inflated_outline: bool,
}

/// The scene `name` names for artrender's renderer: `handout` (the C++ course's app) or a
/// WebGL2 term with an app scene ([`term_scene`]); an error listing the names otherwise.
pub fn scene_named(name: &str) -> std::result::Result<NamedScene, String> {
    use crate::glsl::terms::{Era, Role, TERMS};
    if name == "handout" {
        return Ok(NamedScene {
            scene: Scene::course_default(),
            inflated_outline: false,
        });
    }
    let webgl = || TERMS.iter().filter(|t| t.era == Era::WebGl2);
    if let Some(term) = webgl().find(|t| t.name == name) {
        if let Some(facts) = &term.scene {
            return Ok(NamedScene {
                scene: term_scene(facts),
                inflated_outline: term.name_in("outline.vert", Role::LeftNormal).is_none(),
            });
        }
    }
    let names: Vec<&str> = std::iter::once("handout")
        .chain(webgl().filter(|t| t.scene.is_some()).map(|t| t.name))
        .collect();
    Err(format!(
        "unknown scene `{name}`: the scenes are {}",
        names.join(", ")
    ))
}

/// The term's app scene for artrender's renderer: its orbit camera (near 0.1), lights,
/// material, outline thickness and background, the model unmoved.
pub fn term_scene(facts: &SceneFacts) -> Scene {
    let (rotation, eye) = orbit(facts);
    Scene {
        camera: Camera {
            eye,
            target: Vec3::ZERO,
            up: rotation * Vec3::Y,
            fovy_deg: facts.fovy_degrees,
            near: 0.1,
            far: facts.far,
        },
        thickness: facts.thickness,
        world_lighting: Some(term_lighting(facts)),
        ..Scene::course_default()
    }
}

impl CourseScene {
    /// The scene's buffer of [`crate::glsl::es::translate::Flavour::Render`]: the case's words,
    /// then the four matrices, column by column.
    pub fn words(&self) -> Vec<u32> {
        let mut w = self.uniforms.words().to_vec();
        for m in [self.model, self.view, self.projection, self.normal] {
            w.extend(m.to_cols_array().map(f32::to_bits));
        }
        debug_assert_eq!(w.len(), SCENE_VEC4S as usize * 4);
        w
    }
}

/// Draws `mesh` with `program` over `scene` into a `width` × `height` RGBA8 picture, top row
/// first, cleared to `clear`; the ramps are the toon shader's (the surface texture, where a
/// file reads one, is the diffuse ramp, as the app's unit 0 holds).
pub fn draw(
    gpu: &Gpu,
    program: &EsProgram,
    mesh: &Mesh,
    scene: &CourseScene,
    ramps: (&Ramp, &Ramp),
    (width, height): (u32, u32),
    clear: [f32; 4],
) -> Result<Vec<u8>> {
    let device = &gpu.device;
    let module = |m: &naga::Module, label: &str| {
        naga_shader_module(
            gpu,
            &StageModule {
                label: label.to_string(),
                module: m.clone(),
            },
        )
    };
    let vs = module(&program.vertex, &program.files.0)?;
    let fs = module(&program.fragment, &program.files.1)?;
    let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("es scene"),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    });
    let textures = textures_layout(device);
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("es render"),
        bind_group_layouts: &[Some(&scene_layout), Some(&textures)],
        immediate_size: 0,
    });
    let attribute = |location: u32, format: wgpu::VertexFormat, stride: u64| {
        (
            stride,
            [wgpu::VertexAttribute {
                format,
                offset: 0,
                shader_location: location,
            }],
        )
    };
    let attributes = [
        attribute(0, wgpu::VertexFormat::Float32x3, 12),
        attribute(1, wgpu::VertexFormat::Float32x3, 12),
        attribute(2, wgpu::VertexFormat::Float32x4, 16),
        attribute(3, wgpu::VertexFormat::Float32x2, 8),
    ];
    let buffers: Vec<Option<wgpu::VertexBufferLayout>> = attributes
        .iter()
        .map(|(stride, a)| {
            Some(wgpu::VertexBufferLayout {
                array_stride: *stride,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: a,
            })
        })
        .collect();
    const COLOUR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
    const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("es render"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &vs,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            buffers: &buffers,
        },
        primitive: wgpu::PrimitiveState {
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: Some(wgpu::Face::Back),
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &fs,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOUR,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let init = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
    };
    let vertex = wgpu::BufferUsages::VERTEX;
    let n = mesh.positions.len();
    let positions = init("positions", bytemuck::cast_slice(&mesh.positions), vertex);
    let normals = init("normals", bytemuck::cast_slice(&mesh.normals), vertex);
    let colours = init(
        "colours",
        bytemuck::cast_slice(&vec![[1.0f32; 4]; n]),
        vertex,
    );
    let uvs = init("uvs", bytemuck::cast_slice(&vec![[0.0f32; 2]; n]), vertex);
    let indices = init(
        "indices",
        bytemuck::cast_slice(&mesh.triangles),
        wgpu::BufferUsages::INDEX,
    );
    let words = scene.words();
    let uniforms = init(
        "es scene",
        bytemuck::cast_slice(&words),
        wgpu::BufferUsages::STORAGE,
    );
    let scene_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("es scene"),
        layout: &scene_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: uniforms.as_entire_binding(),
        }],
    });
    let (d, s) = (ramp_texture(gpu, ramps.0), ramp_texture(gpu, ramps.1));
    let texture_group = textures_group(device, &textures, &d, &s);
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let colour = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("es render colour"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: COLOUR,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let depth = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("es render depth"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let view = colour.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("es render"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        r: f64::from(clear[0]),
                        g: f64::from(clear[1]),
                        b: f64::from(clear[2]),
                        a: f64::from(clear[3]),
                    }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &scene_group, &[]);
        pass.set_bind_group(1, &texture_group, &[]);
        for (slot, buffer) in [&positions, &normals, &colours, &uvs].iter().enumerate() {
            pass.set_vertex_buffer(slot as u32, buffer.slice(..));
        }
        pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..mesh.triangles.len() as u32 * 3, 0, 0..1);
    }
    let pixels = read_texture(gpu, &mut encoder, &colour, size, 4)?;
    gpu.take_error()?;
    Ok(pixels)
}

/// The textures of group 1: the ramps (bindings 0 and 1), their sampler (2) and the surface
/// texture (3).
fn textures_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let texture = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("es textures"),
        entries: &[
            texture(0),
            texture(1),
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
            texture(3),
        ],
    })
}

/// Group 1's bind group: the ramps, their sampler, and the diffuse ramp as the surface texture.
fn textures_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    diffuse: &wgpu::Texture,
    specular: &wgpu::Texture,
) -> wgpu::BindGroup {
    let (d, s) = (
        diffuse.create_view(&Default::default()),
        specular.create_view(&Default::default()),
    );
    let sampler = ramp_sampler(device);
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("es textures"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&d),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&s),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: wgpu::BindingResource::TextureView(&d),
            },
        ],
    })
}
