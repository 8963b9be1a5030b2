//! Whole frames of the WebGL2 course's scene drawn by artrender's renderer (`render --scene
//! TERM`) on every adapter: the surface lit in world space by several lights
//! (`shaders/world.wgsl`, `lights.wgsl`), every pixel judged against the reference rasterizer's
//! world vertex stage and the course's lighting bounds. Each term's app scene, Phong and toon,
//! with and without the inflated outline; random views (orbit, model transforms) with random
//! lights, materials and specular models; wrong lighting that must fail, and right lighting
//! written another way that must pass.

use crate::common;
use crate::frames::{expect_pass, frame_in as frame, model, random_views, SIZES};
use crate::gpu_test;

use common::mutant;

use artrender::glsl::terms::{Era, TERMS};
use artrender::gpu::render::{OutlineStyle, Renderer, Style};
use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::Gpu;
use artrender::harness::es_render::term_scene;
use artrender::harness::lights::random_world_lighting;
use artrender::harness::properties::VIEW_MODELS;
use artrender::reference::scene::Scene;
use glam::{Mat4, Quat, Vec3};
use proptest::test_runner::TestRunner;
use serde_json::json;

/// Random views per model, each with lights of its own.
const VIEWS: usize = 30;

fn term_scenes(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let m = model(&renderer, "torus");
    let mut frames = 0;
    for term in TERMS.iter().filter(|t| t.era == Era::WebGl2) {
        let facts = term
            .scene
            .as_ref()
            .expect("every WebGL2 term has an app scene");
        let scene = term_scene(facts);
        for style in [Style::Phong, Style::Artsy] {
            for outline in [None, Some(OutlineStyle::Inflated)] {
                let (image, check) = frame(&renderer, &m, style, outline, &scene, (640, 360));
                let ctx = json!({ "term": term.name, "outline": outline.is_some() });
                expect_pass(gpu, &format!("scene-{}", term.name), &image, &check, ctx);
                assert!(check.counts.covered > 5000, "{}", check.summary());
                frames += 1;
            }
        }
    }
    eprintln!("{frames} frames of the terms' scenes verified");
}

fn random_frames(gpu: &Gpu) {
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let mut runner = TestRunner::deterministic();
    let lighting = random_world_lighting(41, VIEWS * VIEW_MODELS.len());
    let mut frames = 0;
    for (k, name) in VIEW_MODELS.iter().enumerate() {
        let m = model(&renderer, name);
        for (i, view) in random_views(&mut runner, VIEWS).into_iter().enumerate() {
            let mut scene = view.scene();
            scene.world_lighting = Some(lighting[k * VIEWS + i]);
            let style = [Style::Phong, Style::Artsy][i % 2];
            let outline = (i % 3 == 0).then_some(OutlineStyle::Inflated);
            let size = SIZES[i % SIZES.len()];
            let (image, check) = frame(&renderer, &m, style, outline, &scene, size);
            let ctx = json!({ "model": name, "view": format!("{view:?}") });
            expect_pass(gpu, &format!("world-{name}"), &image, &check, ctx);
            assert!(check.counts.covered > 0, "{name} in view: {view:?}");
            frames += 1;
        }
    }
    eprintln!("{frames} random frames lit in world space verified");
}

/// Fall 2022's scene with the torus turned, stretched and moved, its lights in colours: where
/// the normal matrix differs from the model matrix and the channels differ.
fn stretched() -> Scene {
    let term = TERMS
        .iter()
        .find(|t| t.name == "fall-2022")
        .expect("a term");
    let mut scene = term_scene(term.scene.as_ref().expect("its scene"));
    scene.model = Mat4::from_scale_rotation_translation(
        Vec3::new(1.5, 0.6, 1.0),
        Quat::from_axis_angle(Vec3::new(0.3, 1.0, 0.2).normalize(), 0.7),
        Vec3::new(0.1, -0.1, 0.1),
    );
    let lighting = scene.world_lighting.as_mut().expect("world lighting");
    lighting.lights[1].diffuse = [1.0, 0.6, 0.3];
    lighting.material.ambient = [0.2, 0.5, 0.9];
    scene
}

/// The failing pixels of `sources`' Phong frame of the stretched torus.
fn failures_of(gpu: &Gpu, sources: &ShaderSources, style: Style) -> usize {
    let renderer = Renderer::new(gpu, sources).expect("the variant compiles");
    let m = model(&renderer, "torus");
    let (_, check) = frame(&renderer, &m, style, None, &stretched(), (512, 384));
    check.counts.failures
}

fn wrong_lighting_fails(gpu: &Gpu) {
    for style in [Style::Phong, Style::Artsy] {
        assert_eq!(failures_of(gpu, &ShaderSources::builtin(), style), 0);
    }
    for (what, file, from, to) in [
        (
            "the normal by the model matrix",
            ShaderFile::World,
            "(f.normal_matrix * vec4f(normal, 0.0))",
            "(f.model * vec4f(normal, 0.0))",
        ),
        (
            "the position left in object space",
            ShaderFile::World,
            "return WorldVaryings(f.projection * (f.view * p), p.xyz, n);",
            "return WorldVaryings(f.projection * (f.view * p), position, n);",
        ),
        (
            "the ambient term left out",
            ShaderFile::Lights,
            "return lighting.ka * light.ambient + ",
            "return ",
        ),
        (
            "green and blue exchanged",
            ShaderFile::World,
            "return fragment_colour(c, vec4f(1.0), false, vec4f(1.0));",
            "return fragment_colour(c.rbg, vec4f(1.0), false, vec4f(1.0));",
        ),
    ] {
        let sources = mutant(file, from, to);
        for style in [Style::Phong, Style::Artsy] {
            let failures = failures_of(gpu, &sources, style);
            eprintln!("{what}, {style:?}: {failures} failing pixels");
            assert!(
                failures >= 20,
                "{what}, {style:?}: {failures} failing pixels"
            );
        }
    }
}

fn right_lighting_passes(gpu: &Gpu) {
    for (what, from, to) in [
        (
            "the matrices multiplied first",
            "return WorldVaryings(f.projection * (f.view * p), p.xyz, n);",
            "return WorldVaryings((f.projection * f.view) * p, p.xyz, n);",
        ),
        (
            "the white vertex colour's product left out",
            "return fragment_colour(c, vec4f(1.0), false, vec4f(1.0));",
            "return vec4f(c, 1.0);",
        ),
    ] {
        let sources = mutant(ShaderFile::World, from, to);
        for style in [Style::Phong, Style::Artsy] {
            let failures = failures_of(gpu, &sources, style);
            assert_eq!(failures, 0, "{what}, {style:?}: {failures} failing pixels");
        }
    }
}

gpu_test!(term_scenes_match_reference, super::term_scenes);
gpu_test!(world_lit_frames_match_reference, super::random_frames);
gpu_test!(world_wrong_lighting_fails, super::wrong_lighting_fails);
gpu_test!(world_right_lighting_passes, super::right_lighting_passes);
