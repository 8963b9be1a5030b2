//! Trust: correct code written another way passes, a run that did not verify everything is
//! never "passed", and a failure is blamed on the right file and channel. Each test runs
//! `verify --glsl` on the exported solution edited as a student would, on every adapter.

use crate::common;

use std::path::{Path, PathBuf};

use common::cli::{artrender, backends, diagnosis_of, edit_file, temp_dir, verify};
use serde_json::Value;

/// The exported GLSL solution in a fresh folder, with each `(file, from, to)` edit made.
fn edited(name: &str, edits: &[(&str, &str, &str)]) -> PathBuf {
    let dir = temp_dir(name).join("glsl");
    let out = artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for (file, from, to) in edits {
        edit_file(&dir, file, from, to);
    }
    dir
}

/// Replaces the body of `main` in `dir/file` (everything from `void main() {` on) with `body`,
/// and puts `before` above it (helper functions of the student's own).
fn rewrite_main(dir: &Path, file: &str, before: &str, body: &str) {
    let path = dir.join(file);
    let src = std::fs::read_to_string(&path).unwrap();
    let at = src.find("void main() {").expect("a main");
    std::fs::write(
        &path,
        format!("{}{before}void main() {{\n{body}}}\n", &src[..at]),
    )
    .unwrap();
}

/// `verify --glsl DIR` on `backend` with `extra` arguments: the exit code and the summary.
fn run(backend: &str, name: &str, dir: &Path, extra: &[&str]) -> (Option<i32>, Value, PathBuf) {
    let report = temp_dir(&format!("{name}-{backend}-report"));
    let mut args = vec!["--glsl", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (out, s) = verify(backend, &report, &args);
    (out.status.code(), s, report)
}

/// The shading-kernel check of a summary.
fn kernel_check(s: &Value) -> &Value {
    s["checks"]
        .as_array()
        .expect("the checks")
        .iter()
        .find(|c| c["name"] == "shading-kernel")
        .unwrap_or_else(|| panic!("no shading-kernel check: {s}"))
}

/// Correct maths written in other students' styles: the colour clamped (as the RGBA8
/// framebuffer does anyway) with `clamp` or `min`; `clamp(dot(l, n), 0.0, 1.0)` for the
/// diffuse intensity; operands swapped (`e + l`, `dot(n, h)`, `Id * kd`); the view vector as
/// `vec3(0.0) - p`; `pow(max(0.0, h·n), s)` without the solution's guard; the ramp coordinate
/// as `(n·l + 1) / 2` read at v = 0; helper functions and temporaries; the colour written
/// channel by channel; `pow` of h·n computed unclamped but used only where h·n > 0. Each
/// submission must pass every check on every adapter.
#[test]
fn correct_code_written_another_way_passes() {
    let a = edited("styles-a", &[]);
    rewrite_main(
        &a,
        "phong.frag",
        "vec3 ambient_term() {\n    return Ia.rgb * ka.rgb;\n}\n\n",
        "    vec3 N = normalize(normal_in_eye_space);
    vec3 L = normalize(light_in_eye_space - position_in_eye_space);
    vec3 E = normalize(vec3(0.0) - position_in_eye_space);
    vec3 H = normalize(E + L);
    vec3 diffuse = Id.rgb * kd.rgb * clamp(dot(L, N), 0.0, 1.0);
    vec3 specular = Is.rgb * ks.rgb * pow(max(0.0, dot(N, H)), s);
    color = vec4(clamp(ambient_term() + diffuse + specular, 0.0, 1.0), 1.0);
",
    );
    rewrite_main(
        &a,
        "artsy.frag",
        "float diffuse_coordinate(vec3 n, vec3 l) {\n    return (dot(n, l) + 1.0) / 2.0;\n}\n\n",
        "    vec3 n = normalize(normal_in_eye_space);
    vec3 l = normalize(light_in_eye_space - position_in_eye_space);
    vec3 e = normalize(-position_in_eye_space);
    vec3 h = normalize(l + e);
    float spec = pow(max(dot(n, h), 0.0), s);
    vec3 d = texture(diffuse_ramp, vec2(diffuse_coordinate(n, l), 0.0)).rgb;
    vec3 sp = texture(specular_ramp, vec2(spec, 0.0)).rgb;
    vec3 c = ka.rgb * Ia.rgb + kd.rgb * Id.rgb * d + ks.rgb * Is.rgb * sp;
    color = vec4(min(c, vec3(1.0)), 1.0);
",
    );
    let b = edited(
        "styles-b",
        &[
            (
                "phong.frag",
                "color = vec4(c, 1.0);",
                "color.rgb = min(c, vec3(1.0));\n    color.a = 1.0;",
            ),
            // pow of a negative number computed, but its undefined result never used.
            (
                "phong.frag",
                "float specular = x == 0.0 ? 0.0 : pow(x, s);",
                "float raw = pow(dot(h, n), s);\n    float specular = dot(h, n) > 0.0 ? raw : 0.0;",
            ),
            (
                "artsy.frag",
                "color = vec4(c, 1.0);",
                "color = vec4(clamp(c, vec3(0.0), vec3(1.0)), 1.0);",
            ),
        ],
    );
    for backend in backends() {
        for (name, dir) in [("styles-a", &a), ("styles-b", &b)] {
            let (code, s, _) = run(backend, name, dir, &["--cases", "25", "--seed", "21"]);
            assert_eq!(code, Some(0), "{name} on {backend}: {s}");
            assert_eq!(s["passed"], true, "{name} on {backend}");
        }
    }
}

/// The clamp leaves slips visible: the clamped solution with the normal left unnormalised
/// still fails, and the diagnosis still names that slip.
#[test]
fn a_slip_behind_a_clamp_is_still_caught_and_named() {
    let dir = edited(
        "clamped-slip",
        &[
            (
                "phong.frag",
                "color = vec4(c, 1.0);",
                "color = vec4(clamp(c, 0.0, 1.0), 1.0);",
            ),
            (
                "phong.frag",
                "vec3 n = normalize(normal_in_eye_space);",
                "vec3 n = normal_in_eye_space;",
            ),
        ],
    );
    for backend in backends() {
        let (code, s, report) = run(
            backend,
            "clamped-slip",
            &dir,
            &["--cases", "10", "--seed", "9"],
        );
        assert_eq!(code, Some(1), "{backend}: {s}");
        let d = diagnosis_of(&s, "phong.frag");
        assert_eq!(
            d["slips"],
            serde_json::json!(["normal-not-normalised"]),
            "{backend}: {d}"
        );
        assert_eq!(
            diagnosis_of(&s, "artsy.frag")["verdict"],
            "pass",
            "{backend}"
        );
        shrunk_case_is_clear(backend, &s, &report);
    }
}

/// The shading kernel's failure was shrunk only while it stayed clear: its stored value lies
/// outside the interval by at least the margin (a step of the 8-bit framebuffer, or half the
/// found case's distance), and the message and the report show the case as found beside it,
/// in words, with the record itself folded away.
fn shrunk_case_is_clear(backend: &str, s: &Value, report: &Path) {
    let kernel = kernel_check(s);
    let f = &kernel["failure"];
    let gpu = f["gpu"].as_f64().unwrap().clamp(0.0, 1.0);
    let (lo, hi) = (
        f["interval"]["lo"].as_f64().unwrap(),
        f["interval"]["hi"].as_f64().unwrap(),
    );
    let distance = (lo - gpu).max(gpu - hi);
    let margin = f["shrink_margin"].as_f64().unwrap();
    assert!(margin > 1e-3, "{backend}: a margin a reader can see: {f}");
    assert!(
        distance >= margin,
        "{backend}: {distance} outside, margin {margin}: {f}"
    );
    let message = kernel["message"].as_str().unwrap();
    assert!(
        message.contains("from the case as found, position in eye space"),
        "{backend}: {message}"
    );
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(
        html.contains("<table class=\"case\">") && html.contains("as found</th>"),
        "{backend}"
    );
    assert!(
        html.contains("<details><summary>The whole failure record"),
        "{backend}"
    );
}

/// A file that does not compile makes the run "not verified", never "passed": in the JSON,
/// the report's banner and the terminal alike, each saying which file stopped which checks.
#[test]
fn a_file_that_does_not_compile_is_never_passed() {
    let dir = edited(
        "no-semicolon",
        &[(
            "phong.frag",
            "vec3 v = normalize(-position_in_eye_space);",
            "vec3 v = normalize(-position_in_eye_space)",
        )],
    );
    for backend in backends() {
        let (code, s, report) = run(
            backend,
            "no-semicolon",
            &dir,
            &["--cases", "5", "--seed", "3"],
        );
        assert_eq!(code, Some(2), "{backend}: {s}");
        assert_eq!(s["complete"], true);
        assert_eq!(s["passed"], false, "{backend}: {s}");
        let unverified = s["unverified"].as_array().expect("unverified");
        assert!(
            unverified.iter().any(|u| u
                .as_str()
                .unwrap()
                .starts_with("phong.frag does not compile, so ")),
            "{backend}: {s}"
        );
        let html = std::fs::read_to_string(report.join("index.html")).unwrap();
        assert!(
            html.contains("NOT VERIFIED: phong.frag does not compile"),
            "{backend}"
        );
        assert!(!html.contains("PASSED"), "{backend}");
        let terminal = artrender(&[
            "verify",
            "--backend",
            backend,
            "--cases",
            "5",
            "--report",
            report.to_str().unwrap(),
            "--glsl",
            dir.to_str().unwrap(),
        ]);
        let stdout = String::from_utf8_lossy(&terminal.stdout);
        assert_eq!(terminal.status.code(), Some(2));
        assert!(
            stdout.contains("NOT VERIFIED (phong.frag does not compile, so "),
            "{backend}: {stdout}"
        );
        assert!(!stdout.contains("passed: report"), "{backend}: {stdout}");
    }
}

/// `vec4(c, 0.0)` in phong.frag is blamed on phong.frag, by its alpha, and not on phong.vert.
#[test]
fn a_wrong_alpha_is_blamed_on_the_fragment_shader() {
    let dir = edited(
        "alpha",
        &[(
            "phong.frag",
            "color = vec4(c, 1.0);",
            "color = vec4(c, 0.0);",
        )],
    );
    for backend in backends() {
        let (code, s, _) = run(backend, "alpha", &dir, &["--cases", "10", "--seed", "5"]);
        assert_eq!(code, Some(1), "{backend}: {s}");
        let kernel = kernel_check(&s);
        let message = kernel["message"].as_str().unwrap_or_default();
        assert!(
            message.contains("phong.frag") && message.contains("alpha"),
            "{backend}: {kernel}"
        );
        let d = diagnosis_of(&s, "phong.frag");
        assert_eq!(d["verdict"], "fail", "{backend}: {d}");
        assert!(
            d["sentence"].as_str().unwrap().contains("alpha"),
            "{backend}: {d}"
        );
        assert_ne!(
            diagnosis_of(&s, "phong.vert")["verdict"],
            "fail",
            "{backend}: {s}"
        );
        assert_eq!(
            diagnosis_of(&s, "artsy.frag")["verdict"],
            "pass",
            "{backend}"
        );
    }
}

/// One name for the shader options everywhere (`--shader`, with `--shaders` the same option),
/// and `edges` takes them too: the exported `outline.vert` has no mismatch on any adapter, and
/// one that displaces every vertex has some.
#[test]
fn edges_checks_a_students_outline_stage() {
    for command in ["view", "render", "verify", "stages", "edges"] {
        let help = artrender(&[command, "--help"]);
        let help = String::from_utf8_lossy(&help.stdout);
        assert!(help.contains("--shader <"), "{command}: {help}");
        assert!(help.contains("--glsl <DIR>"), "{command}: {help}");
        assert!(!help.contains("--shaders <"), "{command}: {help}");
    }
    let right = edited("edges-right", &[]);
    let wrong = edited(
        "edges-wrong",
        &[(
            "outline.vert",
            "vec3 displaced = silhouette ? vertex + thickness * normal : vertex;",
            "vec3 displaced = vertex + thickness * normal;",
        )],
    );
    for backend in backends() {
        let edges = |dir: &Path, flag: &str| {
            let out = artrender(&[
                "edges",
                "--json",
                "--model",
                "torus",
                "--yaw",
                "30",
                "--backend",
                backend,
                flag,
                dir.to_str().unwrap(),
            ]);
            let json: Value = serde_json::from_slice(&out.stdout)
                .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
            (out.status.code(), json)
        };
        let (code, json) = edges(&right, "--glsl");
        assert_eq!(code, Some(0), "{backend}: {json}");
        assert_eq!(json["vertex_stage_checked"], true, "{backend}: {json}");
        assert_eq!(json["mismatches"], 0, "{backend}: {json}");
        assert!(
            json["silhouette_edges"].as_u64().unwrap() > 0,
            "{backend}: {json}"
        );
        let (code, json) = edges(&wrong, "--glsl");
        assert_eq!(code, Some(1), "{backend}: {json}");
        assert!(
            json["mismatches"].as_u64().unwrap() > 0,
            "{backend}: {json}"
        );
    }
}

/// A shader whose loop runs for minutes (32 dependent sines an iteration, so that lavapipe's cap
/// of 65,535 iterations a loop still leaves tens of seconds a draw) stops the run after
/// `--timeout` seconds of GPU work
/// with one sentence naming the check and the files it draws, exit 2, on every adapter (where
/// the driver runs the work inside the wait, as llvmpipe's GL does, a watchdog says it).
#[test]
fn a_shader_that_runs_too_long_is_stopped_with_a_sentence() {
    let dir = edited(
        "too-slow",
        &[(
            "phong.frag",
            "    color = vec4(c, 1.0);",
            "    // A loop that runs far too long, whose result changes nothing.
    float slow = 0.0;
    for (int i = 0; i < int(s) * 10000000; i++) {
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
        slow = sin(slow * 1.0001 + float(i));
    }
    color = vec4(slow > s * 100.0 ? vec3(1.0) : c, 1.0);",
        )],
    );
    for backend in backends() {
        let report = temp_dir(&format!("too-slow-{backend}-report"));
        let start = std::time::Instant::now();
        let out = artrender(&[
            "verify",
            "--backend",
            backend,
            "--timeout",
            "2",
            "--cases",
            "5",
            "--report",
            report.to_str().unwrap(),
            "--glsl",
            dir.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{backend}: {stderr}");
        let last = stderr.lines().last().unwrap_or_default();
        assert!(
            last.starts_with("artrender: ")
                && last.contains("phong.frag")
                && last.contains("took longer than 2 s for one draw of the ")
                && last.contains("does a loop run too long?"),
            "{backend}: {stderr}"
        );
        // Bounded, not the minutes the loop would take.
        assert!(start.elapsed().as_secs() < 90, "{backend}: {stderr}");
    }
}

/// What GLSL leaves undefined fails on every adapter, even where the output happens to be
/// right: `clamp(pow(h·n, s), 0, 1)` is right where pow of a negative number gives NaN and the
/// clamp turns it into 0 (lavapipe, llvmpipe), but GLSL leaves that result undefined and GPUs
/// differ; the shading check runs the kernels with the undefined result 0.5 too, and the
/// message says why.
#[test]
fn undefined_results_fail_on_every_adapter() {
    let dir = edited(
        "undefined",
        &[(
            "artsy.frag",
            "float specular = x == 0.0 ? 0.0 : pow(x, s);",
            "float specular = clamp(pow(dot(h, n), s), 0.0, 1.0);",
        )],
    );
    for backend in backends() {
        let (code, s, _) = run(
            backend,
            "undefined",
            &dir,
            &["--cases", "10", "--seed", "4"],
        );
        assert_eq!(code, Some(1), "{backend}: {s}");
        let kernel = kernel_check(&s);
        let message = kernel["message"].as_str().unwrap_or_default();
        assert!(
            message.starts_with("artsy.frag: ")
                && message.contains("a result GLSL leaves undefined (pow of a negative number")
                && message.contains("is wrong where it is a number (0.5, or a quotient of 0 for a division by zero)"),
            "{backend}: {message}"
        );
        let d = diagnosis_of(&s, "artsy.frag");
        assert_eq!(d["verdict"], "fail", "{backend}: {d}");
        assert!(
            d["sentence"]
                .as_str()
                .unwrap()
                .contains("a result GLSL leaves undefined"),
            "{backend}: {d}"
        );
    }
}

// Varyings renamed the same in both files are legal GLSL (GL links them by name): the checks
// read them by what the vertex stage computes into them, and verify the files on every
// adapter; the same names with the position read as the normal fail.
crate::cli_test!(renamed_varyings_are_verified, |backend: &str| {
    use crate::glsl_fixtures::FIXTURES;
    let fixture = |name: &str| FIXTURES.iter().find(|f| f.name == name).unwrap();
    let root = super::temp_dir(&format!("renamed-{backend}"));
    for (name, expected) in [
        ("renamed-varyings", Some(0)),
        ("renamed-varyings-misused", Some(1)),
    ] {
        let dir = fixture(name).write(&root);
        let (code, s, _) = super::run(backend, name, &dir, &["--cases", "25", "--seed", "8"]);
        assert_eq!(code, expected, "{name} on {backend}: {s}");
        assert_eq!(s["complete"], true, "{name} on {backend}: {s}");
    }
});

// outline.frag is judged on its own pixels: right beside a wrong phong.frag (not left
// "unjudged"), and a colour that is not opaque black fails, named as the framebuffer stores it.
crate::cli_test!(
    outline_frag_is_judged_beside_a_wrong_file,
    |backend: &str| {
        let normal = (
            "phong.frag",
            "vec3 n = normalize(normal_in_eye_space);",
            "vec3 n = normal_in_eye_space;",
        );
        let beside = super::edited(&format!("outline-frag-beside-{backend}"), &[normal]);
        let (code, s, _) = super::run(backend, "outline-frag-beside", &beside, &["--cases", "10"]);
        assert_eq!(code, Some(1), "{backend}: {s}");
        let d = super::diagnosis_of(&s, "outline.frag");
        assert_eq!(d["verdict"], "pass", "{backend}: {d}");

        let red = super::edited(
            &format!("outline-frag-red-{backend}"),
            &[
                normal,
                (
                    "outline.frag",
                    "vec4(0.0, 0.0, 0.0, 1.0)",
                    "vec4(0.2, 0.0, 0.0, 1.0)",
                ),
            ],
        );
        let (code, s, _) = super::run(backend, "outline-frag-red", &red, &["--cases", "10"]);
        assert_eq!(code, Some(1), "{backend}: {s}");
        let d = super::diagnosis_of(&s, "outline.frag");
        assert_eq!(d["verdict"], "fail", "{backend}: {d}");
        assert!(
        d["sentence"]
            .as_str()
            .unwrap()
            .starts_with("outline.frag writes (51, 0, 0, 255) where the course's outline colour is opaque black"),
        "{backend}: {d}"
    );
    }
);

// A division by zero and a NaN texture coordinate, each right by luck where the real pipeline
// gives IEEE's infinity or the sampler's edge: the kernels instrument every divisor and every
// lookup, so both fail the shading check on every adapter, saying why.
crate::cli_test!(
    divisions_by_zero_and_nan_coordinates_fail_on_every_adapter,
    |backend: &str| {
        let specular = "float specular = x == 0.0 ? 0.0 : pow(x, s);";
        for (name, file, to) in [
            // pow(x, s) underflows to 0 for small x: 1 / 0 is infinite, and 1 / infinity is 0.
            (
                "division-by-zero",
                "phong.frag",
                "float specular = 1.0 / (1.0 / pow(x, s));",
            ),
            // 0 / 0 where h·n ≤ 0: the specular ramp's coordinate is NaN there.
            (
                "nan-coordinate",
                "artsy.frag",
                "float specular = x * (pow(x, s) / x);",
            ),
        ] {
            let dir = super::edited(&format!("{name}-{backend}"), &[(file, specular, to)]);
            let (code, s, _) = super::run(backend, name, &dir, &["--cases", "10", "--seed", "6"]);
            assert_eq!(code, Some(1), "{name} on {backend}: {s}");
            let message = super::kernel_check(&s)["message"]
                .as_str()
                .unwrap_or_default();
            assert!(
                message.starts_with(&format!("{file}: "))
                    && message.contains("the colour is NaN: a result GLSL leaves undefined")
                    && message.contains("a division by zero, or a texture coordinate that is NaN"),
                "{name} on {backend}: {message}"
            );
            let d = super::diagnosis_of(&s, file);
            assert_eq!(d["verdict"], "fail", "{name} on {backend}: {d}");
        }
    }
);
