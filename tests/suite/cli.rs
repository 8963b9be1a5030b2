//! The command line: bad input gives one line naming the file and the problem, exit code 2,
//! before any GPU work; `stages` writes the five stages on each backend.

use crate::common;

use std::path::Path;
use std::process::{Command, Output};

fn artrender(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_artrender"))
        .args(args)
        .output()
        .expect("run artrender")
}

fn assert_input_error(out: &Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{stderr:?} should mention {n:?}");
    }
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("artrender-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn render_with(dir: &Path, extra: &[&str]) -> Output {
    let out = dir.join("out.png");
    let mut args = vec!["render", "-o", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = artrender(&args);
    assert!(!out.exists(), "nothing is written on an input error");
    o
}

#[test]
fn missing_model_file() {
    let dir = temp_dir("missing");
    let model = dir.join("nowhere.obj");
    let out = render_with(&dir, &["--model", model.to_str().unwrap()]);
    assert_input_error(&out, &["nowhere.obj", "cannot read"]);
}

#[test]
fn malformed_obj() {
    let dir = temp_dir("malformed");
    let model = dir.join("broken.obj");
    std::fs::write(&model, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let out = render_with(&dir, &["--model", model.to_str().unwrap()]);
    assert_input_error(&out, &["broken.obj", "malformed OBJ"]);
}

#[test]
fn unreadable_ramp() {
    let dir = temp_dir("ramp");
    let ramp = dir.join("ramp.png");
    std::fs::write(&ramp, "this is not an image").unwrap();
    let out = render_with(
        &dir,
        &[
            "--shading",
            "artsy",
            "--diffuse-ramp",
            ramp.to_str().unwrap(),
        ],
    );
    assert_input_error(&out, &["ramp.png", "unreadable ramp image"]);
}

#[test]
fn unknown_model_name() {
    let dir = temp_dir("unknown");
    let out = render_with(&dir, &["--model", "teapotz"]);
    assert_input_error(&out, &["unknown model 'teapotz'", "sphere"]);
}

#[test]
fn unknown_scene_names_the_scenes() {
    let dir = temp_dir("scene");
    let out = render_with(&dir, &["--scene", "fall-2099"]);
    assert_input_error(&out, &["unknown scene `fall-2099`", "handout", "fall-2022"]);
}

/// The C++ course's GLSL files draw neither a WebGL2 term's scene nor its outline: said in one
/// line, nothing written.
#[test]
fn the_cpp_course_files_draw_no_webgl_scene() {
    let dir = temp_dir("cpp-webgl");
    let glsl = dir.join("glsl");
    let export = artrender(&["shaders", "export", "--glsl", glsl.to_str().unwrap()]);
    assert!(export.status.success());
    let g = glsl.to_str().unwrap();
    let out = render_with(&dir, &["--glsl", g, "--outline", "inflated"]);
    assert_input_error(&out, &["no inflated outline", "--outline edges"]);
    let out = render_with(&dir, &["--glsl", g, "--scene", "fall-2022"]);
    assert_input_error(&out, &["the C++ course's scene only"]);
}

#[test]
fn an_unreadable_normal_map_is_named_before_gpu_work() {
    let dir = temp_dir("normal-map");
    let map = dir.join("gravel-normal.jpg");
    std::fs::write(
        &map,
        [0xff, 0xd8, 0xff, 0xe0, 0, 0x10, b'J', b'F', b'I', b'F', 0],
    )
    .unwrap();
    let m = map.to_str().unwrap();
    let out = render_with(&dir, &["--scene", "fall-2022", "--normal-map", m]);
    assert_input_error(
        &out,
        &["gravel-normal.jpg: unreadable normal map image: not a PNG image (it looks like JPEG)"],
    );
}

#[test]
fn normal_mapping_needs_texture_coordinates_and_a_webgl_scene() {
    let dir = temp_dir("normal-map-model");
    let map = dir.join("flat.png");
    image::RgbaImage::from_pixel(2, 2, image::Rgba([128, 128, 255, 255]))
        .save(&map)
        .unwrap();
    let m = map.to_str().unwrap();
    let out = render_with(&dir, &["--scene", "fall-2022", "--normal-map", m]);
    assert_input_error(&out, &["sphere: the model has no texture coordinates"]);
    let out = render_with(&dir, &["--normal-map", m]);
    assert_input_error(&out, &["a WebGL2 term's scene (--scene TERM)"]);
    let args = [
        "--scene",
        "fall-2022",
        "--shading",
        "artsy",
        "--normal-map",
        m,
    ];
    assert_input_error(&render_with(&dir, &args), &["Phong shading"]);
}

#[test]
fn unknown_option_is_a_usage_error() {
    let out = artrender(&["render", "--frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
}

fn stages_on(backend: &str) {
    let dir = temp_dir(&format!("stages-{backend}"));
    let out = artrender(&[
        "-v",
        "stages",
        "--backend",
        backend,
        "--width",
        "256",
        "--height",
        "192",
        "-o",
        dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("adapter:"),
        "-v names the adapter: {stderr}"
    );
    for f in [
        "stage1-unlit.png",
        "stage2-phong.png",
        "stage3-standard-ramps.png",
        "stage4-toon.png",
        "stage5-toon-outline.png",
    ] {
        let img = image::open(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!((img.width(), img.height()), (256, 192));
    }
}

#[test]
fn stages_command_vulkan() {
    if common::required(artrender::gpu::BackendChoice::Vulkan) {
        stages_on("vulkan");
    }
}

#[test]
fn stages_command_gl() {
    if common::required(artrender::gpu::BackendChoice::Gl) {
        stages_on("gl");
    }
}

#[test]
fn an_unwritable_output_fails_before_gpu_work() {
    let dir = temp_dir("unwritable");
    let out = dir.join("no-such-folder").join("out.png");
    let o = artrender(&["render", "-v", "-o", out.to_str().unwrap()]);
    assert_input_error(&o, &["no-such-folder", "cannot write"]);
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("adapter:"),
        "no GPU was opened"
    );
}
