//! Whole frames of the inflated outline (the WebGL2 course's from Fall 2022) on every adapter:
//! the renderer's two passes through the stencil against the reference rasterizer's, for the
//! view models in random views (cameras, non-uniform scale and rotation, the thickness) with
//! Phong and toon shading, and the course's own view; wrong inflations that must fail, and
//! right ones written another way that must pass.

use crate::common;
use crate::frames::{expect_pass, frame_in, model, random_views, Model, SIZES};
use crate::gpu_test;

use common::mutant;

use artrender::gpu::render::{OutlineStyle, Renderer, Style};
use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::Gpu;
use artrender::harness::frames::FrameCheck;
use artrender::harness::properties::VIEW_MODELS;
use artrender::reference::scene::Scene;
use glam::{Mat4, Quat, Vec3};
use image::RgbaImage;
use proptest::test_runner::TestRunner;
use serde_json::json;

/// Random views per model and shading.
const VIEWS: usize = 40;

/// The two shadings the course draws the outline around.
const STYLES: [Style; 2] = [Style::Phong, Style::Artsy];

/// Renders and checks one frame with the inflated outline, toon ramps for artsy shading.
fn frame(
    renderer: &Renderer,
    m: &Model,
    style: Style,
    scene: &Scene,
    size: (u32, u32),
) -> (RgbaImage, FrameCheck) {
    frame_in(
        renderer,
        m,
        style,
        Some(OutlineStyle::Inflated),
        scene,
        size,
    )
}

fn random_frames(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let mut runner = TestRunner::deterministic();
    let (mut frames, mut outline) = (0, 0);
    for name in VIEW_MODELS {
        let m = model(&renderer, name);
        for style in STYLES {
            for (i, view) in random_views(&mut runner, VIEWS).into_iter().enumerate() {
                let scene = aside(view.scene(), i);
                let (image, check) = frame(&renderer, &m, style, &scene, SIZES[i % SIZES.len()]);
                let ctx =
                    json!({ "model": name, "outline": "inflated", "view": format!("{view:?}") });
                expect_pass(gpu, &format!("{name}-inflated"), &image, &check, ctx);
                assert!(check.counts.covered > 0, "{name} in view: {view:?}");
                frames += 1;
                outline += check.counts.outline;
            }
        }
    }
    eprintln!(
        "{frames} random frames with the inflated outline verified ({outline} outline pixels)"
    );
    // The outline is drawn and judged: about 1 % of the frames' pixels.
    assert!(outline > 10_000, "outline pixels: {outline}");
}

/// `scene` with its camera moved sideways by up to 0.3 (eye and target alike), the move drawn
/// from `i`: the views orbit the origin, where the view's translation has no x or y in view
/// space and a normal moved as a point (w = 1) goes undetected.
fn aside(mut scene: Scene, i: usize) -> Scene {
    let turn = i as f32 * 2.399_963; // the golden angle, radians
    let by = 0.3 * ((i % 7) as f32 + 1.0) / 7.0;
    let offset = by * Vec3::new(turn.cos(), turn.sin(), 0.5 * (1.7 * turn).sin());
    scene.camera.eye += offset;
    scene.camera.target += offset;
    scene
}

/// The course's model turned, stretched and moved, seen from the course's camera moved aside:
/// the outline is judged where the model matrix stretches the normals and the view moves
/// across.
fn stretched() -> Scene {
    let mut scene = aside(Scene::course_default(), 3);
    scene.model = Mat4::from_scale_rotation_translation(
        Vec3::new(1.5, 0.7, 1.0),
        Quat::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), 0.7),
        Vec3::new(0.2, -0.1, 0.1),
    );
    scene.thickness = 0.04;
    scene
}

fn course_view(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let m = model(&renderer, "torus");
    for scene in [Scene::course_default(), stretched()] {
        let (image, check) = frame(&renderer, &m, Style::Artsy, &scene, (1024, 768));
        let ctx = json!({ "model": "torus", "outline": "inflated" });
        expect_pass(gpu, "inflated-course-view", &image, &check, ctx);
        eprintln!("inflated outline, course view: {}", check.summary());
        assert!(check.counts.outline > 1000, "{}", check.summary());
    }
}

/// Whether the frame check fails `sources` on the stretched torus.
fn failures_of(gpu: &Gpu, sources: &ShaderSources) -> usize {
    let renderer = Renderer::new(gpu, sources).expect("the variant compiles");
    let m = model(&renderer, "torus");
    let (_, check) = frame(&renderer, &m, Style::Phong, &stretched(), (512, 384));
    check.counts.failures
}

/// Wrong inflations fail the frame check, each on many pixels.
fn wrong_inflations_fail(gpu: &Gpu) {
    assert_eq!(failures_of(gpu, &ShaderSources::builtin()), 0);
    for (what, from, to) in [
        (
            "the view normal's z left in",
            "return normalize(vec3f(view_normal.xy, 0.0));",
            "return normalize(view_normal);",
        ),
        (
            "the normal taken to view space as a point",
            "return (f.view * vec4f(world, 0.0)).xyz;",
            "return (f.view * vec4f(world, 1.0)).xyz;",
        ),
        (
            "moved after the projection",
            "return f.projection * moved;",
            "return f.projection * view_position(f, position) + vec4f(f.thickness * direction, 0.0);",
        ),
        (
            "the thickness doubled",
            "vec4f(f.thickness * direction, 0.0)",
            "vec4f(2.0 * f.thickness * direction, 0.0)",
        ),
    ] {
        let failures = failures_of(gpu, &mutant(ShaderFile::Inflate, from, to));
        eprintln!("{what}: {failures} failing pixels");
        assert!(failures >= 20, "{what}: {failures} failing pixels");
    }
}

/// The inflation written another way passes.
fn right_inflations_pass(gpu: &Gpu) {
    for (what, from, to) in [
        (
            "the matrices multiplied first",
            "return f.view * (f.model * vec4f(position, 1.0));",
            "return (f.view * f.model) * vec4f(position, 1.0);",
        ),
        (
            "the world normal not normalised",
            "let world = normalize((f.normal_matrix * vec4f(normal, 0.0)).xyz);",
            "let world = (f.normal_matrix * vec4f(normal, 0.0)).xyz;",
        ),
        (
            "z zeroed by a product, divided by the length",
            "return normalize(vec3f(view_normal.xy, 0.0));",
            "let flat = view_normal * vec3f(1.0, 1.0, 0.0); return flat / length(flat);",
        ),
    ] {
        let failures = failures_of(gpu, &mutant(ShaderFile::Inflate, from, to));
        assert_eq!(failures, 0, "{what}: {failures} failing pixels");
    }
}

gpu_test!(inflated_frames_match_reference, super::random_frames);
gpu_test!(inflated_course_view_matches_reference, super::course_view);
gpu_test!(inflated_wrong_variants_fail, super::wrong_inflations_fail);
gpu_test!(inflated_right_variants_pass, super::right_inflations_pass);
