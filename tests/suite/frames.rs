//! Whole frames on every adapter: the real pipeline's frames, every pixel judged against the
//! reference rasterizer (`artrender::harness::frames`), for every built-in view model, every
//! stage and random cameras and model transforms; the course's own view at 1024 × 768; and
//! wrong shaders (one per shading path: Phong, toon ramps, outlines) that must fail the same
//! check.

use crate::common;
use crate::gpu_test;

use common::mutant;

use artrender::assets::models::builtin;
use artrender::assets::ramps::{resolve_ramp, RampRole};
use artrender::gpu::render::{GpuModel, OutlineStyle, Renderer, Style};
use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::Gpu;
use artrender::harness::frames::{
    check_frame, verify_frame, verify_frame_unfiltered, FrameCheck, FrameSpec, Precision,
};
use artrender::harness::properties::{views, View, VIEW_MODELS};
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::mesh::Mesh;
use artrender::reference::ramp::Ramp;
use artrender::reference::scene::Scene;
use artrender::stages::{Stage, STAGES};
use glam::{Mat4, Quat, Vec3};
use image::RgbaImage;
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use serde_json::json;

/// Random views per model and stage (`ARTRENDER_FRAME_VIEWS` overrides, for soak runs).
const VIEWS: usize = 100;
/// The frame sizes the random views cycle through: moderate, and odd ones whose pixel grid
/// does not line up with the centre of the view.
pub(crate) const SIZES: [(u32, u32); 3] = [(256, 192), (199, 131), (160, 240)];

fn view_count() -> usize {
    std::env::var("ARTRENDER_FRAME_VIEWS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(VIEWS)
}

/// The ambiguous share a frame may have. Ambiguity lives in bands along edges (the sub-pixel
/// uncertainty, r ≈ 2^-8 pixel either side, also along edges two triangles share) and where
/// outline and surface depths come within the depth bias's margins; over 4,500 random frames
/// per adapter it measured 0.07 % on average and 0.47 % at most (a small torus of many tiny
/// triangles), 0.03 % for the course view at 1024 × 768. 1 % is twice the worst seen and far
/// below a frame that is ambiguous everywhere, or along whole regions instead of edges.
pub(crate) const MAX_AMBIGUOUS_SHARE: f64 = 0.01;

pub(crate) struct Model {
    pub(crate) mesh: Mesh,
    pub(crate) edges: EdgeMesh,
    pub(crate) gpu: GpuModel,
}

pub(crate) fn model(renderer: &Renderer, name: &str) -> Model {
    let mesh = builtin(name).expect("built-in model");
    let edges = EdgeMesh::build(&mesh);
    let gpu = renderer.upload_model_with_edges(&mesh, &edges);
    Model { mesh, edges, gpu }
}

fn stage_ramps(stage: &Stage) -> (Ramp, Ramp) {
    (
        resolve_ramp(RampRole::Diffuse, stage.diffuse).expect("built-in ramp"),
        resolve_ramp(RampRole::Specular, stage.specular).expect("built-in ramp"),
    )
}

/// Renders and checks one frame.
fn frame(
    renderer: &Renderer,
    m: &Model,
    stage: &Stage,
    scene: &Scene,
    size: (u32, u32),
) -> (RgbaImage, FrameCheck) {
    let (d, s) = stage_ramps(stage);
    let ramps = renderer.upload_ramps(&d, &s);
    let spec = FrameSpec {
        mesh: &m.mesh,
        edges: &m.edges,
        scene,
        style: stage.style,
        outline: stage.outline,
        diffuse: &d,
        specular: &s,
        width: size.0,
        height: size.1,
    };
    check_frame(renderer, &m.gpu, &ramps, &spec).expect("frame renders")
}

/// Renders and checks one frame of `style` and `outline` in `scene`, toon ramps for artsy
/// shading.
pub(crate) fn frame_in(
    renderer: &Renderer,
    m: &Model,
    style: Style,
    outline: Option<OutlineStyle>,
    scene: &Scene,
    size: (u32, u32),
) -> (RgbaImage, FrameCheck) {
    let d = resolve_ramp(RampRole::Diffuse, "toon").expect("built-in ramp");
    let s = resolve_ramp(RampRole::Specular, "toon").expect("built-in ramp");
    let ramps = renderer.upload_ramps(&d, &s);
    let spec = FrameSpec {
        mesh: &m.mesh,
        edges: &m.edges,
        scene,
        style,
        outline,
        diffuse: &d,
        specular: &s,
        width: size.0,
        height: size.1,
    };
    check_frame(renderer, &m.gpu, &ramps, &spec).expect("frame renders")
}

/// Fails with the summary and the path of the pictures and record where a frame failed or was
/// too ambiguous.
pub(crate) fn expect_pass(
    gpu: &Gpu,
    name: &str,
    image: &RgbaImage,
    check: &FrameCheck,
    ctx: serde_json::Value,
) {
    if check.passed() && check.ambiguous_share() <= MAX_AMBIGUOUS_SHARE {
        return;
    }
    let name = format!("frames-{name}-{}", artrender::gpu::slug(&gpu.info));
    let record = check.write_failure(&name, image, &gpu.info, ctx);
    panic!(
        "{name}: {}\nrecord: {record:?}\n(ambiguous share allowed: {} %)",
        check.summary(),
        MAX_AMBIGUOUS_SHARE * 100.0
    );
}

/// Random views from the property harness's strategy, the same on every run.
pub(crate) fn random_views(runner: &mut TestRunner, n: usize) -> Vec<View> {
    (0..n)
        .map(|_| views(1).new_tree(runner).expect("a view").current())
        .collect()
}

fn whole_frames(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let mut runner = TestRunner::deterministic();
    let (mut frames, mut pixels, mut ambiguous, mut worst) = (0, 0, 0, 0.0f64);
    for name in VIEW_MODELS {
        let m = model(&renderer, name);
        for (k, stage) in STAGES.iter().enumerate() {
            for (i, view) in random_views(&mut runner, view_count())
                .into_iter()
                .enumerate()
            {
                let scene = view.scene();
                let size = SIZES[i % SIZES.len()];
                let (image, check) = frame(&renderer, &m, stage, &scene, size);
                let ctx =
                    json!({ "model": name, "stage": stage.file, "view": format!("{view:?}") });
                expect_pass(gpu, &format!("{name}-stage{}", k + 1), &image, &check, ctx);
                frames += 1;
                pixels += check.counts.pixels;
                ambiguous += check.counts.ambiguous;
                worst = worst.max(check.ambiguous_share());
                assert!(check.counts.covered > 0, "{name} in view: {view:?}");
            }
        }
    }
    eprintln!(
        "{frames} random frames verified: ambiguous {:.4} % overall, {:.4} % at most",
        100.0 * ambiguous as f64 / pixels as f64,
        100.0 * worst
    );
}

/// The inner test of the frame check changes no verdict: frames of the Phong and artsy stages
/// in random views, as the GPU drew them and with bytes moved by 1 to 8 at one pixel in ten
/// (so that pixels fail, and pass at and beside the inner bounds), judged with and without
/// the filter, give the same counts, verdicts and failures.
fn frame_filter_changes_no_verdict(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let precision = Precision::of(&gpu.info);
    let mut runner = TestRunner::deterministic();
    let mut rng = 0x2545_f491_u64;
    let (mut frames, mut failures) = (0, 0);
    for name in VIEW_MODELS {
        let m = model(&renderer, name);
        for stage in STAGES.iter().filter(|s| s.style != Style::Unlit) {
            for view in random_views(&mut runner, 4) {
                let scene = view.scene();
                let (mut image, _) = frame(&renderer, &m, stage, &scene, (256, 192));
                for moved in [false, true] {
                    if moved {
                        for p in image.pixels_mut() {
                            rng = rng
                                .wrapping_mul(6364136223846793005)
                                .wrapping_add(1442695040888963407);
                            if (rng >> 33).is_multiple_of(10) {
                                let c = ((rng >> 40) % 3) as usize;
                                let by = 1 + ((rng >> 45) % 8) as u8;
                                p.0[c] = if rng >> 63 == 0 {
                                    p.0[c].saturating_add(by)
                                } else {
                                    p.0[c].saturating_sub(by)
                                };
                            }
                        }
                    }
                    let (d, s) = stage_ramps(stage);
                    let spec = FrameSpec {
                        mesh: &m.mesh,
                        edges: &m.edges,
                        scene: &scene,
                        style: stage.style,
                        outline: stage.outline,
                        diffuse: &d,
                        specular: &s,
                        width: 256,
                        height: 192,
                    };
                    let a = verify_frame(&image, &spec, precision);
                    let b = verify_frame_unfiltered(&image, &spec, precision);
                    assert_eq!(a.counts, b.counts, "{name}, {}, moved {moved}", stage.file);
                    assert_eq!(
                        a.verdicts, b.verdicts,
                        "{name}, {}, moved {moved}",
                        stage.file
                    );
                    assert_eq!(
                        a.failures, b.failures,
                        "{name}, {}, moved {moved}",
                        stage.file
                    );
                    frames += 1;
                    failures += a.counts.failures;
                }
            }
        }
    }
    eprintln!(
        "{frames} frames judged alike with and without the filter ({failures} failing pixels)"
    );
    assert!(failures > 1000, "the moved frames failed: {failures}");
}

fn course_view(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let m = model(&renderer, "sphere");
    let scene = Scene::course_default();
    for stage in &STAGES {
        let (image, check) = frame(&renderer, &m, stage, &scene, (1024, 768));
        let ctx = json!({ "model": "sphere", "stage": stage.file, "view": "course default" });
        expect_pass(
            gpu,
            stage.file.trim_end_matches(".png"),
            &image,
            &check,
            ctx,
        );
        eprintln!("{}: {}", stage.file, check.summary());
        // The sphere covers about π·(0.631·384)² pixels.
        assert!(check.counts.covered > 180_000, "{}", check.counts.covered);
    }
}

/// The wrong shader must fail the whole-frame check on a frame the right one passes.
fn expect_caught(gpu: &Gpu, sources: ShaderSources, stage: &Stage, scene: &Scene) {
    let size = (512, 384);
    let good = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let m = model(&good, "sphere");
    let (_, check) = frame(&good, &m, stage, scene, size);
    assert!(check.passed(), "the right shader: {}", check.summary());
    let bad = Renderer::new(gpu, &sources).expect("the mutant compiles");
    let m = model(&bad, "sphere");
    let (_, check) = frame(&bad, &m, stage, scene, size);
    eprintln!("caught: {}", check.summary());
    assert!(
        check.counts.failures >= 20,
        "the wrong shader passed: {}",
        check.summary()
    );
    assert_eq!(check.failures.len() + check.omitted, check.counts.failures);
    let lines = check.failure_lines();
    assert_eq!(
        lines.last().unwrap(),
        &format!("and {} more", check.omitted)
    );
    assert!(check.summary().contains("the first: pixel"));
}

fn unnormalised_normal(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::BlinnPhong,
        "let n = normalize(normal_eye);",
        "let n = normal_eye;",
    );
    expect_caught(gpu, s, &STAGES[1], &Scene::course_default());
}

fn diffuse_coord_not_rescaled(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::Ramp,
        "return 0.5 * n_dot_l + 0.5;",
        "return n_dot_l;",
    );
    expect_caught(gpu, s, &STAGES[3], &Scene::course_default());
}

fn model_view_as_normal_matrix(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::Silhouette,
        "eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal)",
        "eye_normal(frame.model_view, left_normal), eye_normal(frame.model_view, right_normal)",
    );
    // Under non-uniform scale the model-view turns normals off their faces, so silhouettes
    // are decided on the wrong edges.
    let mut scene = Scene::course_default();
    scene.model = Mat4::from_scale_rotation_translation(
        Vec3::new(1.7, 0.6, 1.0),
        Quat::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), 0.7),
        Vec3::ZERO,
    );
    expect_caught(gpu, s, &STAGES[4], &scene);
}

gpu_test!(whole_frames_match_reference, super::whole_frames);
gpu_test!(course_view_frames_match_reference, super::course_view);
gpu_test!(
    frame_filter_changes_no_verdict,
    super::frame_filter_changes_no_verdict
);
gpu_test!(
    whole_frame_mutant_unnormalised_normal_is_caught,
    super::unnormalised_normal
);
gpu_test!(
    whole_frame_mutant_diffuse_coord_not_rescaled_is_caught,
    super::diffuse_coord_not_rescaled
);
gpu_test!(
    whole_frame_mutant_model_view_as_normal_matrix_is_caught,
    super::model_view_as_normal_matrix
);
