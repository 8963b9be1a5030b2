//! Harness throughput: shading samples verified per second end to end (generate, upload,
//! dispatch, read back, reference bounds, compare) and edge-quad vertices classified and
//! verified per second on `blob`. `cargo run --release --example bench_harness [-- --backend gl]`

use std::time::Instant;

use artrender::assets::models::builtin;
use artrender::assets::ramps::{builtin_ramp, RampRole};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::{BackendChoice, Gpu};
use artrender::harness::edges::check_edges;
use artrender::harness::kernels::Kernels;
use artrender::harness::shading::{check_batch, fill_random_cases, random_cases, Observed};
use artrender::harness::sub_texel_bits;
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
    for round in 0..3 {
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
    for round in 0..3 {
        // The same cases and checks, streamed: chunks generated, run and checked while the
        // device runs the next, in pooled buffers.
        let t0 = Instant::now();
        let failure = kernels
            .stream_shading(
                N,
                &d,
                &s,
                |first, out| fill_random_cases(round, first, out),
                |first, cases, results| {
                    check_batch(cases, results, &d, &s, bits, Observed::All)
                        .map(|(i, m)| (first + i, m))
                },
            )
            .expect("dispatch");
        let total = t0.elapsed().as_secs_f64();
        assert!(failure.is_none(), "{failure:?}");
        println!(
            "shading, streamed: {N} samples in {total:.3} s = {:.2} M/s",
            N as f64 / total / 1e6
        );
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
