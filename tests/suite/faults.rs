//! GPU faults: a device lost in the middle of a run ends it with a clear error, never a panic
//! (wgpu's buffer helpers panic on a lost device, so it is checked first) or a hang.

use crate::gpu_test;

use artrender::gpu::render::{FrameRequest, OutlineStyle, Renderer, Style};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::Gpu;
use artrender::harness::kernels::Kernels;
use artrender::harness::shading::random_cases;
use artrender::reference::ramp::Ramp;
use artrender::reference::scene::Scene;

fn device_lost_mid_run(gpu: &Gpu) {
    let kernels = Kernels::new(gpu, &ShaderSources::builtin()).expect("kernels");
    let renderer = Renderer::new(gpu, &ShaderSources::builtin()).expect("pipelines");
    let model = renderer.upload_model(&artrender::assets::models::builtin("cube").unwrap());
    let ramp = Ramp::grey([0, 255]);
    let ramps = renderer.upload_ramps(&ramp, &ramp);
    let cases = random_cases(1, 1000);
    assert!(
        kernels.run_shading(&cases, &ramp, &ramp).is_ok(),
        "a healthy device runs"
    );

    // Lose the device, as a driver reset or an out-of-memory would.
    gpu.device.destroy();
    let start = std::time::Instant::now();
    let err = kernels
        .run_shading(&cases, &ramp, &ramp)
        .expect_err("a lost device is an error");
    eprintln!("kernel after loss: {err}");
    assert!(err.to_string().contains("device was lost"), "{err}");
    let scene = Scene::course_default();
    let req = FrameRequest {
        maps: None,
        style: Style::Phong,
        outline: Some(OutlineStyle::Edges),
        width: 64,
        height: 48,
        scene: &scene,
    };
    let err = renderer
        .render(&model, &ramps, &req)
        .expect_err("a lost device is an error");
    eprintln!("render after loss: {err}");
    assert!(err.to_string().contains("device was lost"), "{err}");
    assert!(start.elapsed().as_secs() < 30, "no hang");
}

gpu_test!(device_lost_mid_run_is_an_error, super::device_lost_mid_run);

/// A mesh larger than the device's largest buffer is drawn in parts: forced here with a
/// 4 KiB part limit, the frames equal the unsplit ones, and the split model passes the outline
/// vertex-stage check, the outline kernel's check on its parts, and the whole-frame check.
fn split_meshes(gpu: &Gpu) {
    use artrender::harness::capture::Capture;
    use artrender::harness::edges::{check_edge_run, check_edges, EdgeStats};
    use artrender::harness::frames::{check_frame, FrameSpec};
    use artrender::reference::edge_mesh::EdgeMesh;

    let sources = ShaderSources::builtin();
    let whole = Renderer::new(gpu, &sources).expect("pipelines");
    let mut split = Renderer::new(gpu, &sources).expect("pipelines");
    split.set_max_part_bytes(4096);
    let mesh = artrender::assets::models::builtin("torus").unwrap();
    let edges = EdgeMesh::build(&mesh);
    let (a, b) = (
        whole.upload_model_with_edges(&mesh, &edges),
        split.upload_model_with_edges(&mesh, &edges),
    );
    assert_eq!(a.parts(), (1, 1));
    let (surface_parts, edge_parts) = b.parts();
    assert!(surface_parts > 4 && edge_parts > 100, "{:?}", b.parts());

    let toon = |role, name| artrender::assets::ramps::builtin_ramp(role, name).unwrap();
    let (d, s) = (
        toon(artrender::assets::ramps::RampRole::Diffuse, "toon"),
        toon(artrender::assets::ramps::RampRole::Specular, "toon"),
    );
    let scene = Scene::course_default();
    let req = FrameRequest {
        maps: None,
        style: Style::Artsy,
        outline: Some(OutlineStyle::Edges),
        width: 320,
        height: 240,
        scene: &scene,
    };
    let image_whole = whole.render(&a, &whole.upload_ramps(&d, &s), &req).unwrap();
    let image_split = split.render(&b, &split.upload_ramps(&d, &s), &req).unwrap();
    assert!(image_whole == image_split, "split and whole frames differ");

    let capture = Capture::new(&split, &sources).expect("capture");
    let results = capture.outline(&b, &scene, 320, 240).unwrap();
    let stats = check_edges(&scene.frame(320.0 / 240.0), &edges.vertices, &results);
    assert!(
        stats.mismatches.is_empty(),
        "{:?}",
        stats.mismatches.first()
    );
    assert!(stats.silhouette > 0);

    // The outline kernel reads the split model's vertex buffers part by part, in order: the
    // same results as from an upload of the whole vertex list, all of them right.
    let kernels = Kernels::new(gpu, &sources).expect("kernels");
    let frame = scene.frame(320.0 / 240.0);
    let on_device = kernels.run_outline_model(&frame, &b).unwrap();
    assert!(on_device == kernels.run_outline(&frame, &edges.vertices).unwrap());
    let stats = check_edges(&frame, &edges.vertices, &on_device);
    assert!(stats.mismatches.is_empty() && stats.silhouette > 0);
    // Judged part by part where the results lie, as the edge check does: the same counts; and
    // a silhouette decision turned over in the third run is named by its vertex in the whole
    // mesh.
    let (mut in_place, mut runs, mut turned) = (EdgeStats::default(), 0, None);
    kernels
        .run_outline_model_with(&frame, &b, |first, results| {
            let run = first..first + results.len();
            in_place.merge(check_edge_run(
                &frame,
                &edges.vertices,
                run.clone(),
                results,
            ));
            if runs == 2 {
                let mut wrong = results.to_vec();
                let k = wrong.len() - 3;
                wrong[k].silhouette ^= 1;
                turned = Some((
                    first + k,
                    check_edge_run(&frame, &edges.vertices, run, &wrong),
                ));
            }
            runs += 1;
        })
        .unwrap();
    assert_eq!(in_place, stats);
    assert!(runs > 100, "{runs} runs");
    let (vertex, wrong) = turned.unwrap();
    assert_eq!(wrong.mismatches.first().map(|m| m.vertex), Some(vertex));

    let spec = FrameSpec {
        mesh: &mesh,
        edges: &edges,
        scene: &scene,
        style: Style::Artsy,
        outline: Some(OutlineStyle::Edges),
        diffuse: &d,
        specular: &s,
        width: 320,
        height: 240,
    };
    let (_, check) = check_frame(&split, &b, &split.upload_ramps(&d, &s), &spec).unwrap();
    assert!(check.passed(), "{}", check.summary());
}

gpu_test!(
    meshes_beyond_the_largest_buffer_are_drawn_in_parts,
    super::split_meshes
);

/// A readback that does not complete in time is an error after a bounded wait, not a hang:
/// forced here with a zero timeout on a dispatch that takes lavapipe tens of milliseconds.
fn readback_timeout(gpu: &Gpu) {
    let mut gpu = gpu.clone();
    gpu.set_readback_timeout(std::time::Duration::ZERO);
    let kernels = Kernels::new(&gpu, &ShaderSources::builtin()).expect("kernels");
    let ramp = Ramp::grey([0, 255]);
    let cases = random_cases(2, 200_000);
    let start = std::time::Instant::now();
    match kernels.run_shading(&cases, &ramp, &ramp) {
        Err(e) => {
            assert!(
                e.to_string()
                    .contains("the GPU took longer than 0 s for one step"),
                "{e}"
            );
            assert!(gpu.timed_out());
            assert!(start.elapsed().as_secs() < 30, "no hang");
        }
        // A GPU fast enough to finish before the first poll has nothing to time out.
        Ok(_) => eprintln!("note: {} finished within a zero timeout", gpu.describe()),
    }
}

gpu_test!(
    a_readback_that_does_not_complete_is_an_error,
    super::readback_timeout
);
