//! The harness must fail on known-wrong shaders: each mutant is a built-in shader file with one
//! classic mistake from the handout, and the property that should catch it must fail, with a
//! failure record naming what was wrong.

use crate::common;
use crate::gpu_test;

use common::mutant;

use artrender::gpu::render::Renderer;
use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::Gpu;
use artrender::harness::capture::Capture;
use artrender::harness::kernels::Kernels;
use artrender::harness::properties::{
    edge_property, fragment_property, shading_property, Models, PropertyConfig, PropertyFailure,
    VIEW_MODELS,
};

fn config(name: &str, gpu: &Gpu) -> PropertyConfig {
    let name = format!("mutant-{name}-{}", artrender::gpu::slug(&gpu.info));
    let mut cfg = PropertyConfig::new(name, 50, 2_000, None);
    // Failure records of expected failures go to a scratch folder, not target/.
    cfg.failures = std::env::temp_dir().join("artrender-mutants");
    cfg
}

fn expect_failure(result: Result<impl std::fmt::Debug, PropertyFailure>, needle: &str) {
    match result {
        Ok(v) => panic!("the wrong shader passed: {v:?}"),
        Err(f) => {
            eprintln!("caught: {f}");
            assert!(
                f.message.contains(needle),
                "expected {needle:?} in {}",
                f.message
            );
            let record = f.record.expect("a failure record");
            let text = std::fs::read_to_string(&record).expect("record readable");
            assert!(text.contains("\"adapter\""), "{text}");
        }
    }
}

fn shading_mutant(gpu: &Gpu, name: &str, sources: ShaderSources, needle: &str) {
    let kernels = Kernels::new(gpu, &sources).expect("the mutant compiles");
    let cfg = config(name, gpu);
    let result = shading_property(&kernels, &cfg);
    // The samples counted as checked are those up to the failing one, and it: at least one.
    if let Err(f) = &result {
        let record: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(f.record.as_ref().expect("a failure record"))
                .expect("record readable"),
        )
        .expect("record is JSON");
        let at = record["batch"].as_u64().expect("batch") * cfg.batch as u64
            + record["index"].as_u64().expect("index");
        assert_eq!(f.checked, at + 1, "samples checked before case {at} and it");
    }
    expect_failure(result, needle);
}

fn edge_mutant(gpu: &Gpu, name: &str, sources: ShaderSources, needle: &str) {
    let renderer = Renderer::new(gpu, &sources).expect("pipelines");
    let capture = Capture::new(&renderer, &sources).expect("capture");
    let kernels = Kernels::new(gpu, &sources).expect("kernels");
    let models = Models::new(&renderer, &VIEW_MODELS);
    expect_failure(
        edge_property(Some(&kernels), &capture, &models, &config(name, gpu)),
        needle,
    );
}

fn unnormalised_normal(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::BlinnPhong,
        "let n = normalize(normal_eye);",
        "let n = normal_eye;",
    );
    // The first wrong value is n·l, scaled by the normal's length; or, in a case where n·l is
    // so near 0 that the scaled value stays inside its bounds, h·n. Either names the function.
    shading_mutant(
        gpu,
        "unnormalised",
        s.clone(),
        "lighting_terms (blinn_phong.wgsl): ",
    );
    // The real fragment stage is caught per pixel too.
    let renderer = Renderer::new(gpu, &s).expect("pipelines");
    let capture = Capture::new(&renderer, &s).expect("capture");
    let models = Models::new(&renderer, &VIEW_MODELS);
    expect_failure(
        fragment_property(
            &capture,
            &renderer,
            &models,
            &config("unnormalised-fragments", gpu),
        ),
        "pixel",
    );
}

fn diffuse_coord_not_rescaled(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::Ramp,
        "return 0.5 * n_dot_l + 0.5;",
        "return n_dot_l;",
    );
    shading_mutant(gpu, "unscaled-ramp", s, "the diffuse ramp coordinate");
}

fn specular_without_clamp(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::BlinnPhong,
        "let x = max(h_dot_n, 0.0);",
        "let x = h_dot_n;",
    );
    shading_mutant(gpu, "unclamped-specular", s, "the specular intensity");
}

fn silhouette_in_object_space(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::Silhouette,
        "let silhouette = is_silhouette(position_eye, eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal));",
        "let silhouette = is_silhouette(position, left_normal, right_normal);",
    );
    edge_mutant(gpu, "object-space-test", s, "the silhouette decision");
}

fn displacement_after_model_view(gpu: &Gpu) {
    let s = mutant(
        ShaderFile::Silhouette,
        "return OutlineVertex(frame.proj * (frame.model_view * vec4f(displaced, 1.0)), displaced, silhouette);",
        "let eye = outline_displace(position_eye, normal, silhouette, frame.thickness);\n    return OutlineVertex(frame.proj * vec4f(eye, 1.0), displaced, silhouette);",
    );
    edge_mutant(
        gpu,
        "eye-space-displacement",
        s,
        "the position of the edge vertex",
    );
}

fn model_view_as_normal_matrix(gpu: &Gpu) {
    let s = mutant(ShaderFile::Silhouette, "eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal)", "eye_normal(frame.model_view, left_normal), eye_normal(frame.model_view, right_normal)");
    edge_mutant(gpu, "model-view-normals", s, "the silhouette decision");
}

fn unwritten_results(gpu: &Gpu) {
    // A kernel that runs but writes nothing must be caught by the sentinel, not pass (the
    // shading check runs k_shading_counter, on the cases it makes).
    let s = mutant(
        ShaderFile::Kernels,
        "    shading_results[i] = shade_case(shading_case_at(",
        "    let unused = shade_case(shading_case_at(",
    );
    shading_mutant(gpu, "unwritten", s, "was never written");
}

gpu_test!(
    mutant_unnormalised_normal_is_caught,
    super::unnormalised_normal
);
gpu_test!(
    mutant_diffuse_coord_not_rescaled_is_caught,
    super::diffuse_coord_not_rescaled
);
gpu_test!(
    mutant_specular_without_clamp_is_caught,
    super::specular_without_clamp
);
gpu_test!(
    mutant_silhouette_in_object_space_is_caught,
    super::silhouette_in_object_space
);
gpu_test!(
    mutant_displacement_after_model_view_is_caught,
    super::displacement_after_model_view
);
gpu_test!(
    mutant_model_view_as_normal_matrix_is_caught,
    super::model_view_as_normal_matrix
);
gpu_test!(
    mutant_unwritten_results_are_caught,
    super::unwritten_results
);
