//! Harness throughput: shading samples verified per second end to end (generate, upload,
//! dispatch, read back, reference bounds, compare) and edge-quad vertices classified and
//! verified per second on `blob`.
//!
//! `cargo run --release --example bench_harness [-- [gl] [phases] [streamed] [counter] [edges] [rounds N]]`:
//! `gl` for llvmpipe-GL instead of Vulkan; naming parts runs only those (default all four;
//! `counter` streams cases the GPU makes itself);
//! `rounds N` streamed rounds (default 3). The streamed rounds also print the process's core
//! time per sample (all threads, the driver's included), which drifts less than the wall time
//! when the machine is shared.

use std::time::Instant;

use artrender::assets::models::builtin;
use artrender::assets::ramps::{builtin_ramp, RampRole};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::{BackendChoice, Gpu};
use artrender::harness::edges::check_edges;
use artrender::harness::kernels::Kernels;
use artrender::harness::shading::{
    check_batch, fill_random_cases, random_cases, Observed, ShadingJudge,
};
use artrender::harness::sub_texel_bits;
use artrender::reference::counter::{key_of, shading_case_at};
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::scene::Scene;

fn main() {
    let backend = if std::env::args().any(|a| a == "gl") {
        BackendChoice::Gl
    } else {
        BackendChoice::Vulkan
    };
    let gpu = Gpu::new(backend).expect("adapter");
    println!("adapter: {}", gpu.describe());
    let kernels = Kernels::new(&gpu, &ShaderSources::builtin()).expect("kernels");
    let d = builtin_ramp(RampRole::Diffuse, "toon").unwrap();
    let s = builtin_ramp(RampRole::Specular, "toon").unwrap();
    let bits = sub_texel_bits(&gpu.info);
    const N: usize = 1 << 20;
    let args: Vec<String> = std::env::args().collect();
    let only = |part: &str| {
        let parts = ["phases", "judge", "streamed", "counter", "edges"];
        let named: Vec<&String> = args
            .iter()
            .filter(|a| parts.contains(&a.as_str()))
            .collect();
        named.is_empty() || named.iter().any(|a| *a == part)
    };
    let rounds = args
        .iter()
        .position(|a| a == "rounds")
        .and_then(|i| args.get(i + 1)?.parse().ok())
        .unwrap_or(3);
    for round in (0..3).filter(|_| only("phases")) {
        let t0 = Instant::now();
        let cases = random_cases(round, N);
        let t1 = Instant::now();
        let results = kernels.run_shading(&cases, &d, &s).expect("dispatch");
        let t2 = Instant::now();
        let failure = check_batch(&cases, &results, &d, &s, bits, Observed::All);
        let t3 = Instant::now();
        assert!(failure.is_none(), "{failure:?}");
        let total = (t3 - t0).as_secs_f64();
        println!(
            "shading: {N} samples in {total:.3} s = {:.2} M/s (generate {:.3} s, GPU {:.3} s, reference+compare {:.3} s)",
            N as f64 / total / 1e6,
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64(),
            (t3 - t2).as_secs_f64()
        );
    }
    if only("judge") {
        // The judge alone on one core: 2^20 samples with the GPU's results, the full analysis
        // for every sample against the inner test first.
        let cases = random_cases(9, N);
        let results = kernels.run_shading(&cases, &d, &s).expect("dispatch");
        let counter: Vec<_> = (0..N as u32)
            .map(|i| shading_case_at(key_of(9, 0), i))
            .collect();
        let counter_results = kernels.run_shading(&counter, &d, &s).expect("dispatch");
        for (what, cases, results) in [
            ("uploaded cases", &cases, &results),
            ("counter cases", &counter, &counter_results),
        ] {
            let filtered = ShadingJudge::new(&d, &s, bits);
            let full = filtered.clone().unfiltered();
            let time = |j: &ShadingJudge| {
                let mut best = f64::INFINITY;
                for _ in 0..3 {
                    let t0 = Instant::now();
                    assert!(j.first_failure(cases, results).is_none());
                    best = best.min(t0.elapsed().as_secs_f64());
                }
                best * 1e9 / N as f64
            };
            let (a, b) = (time(&full), time(&filtered));
            let share = filtered.inner_share(cases, results) as f64 / N as f64;
            println!(
                "judge on one core, {what}: full analysis {a:.0} ns a sample, inner test first {b:.0} ns ({:.2} % accepted at once, {:.2} % fall through)",
                share * 100.0,
                (1.0 - share) * 100.0
            );
        }
    }
    let mut rates = Vec::new();
    for round in (0..rounds).filter(|_| only("streamed")) {
        // The same cases and checks, streamed: chunks generated, run and checked on every core
        // while the device runs others, in pooled buffers.
        let (t0, c0) = (Instant::now(), core_seconds());
        // The judge before the filter: every sample gets the full analysis.
        let judge = ShadingJudge::new(&d, &s, bits).unfiltered();
        let failure = kernels
            .stream_shading(
                N,
                &d,
                &s,
                |first, out| fill_random_cases(round, first, out),
                |first, cases, results| {
                    judge
                        .first_failure(cases, results)
                        .map(|(i, m)| (first + i, m))
                },
            )
            .expect("dispatch");
        let total = t0.elapsed().as_secs_f64();
        assert!(failure.is_none(), "{failure:?}");
        let core = match (c0, core_seconds()) {
            (Some(a), Some(b)) => {
                format!(", core time {:.0} ns a sample", (b - a) * 1e9 / N as f64)
            }
            _ => String::new(),
        };
        rates.push(N as f64 / total / 1e6);
        println!(
            "shading, streamed: {N} samples in {total:.3} s = {:.2} M/s{core}",
            N as f64 / total / 1e6
        );
    }
    if rates.len() > 1 {
        rates.sort_by(f64::total_cmp);
        println!(
            "shading, streamed: median {:.2} M/s of {} rounds (range {:.2} to {:.2})",
            rates[rates.len() / 2],
            rates.len(),
            rates[0],
            rates[rates.len() - 1]
        );
    }
    let mut rates = Vec::new();
    for round in (0..rounds).filter(|_| only("counter")) {
        // The cases made where they are used: the GPU makes each from the key and its index,
        // the judge makes it again on the CPU; only results travel.
        let (t0, c0) = (Instant::now(), core_seconds());
        let judge = ShadingJudge::new(&d, &s, bits);
        let failure = kernels
            .stream_counter(key_of(round, 0), N, &d, &s, |first, cases, results| {
                judge
                    .first_failure(cases, results)
                    .map(|(i, m)| (first + i, m))
            })
            .expect("dispatch");
        let total = t0.elapsed().as_secs_f64();
        assert!(failure.is_none(), "{failure:?}");
        let core = match (c0, core_seconds()) {
            (Some(a), Some(b)) => {
                format!(", core time {:.0} ns a sample", (b - a) * 1e9 / N as f64)
            }
            _ => String::new(),
        };
        rates.push(N as f64 / total / 1e6);
        println!(
            "shading, counter cases: {N} samples in {total:.3} s = {:.2} M/s{core}",
            N as f64 / total / 1e6
        );
    }
    if only("counter") {
        // What making the cases costs on one core: the counter generator and the SplitMix one.
        let mut out = vec![bytemuck::Zeroable::zeroed(); N];
        let t0 = Instant::now();
        for (i, c) in out.iter_mut().enumerate() {
            *c = shading_case_at(key_of(0, 0), i as u32);
        }
        let t1 = Instant::now();
        fill_random_cases(0, 0, &mut out);
        let t2 = Instant::now();
        println!(
            "making a case on one core: counter {:.0} ns, SplitMix and make_case {:.0} ns",
            (t1 - t0).as_secs_f64() * 1e9 / N as f64,
            (t2 - t1).as_secs_f64() * 1e9 / N as f64
        );
    }
    if rates.len() > 1 {
        rates.sort_by(f64::total_cmp);
        println!(
            "shading, counter cases: median {:.2} M/s of {} rounds (range {:.2} to {:.2})",
            rates[rates.len() / 2],
            rates.len(),
            rates[0],
            rates[rates.len() - 1]
        );
    }
    if !only("edges") {
        return;
    }
    let mesh = builtin("blob").unwrap();
    let edges = EdgeMesh::build(&mesh);
    let mut scene = Scene::course_default();
    for round in 0..3 {
        scene.camera = Scene::course_default()
            .camera
            .orbit(round as f32 * 40.0, 20.0);
        let frame = scene.frame(4.0 / 3.0);
        let t0 = Instant::now();
        let r = kernels
            .run_outline(&frame, &edges.vertices)
            .expect("dispatch");
        let t1 = Instant::now();
        let stats = check_edges(&frame, &edges.vertices, &r);
        let t2 = Instant::now();
        assert!(stats.mismatches.is_empty());
        let total = (t2 - t0).as_secs_f64();
        println!(
            "edges (blob): {} edges / {} vertices in {total:.3} s = {:.2} M edges/s (GPU {:.3} s, reference+compare {:.3} s)",
            edges.edge_count(),
            edges.vertices.len(),
            edges.edge_count() as f64 / total / 1e6,
            (t1 - t0).as_secs_f64(),
            (t2 - t1).as_secs_f64()
        );
    }
}

/// The process's user and system time so far, every thread's, from `/proc/self/stat` (in
/// clock ticks of 1/100 s, Linux's USER_HZ); `None` where there is no such file.
fn core_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (which is in parentheses and may hold spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    // utime and stime are fields 14 and 15 of the whole line, 12 and 13 after the name.
    let ticks: u64 = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(ticks as f64 / 100.0)
}
