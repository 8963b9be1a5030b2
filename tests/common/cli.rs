//! Running the `artrender` binary from tests: `verify` with its JSON summary, temporary
//! folders, and the backends the run must cover.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

/// Runs the binary with `args`.
pub fn artrender(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_artrender"))
        .args(args)
        .output()
        .expect("run artrender")
}

/// A fresh, empty folder under the system's temporary folder, its own for each call: the
/// tests of every file share one process, so the name alone need not be unique.
pub fn temp_dir(name: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!(
        "artrender-verify-{name}-{}-{call}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Replaces `from` with `to` in `dir/file`, as a student would edit an exported shader; the
/// text must be there.
pub fn edit_file(dir: &Path, file: &str, from: &str, to: &str) {
    let path = dir.join(file);
    let src = std::fs::read_to_string(&path).unwrap();
    assert!(src.contains(from), "{file} lacks {from:?}");
    std::fs::write(&path, src.replace(from, to)).unwrap();
}

/// Runs `verify --json` on `backend` with `extra` arguments; returns the output and the printed
/// summary, after checking that `summary.json` in the report holds the same.
pub fn verify(backend: &str, report: &Path, extra: &[&str]) -> (Output, Value) {
    let mut args = vec![
        "verify",
        "--json",
        "--backend",
        backend,
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = artrender(&args);
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: stdout {:?} stderr {}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let on_disk: Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary, on_disk, "summary.json holds the printed summary");
    (out, summary)
}

/// The names of the checks that failed in a summary.
pub fn failed_checks(summary: &Value) -> Vec<String> {
    summary["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["failures"] != 0)
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect()
}

/// Runs `verify --cases 20 --seed 3 FLAG DIR` on `backend` and asserts that the shaders under
/// test (the wrong variant `name`) exit 1, with `check` among the failed checks and in the
/// report.
pub fn assert_caught(backend: &str, name: &str, flag: &str, dir: &Path, check: &str) {
    let report = temp_dir(&format!("{name}-report"));
    let (out, s) = verify(
        backend,
        &report,
        &["--cases", "20", "--seed", "3", flag, dir.to_str().unwrap()],
    );
    assert_eq!(out.status.code(), Some(1), "{name}: {s}");
    let failed = failed_checks(&s);
    assert!(
        failed.iter().any(|f| f == check),
        "{name}: {check} should fail, failed: {failed:?}"
    );
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        html.contains("FAILED") && html.contains(&format!("id=\"{check}\"")),
        "{name}: report lacks {check}"
    );
}

/// The backends a run must cover here (`ARTRENDER_TEST_BACKENDS`).
pub fn backends() -> Vec<&'static str> {
    let mut b = Vec::new();
    if super::required(artrender::gpu::BackendChoice::Vulkan) {
        b.push("vulkan");
    }
    if super::required(artrender::gpu::BackendChoice::Gl) {
        b.push("gl");
    }
    b
}

/// Runs the binary with no display in its environment, as on a headless server.
pub fn artrender_without_display(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_artrender"))
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(std::process::Stdio::null())
        .output()
        .expect("run artrender")
}

/// The diagnosis of `file` in a summary.
pub fn diagnosis_of<'a>(summary: &'a Value, file: &str) -> &'a Value {
    summary["diagnosis"]
        .as_array()
        .expect("a diagnosis")
        .iter()
        .find(|d| d["file"] == file)
        .unwrap_or_else(|| panic!("no diagnosis of {file}: {summary}"))
}
