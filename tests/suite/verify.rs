//! `artrender verify` end to end: correct shaders pass (default cases), the same
//! seed gives the same summary, a user's wrong shader exits 1 with a report naming the failing
//! check, a shader that does not compile exits 2 with its file and line.

use crate::common;

use std::path::PathBuf;
use std::process::Command;

use crate::cli_test;
use common::cli::{artrender, assert_caught, backends, edit_file, temp_dir, verify};
use serde_json::Value;

/// The summary without timings (which differ between runs).
fn without_times(mut v: Value) -> Value {
    for c in v["checks"].as_array_mut().unwrap() {
        c.as_object_mut().unwrap().remove("seconds");
    }
    v
}

/// The correct shaders pass `verify` with the default cases on `backend`. The tenfold run
/// (`--cases 1000`, ten times as long) is a deep run of the same check, documented in
/// docs/testing.md, and not part of every test run.
fn correct_shaders_pass(backend: &str) {
    let cases = "100";
    let report = temp_dir(&format!("pass-{backend}-{cases}"));
    let (out, s) = verify(backend, &report, &["--cases", cases, "--seed", "7"]);
    assert_eq!(out.status.code(), Some(0), "{backend} --cases {cases}: {s}");
    assert_eq!(s["complete"], true);
    assert_eq!(s["passed"], true);
    assert_eq!(s["checks"].as_array().unwrap().len(), 4);
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("PASSED"), "{html}");
}

cli_test!(
    correct_shaders_pass_with_default_cases,
    super::correct_shaders_pass
);

#[test]
fn the_same_seed_gives_the_same_summary() {
    let backend = backends()[0];
    let a = verify(
        backend,
        &temp_dir("seed-a"),
        &["--cases", "20", "--seed", "42"],
    )
    .1;
    let b = verify(
        backend,
        &temp_dir("seed-b"),
        &["--cases", "20", "--seed", "42"],
    )
    .1;
    assert_eq!(without_times(a), without_times(b));
}

/// Exports the built-in shaders and edits one file as a student would.
fn planted(name: &str, file: &str, from: &str, to: &str) -> PathBuf {
    let dir = temp_dir(name).join("shaders");
    let out = artrender(&["shaders", "export", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    edit_file(&dir, file, from, to);
    dir
}

/// A failing shading sample is shrunk toward the course's scene, and the same seed gives the
/// same minimal case: its record names the seed, batch and index it was found at, the inputs
/// the mistake does not depend on take the course's values, and the message says so.
#[test]
fn a_failing_sample_is_shrunk_and_its_seed_reproduces_it() {
    let backend = backends()[0];
    // The half vector slightly off: only h·n and what follows from it are wrong.
    let shaders = planted(
        "shrunk",
        "blinn_phong.wgsl",
        "let h = normalize(l + v);",
        "let h = normalize(l + v * 1.001);",
    );
    let record = |name: &str| {
        let report = temp_dir(name);
        let (out, s) = verify(
            backend,
            &report,
            &[
                "--cases",
                "3",
                "--seed",
                "9",
                "--shader",
                shaders.to_str().unwrap(),
            ],
        );
        assert_eq!(out.status.code(), Some(1), "{s}");
        let check = &s["checks"][0];
        assert_eq!(check["name"], "shading-kernel");
        let message = check["message"].as_str().unwrap().to_string();
        let path = check["record"].as_str().unwrap().to_string();
        let record: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        (message, record)
    };
    let (message, a) = record("shrunk-a");
    let (_, b) = record("shrunk-b");
    assert_eq!(a, b, "the same seed, the same record");
    assert_eq!(a["seed"], 9);
    assert_eq!(a["field"], "h_dot_n", "{a}");
    assert!(a["shrink_steps"].as_u64().unwrap() > 0);
    assert_ne!(a["case"], a["case_as_found"]);
    // ka, Ia and the shininess do not enter h·n: they are the course's.
    assert_eq!(
        a["case"]["ka"],
        serde_json::json!([1.0, 0.4000000059604645, 0.4000000059604645])
    );
    assert_eq!(
        a["case"]["Ia"],
        serde_json::json!([
            0.30000001192092896,
            0.30000001192092896,
            0.30000001192092896
        ])
    );
    assert_eq!(a["case"]["s"], 50.0);
    assert!(
        message.contains("shrunk toward the course's scene"),
        "{message}"
    );
    assert!(message.contains("of seed 9"), "{message}");
}

#[test]
fn an_exported_and_unchanged_shader_set_passes() {
    let backend = backends()[0];
    let dir = temp_dir("exported").join("shaders");
    assert!(artrender(&["shaders", "export", dir.to_str().unwrap()])
        .status
        .success());
    let (out, s) = verify(
        backend,
        &temp_dir("exported-report"),
        &["--cases", "20", "--shader", dir.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(0), "{s}");
}

#[test]
fn wrong_shaders_exit_1_and_the_report_names_the_check() {
    let mutants = [
        ("unnormalised", "blinn_phong.wgsl", "let n = normalize(normal_eye);", "let n = normal_eye;", "shading-kernel"),
        ("unscaled-ramp", "ramp.wgsl", "return 0.5 * n_dot_l + 0.5;", "return n_dot_l;", "shading-kernel"),
        ("unclamped", "blinn_phong.wgsl", "let x = max(h_dot_n, 0.0);", "let x = h_dot_n;", "shading-kernel"),
        ("object-space", "silhouette.wgsl", "let silhouette = is_silhouette(position_eye, eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal));", "let silhouette = is_silhouette(position, left_normal, right_normal);", "edges"),
        ("model-view-normals", "silhouette.wgsl", "eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal)", "eye_normal(frame.model_view, left_normal), eye_normal(frame.model_view, right_normal)", "edges"),
        ("eye-space-displacement", "silhouette.wgsl", "return OutlineVertex(frame.proj * (frame.model_view * vec4f(displaced, 1.0)), displaced, silhouette);", "let eye = outline_displace(position_eye, normal, silhouette, frame.thickness);\n    return OutlineVertex(frame.proj * vec4f(eye, 1.0), displaced, silhouette);", "edges"),
    ];
    let backend = backends()[0];
    for (name, file, from, to, check) in mutants {
        let shaders = planted(name, file, from, to);
        assert_caught(backend, name, "--shader", &shaders, check);
    }
}

#[test]
fn a_shader_that_does_not_compile_names_its_file_and_line() {
    let shaders = planted(
        "syntax",
        "blinn_phong.wgsl",
        "let v = normalize(-position_eye);",
        "let v = normalize(-position_eye)",
    );
    let out = artrender(&[
        "verify",
        "--shader",
        shaders.to_str().unwrap(),
        "--report",
        temp_dir("syntax-report").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let src = std::fs::read_to_string(shaders.join("blinn_phong.wgsl")).unwrap();
    let line = src
        .lines()
        .position(|l| l.contains("let v = normalize(-position_eye)"))
        .unwrap()
        + 1;
    // naga reports the error where it notices it: the start of the following statement.
    let expected = [
        format!("blinn_phong.wgsl:{line}:"),
        format!("blinn_phong.wgsl:{}:", line + 1),
    ];
    assert!(
        expected.iter().any(|e| stderr.contains(e.as_str())),
        "{stderr} should point at line {line}"
    );
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
}

#[test]
fn a_missing_entry_point_is_named() {
    let shaders = planted(
        "entry",
        "phong.wgsl",
        "fn fs_phong(",
        "fn fs_phong_renamed(",
    );
    let out = artrender(&[
        "verify",
        "--shader",
        shaders.to_str().unwrap(),
        "--report",
        temp_dir("entry-report").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("phong.wgsl") && stderr.contains("missing entry point `fs_phong`"),
        "{stderr}"
    );
}

#[test]
fn a_misnamed_shader_file_is_an_error() {
    let dir = temp_dir("misnamed");
    std::fs::write(dir.join("phongg.wgsl"), "fn f() {}").unwrap();
    let out = artrender(&[
        "verify",
        "--shader",
        dir.to_str().unwrap(),
        "--report",
        temp_dir("misnamed-report").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("phongg.wgsl: not a file of the shader interface"),
        "{stderr}"
    );
}

#[test]
fn an_unwritable_report_folder_fails_before_gpu_work() {
    let file = temp_dir("unwritable").join("a-file");
    std::fs::write(&file, "x").unwrap();
    let report = file.join("report");
    let out = artrender(&["verify", "--report", report.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("cannot write") && !stderr.contains("verifying on"),
        "{stderr}"
    );
}

#[test]
fn a_wrong_signature_is_named() {
    let shaders = planted(
        "signature",
        "blinn_phong.wgsl",
        "fn blinn_phong(t: LightingTerms, m: Shading) -> vec3f {",
        "fn blinn_phong(t: LightingTerms) -> vec3f {\n    let m = shading;",
    );
    let out = artrender(&[
        "verify",
        "--shader",
        shaders.to_str().unwrap(),
        "--report",
        temp_dir("signature-report").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    // The caller's file and line, and the function by name.
    assert!(
        stderr.contains("phong.wgsl:") && stderr.contains("Call to `blinn_phong` is invalid"),
        "{stderr}"
    );
}

#[test]
fn no_adapter_is_an_environment_error_naming_the_package() {
    // No Vulkan driver manifests: the loader finds no adapter.
    let out = Command::new(env!("CARGO_BIN_EXE_artrender"))
        .args([
            "verify",
            "--backend",
            "vulkan",
            "--report",
            temp_dir("no-adapter").to_str().unwrap(),
        ])
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no GPU adapter found for Vulkan")
            && stderr.contains("mesa-vulkan-drivers"),
        "{stderr}"
    );
}

#[test]
fn an_interrupted_run_leaves_a_report_marked_incomplete() {
    let report = temp_dir("interrupted");
    let mut child = Command::new(env!("CARGO_BIN_EXE_artrender"))
        .args([
            "verify",
            "--cases",
            "100000",
            "--backend",
            backends()[0],
            "--report",
            report.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the run has its adapter and is into its first check, then stop it the way
    // Ctrl-C does.
    let summary = report.join("summary.json");
    let start = std::time::Instant::now();
    while !std::fs::read_to_string(&summary).is_ok_and(|s| s.contains("\"backend\"")) {
        assert!(start.elapsed().as_secs() < 120, "the run never started");
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success());
    let s: Value = serde_json::from_str(&std::fs::read_to_string(&summary).unwrap())
        .expect("summary.json is whole");
    assert_eq!(s["complete"], false);
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("INCOMPLETE"), "{html}");
}
