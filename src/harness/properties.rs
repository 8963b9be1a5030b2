//! The properties, run through proptest: many cases per GPU dispatch, and on failure proptest
//! shrinks the batch to a minimal failing case, which is recorded (see [`super::failures`]).

use glam::{Mat4, Quat, Vec3};
use proptest::prelude::*;
use proptest::test_runner::{
    Config, FileFailurePersistence, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner,
};
use serde_json::json;

use crate::assets::models::builtin;
use crate::gpu::render::{GpuModel, Renderer, Style};
use crate::harness::capture::Capture;
use crate::harness::edges::{check_edges, check_edges_by_clip, check_edges_on_device, EdgeStats};
use crate::harness::failures;
use crate::harness::fragments::{check_frame, frame_images};
use crate::harness::kernels::Kernels;
use crate::harness::run::ramp_pair;
pub use crate::harness::run::{Progress, PropertyConfig, PropertyFailure, ShadingRunner};
use crate::harness::shading::{make_case, number, vector, UNIFORMS_PER_CASE};
use crate::harness::sub_texel_bits;
use crate::reference::camera::Camera;
use crate::reference::edge_mesh::EdgeMesh;
use crate::reference::mesh::Mesh;
use crate::reference::scene::Scene;

fn runner(cfg: &PropertyConfig) -> TestRunner {
    let config = Config {
        cases: cfg.cases,
        failure_persistence: cfg
            .regressions
            .map(|p| Box::new(FileFailurePersistence::Direct(p)) as Box<_>),
        max_shrink_iters: 2048,
        ..Config::default()
    };
    match cfg.seed {
        Some(seed) => {
            let mut bytes = [0u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &bytes))
        }
        None => TestRunner::new(config),
    }
}

fn uniforms() -> impl Strategy<Value = [f32; UNIFORMS_PER_CASE]> {
    proptest::array::uniform30(0.0f32..1.0)
}

/// Kernel property: every shading sample's every observed output lies in its interval.
/// Returns the number of samples verified.
///
/// `cfg.cases` batches of `cfg.batch` counter cases ([`super::streamed`]): artrender's kernel
/// makes them itself and streams; a student's fragment shaders get them uploaded. A failure is
/// shrunk afterwards and recorded, and the seed reproduces it.
pub fn shading_property<'a>(
    shader: impl Into<ShadingRunner<'a>>,
    cfg: &PropertyConfig,
) -> Result<u64, PropertyFailure> {
    match shader.into() {
        ShadingRunner::Kernel(k) => super::streamed::streamed_shading_property(k, cfg),
        runner => super::streamed::uploaded_shading_property(runner, cfg),
    }
}

impl View {
    /// The view as JSON with named fields (degrees, object-space units).
    pub fn to_json(&self) -> serde_json::Value {
        json!({
            "model": self.model,
            "yaw_degrees": self.yaw,
            "pitch_degrees": self.pitch,
            "distance": self.distance,
            "vertical_field_of_view_degrees": self.fovy,
            "model_scale": self.scale,
            "model_rotation_axis": self.rotation.0,
            "model_rotation_radians": self.rotation.1,
            "model_translation": self.translation,
            "outline_thickness": self.thickness,
        })
    }

    /// The view in words.
    pub fn describe(&self) -> String {
        format!(
            "camera at yaw {}°, pitch {}°, distance {}, field of view {}°; the model scaled by {}, turned {} rad about {}, moved by {}; outline thickness {}",
            number(f64::from(self.yaw)),
            number(f64::from(self.pitch)),
            number(f64::from(self.distance)),
            number(f64::from(self.fovy)),
            vector(&self.scale),
            number(f64::from(self.rotation.1)),
            vector(&self.rotation.0),
            vector(&self.translation),
            number(f64::from(self.thickness)),
        )
    }
}

/// A random view: camera orbit, distance and field of view, a model transform with rotation,
/// translation and non-uniform scale (so a normal matrix that is not the inverse transpose is
/// caught), and the outline thickness (so a shader that ignores it, or uses the course's 0.01
/// in its place, is caught).
#[derive(Clone, Debug)]
pub struct View {
    /// Which built-in model (index into the list the property uses).
    pub model: usize,
    /// Camera yaw, degrees.
    pub yaw: f32,
    /// Camera pitch, degrees.
    pub pitch: f32,
    /// Eye distance from the origin.
    pub distance: f32,
    /// Vertical field of view, degrees.
    pub fovy: f32,
    /// Non-uniform model scale.
    pub scale: [f32; 3],
    /// Model rotation (axis direction, angle in radians).
    pub rotation: ([f32; 3], f32),
    /// Model translation.
    pub translation: [f32; 3],
    /// Outline thickness, object-space units.
    pub thickness: f32,
}

impl View {
    /// The scene for this view.
    pub fn scene(&self) -> Scene {
        let mut scene = Scene::course_default();
        let camera = Camera {
            eye: Vec3::new(0.0, 0.0, self.distance),
            fovy_deg: self.fovy,
            near: 0.1,
            ..Camera::course_default()
        };
        scene.camera = camera.orbit(self.yaw, self.pitch);
        let axis = Vec3::from(self.rotation.0)
            .try_normalize()
            .unwrap_or(Vec3::Y);
        scene.model = Mat4::from_scale_rotation_translation(
            Vec3::from(self.scale),
            Quat::from_axis_angle(axis, self.rotation.1),
            Vec3::from(self.translation),
        );
        scene.thickness = self.thickness;
        scene
    }
}

/// Random views over `models` models.
pub fn views(models: usize) -> impl Strategy<Value = View> {
    let v3 = |lo: f32, hi: f32| (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| [x, y, z]);
    (
        0..models,
        -180.0f32..180.0,
        -85.0f32..85.0,
        2.5f32..8.0,
        15.0f32..70.0,
        v3(0.4, 2.0),
        (v3(-1.0, 1.0), 0.0f32..std::f32::consts::TAU),
        v3(-0.3, 0.3),
        // Around the course's 0.01, a factor of 5 either way.
        0.002f32..0.05,
    )
        .prop_map(
            |(model, yaw, pitch, distance, fovy, scale, rotation, translation, thickness)| View {
                model,
                yaw,
                pitch,
                distance,
                fovy,
                scale,
                rotation,
                translation,
                thickness,
            },
        )
}

/// The built-in models the camera properties run over (the 330k-triangle blob has its own
/// test with fewer views).
pub const VIEW_MODELS: [&str; 3] = ["sphere", "cube", "torus"];

/// Uploaded models and their edge meshes.
pub struct Models {
    meshes: Vec<(EdgeMesh, GpuModel)>,
    sources: Vec<Mesh>,
}

impl Models {
    /// Uploads the named built-in models.
    ///
    /// # Panics
    /// If a name is not a built-in model.
    pub fn new(renderer: &Renderer, names: &[&str]) -> Models {
        let meshes: Vec<_> = names
            .iter()
            .map(|n| builtin(n).expect("built-in model"))
            .collect();
        Models::from_meshes(renderer, &meshes)
    }

    /// Uploads the given meshes with their edge meshes.
    pub fn from_meshes(renderer: &Renderer, meshes: &[Mesh]) -> Models {
        let sources = meshes.to_vec();
        let meshes = meshes
            .iter()
            .map(|mesh| {
                let edges = EdgeMesh::build(mesh);
                let gpu = renderer.upload_model_with_edges(mesh, &edges);
                (edges, gpu)
            })
            .collect();
        Models { meshes, sources }
    }

    /// How many models there are.
    pub fn len(&self) -> usize {
        self.meshes.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.meshes.is_empty()
    }

    /// Model `i`: the mesh, its edge mesh and its GPU buffers.
    pub fn get(&self, i: usize) -> (&Mesh, &EdgeMesh, &GpuModel) {
        let (edges, gpu) = &self.meshes[i];
        (&self.sources[i], edges, gpu)
    }
}

/// Edge property: for every view, the kernel's and the real outline vertex stage's decisions
/// and positions for every edge-quad vertex match the reference. Returns the counts over all
/// views; the caller bounds the ambiguous share.
pub fn edge_property(
    kernels: Option<&Kernels>,
    capture: &Capture,
    models: &Models,
    cfg: &PropertyConfig,
) -> Result<EdgeStats, PropertyFailure> {
    const W: u32 = 64;
    const H: u32 = 48;
    let stats = std::cell::RefCell::new(EdgeStats::default());
    let done = std::cell::Cell::new(0u32);
    let check = |view: &View| -> Result<EdgeStats, String> {
        let (edges, gpu_model) = &models.meshes[view.model % models.meshes.len()];
        let scene = view.scene();
        let frame = scene.frame(W as f32 / H as f32);
        if kernels.is_none() && !capture.can_capture_outline() {
            return Err(
                "nothing observes the outline: no kernel, and this adapter has no vertex-stage storage writes"
                    .into(),
            );
        }
        let mut s = EdgeStats::default();
        if let Some(kernels) = kernels {
            s = check_edges_on_device(kernels, &frame, gpu_model, &edges.vertices)
                .map_err(|e| e.to_string())?;
            if let Some(m) = s.mismatches.first() {
                return Err(format!(
                    "k_outline (silhouette.wgsl): edge-quad vertex {} of {} (edge {}): {}; at {}",
                    m.vertex,
                    edges.vertices.len(),
                    m.vertex / 4,
                    m.error,
                    view.describe()
                ));
            }
        }
        if capture.can_capture_outline() {
            let stage = capture
                .outline(gpu_model, &scene, W, H)
                .map_err(|e| e.to_string())?;
            // artrender's WGSL exposes its decisions; the course's outline.vert only its
            // gl_Position.
            let (v, name) = if capture.outline_decisions() {
                (
                    check_edges(&frame, &edges.vertices, &stage),
                    "vs_outline (silhouette.wgsl)",
                )
            } else {
                (
                    check_edges_by_clip(&frame, &edges.vertices, &stage),
                    "outline.vert",
                )
            };
            if let Some(m) = v.mismatches.first() {
                return Err(format!(
                    "{name}: edge-quad vertex {} of {} (edge {}): {}; at {}",
                    m.vertex,
                    edges.vertices.len(),
                    m.vertex / 4,
                    m.error,
                    view.describe()
                ));
            }
            s.merge(EdgeStats {
                mismatches: Vec::new(),
                ..v
            });
        }
        Ok(s)
    };
    let result = runner(cfg).run(&views(models.meshes.len()), |view| {
        let s = check(&view).map_err(TestCaseError::fail)?;
        stats.borrow_mut().merge(s);
        done.set(done.get() + 1);
        cfg.tick(done.get());
        Ok(())
    });
    match result {
        Ok(()) => Ok(stats.into_inner()),
        Err(TestError::Fail(message, view)) => {
            let record = failures::write_record_in(
                &cfg.failures,
                &cfg.name,
                &json!({
                    "check": cfg.name,
                    "adapter": failures::adapter(&capture.gpu().info),
                    "view": view.to_json(),
                    "model_index": view.model % models.meshes.len(),
                    "error": message.to_string(),
                }),
            )
            .ok();
            // The failing view's vertices were judged too.
            let failing = models.meshes[view.model % models.meshes.len()]
                .0
                .vertices
                .len();
            Err(PropertyFailure {
                message: message.to_string(),
                record,
                checked: (stats.borrow().vertices + failing) as u64,
            })
        }
        Err(TestError::Abort(message)) => Err(PropertyFailure {
            message: message.to_string(),
            record: None,
            checked: stats.borrow().vertices as u64,
        }),
    }
}

/// Fragment property: for random views, lights and materials, every covered pixel of the real
/// Phong and artsy fragment stages lies in the interval recomputed from its captured inputs.
/// Returns the pixels verified.
pub fn fragment_property(
    capture: &Capture,
    renderer: &Renderer,
    models: &Models,
    cfg: &PropertyConfig,
) -> Result<u64, PropertyFailure> {
    // 384 × 288: about 13,000 covered pixels a frame on average (the models cover an eighth
    // of the frame), so that 100 frames check over a million pixels.
    const W: u32 = 384;
    const H: u32 = 288;
    let gpu = &renderer.gpu;
    let bits = sub_texel_bits(&gpu.info);
    let pixels = std::cell::Cell::new(0u64);
    let done = std::cell::Cell::new(0u32);
    let light = (-6.0f32..6.0, -6.0f32..6.0, -6.0f32..6.0);
    let strategy = (
        views(models.meshes.len()),
        light,
        uniforms(),
        any::<bool>(),
        any::<u8>(),
        any::<u64>(),
    );
    let render = |view: &View,
                  l: (f32, f32, f32),
                  u: &[f32; UNIFORMS_PER_CASE],
                  artsy: bool,
                  choice: u8,
                  seed: u64| {
        let mut scene = view.scene();
        scene.light.position = Vec3::new(l.0, l.1, l.2);
        let m = make_case(u).shading;
        scene.material.ka = Vec3::from_slice(&m.ka[..3]);
        scene.material.kd = Vec3::from_slice(&m.kd[..3]);
        scene.material.ks = Vec3::from_slice(&m.ks[..3]);
        scene.material.shininess = m.shininess;
        let (d, s) = ramp_pair(choice, seed);
        let ramps = renderer.upload_ramps(&d, &s);
        let style = if artsy { Style::Artsy } else { Style::Phong };
        let model = &models.meshes[view.model % models.meshes.len()].1;
        let frame = capture
            .fragments(model, &ramps, style, &scene, W, H)
            .map_err(|e| e.to_string())?;
        let check = check_frame(&frame, style, &scene, &d, &s, bits);
        Ok::<_, String>((check, frame, scene, style, d, s))
    };
    let result = runner(cfg).run(&strategy, |(view, l, u, artsy, choice, seed)| {
        let (check, ..) = render(&view, l, &u, artsy, choice, seed).map_err(TestCaseError::fail)?;
        if let Some(p) = check.mismatches.first() {
            // artrender's WGSL exposes its decisions; the course's GLSL files do not.
            let file = match (capture.outline_decisions(), artsy) {
                (true, false) => "fs_phong (phong.wgsl)",
                (true, true) => "fs_artsy (artsy.wgsl)",
                (false, false) => "phong.frag",
                (false, true) => "artsy.frag",
            };
            return Err(TestCaseError::fail(format!(
                "{file}: pixel ({}, {}), one of {} covered: {}; at {}, the light at {} in world space",
                p.x,
                p.y,
                check.covered,
                p.mismatch,
                view.describe(),
                vector(&[l.0, l.1, l.2])
            )));
        }
        pixels.set(pixels.get() + check.covered as u64);
        done.set(done.get() + 1);
        cfg.tick(done.get());
        Ok(())
    });
    match result {
        Ok(()) => Ok(pixels.get()),
        Err(TestError::Fail(message, (view, l, u, artsy, choice, seed))) => {
            let images = render(&view, l, &u, artsy, choice, seed).ok().and_then(
                |(_, frame, scene, style, d, s)| {
                    let (g, r, verdicts) = frame_images(&frame, style, &scene, &d, &s, bits);
                    failures::write_images_in(&cfg.failures, &cfg.name, &g, &r, &verdicts).ok()
                },
            );
            let record = failures::write_record_in(
                &cfg.failures,
                &cfg.name,
                &json!({
                    "check": cfg.name,
                    "adapter": failures::adapter(&gpu.info),
                    "sub_texel_bits": bits,
                    "view": view.to_json(),
                    "light": [l.0, l.1, l.2],
                    "style": if artsy { "artsy" } else { "phong" },
                    "ramps": { "choice": choice % 4, "seed": seed },
                    "material_uniforms": u.to_vec(),
                    "images": images.map(|d| d.display().to_string()),
                    "error": message.to_string(),
                }),
            )
            .ok();
            Err(PropertyFailure {
                message: message.to_string(),
                record,
                checked: pixels.get(),
            })
        }
        Err(TestError::Abort(message)) => Err(PropertyFailure {
            message: message.to_string(),
            record: None,
            checked: pixels.get(),
        }),
    }
}
