//! Frame time of the viewer's 3D view: the artsy pipeline with outlines at 1024 × 768 for a
//! torus of 49,920 triangles (the size of the course's hippo), the camera turning a little each
//! frame as under a trackball spin. Each frame is recorded by `Renderer::draw`, the viewer's own
//! path, submitted and waited for (no readback).
//!
//! `cargo run --release --example bench_viewer [-- gl] [-- frames N] [-- blob] [-- hd] [-- obj PATH]`
//! (`blob`: the built-in 327,680-triangle model; `hd`: 1920 × 1080); with
//! `obj PATH` the torus is also written as an OBJ file, to time the whole window with
//! `artrender -v view --model PATH --script ...` (see `docs/viewer.md`).

use std::f32::consts::TAU;
use std::time::Instant;

use artrender::assets::ramps::{builtin_ramp, RampRole};
use artrender::gpu::render::{FrameRequest, Renderer, Style, COLOR_FORMAT, DEPTH_FORMAT};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::{BackendChoice, Gpu};
use artrender::reference::mesh::Mesh;
use artrender::reference::scene::Scene;
use artrender::reference::trackball::Orbit;
use glam::{Quat, Vec3};

/// The frame size: 1024 × 768, or 1920 × 1080 with `hd`.
fn size() -> (u32, u32) {
    if std::env::args().any(|a| a == "hd") {
        (1920, 1080)
    } else {
        (1024, 768)
    }
}

/// A closed torus of `around` × `tube` quads (two triangles each), counter-clockwise outward,
/// fitted to the unit box like the built-in models.
fn torus(around: u32, tube: u32) -> Mesh {
    let (major, minor) = (0.35f32, 0.15f32);
    let mut mesh = Mesh::default();
    for i in 0..around {
        let u = TAU * i as f32 / around as f32;
        for j in 0..tube {
            let v = TAU * j as f32 / tube as f32;
            // ∂u × ∂v points outward with this orientation of u about +y.
            let n = Vec3::new(v.cos() * u.cos(), v.sin(), -v.cos() * u.sin());
            mesh.positions
                .push(Vec3::new(u.cos(), 0.0, -u.sin()) * major + minor * n);
            mesh.normals.push(n);
        }
    }
    let at = |i: u32, j: u32| (i % around) * tube + j % tube;
    for i in 0..around {
        for j in 0..tube {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            mesh.triangles.extend([[a, b, c], [a, c, d]]);
        }
    }
    mesh.normalize_to_unit_box();
    mesh
}

/// The mesh as OBJ text: positions, normals, and faces naming both by the same index.
fn obj_text(mesh: &Mesh) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    for p in &mesh.positions {
        let _ = writeln!(out, "v {} {} {}", p.x, p.y, p.z);
    }
    for n in &mesh.normals {
        let _ = writeln!(out, "vn {} {} {}", n.x, n.y, n.z);
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        let _ = writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}");
    }
    out
}

fn target(gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::TextureView {
    gpu.device
        .create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d {
                width: size().0,
                height: size().1,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let backend = if args.iter().any(|a| a == "gl") {
        BackendChoice::Gl
    } else {
        BackendChoice::Vulkan
    };
    let frames: usize = args
        .iter()
        .position(|a| a == "frames")
        .and_then(|i| args.get(i + 1)?.parse().ok())
        .unwrap_or(100);
    // `blob` times the 327,680-triangle built-in model instead of the torus.
    let (name, mesh) = if args.iter().any(|a| a == "blob") {
        (
            "blob",
            artrender::assets::models::builtin("blob").expect("built-in"),
        )
    } else {
        ("torus", torus(160, 156))
    };
    if let Some(path) = args
        .iter()
        .position(|a| a == "obj")
        .and_then(|i| args.get(i + 1))
    {
        std::fs::write(path, obj_text(&mesh)).expect("OBJ written");
        println!("wrote {path}");
    }
    let gpu = Gpu::new(backend).expect("adapter");
    println!("adapter: {}", gpu.describe());
    let renderer = Renderer::new(&gpu, &ShaderSources::builtin()).expect("pipelines");
    let model = renderer.upload_model(&mesh);
    let ramps = renderer.upload_ramps(
        &builtin_ramp(RampRole::Diffuse, "toon").unwrap(),
        &builtin_ramp(RampRole::Specular, "toon").unwrap(),
    );
    let (color, depth) = (target(&gpu, COLOR_FORMAT), target(&gpu, DEPTH_FORMAT));
    println!(
        "model: {name}, {} vertices, {} triangles; frame {}x{}",
        mesh.positions.len(),
        mesh.triangles.len(),
        size().0,
        size().1
    );
    for (name, style, outline) in [
        ("artsy + outline", Style::Artsy, true),
        ("artsy", Style::Artsy, false),
        ("phong", Style::Phong, false),
    ] {
        let mut orbit = Orbit::course_default();
        let mut times = Vec::with_capacity(frames);
        for k in 0..frames + 5 {
            orbit.rotate(Quat::from_rotation_y(0.02) * Quat::from_rotation_x(0.01));
            let mut scene = Scene::course_default();
            scene.camera = orbit.camera(&scene.camera);
            let req = FrameRequest {
                style,
                outline,
                width: size().0,
                height: size().1,
                scene: &scene,
            };
            let t = Instant::now();
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            renderer.draw(&mut encoder, &color, &depth, &model, &ramps, &req);
            gpu.queue.submit([encoder.finish()]);
            gpu.device
                .poll(wgpu::PollType::wait_indefinitely())
                .expect("frame done");
            // The first frames warm the driver's caches.
            if k >= 5 {
                times.push(t.elapsed().as_secs_f64());
            }
        }
        gpu.take_error().expect("no GPU error");
        times.sort_by(f64::total_cmp);
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        println!(
            "{name:>16}: {:.2} ms a frame = {:.1} frames/s (median {:.2} ms, slowest {:.2} ms, {frames} frames)",
            mean * 1e3,
            1.0 / mean,
            times[times.len() / 2] * 1e3,
            times[times.len() - 1] * 1e3,
        );
    }
}
