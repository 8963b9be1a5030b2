//! The property harness on every adapter: correct shaders pass at least 1,000,000 random
//! shading samples and 10,000 random views, and the fragment stage passes per pixel.

use crate::gpu_test;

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

/// The streamed run judges every case exactly once, whatever the threads do, and its verdict is
/// the lowest chunk's however the chunks fall to them.
fn streamed_verdicts(gpu: &Gpu) {
    use artrender::assets::ramps::{builtin_ramp, RampRole};
    use artrender::harness::shading::{fill_random_cases, random_cases};
    use artrender::reference::cases::{ShadingCase, ShadingResult};
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::Mutex;
    let kernels = Kernels::new(gpu, &ShaderSources::builtin()).expect("kernels");
    let d = builtin_ramp(RampRole::Diffuse, "toon").unwrap();
    let s = builtin_ramp(RampRole::Specular, "toon").unwrap();
    // Several chunks a core, the last one short.
    let count = 300_001;
    let expected = random_cases(5, count);
    type Judge<'a> = dyn Fn(usize, &[ShadingCase], &[ShadingResult]) -> Option<usize> + Sync + 'a;
    let stream = |judge: &Judge| {
        kernels
            .stream_shading(
                count,
                &d,
                &s,
                |first, out| fill_random_cases(5, first, out),
                judge,
            )
            .expect("stream")
    };
    let seen = Mutex::new(vec![0u8; count]);
    let judged = AtomicUsize::new(0);
    let verdict = stream(&|first, cases, results| {
        assert_eq!(cases.len(), results.len());
        assert_eq!(
            cases,
            &expected[first..first + cases.len()],
            "chunk at {first}"
        );
        // Every result was written: none is left as the sentinel.
        assert!(results.iter().all(|r| r.n_dot_l.to_bits() != u32::MAX));
        let mut seen = seen.lock().unwrap();
        for i in first..first + cases.len() {
            seen[i] += 1;
        }
        judged.fetch_add(cases.len(), Ordering::Relaxed);
        None
    });
    assert_eq!(verdict, None);
    assert_eq!(judged.into_inner(), count);
    assert!(seen.into_inner().unwrap().iter().all(|&n| n == 1));
    // Verdicts in several chunks, judged out of order: the lowest is returned, not the first.
    // The chunk at 120,000 is held back while later chunks' verdicts come.
    let planted = [(120_000, 100), (250_000, 0), (290_000, 0)];
    let verdict = stream(&|first, cases, _| {
        let range = first..first + cases.len();
        let (i, ms) = planted.iter().copied().find(|(i, _)| range.contains(i))?;
        std::thread::sleep(std::time::Duration::from_millis(ms));
        Some(i)
    });
    assert_eq!(verdict, Some(120_000), "held back");
    // Nor the last: while the verdict at 120,000 is held back, the other thread begins judging
    // a later chunk, and its verdict comes after it.
    let (waiting, began, ended) = (
        AtomicBool::new(false),
        AtomicBool::new(false),
        AtomicBool::new(false),
    );
    let wait_for = |flag: &AtomicBool| {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(5);
        while !flag.load(Ordering::Acquire) && std::time::Instant::now() < deadline {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    };
    let verdict = stream(&|first, cases, _| {
        if (first..first + cases.len()).contains(&120_000) {
            waiting.store(true, Ordering::Release);
            wait_for(&began);
            ended.store(true, Ordering::Release);
            Some(120_000)
        } else if first > 120_000
            && waiting.load(Ordering::Acquire)
            && !began.swap(true, Ordering::AcqRel)
        {
            wait_for(&ended);
            std::thread::sleep(std::time::Duration::from_millis(20));
            Some(first)
        } else {
            None
        }
    });
    // One worker a core: on one core nothing is judged meanwhile.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(
        cores < 2 || began.into_inner(),
        "a later chunk was judged meanwhile"
    );
    assert_eq!(verdict, Some(120_000), "the later verdict came last");
}

gpu_test!(shading_kernel_matches_reference, super::shading_samples);
gpu_test!(streamed_run_judges_each_case_once, super::streamed_verdicts);
gpu_test!(
    silhouette_classification_matches_reference,
    super::silhouettes
);
gpu_test!(fragment_stage_matches_reference, super::fragments);
