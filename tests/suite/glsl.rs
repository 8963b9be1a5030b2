//! `artrender verify --glsl`: the course's own six GLSL files, as students write them, in
//! either naming of the assignment (`course`, `course-2018`). The exported solution of each
//! passes on every adapter; GLSL versions of the wrong variants exit 1 with the report naming
//! the check that caught them; a file that does not compile, or is missing, exits 2 naming the
//! student's file and line.

use crate::common;

use std::path::PathBuf;

use crate::cli_test;
use artrender::glsl::dialect::{Dialect, COURSE, COURSE_2018};
use common::cli::{artrender, assert_caught, backends, edit_file, temp_dir, verify};

/// Exports the GLSL solution into a fresh folder.
fn exported(name: &str) -> PathBuf {
    exported_in(name, &COURSE)
}

/// Exports the GLSL solution in `dialect` into a fresh folder.
fn exported_in(name: &str, dialect: &Dialect) -> PathBuf {
    let dir = temp_dir(name).join("glsl");
    let out = artrender(&[
        "shaders",
        "export",
        "--glsl",
        "--dialect",
        dialect.name,
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// The exported solution with `from` replaced by `to` in `file`, as a student would edit it.
fn planted(name: &str, file: &str, from: &str, to: &str) -> PathBuf {
    let dir = exported(name);
    edit_file(&dir, file, from, to);
    dir
}

/// The exported solution in `dialect` passes `verify --glsl` on `backend`, every check
/// checking something.
fn solution_passes(dialect: &Dialect, backend: &str) {
    let dir = exported_in(&format!("solution-{}-{backend}", dialect.name), dialect);
    let report = temp_dir(&format!("solution-{}-{backend}", dialect.name));
    let (out, s) = verify(
        backend,
        &report,
        &["--glsl", dir.to_str().unwrap(), "--seed", "11"],
    );
    assert_eq!(out.status.code(), Some(0), "{backend}: {s}");
    assert_eq!(s["complete"], true);
    assert!(s["shaders"].as_str().unwrap().starts_with("GLSL "), "{s}");
    let checks = s["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 4);
    for c in checks {
        assert!(
            c["checked"].as_u64().unwrap() > 0,
            "{backend}: {c} checked nothing"
        );
    }
}

cli_test!(
    the_exported_solution_passes_on_every_adapter_with_default_cases,
    |backend| super::solution_passes(&super::COURSE, backend)
);
cli_test!(
    the_exported_2018_solution_passes_on_every_adapter_with_default_cases,
    |backend| super::solution_passes(&super::COURSE_2018, backend)
);

/// The wrong variants, in `dialect` (each written in the course's names and renamed by the
/// dialect's table, as the solution is), each caught by the check named.
fn wrong_shaders_are_caught(dialect: &Dialect) {
    let mutants = [
        (
            "unnormalised",
            "phong.frag",
            "vec3 n = normalize(normal_in_eye_space);",
            "vec3 n = normal_in_eye_space;",
            "shading-kernel",
        ),
        (
            "unscaled-ramp",
            "artsy.frag",
            "vec2(0.5 * dot(n, l) + 0.5, 0.5)",
            "vec2(dot(n, l), 0.5)",
            "shading-kernel",
        ),
        (
            "unclamped",
            "phong.frag",
            "float x = max(dot(h, n), 0.0);",
            "float x = dot(h, n);",
            "shading-kernel",
        ),
        (
            "object-space",
            "outline.vert",
            "bool silhouette = (dot(left, e) > 0.0) != (dot(right, e) > 0.0);",
            "bool silhouette = (dot(left_normal, -vertex) > 0.0) != (dot(right_normal, -vertex) > 0.0);",
            "edges",
        ),
        (
            "model-view-normals",
            "outline.vert",
            "vec3 left = (normal_matrix * vec4(left_normal, 0.0)).xyz;\n    vec3 right = (normal_matrix * vec4(right_normal, 0.0)).xyz;",
            "vec3 left = (model_view_matrix * vec4(left_normal, 0.0)).xyz;\n    vec3 right = (model_view_matrix * vec4(right_normal, 0.0)).xyz;",
            "edges",
        ),
        (
            "eye-space-displacement",
            "outline.vert",
            "gl_Position = proj_matrix * (model_view_matrix * vec4(displaced, 1.0));",
            "vec4 p = model_view_matrix * vec4(vertex, 1.0);\n    if (silhouette) p.xyz += thickness * normal;\n    gl_Position = proj_matrix * p;",
            "edges",
        ),
        // The surface's normal matrix taken as the model-view matrix: only whole frames see the
        // vertex stage of the surface (the fragment check starts from its outputs).
        (
            "model-view-surface-normals",
            "phong.vert",
            "normalize((normal_matrix * vec4(normal, 0.0)).xyz)",
            "normalize((model_view_matrix * vec4(normal, 0.0)).xyz)",
            "frames",
        ),
    ];
    let backend = backends()[0];
    for (name, file, from, to, check) in mutants {
        let name = format!("{name}-{}", dialect.name);
        let dir = exported_in(&name, dialect);
        let (from, to) = (
            dialect.rename_from(&COURSE, from),
            dialect.rename_from(&COURSE, to),
        );
        edit_file(&dir, file, &from, &to);
        assert_caught(backend, &name, "--glsl", &dir, check);
    }
}

#[test]
fn wrong_glsl_shaders_exit_1_and_the_report_names_the_check() {
    wrong_shaders_are_caught(&COURSE);
}

#[test]
fn wrong_2018_shaders_exit_1_and_the_report_names_the_check() {
    wrong_shaders_are_caught(&COURSE_2018);
}

/// Runs `verify --glsl` on `dir` and returns its stderr, which must be one line, exit 2.
fn refused(dir: &std::path::Path) -> String {
    refused_with(dir, &[])
}

/// [`refused`], with `extra` arguments.
fn refused_with(dir: &std::path::Path, extra: &[&str]) -> String {
    let stderr = refused_stderr(dir, extra);
    // One line for each file that does not compile (where every check is stopped, each of
    // them is named at once); the first is the test's.
    let ours = ours(&stderr);
    assert!(!ours.is_empty(), "{stderr}");
    ours[0].to_string()
}

/// The whole stderr of `verify --glsl` on `dir` with `extra` arguments, which must exit 2.
fn refused_stderr(dir: &std::path::Path, extra: &[&str]) -> String {
    let report = temp_dir("refused-report");
    let mut args = vec![
        "verify",
        "--glsl",
        dir.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = artrender(&args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    stderr
}

/// artrender's own lines of stderr (those it prints as messages, not progress).
fn ours(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.starts_with("artrender:"))
        .collect()
}

#[test]
fn a_syntax_error_names_the_students_file_and_line() {
    let dir = planted(
        "glsl-syntax",
        "phong.frag",
        "vec3 v = normalize(-position_in_eye_space);",
        "vec3 v = normalize(-position_in_eye_space)",
    );
    let src = std::fs::read_to_string(dir.join("phong.frag")).unwrap();
    let line = src
        .lines()
        .position(|l| l.contains("vec3 v = normalize(-position_in_eye_space)"))
        .unwrap()
        + 1;
    let stderr = refused(&dir);
    // naga notices a missing semicolon at the start of the next statement.
    assert!(
        [line, line + 1]
            .iter()
            .any(|l| stderr.contains(&format!("phong.frag:{l}:"))),
        "{stderr} should point at phong.frag line {line}"
    );
}

#[test]
fn an_unknown_function_names_its_line_and_column() {
    let dir = planted(
        "glsl-unknown",
        "artsy.frag",
        "vec3 v = normalize(-position_in_eye_space);",
        "vec3 v = normalise(-position_in_eye_space);",
    );
    let src = std::fs::read_to_string(dir.join("artsy.frag")).unwrap();
    let line = src.lines().position(|l| l.contains("normalise")).unwrap() + 1;
    let stderr = refused(&dir);
    assert!(
        stderr.contains(&format!(
            "artsy.frag:{line}:14: Unknown function 'normalise'"
        )),
        "{stderr}"
    );
}

#[test]
fn a_name_of_the_course_app_left_undeclared_is_named() {
    let dir = planted(
        "glsl-uniform",
        "phong.frag",
        "uniform float s;",
        "uniform float shininess;",
    );
    let d = dir.display();
    assert_eq!(
        refused(&dir),
        format!("artrender: {d}/phong.frag:25:46: `s` is not declared (the course app sets a uniform of that name: declare `uniform float s;`)")
    );
}

#[test]
fn a_missing_file_is_named() {
    let dir = exported("glsl-missing");
    std::fs::remove_file(dir.join("outline.vert")).unwrap();
    let stderr = refused(&dir);
    assert!(
        stderr.contains("outline.vert: missing: verify --glsl needs all six course files"),
        "{stderr}"
    );
}

/// Rust's notation of naga's types and operators, which no message shows a student.
const RUST_NOTATION: [&str; 8] = [
    "Vector {", "Matrix {", "Scalar", "Quad", "size:", "f32", "Some(", "Multiply",
];

/// `file` of the exported solution with `from` replaced by `to` is refused with exactly
/// `FILE:LINE:COLUMN: words`, at the one place `at` is in the file; with `extra` arguments
/// (`--strict` stops before any GPU work, where the message is the same). Nothing of Rust's
/// notation of naga's types is anywhere in stderr.
fn refused_at(
    name: &str,
    file: &str,
    (from, to): (&str, &str),
    at: &str,
    words: &str,
    extra: &[&str],
) {
    let dir = planted(name, file, from, to);
    let src = std::fs::read_to_string(dir.join(file)).unwrap();
    assert_eq!(src.matches(at).count(), 1, "{at:?} is not in {file} once");
    let (line, text) = src
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(at))
        .unwrap();
    let column = text.find(at).unwrap() + 1;
    let stderr = refused_stderr(&dir, extra);
    let d = dir.display();
    assert_eq!(
        ours(&stderr)[0],
        format!("artrender: {d}/{file}:{}:{column}: {words}", line + 1),
        "{stderr}"
    );
    for rust in RUST_NOTATION {
        assert!(!stderr.contains(rust), "{rust:?} in {stderr}");
    }
}

/// The `;` ending `statement` in `file` removed is refused at the column just past the line's
/// last token, `last`, naming the line.
fn missing_semicolon(name: &str, file: &str, statement: &str, last: &str, extra: &[&str]) {
    let text = statement.strip_suffix(';').unwrap();
    let dir = planted(name, file, statement, text);
    let src = std::fs::read_to_string(dir.join(file)).unwrap();
    let (line, full) = src
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains(text))
        .unwrap();
    let (line, column) = (line + 1, full.len() + 1);
    let d = dir.display();
    assert_eq!(
        refused_with(&dir, extra),
        format!("artrender: {d}/{file}:{line}:{column}: expected `;` at the end of line {line} (after `{last}`)")
    );
}

#[test]
fn a_type_mismatch_names_its_statement_and_glsl_types() {
    refused_at(
        "glsl-type-mismatch",
        "phong.frag",
        ("vec3 c = ka.rgb * Ia.rgb", "vec3 c = ka * Ia.rgb"),
        "ka * Ia.rgb",
        "type mismatch: `vec4 * vec3` (GL refuses this too)",
        &[],
    );
}

#[test]
fn a_missing_semicolon_is_placed_at_the_end_of_its_line() {
    // naga finds it at the next line's first token; the student is told where it goes.
    missing_semicolon(
        "glsl-semicolon",
        "phong.frag",
        "vec3 v = normalize(-position_in_eye_space);",
        ")",
        &[],
    );
}

#[test]
fn a_missing_semicolon_after_a_name_names_that_name() {
    missing_semicolon(
        "glsl-semicolon-name",
        "outline.vert",
        "vec3 e = -position_in_eye_space;",
        "position_in_eye_space",
        &["--strict"],
    );
}

#[test]
fn a_matrix_times_a_vector_of_another_size_names_both_types() {
    refused_at(
        "glsl-matrix-vector",
        "outline.vert",
        (
            "(normal_matrix * vec4(left_normal, 0.0)).xyz",
            "(normal_matrix * left_normal).xyz",
        ),
        "normal_matrix * left_normal",
        "type mismatch: `mat4 * vec3` (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn a_matrix_times_a_matrix_of_another_size_names_both_types() {
    // naga's front end refuses this one itself, with its own message.
    refused_at(
        "glsl-matrix-matrix",
        "outline.vert",
        (
            "gl_Position = proj_matrix * (model_view_matrix * vec4(displaced, 1.0));",
            "gl_Position = (mat3(proj_matrix) * model_view_matrix) * vec4(displaced, 1.0);",
        ),
        "mat3(proj_matrix) * model_view_matrix",
        "type mismatch: `mat3 * mat4` (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn a_value_of_the_wrong_type_assigned_names_both_types() {
    refused_at(
        "glsl-store-type",
        "phong.frag",
        ("color = vec4(c, 1.0);", "color = c;"),
        "c;",
        "type mismatch: a vec3 is assigned to a vec4 (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn a_condition_that_is_not_a_bool_names_its_type() {
    refused_at(
        "glsl-condition",
        "outline.vert",
        ("vec3 displaced = silhouette ?", "vec3 displaced = e ?"),
        "e ?",
        "the condition is a vec3, not a bool (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn a_logical_operator_on_a_float_names_its_type() {
    refused_at(
        "glsl-logical",
        "outline.vert",
        (
            "bool silhouette = (dot(left, e) > 0.0) != (dot(right, e) > 0.0);",
            "bool silhouette = dot(left, e) && (dot(right, e) > 0.0);",
        ),
        "dot(left, e) &&",
        "`&&` does not take a float (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn a_unary_operator_on_a_vector_names_its_type() {
    refused_at(
        "glsl-unary",
        "outline.vert",
        (
            "vec3 e = -position_in_eye_space;",
            "vec3 e = !position_in_eye_space;",
        ),
        "!position_in_eye_space",
        "`!` does not take a vec3 (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn a_value_returned_from_main_names_its_type() {
    refused_at(
        "glsl-return",
        "phong.frag",
        (
            "color = vec4(c, 1.0);",
            "color = vec4(c, 1.0);\n    return 1.0;",
        ),
        "1.0;",
        "`return` of a float from a function whose type is void (GL refuses this too)",
        &["--strict"],
    );
}

#[test]
fn glsl_and_shader_cannot_be_given_together() {
    let out = artrender(&["verify", "--glsl", "a", "--shader", "b"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot be used with"));
}

#[test]
fn stages_and_render_draw_the_students_shaders() {
    let dir = exported("glsl-stages");
    let out_dir = temp_dir("glsl-stages-out");
    let out = artrender(&[
        "stages",
        "--glsl",
        dir.to_str().unwrap(),
        "--width",
        "128",
        "--height",
        "96",
        "-o",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for stage in artrender::stages::STAGES {
        let img = image::open(out_dir.join(stage.file)).unwrap();
        assert_eq!((img.width(), img.height()), (128, 96), "{}", stage.file);
    }
    // A broken file is refused before any GPU work, naming it.
    let broken = planted(
        "glsl-render-broken",
        "outline.vert",
        "uniform float thickness;",
        "uniform float thickness",
    );
    let png = out_dir.join("never.png");
    let out = artrender(&[
        "render",
        "--glsl",
        broken.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("outline.vert:"), "{stderr}");
    assert!(!png.exists(), "nothing half-written");
}

#[test]
fn two_namings_in_one_submission_are_refused_naming_both() {
    let dir = planted(
        "glsl-mixed",
        "phong.frag",
        "uniform vec3 light_in_eye_space;",
        "uniform vec3 lightPosition;",
    );
    let d = dir.display();
    assert_eq!(
        refused(&dir),
        format!("artrender: {d}/phong.frag:9:14: `lightPosition` is a name of the course-2018 dialect, but {d}/phong.vert:9:14 declares `model_view_matrix`, a name of the course dialect: use one naming in all six files (or choose one with --dialect)")
    );
}

#[test]
fn dialect_forces_a_naming_and_says_whose_a_name_is() {
    let dir = exported("glsl-forced");
    let d = dir.display();
    assert_eq!(
        refused_with(&dir, &["--dialect", "course-2018"]),
        format!("artrender: {d}/phong.vert:9:14: uniform `model_view_matrix` is not one the course app sets (it sets modelViewMatrix, normalMatrix, projectionMatrix, thickness, lightPosition, Ia, Id, Is, ka, kd, ks, s, diffuseRamp, specularRamp); `model_view_matrix` is a name of the course dialect, and these files are read in the course-2018 dialect (--dialect chooses)")
    );
    assert_eq!(
        refused_with(&dir, &["--dialect", "2018"]),
        "artrender: unknown GLSL dialect '2018' (the dialects are course, course-2018)"
    );
    let out = artrender(&[
        "shaders",
        "export",
        "--glsl",
        "--dialect",
        "camel",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "artrender: unknown GLSL dialect 'camel' (the dialects are course, course-2018)\n"
    );
}

use crate::glsl_fixtures;

/// Runs `verify --glsl` on `fixture`'s files, plainly and under `--strict`, and checks the
/// verdict: the exit code, the warnings (on stderr and in the summary), or the one line of a
/// refusal.
fn fixture_verdict(name: &str) {
    use glsl_fixtures::{Verdict, FIXTURES};
    let fixture = FIXTURES.iter().find(|f| f.name == name).unwrap();
    let dir = fixture.write(&temp_dir(&format!("fixture-{name}")));
    let d = dir.display();
    let backend = backends()[0];
    let run = |strict: bool| {
        let report = temp_dir(&format!("fixture-{name}-{strict}-report"));
        let mut args = vec![
            "verify",
            "--json",
            "--backend",
            backend,
            "--cases",
            "2",
            "--seed",
            "5",
            "--glsl",
            dir.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ];
        if strict {
            args.push("--strict");
        }
        let out = artrender(&args);
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        (out, stderr, report)
    };
    for strict in [false, true] {
        let (out, stderr, report) = run(strict);
        let code = out.status.code();
        match fixture.verdict {
            Verdict::Accepted(warnings) | Verdict::Failing(warnings) => {
                let expected: Vec<String> = warnings.iter().map(|w| format!("{d}/{w}")).collect();
                if strict && !expected.is_empty() {
                    let first = expected[0].replacen(": warning: ", ": ", 1);
                    let more = match expected.len() - 1 {
                        0 => String::new(),
                        1 => ", and 1 more warning".into(),
                        n => format!(", and {n} more warnings"),
                    };
                    assert_eq!(code, Some(2), "{name} --strict: {stderr}");
                    assert_eq!(
                        ours(&stderr),
                        [format!(
                            "artrender: {first} (an error under --strict{more})"
                        )],
                        "{name} --strict"
                    );
                    continue;
                }
                let passes = matches!(fixture.verdict, Verdict::Accepted(_));
                assert_eq!(code, Some(if passes { 0 } else { 1 }), "{name}: {stderr}");
                let printed: Vec<&str> = stderr
                    .lines()
                    .filter(|l| l.contains(": warning: "))
                    .collect();
                assert_eq!(printed, expected, "{name}: warnings on stderr");
                let summary: serde_json::Value = serde_json::from_str(
                    &std::fs::read_to_string(report.join("summary.json")).unwrap(),
                )
                .unwrap();
                assert_eq!(
                    summary["warnings"],
                    serde_json::json!(expected),
                    "{name}: warnings in the summary"
                );
                assert_eq!(summary["complete"], true);
            }
            Verdict::Refused(error) => {
                assert_eq!(code, Some(2), "{name}: {stderr}");
                // The fixture's file first; where it is in every file, each file gets its line.
                let lines = ours(&stderr);
                assert_eq!(lines[0], format!("artrender: {d}/{error}"), "{name}");
                assert!(
                    lines
                        .iter()
                        .all(|l| l.starts_with(&format!("artrender: {d}/"))),
                    "{name}: {stderr}"
                );
            }
        }
    }
}

macro_rules! fixture_tests {
    ($($test:ident: $name:literal,)*) => {
        $(
            #[test]
            fn $test() {
                fixture_verdict($name);
            }
        )*
        /// Every fixture has its test.
        #[test]
        fn every_fixture_has_a_test() {
            let tested = [$($name),*];
            for f in glsl_fixtures::FIXTURES {
                assert!(tested.contains(&f.name), "{} has no test", f.name);
            }
        }
    };
}

fixture_tests! {
    version_330_core_is_accepted: "version-core",
    precision_statements_are_accepted: "precision",
    an_output_location_is_accepted: "output-location",
    crlf_line_ends_are_accepted: "crlf",
    a_byte_order_mark_is_refused_as_gl_refuses_it: "byte-order-mark",
    a_missing_final_newline_is_accepted: "no-final-newline",
    the_starters_comments_are_accepted: "starter-comments",
    texture2d_is_accepted_with_a_warning: "texture2D",
    texture2dlod_is_accepted_with_a_warning: "texture2DLod",
    an_unused_input_nobody_writes_is_fed_zero_with_a_warning: "unused-input",
    a_read_input_nobody_writes_is_read_as_zero_with_a_warning: "used-unwritten-input",
    an_undeclared_name_is_refused: "undeclared",
    renamed_varyings_are_verified: "renamed-varyings",
    renamed_varyings_misused_fail: "renamed-varyings-misused",
    a_varying_renamed_in_one_file_is_read_as_zero_with_both_names: "varying-renamed-in-one-file",
    a_missing_version_is_refused_saying_gl_reads_glsl_110: "no-version",
    texture2d_at_version_420_is_refused: "texture2D-at-420",
    version_300_es_is_refused_and_echoed_whole: "version-300-es",
    a_compatibility_profile_is_refused: "compatibility-profile",
    a_missing_semicolon_is_refused_at_its_line: "missing-semicolon",
    an_assignment_to_a_uniform_is_refused: "assigned-uniform",
    an_assignment_to_an_input_is_refused: "assigned-input",
    a_type_mismatch_is_refused_in_words: "type-mismatch",
    a_call_no_overload_takes_is_refused_in_words: "no-overload",
    an_extra_uniform_is_read_as_zero_with_a_warning: "extra-uniform",
    a_uniform_the_app_does_not_set_gets_a_verdict: "renamed-uniform",
    gl_fragcolor_is_accepted_with_a_warning: "gl_FragColor",
    gl_fragcolor_at_version_420_is_refused: "gl_FragColor-at-420",
    varying_is_accepted_with_a_warning: "varying",
    varying_at_version_420_is_refused: "varying-at-420",
}

#[test]
fn a_file_that_does_not_compile_stops_only_the_checks_that_need_it() {
    let dir = planted(
        "glsl-partial",
        "outline.vert",
        "uniform float thickness;",
        "uniform float thickness",
    );
    let backend = backends()[0];
    let report = temp_dir("glsl-partial-report");
    let out = artrender(&[
        "verify",
        "--json",
        "--backend",
        backend,
        "--cases",
        "10",
        "--seed",
        "4",
        "--glsl",
        dir.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).expect("the summary");
    let ran: Vec<&str> = s["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(ran, ["shading-kernel", "fragments"], "{s}");
    assert!(s["checks"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["failures"] == 0 && c["checked"].as_u64().unwrap() > 0));
    assert_eq!(s["not_run"], serde_json::json!(["edges", "frames"]));
    assert_eq!(s["stopped"][0]["file"], "outline.vert", "{s}");
    assert_eq!(
        s["stopped"][0]["checks"],
        serde_json::json!(["edges", "frames"])
    );
    let outline = s["diagnosis"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["file"] == "outline.vert")
        .expect("outline.vert's panel");
    assert_eq!(outline["verdict"], "does not compile");
    assert!(stderr.contains("outline.vert:"), "{stderr}");
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("outline.vert does not compile, so edges, frames did not run"));
}
