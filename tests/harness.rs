//! The property harness on every adapter: correct shaders pass at least 1,000,000 random
//! shading samples and 10,000 random views, and the fragment stage passes per pixel.

mod common;

use artrender::gpu::render::Renderer;
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::Gpu;
use artrender::harness::capture::Capture;
use artrender::harness::kernels::Kernels;
use artrender::harness::properties::{
    edge_property, fragment_property, shading_property, Models, PropertyConfig, VIEW_MODELS,
};

fn config(
    name: &str,
    cases: u32,
    batch: usize,
    regressions: &'static str,
    gpu: &Gpu,
) -> PropertyConfig {
    PropertyConfig::new(
        format!("{name}-{}", artrender::gpu::slug(&gpu.info)),
        cases,
        batch,
        Some(regressions),
    )
}

fn shading_samples(gpu: &Gpu) {
    let kernels = Kernels::new(gpu, &ShaderSources::builtin()).expect("kernels");
    // 100 batches of 10,000 to 20,000 samples (half the largest batch to all of it): at least
    // 1,000,000 samples, one dispatch per batch.
    let cfg = config("shading", 100, 20_000, "tests/regressions/shading.txt", gpu);
    let n = shading_property(&kernels, &cfg).unwrap_or_else(|f| panic!("{f}"));
    eprintln!("shading samples verified: {n}");
    assert!(n >= 1_000_000, "only {n} samples ran");
}

fn silhouettes(gpu: &Gpu) {
    let sources = ShaderSources::builtin();
    let renderer = Renderer::new(gpu, &sources).expect("pipelines");
    let capture = Capture::new(&renderer, &sources).expect("capture pipelines");
    assert!(
        capture.can_capture_outline(),
        "adapter lacks vertex-stage storage writes"
    );
    let kernels = Kernels::new(gpu, &sources).expect("kernels");
    let models = Models::new(&renderer, &VIEW_MODELS);
    let cfg = config("edges", 10_000, 0, "tests/regressions/edges.txt", gpu);
    let stats =
        edge_property(Some(&kernels), &capture, &models, &cfg).unwrap_or_else(|f| panic!("{f}"));
    let share = stats.ambiguous as f64 / stats.vertices as f64;
    eprintln!(
        "edge-quad vertices checked: {} ({} silhouette, {} ambiguous = {:.4} %)",
        stats.vertices,
        stats.silhouette,
        stats.ambiguous,
        share * 100.0
    );
    // Ambiguity is counted, not hidden: a run where too many decisions were ambiguous has not
    // checked anything.
    assert!(
        share <= 0.01,
        "{:.3} % of decisions were ambiguous",
        share * 100.0
    );
    assert!(
        stats.silhouette > stats.vertices / 50,
        "silhouettes were seen: {}",
        stats.silhouette
    );
}

fn fragments(gpu: &Gpu) {
    let sources = ShaderSources::builtin();
    let renderer = Renderer::new(gpu, &sources).expect("pipelines");
    let capture = Capture::new(&renderer, &sources).expect("capture pipelines");
    let models = Models::new(&renderer, &VIEW_MODELS);
    let cfg = config("fragments", 300, 0, "tests/regressions/fragments.txt", gpu);
    let n = fragment_property(&capture, &renderer, &models, &cfg).unwrap_or_else(|f| panic!("{f}"));
    eprintln!("fragments verified: {n}");
    assert!(n > 30_000, "only {n} covered pixels were checked");
}

gpu_test!(shading_kernel_matches_reference, super::shading_samples);
gpu_test!(
    silhouette_classification_matches_reference,
    super::silhouettes
);
gpu_test!(fragment_stage_matches_reference, super::fragments);
