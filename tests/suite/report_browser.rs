//! The report in a real browser: a run with a planted wrong shader, opened from disk in
//! headless Chromium (Debian's `chromium`, which .ci/run installs; `CHROMIUM` overrides the
//! path): the failure is listed and its images decode; the first screen names each of the
//! student's files with its diagnosis and shows the course's scene.

use std::path::PathBuf;
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("artrender-browser-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Opens `page` in headless Chromium and returns the DOM after its scripts ran.
fn dom_of(page: &std::path::Path, profile: &std::path::Path) -> String {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let dom = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=5000",
            &format!("--user-data-dir={}", profile.display()),
            "--dump-dom",
            &format!("file://{}", page.display()),
        ])
        .output()
        .unwrap_or_else(|e| panic!("cannot start {chromium} (apt-get install chromium): {e}"));
    String::from_utf8_lossy(&dom.stdout).into_owned()
}

/// The value of the numeric attribute `name` in a DOM dump.
fn attr(dom: &str, name: &str) -> usize {
    let key = format!("{name}=\"");
    let at = dom
        .find(&key)
        .unwrap_or_else(|| panic!("no {name} in the DOM"))
        + key.len();
    dom[at..].split('"').next().unwrap().parse().unwrap()
}

/// Exports the shaders (`flag`: `--shader` for the WGSL interface, `--glsl` for the course's
/// files), replaces `from` by `to` in `file` as a student would, runs `verify` on them (which
/// must fail) and returns the DOM of its report in Chromium.
fn wrong_report(name: &str, flag: &str, file: &str, from: &str, to: &str) -> String {
    let bin = env!("CARGO_BIN_EXE_artrender");
    let work = temp_dir(name);
    let shaders = work.join("shaders");
    let mut export = vec!["shaders", "export", shaders.to_str().unwrap()];
    if flag == "--glsl" {
        export.push("--glsl");
    }
    assert!(Command::new(bin).args(&export).status().unwrap().success());
    let path = shaders.join(file);
    let src = std::fs::read_to_string(&path).unwrap();
    assert!(src.contains(from), "{file} lacks {from:?}");
    std::fs::write(&path, src.replace(from, to)).unwrap();
    let report = work.join("report");
    let out = Command::new(bin)
        .args(["verify", "--cases", "10", "--seed", "5", flag])
        .arg(&shaders)
        .arg("--report")
        .arg(&report)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dom_of(&report.join("index.html"), &work.join("profile"))
}

#[test]
fn the_first_screen_names_each_file_and_shows_the_course_scene() {
    let dom = wrong_report(
        "files",
        "--glsl",
        "phong.frag",
        "vec3 h = normalize(l + v);",
        "vec3 h = normalize(1 + v);",
    );
    let files = &dom[dom
        .find("<section id=\"files\">")
        .expect("the files section")..];
    let files = &files[..files.find("</section>").unwrap()];
    assert!(
        files.contains("phong.frag <span class=\"verdict\">fail</span>"),
        "{files}"
    );
    assert!(
        files.contains("the half vector adds 1 where it should add l"),
        "{files}"
    );
    assert!(files.contains("the diffuse term is right"), "{files}");
    for name in ["artsy.frag", "outline.vert"] {
        assert!(
            files.contains(&format!("{name} <span class=\"verdict\">pass</span>")),
            "{name}: {files}"
        );
    }
    // The course's scene: yours, expected and the difference, before the checks table.
    assert!(files.contains("yours, at the course's scene") && files.contains("expected"));
    assert!(dom.find("id=\"files\"").unwrap() < dom.find("id=\"checks\"").unwrap());
    let (images, loaded) = (attr(&dom, "data-images"), attr(&dom, "data-images-loaded"));
    assert!(
        images >= 3 && loaded == images,
        "{loaded} of {images} images decoded"
    );
}

#[test]
fn report_of_a_wrong_shader_lists_the_failure_and_its_images_load() {
    let dom = wrong_report(
        "report",
        "--shader",
        "blinn_phong.wgsl",
        "let n = normalize(normal_eye);",
        "let n = normal_eye;",
    );
    assert!(dom.contains("FAILED: at least one check failed"), "{dom}");
    assert!(
        dom.contains("<section class=\"failure\" id=\"fragments\">"),
        "the fragment failure is listed"
    );
    assert!(
        dom.contains("<section class=\"failure\" id=\"shading-kernel\">"),
        "the kernel failure is listed"
    );
    // gpu, reference, mask and heat map of each image check's failure (fragments, frames), all
    // decoded by the browser.
    let (images, loaded) = (attr(&dom, "data-images"), attr(&dom, "data-images-loaded"));
    assert!(
        images >= 4 && loaded == images,
        "{loaded} of {images} images decoded"
    );
}
