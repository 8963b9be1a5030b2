//! Harness throughput: shading samples verified per second end to end (generate, upload,
//! dispatch, read back, reference bounds, compare) and edge-quad vertices classified and
//! verified per second on `blob`.
//!
//! `cargo run --release --example bench_harness [-- [gl] [phases] [judge] [streamed] [counter] [edges] [mesh] [rounds N] [FILE.obj ...]]`:
//! `gl` for llvmpipe-GL instead of Vulkan; naming parts runs only those (default all);
//! `judge` times the judge alone on one core, with and without the inner test; `counter`
//! streams cases the GPU makes itself; `mesh` times `EdgeMesh::build` on a 1.3 M-triangle
//! icosphere and on each OBJ file named;
//! `rounds N` streamed rounds (default 3). The streamed rounds also print the process's core
//! time per sample (all threads, the driver's included), which drifts less than the wall time
//! when the machine is shared.

use std::time::Instant;

use artrender::assets::models::builtin;
use artrender::assets::ramps::{builtin_ramp, RampRole};
use artrender::gpu::render::Renderer;
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::{BackendChoice, Gpu};
use artrender::harness::edges::{
    check_edges, check_edges_on_device, check_edges_unfiltered, EdgeStats,
};
use artrender::harness::kernels::Kernels;
use artrender::harness::shading::{
    check_batch, fill_random_cases, make_counter_cases, random_cases, Observed, ShadingJudge,
};
use artrender::harness::sub_texel_bits;
use artrender::reference::cases::{OutlineResult, ShadingResult};
use artrender::reference::counter::{key_of, shading_case_at};
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::edge_mesh::EdgeVertex;
use artrender::reference::scene::{Frame, Scene};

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
        let parts = ["phases", "judge", "streamed", "counter", "edges", "mesh"];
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
            // The same judges on one block of 4,096 samples again and again, in the cache as
            // the stream's blocks are (its cases are made a block at a time).
            let in_cache = |j: &ShadingJudge| {
                let (c, r) = (&cases[..4096], &results[..4096]);
                let mut best = f64::INFINITY;
                for _ in 0..3 {
                    let t0 = Instant::now();
                    for _ in 0..256 {
                        assert!(j.first_failure(c, r).is_none());
                    }
                    best = best.min(t0.elapsed().as_secs_f64());
                }
                best * 1e9 / (256.0 * 4096.0)
            };
            let (a, b) = (time(&full), time(&filtered));
            let (ca, cb) = (in_cache(&full), in_cache(&filtered));
            // The share the judging loop itself sends on (a clone counts from zero).
            let probe = filtered.clone();
            assert!(probe.first_failure(cases, results).is_none());
            let share = 1.0 - probe.sent_to_full_analysis() as f64 / N as f64;
            println!(
                "judge on one core, {what}: full analysis {a:.0} ns a sample ({ca:.0} ns in the cache), inner test first {b:.0} ns ({cb:.0} ns in the cache; {:.2} % accepted at once, {:.2} % fall through)",
                share * 100.0,
                (1.0 - share) * 100.0
            );
        }
    }
    if only("judge") {
        // The counter stream's judge, which makes its cases itself, the making included in its
        // time; against making blocks of 256 of the same cases (as the stream did before) and
        // judging each. Both on all 2^20 samples, and on the first 4,096 again and again.
        let key = key_of(9, 0);
        let counter: Vec<_> = (0..N as u32).map(|i| shading_case_at(key, i)).collect();
        let results = kernels.run_shading(&counter, &d, &s).expect("dispatch");
        let judge = ShadingJudge::new(&d, &s, bits);
        let best = |samples: usize, run: &dyn Fn()| {
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let t0 = Instant::now();
                run();
                best = best.min(t0.elapsed().as_secs_f64());
            }
            best * 1e9 / samples as f64
        };
        let fused = |r: &[ShadingResult]| assert!(judge.first_failure_counter(key, 0, r).is_none());
        let made = |r: &[ShadingResult]| {
            let mut block = [bytemuck::Zeroable::zeroed(); 256];
            for (b, r) in r.chunks(256).enumerate() {
                let cases = &mut block[..r.len()];
                make_counter_cases(key, (b * 256) as u32, cases);
                assert!(judge.first_failure(cases, r).is_none());
            }
        };
        let cached = &results[..4096];
        let again = |f: &dyn Fn(&[ShadingResult])| {
            for _ in 0..256 {
                f(cached)
            }
        };
        let (a, b) = (best(N, &|| fused(&results)), best(N, &|| made(&results)));
        let (ca, cb) = (
            best(256 * 4096, &|| again(&fused)),
            best(256 * 4096, &|| again(&made)),
        );
        println!(
            "judge on one core, counter cases it makes itself: {a:.0} ns a sample, the making included ({ca:.0} ns in the cache); cases made 256 at a time, then judged: {b:.0} ns ({cb:.0} ns in the cache)"
        );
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
        let key = key_of(round, 0);
        let failure = kernels
            .stream_counter(key, N, &d, &s, |first, results| {
                judge
                    .first_failure_counter(key, first as u32, results)
                    .map(|(i, _, m)| (first + i, m))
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
        make_counter_cases(key_of(0, 0), 0, &mut out);
        let t3 = Instant::now();
        println!(
            "making a case on one core: counter {:.0} ns (compiled for AVX2, as the stream's judge makes them: {:.0} ns); SplitMix and make_case {:.0} ns",
            (t1 - t0).as_secs_f64() * 1e9 / N as f64,
            (t3 - t2).as_secs_f64() * 1e9 / N as f64,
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
    if only("edges") {
        bench_edges(&kernels, rounds as usize);
    }
    if only("mesh") {
        let files = args.iter().filter(|a| a.ends_with(".obj"));
        bench_edge_mesh(files, rounds.max(5) as usize);
    }
}

/// `check_edges` or `check_edges_unfiltered`.
type Check = fn(&Frame, &[EdgeVertex], &[OutlineResult]) -> EdgeStats;

/// Edge-quad vertices verified per second on `blob`, end to end: as the edge check's views
/// do (`k_outline` reading the vertices where the model's upload left them, each run judged
/// where it lies in the mapped results), and, for comparison, read back into a vector first
/// (with the filtered and the unfiltered judge on the same results, and with an upload of the
/// vertices each view).
fn bench_edges(kernels: &Kernels, rounds: usize) {
    let mesh = builtin("blob").unwrap();
    let edges = EdgeMesh::build(&mesh);
    let renderer = Renderer::new(kernels.gpu(), &ShaderSources::builtin()).expect("pipelines");
    let model = renderer.upload_model_with_edges(&mesh, &edges);
    let n = edges.vertices.len();
    let mut uploaded = Vec::new();
    let mut scene = Scene::course_default();
    let (mut filtered, mut unfiltered, mut in_place) = (Vec::new(), Vec::new(), Vec::new());
    let (mut full, mut judged) = (0, 0);
    for round in 0..rounds {
        scene.camera = Scene::course_default()
            .camera
            .orbit(round as f32 * 40.0, 20.0);
        let frame = scene.frame(4.0 / 3.0);
        let t0 = Instant::now();
        let each_view = kernels
            .run_outline(&frame, &edges.vertices)
            .expect("dispatch");
        let upload = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        let r = kernels.run_outline_model(&frame, &model).expect("dispatch");
        let gpu = t0.elapsed().as_secs_f64();
        assert!(each_view == r, "the two ways to the kernel disagree");
        let time = |check: Check| {
            let t = Instant::now();
            let stats = check(&frame, &edges.vertices, &r);
            assert!(stats.mismatches.is_empty());
            (t.elapsed().as_secs_f64(), stats)
        };
        let (old, old_stats) = time(check_edges_unfiltered);
        let (new, stats) = time(check_edges);
        assert_eq!(
            EdgeStats {
                full_analysis: 0,
                ..stats.clone()
            },
            EdgeStats {
                full_analysis: 0,
                ..old_stats
            }
        );
        // As the edge check's views run: each run judged where it lies in the mapped buffer.
        let t0 = Instant::now();
        let in_place_stats =
            check_edges_on_device(kernels, &frame, &model, &edges.vertices).expect("dispatch");
        let fused = t0.elapsed().as_secs_f64();
        assert_eq!(in_place_stats, stats, "judged in place, the same verdicts");
        in_place.push(n as f64 / fused / 1e6);
        (full, judged) = (full + stats.full_analysis, judged + n);
        filtered.push(n as f64 / (gpu + new) / 1e6);
        unfiltered.push(n as f64 / (gpu + old) / 1e6);
        uploaded.push(n as f64 / (upload + new) / 1e6);
        println!(
            "edges (blob): {n} vertices; judged in the mapped results as the edge check does: {fused:.3} s ({:.2} M vertices/s end to end); GPU {gpu:.3} s read back into a vector ({upload:.3} s uploading them for the view), then judged filtered {new:.3} s ({:.2} M vertices/s, {} to the full analysis), unfiltered {old:.3} s ({:.2} M/s)",
            in_place[round],
            filtered[round],
            stats.full_analysis,
            unfiltered[round]
        );
    }
    println!(
        "edges (blob): median of {rounds} rounds {:.2} M vertices/s judged in place; read back first: {:.2} M/s filtered ({:.2} M/s uploading them each view), {:.2} M/s unfiltered; {full} of {judged} vertices ({:.4} %) went to the full analysis",
        median(&mut in_place),
        median(&mut filtered),
        median(&mut uploaded),
        median(&mut unfiltered),
        100.0 * full as f64 / judged as f64
    );
}

/// `EdgeMesh::build` in triangles per second on one core: a subdivided icosahedron of
/// 1,310,720 triangles with shared vertices (as the OBJ loader gives a smooth mesh), and each
/// OBJ file named.
fn bench_edge_mesh<'a>(files: impl Iterator<Item = &'a String>, rounds: usize) {
    let mut meshes = vec![("icosphere".to_string(), icosphere(8))];
    for f in files {
        match artrender::assets::obj::load_obj(std::path::Path::new(f)) {
            Ok(m) => meshes.push((f.clone(), m)),
            Err(e) => println!("{f}: {e}"),
        }
    }
    for (name, mesh) in &meshes {
        let mut rates: Vec<f64> = (0..rounds)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(EdgeMesh::build(mesh));
                mesh.triangles.len() as f64 / t.elapsed().as_secs_f64() / 1e6
            })
            .collect();
        println!(
            "EdgeMesh::build ({name}, {} triangles): median {:.2} M triangles/s of {rounds} rounds",
            mesh.triangles.len(),
            median(&mut rates)
        );
    }
}

/// A unit icosahedron subdivided `levels` times (20·4^levels triangles), vertices shared.
fn icosphere(levels: u32) -> artrender::reference::mesh::Mesh {
    use glam::Vec3;
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut p: Vec<Vec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .map(|c| Vec3::from(c).normalize())
    .to_vec();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut middle = std::collections::HashMap::new();
        let mut mid = |a: u32, b: u32, p: &mut Vec<Vec3>| {
            *middle.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) * 0.5).normalize());
                p.len() as u32 - 1
            })
        };
        let mut next = Vec::with_capacity(triangles.len() * 4);
        for [a, b, c] in triangles {
            let (ab, bc, ca) = (mid(a, b, &mut p), mid(b, c, &mut p), mid(c, a, &mut p));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = next;
    }
    let mut mesh = artrender::reference::mesh::Mesh {
        positions: p,
        normals: Vec::new(),
        triangles,
    };
    mesh.compute_normals();
    mesh
}

/// The median (the upper one of an even count).
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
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
