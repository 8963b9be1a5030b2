//! What a new user runs into: inputs that must be refused rather than silently accepted, files
//! that must not be silently destroyed, and messages in artrender's words. Each test failed
//! before its fix (issue "No silent passes, no silent damage").

use crate::common;

use std::path::Path;
use std::process::Output;

use artrender::gpu::shaders::ShaderFile;
use common::cli::{artrender, backends, edit_file, temp_dir, verify};

/// Asserts exit code 2 and that stderr holds `needle`, with no panic.
fn refused(out: &Output, needle: &str) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains(needle), "{stderr:?} should say {needle:?}");
    stderr
}

/// Asserts exit code 2 with exactly `line` as artrender's one line on stderr.
fn refused_with_line(out: &Output, line: &str) {
    let stderr = refused(out, line);
    assert_eq!(stderr.trim_end(), format!("artrender: {line}"), "{stderr}");
}

#[test]
fn non_finite_numbers_are_refused_everywhere() {
    let dir = temp_dir("non-finite");
    let png = dir.join("x.png");
    let png = png.to_str().unwrap();
    let out_dir = dir.join("stages");
    let out_dir = out_dir.to_str().unwrap();
    for value in ["nan", "NaN", "inf", "-inf", "infinity"] {
        for option in ["--yaw", "--pitch"] {
            for command in [
                vec!["render", "-o", png],
                vec!["stages", "-o", out_dir],
                vec!["edges", "--model", "cube"],
            ] {
                // `--yaw=-inf`: a separate `-inf` would read as an option of its own.
                let given = format!("{option}={value}");
                let mut args = command.clone();
                args.push(&given);
                let out = artrender(&args);
                refused(&out, "must be a finite number");
            }
        }
        let out = artrender(&["render", "-o", png, &format!("--thickness={value}")]);
        refused(&out, "must be a finite number");
    }
    assert!(!Path::new(png).exists(), "no picture written");
    assert!(!Path::new(out_dir).exists(), "no folder made");
}

#[test]
fn a_shader_folder_without_wgsl_files_is_refused() {
    let dir = temp_dir("no-wgsl");
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    std::fs::write(empty.join("notes.txt"), "my notes").unwrap();
    let report = dir.join("report");
    let run = |shaders: &Path| {
        artrender(&[
            "verify",
            "--shader",
            shaders.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ])
    };
    refused_with_line(
        &run(&empty),
        &format!(
            "{}: no .wgsl file of the shader interface in this folder (expected one or more of \
             common.wgsl, blinn_phong.wgsl, ramp.wgsl, silhouette.wgsl, inflate.wgsl, surface.wgsl, \
             unlit.wgsl, phong.wgsl, artsy.wgsl, outline.wgsl, capture.wgsl, outline_capture.wgsl, \
             counter.wgsl, kernels.wgsl, lights.wgsl, lights_kernel.wgsl, world.wgsl, \
             normal_map.wgsl, normal_mapped.wgsl, normal_map_kernel.wgsl)",
            empty.display()
        ),
    );
    // The course's GLSL given to the wrong option.
    let glsl = dir.join("glsl");
    assert!(
        artrender(&["shaders", "export", "--glsl", glsl.to_str().unwrap()])
            .status
            .success()
    );
    refused_with_line(
        &run(&glsl),
        &format!(
            "{}: no .wgsl file in this folder, but GLSL files (artsy.frag, artsy.vert, \
             outline.frag, outline.vert, phong.frag, phong.vert): the course's GLSL files are \
             given with --glsl, not --shader",
            glsl.display()
        ),
    );
    // render and view read shader folders the same way.
    let png = dir.join("x.png");
    let out = artrender(&[
        "render",
        "--shader",
        glsl.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    refused(&out, "given with --glsl, not --shader");
    assert!(!png.exists());
}

#[test]
fn the_summary_names_whose_shader_files_ran_and_which_were_not_read() {
    for backend in backends() {
        let dir = temp_dir(&format!("whose-{backend}"));
        let shaders = dir.join("mine");
        std::fs::create_dir_all(&shaders).unwrap();
        let builtin = std::fs::read_to_string("shaders/ramp.wgsl").unwrap();
        std::fs::write(shaders.join("ramp.wgsl"), &builtin).unwrap();
        std::fs::write(shaders.join("ramp.wgsl.bak"), &builtin).unwrap();
        std::fs::write(shaders.join("notes"), "to do").unwrap();
        let report = dir.join("report");
        // No --seed: the drawn seed must survive any JSON reader too.
        let (out, s) = verify(
            backend,
            &report,
            &["--cases", "1", "--shader", shaders.to_str().unwrap()],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{backend}: {stderr}");
        assert!(
            stderr.contains(&format!(
                "artrender: note: {}: not read, not .wgsl files: notes, ramp.wgsl.bak",
                shaders.display()
            )),
            "{stderr}"
        );
        let files = &s["shader_files"];
        let yours = shaders.join("ramp.wgsl").display().to_string();
        assert_eq!(files["yours"], serde_json::json!([yours]), "{s}");
        let built_in = files["built_in"].as_array().unwrap();
        // Every file of the interface but the one given.
        assert_eq!(built_in.len(), ShaderFile::ALL.len() - 1, "{s}");
        assert!(!built_in.iter().any(|f| f == "ramp.wgsl"), "{s}");
        assert_eq!(files["ignored"].as_array().unwrap().len(), 2, "{s}");
        assert!(stderr.contains("shader files: yours: "), "{stderr}");
        let html = std::fs::read_to_string(report.join("index.html")).unwrap();
        assert!(
            html.contains("id=\"shader-files\"") && html.contains("not read: "),
            "{html}"
        );
        let seed = s["seed"].as_u64().expect("the seed is a JSON integer");
        assert!(seed < 1 << 53, "drawn seed {seed} is beyond 2^53");
    }
    // A seed beyond 2^53 is refused rather than written where JSON readers round it.
    let out = artrender(&["verify", "--seed", "9007199254740992"]);
    refused(&out, "9007199254740992");
}

#[test]
fn export_never_overwrites_edited_files_without_force() {
    for glsl in [false, true] {
        let dir = temp_dir(&format!("export-{glsl}")).join("shaders");
        let export = |extra: &[&str]| {
            let mut args = vec!["shaders", "export", dir.to_str().unwrap()];
            if glsl {
                args.push("--glsl");
            }
            args.extend_from_slice(extra);
            artrender(&args)
        };
        assert!(export(&[]).status.success());
        // Exporting again over untouched files is fine.
        assert!(export(&[]).status.success());
        let (a, b) = if glsl {
            ("phong.frag", "outline.vert")
        } else {
            ("ramp.wgsl", "silhouette.wgsl")
        };
        for f in [a, b] {
            let mut text = std::fs::read_to_string(dir.join(f)).unwrap();
            text.push_str("\n// my work\n");
            std::fs::write(dir.join(f), text).unwrap();
        }
        let (first, second) = if a < b { (a, b) } else { (b, a) };
        let out = export(&[]);
        let stderr = refused(&out, "pass --force to overwrite");
        assert!(
            stderr.contains(&format!("the files {a}, {b}"))
                || stderr.contains(&format!("the files {first}, {second}")),
            "{stderr}"
        );
        for f in [a, b] {
            let text = std::fs::read_to_string(dir.join(f)).unwrap();
            assert!(text.ends_with("// my work\n"), "{f} was overwritten");
        }
        assert!(export(&["--force"]).status.success());
        let text = std::fs::read_to_string(dir.join(a)).unwrap();
        assert!(!text.contains("// my work"), "--force overwrites");
    }
}

#[test]
fn the_viewer_takes_every_option_its_docs_document() {
    let docs = std::fs::read_to_string("docs/viewer.md").unwrap();
    let section = &docs[docs.find("# The viewer").unwrap()..];
    let section = &section[..section.find("**The panel.**").unwrap()];
    let help = artrender(&["view", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    let mut seen = 0;
    for line in section.lines().filter(|l| l.starts_with("| `--")) {
        let cell = line.split('|').nth(1).unwrap();
        for option in cell.split('`').filter(|w| w.starts_with("--")) {
            let name = option.split([' ', '=']).next().unwrap();
            assert!(
                help.contains(&format!("{name} ")),
                "docs/viewer.md documents {name}, which `view --help` lacks:\n{help}"
            );
            seen += 1;
        }
    }
    assert!(
        seen >= 9,
        "found only {seen} options in the option table of docs/viewer.md"
    );
    // `--models DIR` is read (and its folder checked) before any window opens.
    let out = artrender(&["view", "--models", "/nonexistent-models"]);
    refused(&out, "/nonexistent-models: cannot read");
}

#[test]
fn unknown_ramp_names_are_named_as_such() {
    let dir = temp_dir("ramps");
    let png = dir.join("x.png");
    let render = |extra: &[&str]| {
        let mut args = vec!["render", "--shading", "artsy", "-o", png.to_str().unwrap()];
        args.extend_from_slice(extra);
        artrender(&args)
    };
    refused_with_line(
        &render(&["--diffuse-ramp", "bogus"]),
        "unknown diffuse ramp 'bogus': not a built-in diffuse ramp (standard, toon, coolwarm) \
         and no such file",
    );
    refused_with_line(
        &render(&["--specular-ramp", "coolwarm"]),
        "unknown specular ramp 'coolwarm': not a built-in specular ramp (standard, toon, none; \
         coolwarm is a diffuse ramp) and no such file",
    );
    // A path is still read as one.
    refused(
        &render(&["--diffuse-ramp", "missing.png"]),
        "missing.png: cannot read",
    );
    assert!(!png.exists());
}

#[test]
fn ramps_are_not_read_for_styles_that_do_not_use_them() {
    for backend in backends() {
        let dir = temp_dir(&format!("phong-ramps-{backend}"));
        let png = dir.join("phong.png");
        let out = artrender(&[
            "render",
            "--backend",
            backend,
            "--shading",
            "phong",
            "--diffuse-ramp",
            "missing.png",
            "--width",
            "64",
            "--height",
            "48",
            "-o",
            png.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{backend}: {stderr}");
        assert!(
            stderr.contains(
                "artrender: note: --diffuse-ramp is not used: only --shading artsy reads ramps"
            ),
            "{stderr}"
        );
        assert!(png.exists());
    }
}

#[test]
fn a_file_where_a_folder_is_needed_is_named_as_such() {
    let dir = temp_dir("file-not-folder");
    let file = dir.join("sphere.png");
    std::fs::write(&file, b"a picture").unwrap();
    let f = file.to_str().unwrap();
    let expected = format!("{f}: is a file, not a folder");
    refused_with_line(&artrender(&["stages", "-o", f]), &expected);
    refused_with_line(&artrender(&["verify", "--report", f]), &expected);
    refused_with_line(&artrender(&["shaders", "export", f]), &expected);
    refused_with_line(&artrender(&["shaders", "export", "--glsl", f]), &expected);
    assert_eq!(std::fs::read(&file).unwrap(), b"a picture");
    // And a folder where a file is needed.
    let d = dir.to_str().unwrap();
    refused_with_line(
        &artrender(&["render", "-o", d]),
        &format!("{d}: is a folder; give the file to write, such as out.png"),
    );
    refused_with_line(
        &artrender(&["render", "-o", "/"]),
        "/: is a folder; give the file to write, such as out.png",
    );
    // The viewer makes its screenshot folder, as stages and export make theirs (it is made
    // before the window, which cannot open here).
    let shots = dir.join("shots").join("today");
    let out = common::cli::artrender_without_display(&[
        "view",
        "--screenshot-dir",
        shots.to_str().unwrap(),
    ]);
    refused(&out, "cannot open a window");
    assert!(shots.is_dir(), "--screenshot-dir was not created");
}

#[test]
fn render_writes_png_files_only() {
    let dir = temp_dir("formats");
    for name in ["x.jpg", "x.jpeg", "x.bmp", "x"] {
        let path = dir.join(name);
        let p = path.to_str().unwrap();
        let out = artrender(&["render", "-o", p]);
        refused(&out, "artrender writes PNG images only");
        refused(&out, "give a name ending in .png");
        assert!(!path.exists(), "{name} was written");
    }
}

#[test]
fn a_reused_report_folder_loses_only_what_artrender_wrote_there() {
    for backend in backends() {
        let dir = temp_dir(&format!("reused-{backend}"));
        let report = dir.join("report");
        // A wrong shader's failures fill the folder...
        let shaders = dir.join("shaders");
        assert!(artrender(&["shaders", "export", shaders.to_str().unwrap()])
            .status
            .success());
        edit_file(
            &shaders,
            "blinn_phong.wgsl",
            "let n = normalize(normal_eye);",
            "let n = normal_eye;",
        );
        let args = |s: &Path| {
            vec![
                "--cases".to_string(),
                "5".into(),
                "--seed".into(),
                "3".into(),
                "--model".into(),
                "cube".into(),
                "--shader".into(),
                s.display().to_string(),
            ]
        };
        let wrong = args(&shaders);
        let wrong: Vec<&str> = wrong.iter().map(String::as_str).collect();
        let (out, _) = verify(backend, &report, &wrong);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{backend}: the wrong shader failed"
        );
        let failures = report.join("failures");
        let written: Vec<_> = std::fs::read_dir(&failures).unwrap().collect();
        assert!(written.len() > 1, "{backend}: failure records were written");
        std::fs::write(failures.join("my-notes.json"), "{}").unwrap();
        // ...and a passing run in the same folder leaves none of them, and the user's file.
        let fixed = args(&dir.join("none"));
        let fixed: Vec<&str> = fixed[..6].iter().map(String::as_str).collect();
        let (out, s) = verify(backend, &report, &fixed);
        assert_eq!(out.status.code(), Some(0), "{backend}: {s}");
        let left: Vec<String> = std::fs::read_dir(&failures)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(left, vec!["my-notes.json".to_string()], "{backend}");
    }
}

#[test]
fn the_edges_table_prints_names_as_written() {
    for backend in backends() {
        let out = artrender(&["edges", "--model", "cube", "--backend", backend]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(0), "{backend}: {stdout}");
        assert!(
            stdout.lines().any(|l| l.trim() == "model: cube"),
            "{stdout}"
        );
        assert!(!stdout.contains('"'), "{stdout}");
    }
}

#[test]
fn headless_commands_print_nothing_that_is_not_artrenders() {
    for backend in backends() {
        let dir = temp_dir(&format!("quiet-{backend}"));
        let png = dir.join("x.png");
        let run = |args: &[&str]| {
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_artrender"))
                .args(args)
                .env_remove("XDG_RUNTIME_DIR")
                .env_remove("WAYLAND_DISPLAY")
                .output()
                .unwrap();
            let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
            assert_eq!(out.status.code(), Some(0), "{backend}: {stderr}");
            stderr
        };
        let p = png.to_str().unwrap();
        let size = ["--width", "32", "--height", "24"];
        let mut render = vec!["render", "--backend", backend, "-o", p];
        render.extend(size);
        assert_eq!(
            run(&render),
            "",
            "{backend}: render's stderr should be empty"
        );
        let stderr = run(&["edges", "--model", "cube", "--backend", backend]);
        assert_eq!(stderr, "", "{backend}: edges' stderr should be empty");
    }
}
