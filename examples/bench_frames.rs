//! Whole frames verified per second at 1024 × 768 on the default adapter: render, read back,
//! reference frame, compare (`artrender::harness::frames::check_frame`), for the sphere's
//! stage 5 (toon ramps with outlines) and larger models.
//!
//! `cargo run --release --example bench_frames [-- [--backend vulkan|gl] FRAMES [MODEL...]]`
//! (default: the default adapter, 10 frames of sphere and torus; `blob` is the 330k-triangle
//! model).

use std::time::{Duration, Instant};

use artrender::assets::models::builtin;
use artrender::assets::ramps::{resolve_ramp, RampRole};
use artrender::gpu::render::{FrameRequest, Renderer};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::{BackendChoice, Gpu};
use artrender::harness::frames::{verify_frame, verify_frame_unfiltered, FrameSpec, Precision};
use artrender::reference::edge_mesh::EdgeMesh;
use artrender::reference::scene::Scene;
use artrender::stages::STAGES;

const W: u32 = 1024;
const H: u32 = 768;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut backend = BackendChoice::Auto;
    if args.first().map(String::as_str) == Some("--backend") {
        backend = match args.get(1).map(String::as_str) {
            Some("vulkan") => BackendChoice::Vulkan,
            Some("gl") => BackendChoice::Gl,
            other => return Err(format!("--backend vulkan|gl, not {other:?}").into()),
        };
        args.drain(..2);
    }
    let mut args = args.into_iter();
    let frames: u32 = args.next().map_or(Ok(10), |a| a.parse())?;
    let mut models: Vec<String> = args.collect();
    if models.is_empty() {
        models = vec!["sphere".into(), "torus".into()];
    }
    let gpu = Gpu::new(backend)?;
    println!("adapter: {}", gpu.describe());
    println!(
        "threads: {}",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    let renderer = Renderer::new(&gpu, &ShaderSources::builtin())?;
    let stage = &STAGES[4];
    let diffuse = resolve_ramp(RampRole::Diffuse, stage.diffuse)?;
    let specular = resolve_ramp(RampRole::Specular, stage.specular)?;
    let ramps = renderer.upload_ramps(&diffuse, &specular);
    let precision = Precision::of(&gpu.info);
    for name in &models {
        let mesh = builtin(name).ok_or("unknown model")?;
        let edges = EdgeMesh::build(&mesh);
        let model = renderer.upload_model_with_edges(&mesh, &edges);
        let base = Scene::course_default();
        let (mut render, mut reference, mut unfiltered) =
            (Duration::ZERO, Duration::ZERO, Duration::ZERO);
        let mut last = None;
        for f in 0..frames + 1 {
            // A slowly turning camera, so that each frame is a new view.
            let mut scene = base;
            scene.camera = base.camera.orbit(7.0 * f as f32, 10.0);
            let spec = FrameSpec {
                mesh: &mesh,
                edges: &edges,
                scene: &scene,
                style: stage.style,
                outline: stage.outline,
                diffuse: &diffuse,
                specular: &specular,
                width: W,
                height: H,
            };
            let t0 = Instant::now();
            let image = renderer.render(
                &model,
                &ramps,
                &FrameRequest {
                    style: stage.style,
                    outline: stage.outline,
                    width: W,
                    height: H,
                    scene: &scene,
                },
            )?;
            let t1 = Instant::now();
            let check = verify_frame(&image, &spec, precision);
            let t2 = Instant::now();
            // The same frame judged without the inner test first, for comparison.
            let full = verify_frame_unfiltered(&image, &spec, precision);
            let t3 = Instant::now();
            assert_eq!(full.counts, check.counts, "the filter changed a verdict");
            // The first frame warms caches and the driver up; it is not timed.
            if f > 0 {
                render += t1 - t0;
                reference += t2 - t1;
                unfiltered += t3 - t2;
            }
            if !check.passed() {
                println!("{name}: frame {f} FAILED\n{}", check.summary());
            }
            last = Some(check);
        }
        let total = render + reference;
        println!(
            "{name} ({} triangles, {} edges), stage 5 at {W}x{H}: {:.2} frames/s verified \
             (render + readback {:.1} ms, reference + compare {:.1} ms per frame; without the \
             inner test first {:.1} ms, {:.2} frames/s)",
            mesh.triangles.len(),
            edges.edge_count(),
            f64::from(frames) / total.as_secs_f64(),
            render.as_secs_f64() * 1e3 / f64::from(frames),
            reference.as_secs_f64() * 1e3 / f64::from(frames),
            unfiltered.as_secs_f64() * 1e3 / f64::from(frames),
            f64::from(frames) / (render + unfiltered).as_secs_f64(),
        );
        if let Some(c) = last {
            println!("  last frame: {}", c.summary().lines().next().unwrap_or(""));
        }
    }
    Ok(())
}
