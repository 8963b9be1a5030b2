//! `verify --glsl DIR` where DIR is not the folder holding the six files: the folder above
//! them is searched as `grade` searches a submission, and where no folder holds them, one line
//! says what was found instead and what the course names it (exit 2).

use crate::common;

use std::path::{Path, PathBuf};

use common::cli::{artrender, edit_file, temp_dir};

/// Exports the GLSL solution into `dir`.
fn export_glsl(dir: &Path) {
    let out = artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `verify --glsl dir --strict`'s stderr, which must exit 2. `--strict` stops at the first
/// error before any GPU work, so a broken file ends the run there.
fn refused(dir: &Path) -> String {
    let report = temp_dir("folders-report");
    let out = artrender(&[
        "verify",
        "--glsl",
        dir.to_str().unwrap(),
        "--strict",
        "--report",
        report.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    stderr
}

/// The only line of `stderr`.
fn one_line(stderr: &str) -> &str {
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    lines[0]
}

#[test]
fn the_folder_above_the_six_files_is_searched_and_named() {
    let root = temp_dir("folders-above");
    let shaders: PathBuf = root.join("assignment5").join("shaders");
    export_glsl(&shaders);
    // A slip in phong.frag stops the run before any GPU work and shows which files were read.
    edit_file(
        &shaders,
        "phong.frag",
        "uniform float s;",
        "uniform float s",
    );
    let stderr = refused(&root);
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(
        lines[0],
        format!(
            "artrender: note: the six files were found in {}",
            shaders.display()
        ),
        "{stderr}"
    );
    assert!(
        lines[1].starts_with(&format!("artrender: {}/phong.frag:12:", shaders.display())),
        "{stderr}"
    );
}

#[test]
fn a_name_in_other_letter_case_is_named_with_the_courses() {
    let dir = temp_dir("folders-case").join("glsl");
    export_glsl(&dir);
    std::fs::rename(dir.join("phong.vert"), dir.join("Phong.vert")).unwrap();
    assert_eq!(
        one_line(&refused(&dir)),
        format!(
            "artrender: {}: found Phong.vert; the course names it phong.vert (names are case-sensitive)",
            dir.display()
        )
    );
}

#[test]
fn glsl_files_named_glsl_are_told_the_courses_endings() {
    let dir = temp_dir("folders-glsl").join("glsl");
    export_glsl(&dir);
    std::fs::rename(dir.join("phong.frag"), dir.join("phong.glsl")).unwrap();
    assert_eq!(
        one_line(&refused(&dir)),
        format!(
            "artrender: {}: found phong.glsl; the course's files end in .vert and .frag (phong.vert, phong.frag, artsy.vert, artsy.frag, outline.vert and outline.frag)",
            dir.display()
        )
    );
    // All six so named: each counted.
    for name in [
        "phong.vert",
        "artsy.vert",
        "artsy.frag",
        "outline.vert",
        "outline.frag",
    ] {
        std::fs::rename(dir.join(name), dir.join(format!("{name}.glsl"))).unwrap();
    }
    assert!(one_line(&refused(&dir)).contains(
        ": found artsy.frag.glsl and 5 more .glsl files; the course's files end in .vert and .frag"
    ),);
}

#[test]
fn a_wgsl_folder_is_pointed_to_shader() {
    let dir = temp_dir("folders-wgsl").join("wgsl");
    let out = artrender(&["shaders", "export", dir.to_str().unwrap()]);
    assert!(out.status.success());
    let d = dir.display();
    assert_eq!(
        one_line(&refused(&dir)),
        format!("artrender: {d} holds WGSL files (artsy.wgsl ...): `--shader {d}` takes those")
    );
}

#[test]
fn two_folders_holding_the_six_files_are_both_named() {
    let root = temp_dir("folders-two");
    export_glsl(&root.join("first"));
    export_glsl(&root.join("second").join("shaders"));
    assert_eq!(
        one_line(&refused(&root)),
        format!(
            "artrender: {}: 2 folders hold the six files: first and second/shaders; give verify --glsl one of them",
            root.display()
        )
    );
}

#[test]
fn a_file_missing_below_is_named_where_the_others_are() {
    let root = temp_dir("folders-missing");
    let shaders = root.join("shaders");
    export_glsl(&shaders);
    std::fs::remove_file(shaders.join("artsy.frag")).unwrap();
    assert_eq!(
        one_line(&refused(&root)),
        format!(
            "artrender: {}/artsy.frag: missing: verify --glsl needs all six course files (phong.vert, phong.frag, artsy.vert, artsy.frag, outline.vert, outline.frag)",
            shaders.display()
        )
    );
}

/// A WebGL2 term's shader of our own: `#version 300 es`, with these declarations.
fn es_shader(dir: &Path, file: &str, declarations: &str) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(
        dir.join(file),
        format!("#version 300 es\nprecision mediump float;\n{declarations}\nvoid main() {{}}\n"),
    )
    .unwrap();
}

/// A folder of the WebGL2 course is told by its files and declarations, in one line that names
/// the term and why, also inside a student's repository, whose packages are not read; its Phong
/// and toon fragment shaders and its outline are verified, and a later term's files not
/// checked named; `--course` chooses a term and takes an unknown one as a usage error; a C++
/// folder's term is named, with why, before the checks.
#[test]
fn a_webgl2_terms_folder_is_named_and_a_cpp_terms_reason_given() {
    let root = temp_dir("folders-webgl2");
    let repo = root.join("student-repo");
    let shaders = repo.join("src").join("shaders");
    let out = artrender(&[
        "shaders",
        "export",
        shaders.to_str().unwrap(),
        "--glsl",
        "--course",
        "spring-2022",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A package of the repository's own with a later term's files: never read.
    let package = repo.join("node_modules").join("a-package");
    es_shader(&package, "myphong.frag", "uniform vec3 eyePositionWorld;");
    es_shader(&package, "myphong.vert", "in vec3 positionModel;");
    let report = temp_dir("folders-webgl2-report");
    let verify = |dir: &Path, extra: &[&str]| {
        let mut args = vec!["verify", "--cases", "1", "--glsl", dir.to_str().unwrap()];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--report", report.to_str().unwrap()]);
        let out = artrender(&args);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, stdout, stderr) = verify(&repo, &[]);
    assert_eq!(code, Some(0), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(
        lines[1],
        "course: Spring 2022 (WebGL2) (spring-2022): toon.frag is there, outline.vert declares `leftNormal`, no normal.frag",
        "{stderr}"
    );
    assert_eq!(lines[2], format!("shader files: {}", shaders.display()));
    assert!(
        stdout.contains("pass: outline.vert: every edge-quad vertex"),
        "{stdout}"
    );
    for file in ["phong.frag", "toon.frag"] {
        assert!(
            stdout.contains(&format!("pass: {file}: right on every case")),
            "{stdout}"
        );
    }
    // Spring 2023: normal mapping, eight lights.
    let later = root.join("spring-2023");
    es_shader(
        &later,
        "toon.frag",
        "const int MAX_LIGHTS = 8;\nout vec4 fragColor;",
    );
    let s23 = artrender::glsl::terms::by_name("spring-2023").unwrap();
    for file in ["outline.vert", "normal.vert", "normal.frag"] {
        let text = artrender::glsl::es::solution(s23, file).unwrap();
        std::fs::write(later.join(file), text).unwrap();
    }
    // Its toon.frag writes no colour: it fails (exit 1); its outline passes.
    let (code, stdout, stderr) = verify(&later, &[]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("course: Spring 2023 (WebGL2) (spring-2023): "),
        "{stderr}"
    );
    for file in ["outline.vert", "normal.vert", "normal.frag"] {
        assert!(stdout.contains(&format!("pass: {file}: ")), "{stdout}");
    }

    // A C++ folder: the term and why, then the checks; --course chooses one.
    let cpp = root.join("cpp");
    export_glsl(&cpp);
    let report = temp_dir("folders-webgl2-report");
    let run = |extra: &[&str]| {
        let mut args = vec!["verify", "--cases", "2", "--glsl", cpp.to_str().unwrap()];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--report", report.to_str().unwrap()]);
        let out = artrender(&args);
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, stderr) = run(&[]);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(
        stderr.lines().next().unwrap_or_default(),
        format!(
            "course: the C++ course of fall 2018 to fall 2020 (the handout's names) (course): {}:9:14 declares `model_view_matrix`",
            cpp.join("phong.vert").display()
        )
    );
    // A C++ folder read as a WebGL2 term's: its files are not GLSL ES 3.00.
    let (code, stderr) = run(&["--course", "spring-2022"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("chosen with --course"), "{stderr}");
    assert!(
        stderr.contains(
            "#version 330: WebGL2 compiles #version 300 es (#version 330 is the C++ course's)"
        ),
        "{stderr}"
    );
    let (code, stderr) = run(&["--course", "autumn-1999"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        one_line(&stderr).starts_with("artrender: unknown course term `autumn-1999`: the terms are course-2018, course, spring-2022,"),
        "{stderr}"
    );
}
