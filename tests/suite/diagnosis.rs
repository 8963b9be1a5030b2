//! The diagnosis names the slip: every slip of the catalogue has a GLSL variant of the exported
//! solution with exactly that mistake, and `verify --glsl` must fail it and name that slip (and
//! only it) for that file, and nothing for the files left correct. The WGSL wrong variants are
//! diagnosed as their slips too, and the correct shaders get no diagnosis at all.

use crate::common;

use std::collections::BTreeSet;
use std::path::Path;

use crate::cli_test;
use artrender::reference::slips::CATALOGUE;
use common::cli::{artrender, backends, diagnosis_of, edit_file, temp_dir, verify};
use common::variants::GLSL_VARIANTS;
use serde_json::Value;

fn run(backend: &str, name: &str, flag: &str, dir: &Path) -> Value {
    let report = temp_dir(&format!("diagnosis-report-{name}"));
    let (out, s) = verify(
        backend,
        &report,
        &["--cases", "10", "--seed", "9", flag, dir.to_str().unwrap()],
    );
    assert_eq!(
        out.status.code(),
        Some(1),
        "{name}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    s
}

/// Every slip has its variant, and on `backend` each variant is diagnosed as its slip.
fn every_slip_diagnosed(backend: &str) {
    let covered: BTreeSet<&str> = GLSL_VARIANTS.iter().map(|v| v.0).collect();
    for row in CATALOGUE {
        assert!(
            covered.contains(row.name),
            "no variant exercises {}",
            row.name
        );
    }
    let mut wrong = Vec::new();
    for (slip, file, from, to) in GLSL_VARIANTS {
        let dir = temp_dir(&format!("diagnosis-{backend}-{slip}"));
        assert!(
            artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()])
                .status
                .success()
        );
        edit_file(&dir, file, from, to);
        let s = run(backend, slip, "--glsl", &dir);
        let d = diagnosis_of(&s, file);
        let named = d["slips"].clone();
        eprintln!(
            "{backend}: {slip} in {file}: {} {named}, alternatives {}",
            d["verdict"], d["alternatives"]
        );
        // Every variant is changed from the starter by its text, so none is the starter,
        // even where it draws what the starter draws (no-vertex-displaced).
        let expected_verdict = "fail";
        if named != serde_json::json!([slip]) || d["verdict"] != expected_verdict {
            wrong.push(format!("{slip} diagnosed as {named} ({})", d["verdict"]));
        }
        for other in [
            "phong.frag",
            "artsy.frag",
            "outline.vert",
            "phong.vert",
            "artsy.vert",
        ] {
            // A surface vertex stage is judged only beside a right fragment shader.
            let expected = match (*file, other) {
                (f, o) if f == o => continue,
                ("phong.frag", "phong.vert") | ("artsy.frag", "artsy.vert") => "unjudged",
                _ => "pass",
            };
            assert_eq!(
                diagnosis_of(&s, other)["verdict"],
                expected,
                "{slip}: {other}"
            );
        }
    }
    assert!(wrong.is_empty(), "{backend}: {}", wrong.join("; "));
}

cli_test!(
    every_slip_has_a_glsl_variant_diagnosed_as_it,
    super::every_slip_diagnosed
);

/// The WGSL wrong variants of `tests/suite/verify.rs` and `tests/suite/mutants.rs`: (slip, file, from, to,
/// the diagnosed entry point).
const WGSL_VARIANTS: &[(&str, &str, &str, &str, &str)] = &[
    ("normal-not-normalised", "blinn_phong.wgsl", "let n = normalize(normal_eye);", "let n = normal_eye;", "fs_phong"),
    ("diffuse-coord-not-rescaled", "ramp.wgsl", "return 0.5 * n_dot_l + 0.5;", "return n_dot_l;", "fs_artsy"),
    ("specular-base-unclamped", "blinn_phong.wgsl", "let x = max(h_dot_n, 0.0);", "let x = h_dot_n;", "fs_phong"),
    ("silhouette-in-object-space", "silhouette.wgsl", "let silhouette = is_silhouette(position_eye, eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal));", "let silhouette = is_silhouette(position, left_normal, right_normal);", "vs_outline"),
    ("displaced-in-eye-space", "silhouette.wgsl", "return OutlineVertex(frame.proj * (frame.model_view * vec4f(displaced, 1.0)), displaced, silhouette);", "let eye = outline_displace(position_eye, normal, silhouette, frame.thickness);\n    return OutlineVertex(frame.proj * vec4f(eye, 1.0), displaced, silhouette);", "vs_outline"),
    ("model-view-as-normal-matrix", "silhouette.wgsl", "eye_normal(frame.normal_matrix, left_normal), eye_normal(frame.normal_matrix, right_normal)", "eye_normal(frame.model_view, left_normal), eye_normal(frame.model_view, right_normal)", "vs_outline"),
];

/// On `backend`, each WGSL wrong variant is diagnosed as its slip.
fn wgsl_variants_diagnosed(backend: &str) {
    for (slip, file, from, to, entry) in WGSL_VARIANTS {
        let dir = temp_dir(&format!("diagnosis-wgsl-{backend}-{slip}"));
        let text = std::fs::read_to_string(Path::new("shaders").join(file)).unwrap();
        assert!(text.contains(from), "{file} lacks {from:?}");
        std::fs::write(dir.join(file), text.replace(from, to)).unwrap();
        let s = run(backend, slip, "--shader", &dir);
        let d = diagnosis_of(&s, entry);
        assert_eq!(
            d["slips"],
            serde_json::json!([slip]),
            "{backend}: {slip}: {d}"
        );
    }
}

cli_test!(
    the_wgsl_wrong_variants_are_diagnosed_as_their_slips,
    super::wgsl_variants_diagnosed
);

#[test]
fn a_passing_run_has_no_diagnosis() {
    let dir = temp_dir("diagnosis-solution");
    assert!(
        artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()])
            .status
            .success()
    );
    let report = temp_dir("diagnosis-solution-report");
    let (out, s) = verify(
        backends()[0],
        &report,
        &[
            "--cases",
            "10",
            "--seed",
            "9",
            "--glsl",
            dir.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(s["diagnosis"], serde_json::json!([]));
}

/// Runs `verify --glsl` on the exported solution with `edits` made to `file` and returns that
/// file's diagnosis.
fn diagnose_edited(name: &str, file: &str, edits: &[(&str, &str)]) -> Value {
    let dir = temp_dir(&format!("diagnosis-{name}"));
    assert!(
        artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()])
            .status
            .success()
    );
    for (from, to) in edits {
        edit_file(&dir, file, from, to);
    }
    let s = run(backends()[0], name, "--glsl", &dir);
    diagnosis_of(&s, file).clone()
}

#[test]
fn two_slips_in_one_file_are_named_as_a_pair() {
    let d = diagnose_edited(
        "pair",
        "phong.frag",
        &[
            (
                "vec3 n = normalize(normal_in_eye_space);",
                "vec3 n = normal_in_eye_space;",
            ),
            ("ks.rgb * Is.rgb * specular", "vec3(specular)"),
        ],
    );
    assert_eq!(
        d["slips"],
        serde_json::json!(["normal-not-normalised", "specular-without-ks-is"]),
        "{d}"
    );
    let sentence = d["sentence"].as_str().unwrap();
    assert!(sentence.contains("; and "), "{sentence}");
}

#[test]
fn a_mistake_outside_the_catalogue_is_said_to_be_one() {
    let d = diagnose_edited(
        "unknown",
        "phong.frag",
        &[("color = vec4(c, 1.0);", "color = vec4(c.bgr, 1.0);")],
    );
    assert_eq!(d["verdict"], "fail");
    assert_eq!(d["slips"], serde_json::json!([]));
    let sentence = d["sentence"].as_str().unwrap();
    assert!(
        sentence.contains("none of the known slips explains"),
        "{sentence}"
    );
    assert!(!d["terms"].as_array().unwrap().is_empty(), "{d}");
}

/// Whether a file is the starter is decided from its text, on `backend`: a `main` that only
/// writes one constant colour (comments aside) is the starter; the same `main` beside a
/// function of the student's own, or the solution's `main` writing one constant colour at its
/// end, has been changed, and is a fail of its own, with its own sentence.
fn starter_told_from_text(backend: &str) {
    let starter_main =
        "void main() {\n    // TODO: toon shading.\n    color = vec4(0.0, 0.0, 0.0, 1.0);\n}\n";
    let diagnose = |name: &str, edit: &dyn Fn(&str) -> String| {
        let dir = temp_dir(&format!("diagnosis-{name}-{backend}"));
        assert!(
            artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()])
                .status
                .success()
        );
        let path = dir.join("artsy.frag");
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, edit(&text)).unwrap();
        let s = run(backend, &format!("{name}-{backend}"), "--glsl", &dir);
        diagnosis_of(&s, "artsy.frag").clone()
    };
    let main_at = |text: &str| text.find("void main() {").unwrap();
    let starter = diagnose("starter-text", &|text| {
        format!("{}{starter_main}", &text[..main_at(text)])
    });
    assert_eq!(starter["verdict"], "starter", "{backend}: {starter}");
    assert!(
        starter["sentence"]
            .as_str()
            .unwrap()
            .contains("it looks like the unmodified starter file"),
        "{backend}: {starter}"
    );
    // The starter's main, and the solution's body kept in a function of the student's own.
    let helper = diagnose("starter-and-helper", &|text| {
        text.replacen(
            "void main() {",
            &format!("{starter_main}\nvoid unused() {{"),
            1,
        )
    });
    assert_eq!(helper["verdict"], "fail", "{backend}: {helper}");
    let changed = diagnose("changed-like-starter", &|text| {
        text.replacen(
            "color = vec4(c, 1.0);",
            "color = vec4(0.0, 0.0, 0.0, 1.0);",
            1,
        )
    });
    assert_eq!(changed["verdict"], "fail", "{backend}: {changed}");
    assert!(
        changed["sentence"].as_str().unwrap().starts_with(
            "artsy.frag has been changed from the starter, but it still writes the same colour everywhere, whatever the light and material, as the starter does"
        ),
        "{backend}: {changed}"
    );
}

cli_test!(
    the_starter_is_told_from_its_text,
    super::starter_told_from_text
);

#[test]
fn the_diagnosis_docs_list_every_slip_of_the_catalogue() {
    let docs = std::fs::read_to_string("docs/diagnosis.md").unwrap();
    for row in CATALOGUE {
        assert!(
            docs.contains(&format!("| `{}` | ", row.name)),
            "the catalogue of docs/diagnosis.md lacks {}",
            row.name
        );
    }
}

#[test]
fn a_camel_case_student_reads_their_own_names() {
    let dir = temp_dir("diagnosis-2018");
    let out = artrender(&[
        "shaders",
        "export",
        "--glsl",
        "--dialect",
        "course-2018",
        dir.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    edit_file(
        &dir,
        "phong.frag",
        "vec3 l = normalize(lightPosition - Position);",
        "vec3 l = normalize(lightPosition);",
    );
    let s = run(backends()[0], "2018", "--glsl", &dir);
    let d = diagnosis_of(&s, "phong.frag");
    assert_eq!(
        d["slips"],
        serde_json::json!(["light-not-from-point"]),
        "{d}"
    );
    let sentence = d["sentence"].as_str().unwrap();
    assert!(
        sentence.contains("normalize(lightPosition - Position)"),
        "{sentence}"
    );
    assert!(!sentence.contains("light_in_eye_space"), "{sentence}");
    assert!(
        s["shaders"]
            .as_str()
            .unwrap()
            .ends_with("(course-2018 naming)"),
        "{s}"
    );
}

#[test]
fn the_term_lines_blame_only_the_term_that_is_wrong() {
    // A specular term without ks·Is shows even where ks = 0: the ambient and diffuse terms are
    // still right, and the term lines must say so.
    let d = diagnose_edited("terms", "artsy.frag", &[("ks.rgb * Is.rgb * sp", "sp")]);
    assert_eq!(
        d["slips"],
        serde_json::json!(["specular-without-ks-is"]),
        "{d}"
    );
    let terms: Vec<&str> = d["terms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    assert_eq!(
        terms[..2],
        ["the ambient term is right", "the diffuse term is right"],
        "{d}"
    );
    assert!(terms[2].starts_with("the specular term is wrong"), "{d}");
}
