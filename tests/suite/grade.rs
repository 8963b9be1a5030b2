//! `artrender grade` end to end on a small class the test builds: a passing submission nested two
//! levels down, a failing one (the half vector from 1), one that does not compile, the starter's
//! outline.vert, one that hangs for real (a loop that never ends, stopped by `--timeout`), a
//! folder without the six files, one with two candidate folders, a good `.zip` in the other
//! naming, a `.tar.gz` with a `../` path, one with a link, a corrupt `.zip` and one that unpacks past 64 MiB. Every row's
//! verdicts and score are asserted from `grades.json`; nothing is written inside the class
//! folder; a second run grades nothing, a changed file grades one; the class report opens in
//! headless Chromium.
//!
//! The children run on Vulkan (lavapipe where there is no GPU): the grading is a driver of
//! `verify`, whose tests cover both backends, so one is enough here.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::class::{write_submission, zip_folder};
use common::cli::temp_dir;
use common::variants::GLSL_VARIANTS;
use serde_json::Value;

/// The timeout of the class run: long past what a submission takes at `--cases 5` even on a
/// busy 2-core machine (5 to 10 s), short of the 60 s after which a hung child's own readback
/// wait would end it.
const TIMEOUT: &str = "45";

fn grade(args: &[&str]) -> Output {
    grade_in(&std::env::temp_dir(), args)
}

/// `artrender grade ARGS` run in the folder `cwd` (the class run gives relative paths, as a
/// grader at a terminal would).
fn grade_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_artrender"))
        .current_dir(cwd)
        .arg("grade")
        .args(args)
        .output()
        .expect("run artrender grade")
}

fn variant(slip: &str) -> usize {
    GLSL_VARIANTS
        .iter()
        .position(|v| v.0 == slip)
        .unwrap_or_else(|| panic!("no variant {slip}"))
}

/// phong.frag with a loop that never ends: the bound depends on the uniform `s` (never below 1),
/// so no compiler can drop it, and each iteration is long enough that lavapipe's cap on loop
/// iterations (65,535 a loop) still leaves hours a pixel.
fn hang(dir: &Path) {
    write_submission(dir, "course", None);
    let path = dir.join("phong.frag");
    let src = std::fs::read_to_string(&path).unwrap();
    let body: String = (0..64)
        .map(|_| "            t = sin(t * 1.0001 + 0.5);\n")
        .collect();
    let looped = format!(
        "    float t = 0.0;\n    while (s > -1.0) {{\n        for (int i = 0; i < int(s) * 60000; i++) {{\n{body}        }}\n    }}\n    color = vec4(c + vec3(t), 1.0);"
    );
    assert!(src.contains("    color = vec4(c, 1.0);"));
    std::fs::write(&path, src.replace("    color = vec4(c, 1.0);", &looped)).unwrap();
}

/// A gzipped tar holding the six files and a symbolic link.
fn tar_with_link(dest: &Path, scratch: &Path) {
    write_submission(scratch, "course", None);
    let gz = flate2::write::GzEncoder::new(
        std::fs::File::create(dest).unwrap(),
        flate2::Compression::default(),
    );
    let mut tar = tar::Builder::new(gz);
    for f in [
        "phong.vert",
        "phong.frag",
        "artsy.vert",
        "artsy.frag",
        "outline.vert",
        "outline.frag",
    ] {
        tar.append_path_with_name(scratch.join(f), format!("shaders/{f}"))
            .unwrap();
    }
    let mut header = tar::Header::new_gnu();
    header.set_entry_type(tar::EntryType::Symlink);
    header.set_size(0);
    tar.append_link(&mut header, "shaders/notes.txt", "/etc/passwd")
        .unwrap();
    tar.into_inner().unwrap().finish().unwrap();
}

/// A gzipped tar whose one member's path climbs out of the folder it unpacks into (the tar
/// crate refuses to write such a path, so the header's name is set by hand).
fn tar_climbing_out(dest: &Path) {
    let gz = flate2::write::GzEncoder::new(
        std::fs::File::create(dest).unwrap(),
        flate2::Compression::default(),
    );
    let mut tar = tar::Builder::new(gz);
    let data = b"void main() {}\n";
    let mut header = tar::Header::new_old();
    let name = b"../phong.frag";
    header.as_old_mut().name[..name.len()].copy_from_slice(name);
    header.set_size(data.len() as u64);
    header.set_mode(0o644);
    header.set_cksum();
    tar.append(&header, &data[..]).unwrap();
    tar.into_inner().unwrap().finish().unwrap();
}

/// Every file under `dir` with its bytes, to show that nothing changed there.
fn tree(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            if e.file_type().unwrap().is_dir() {
                out.push((p.clone(), Vec::new()));
                stack.push(p);
            } else {
                out.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

fn build_class(root: &Path) -> PathBuf {
    let class = root.join("class");
    let scratch = root.join("scratch");
    write_submission(&class.join("alice/a5-artrender/shaders"), "course", None);
    write_submission(
        &class.join("bob"),
        "course",
        Some(variant("half-vector-from-one")),
    );
    write_submission(&class.join("carol"), "course", None);
    let carol = class.join("carol/phong.frag");
    let src = std::fs::read_to_string(&carol).unwrap();
    std::fs::write(
        &carol,
        src.replace(
            "normalize(normal_in_eye_space)",
            "normalise(normal_in_eye_space)",
        ),
    )
    .unwrap();
    std::fs::create_dir_all(class.join("dave/notes")).unwrap();
    std::fs::write(class.join("dave/notes/README.txt"), "I ran out of time\n").unwrap();
    // Two different sets (identical copies are one set: `grade_reads_what_students_send`).
    write_submission(&class.join("eve/first/shaders"), "course", None);
    write_submission(
        &class.join("eve/second"),
        "course",
        Some(variant("half-vector-from-one")),
    );
    write_submission(&scratch.join("frank/shaders"), "course-2018", None);
    zip_folder(
        &scratch.join("frank"),
        &class.join("frank.zip"),
        "a5-artrender",
    );
    tar_climbing_out(&class.join("gina.tar.gz"));
    hang(&class.join("hank"));
    tar_with_link(&class.join("henry.tar.gz"), &scratch.join("henry"));
    std::fs::write(
        class.join("ivan.zip"),
        b"PK\x03\x04 this is not a whole zip archive",
    )
    .unwrap();
    // 65 MiB of zeros: a 65 KiB archive that unpacks past the bound.
    std::fs::create_dir_all(scratch.join("jack")).unwrap();
    std::fs::write(scratch.join("jack/phong.frag"), vec![0u8; 65 << 20]).unwrap();
    zip_folder(&scratch.join("jack"), &class.join("jack.zip"), "shaders");
    std::fs::remove_dir_all(scratch.join("jack")).unwrap();
    // The starter's outline.vert, by its text: it only transforms the vertex.
    write_submission(&class.join("kim"), "course", None);
    edit_outline(&class.join("kim"), |text| {
        let at = text.find("void main() {").unwrap();
        format!(
                "{}void main() {{\n    // TODO: displace silhouette vertices.\n    gl_Position = proj_matrix * model_view_matrix * vec4(vertex, 1.0);\n}}\n",
                &text[..at]
            )
    });
    // Changed from the starter, yet displacing nothing: the face normals moved with w = 1 and
    // the model-view matrix, whose translation swamps them, so no edge looks like a silhouette.
    write_submission(&class.join("lena"), "course", None);
    edit_outline(&class.join("lena"), |text| {
        text.replace(
            "(normal_matrix * vec4(left_normal, 0.0))",
            "(model_view_matrix * vec4(left_normal, 1.0))",
        )
        .replace(
            "(normal_matrix * vec4(right_normal, 0.0))",
            "(model_view_matrix * vec4(right_normal, 1.0))",
        )
    });
    class
}

/// Rewrites `dir/outline.vert` through `edit`, which must change it.
fn edit_outline(dir: &Path, edit: impl Fn(&str) -> String) {
    let path = dir.join("outline.vert");
    let text = std::fs::read_to_string(&path).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text, "the edit changes outline.vert");
    std::fs::write(&path, edited).unwrap();
}

fn row<'a>(class: &'a Value, name: &str) -> &'a Value {
    class["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no row {name}: {class}"))
}

fn verdicts(row: &Value) -> Vec<String> {
    row["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            format!(
                "{} {}",
                f["file"].as_str().unwrap(),
                f["verdict"].as_str().unwrap()
            )
        })
        .collect()
}

fn file<'a>(row: &'a Value, name: &str) -> &'a Value {
    row["files"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["file"] == name)
        .unwrap()
}

fn item<'a>(row: &'a Value, name: &str) -> &'a Value {
    row["items"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["name"] == name)
        .unwrap_or_else(|| panic!("no item {name}"))
}

fn all_pass(row: &Value) {
    assert_eq!(row["status"], "graded", "{row}");
    assert_eq!(row["passed"], true, "{row}");
    for v in verdicts(row) {
        assert!(v.ends_with(" pass"), "{v}: {row}");
    }
    assert_eq!(row["score"], 30, "{row}");
}

fn bad_input(row: &Value, words: &str) {
    assert_eq!(row["status"], "bad input", "{row}");
    let problem = row["problem"].as_str().unwrap();
    assert!(problem.contains(words), "{problem}");
    assert!(!problem.contains('\n'));
    assert_eq!(row["score"], 0);
    assert!(row["report"].is_null());
}

fn parse(out: &Output) -> Value {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)))
}

/// Opens `page` in headless Chromium and returns the DOM after its scripts ran.
fn dom_of(page: &Path, profile: &Path) -> String {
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

#[test]
fn grade_a_class() {
    let root = temp_dir("grade-class");
    let class = build_class(&root);
    let out = root.join("grades");
    let before = tree(&class);
    let (c, o) = ("class", "grades");
    let common = [
        "-o",
        o,
        "--cases",
        "5",
        "--timeout",
        TIMEOUT,
        "--backend",
        "vulkan",
        "--json",
    ];
    let mut first = vec![c, "--seed", "7"];
    first.extend(common);
    let ran = grade_in(&root, &first);
    let stderr = String::from_utf8_lossy(&ran.stderr).into_owned();
    eprintln!("{stderr}");
    let g = parse(&ran);
    assert_eq!(
        tree(&class),
        before,
        "nothing is written inside the class folder"
    );
    let on_disk: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("grades.json")).unwrap()).unwrap();
    assert_eq!(g, on_disk, "grades.json holds the printed class");
    assert_eq!(g["complete"], true);
    assert_eq!(g["seed"], 7);
    assert_eq!(g["max_score"], 30);
    assert_eq!(
        (g["graded"].as_u64(), g["unchanged"].as_u64()),
        (Some(13), Some(0))
    );
    assert!(stderr.contains("grading 7 submissions"), "{stderr}");
    let names: Vec<&str> = g["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "alice", "bob", "carol", "dave", "eve", "frank", "gina", "hank", "henry", "ivan",
            "jack", "kim", "lena"
        ],
        "sorted by name"
    );

    let alice = row(&g, "alice");
    all_pass(alice);
    assert_eq!(alice["found"], "a5-artrender/shaders");
    assert_eq!(alice["report"], "reports/alice/index.html");
    assert!(out.join("reports/alice/index.html").exists());
    let frank = row(&g, "frank");
    all_pass(frank);
    assert_eq!(frank["entry"], "frank.zip");
    assert_eq!(frank["found"], "a5-artrender/shaders");
    assert!(out
        .join("unpacked/frank.zip/a5-artrender/shaders/phong.frag")
        .exists());

    // The half vector from 1: full marks from a real assessment, not here, and why.
    let bob = row(&g, "bob");
    assert_eq!(bob["status"], "graded");
    assert_eq!(file(bob, "phong.frag")["verdict"], "fail");
    assert_eq!(
        file(bob, "phong.frag")["slips"],
        serde_json::json!(["half-vector-from-one"])
    );
    for f in ["artsy.frag", "artsy.vert", "outline.vert"] {
        assert_eq!(file(bob, f)["verdict"], "pass", "{f}");
    }
    assert_eq!(file(bob, "phong.vert")["verdict"], "unjudged");
    let proper = item(bob, "Phong shader properly implemented");
    assert_eq!(proper["awarded"], 0);
    let why = proper["reason"].as_str().unwrap();
    assert!(
        why.contains("the half vector adds 1 where it should add l: h = normalize(l + v), not normalize(1 + v)"),
        "{why}"
    );
    assert_eq!(
        item(bob, "phong.frag has been modified in some way")["awarded"],
        3
    );
    assert_eq!(bob["score"], 23);

    let carol = row(&g, "carol");
    assert_eq!(carol["status"], "graded");
    let broken = file(carol, "phong.frag");
    assert_eq!(broken["verdict"], "does not compile");
    let error = broken["sentence"].as_str().unwrap();
    assert!(
        error.starts_with("phong.frag:") && error.contains("normalise"),
        "{error}"
    );
    for f in ["artsy.frag", "outline.vert"] {
        assert_eq!(file(carol, f)["verdict"], "pass", "{f}");
    }
    assert_eq!(
        carol["score"], 23,
        "modified, but neither implemented nor working"
    );

    let kim = row(&g, "kim");
    assert_eq!(file(kim, "outline.vert")["verdict"], "starter");
    // Judged on its own pixels beside the starter's outline.vert.
    assert_eq!(file(kim, "outline.frag")["verdict"], "pass", "{kim}");
    for name in [
        "outline.vert has been modified in some way",
        "Outlines are displayed on the mesh",
        "Only silhouette edges are outlined",
    ] {
        assert_eq!(item(kim, name)["awarded"], 0, "{name}");
    }
    assert_eq!(kim["score"], 20);

    // Modified by its text, though it draws what the starter draws: a fail of its own.
    let lena = row(&g, "lena");
    let outline = file(lena, "outline.vert");
    assert_eq!(outline["verdict"], "fail", "{lena}");
    assert!(
        outline["sentence"]
            .as_str()
            .unwrap()
            .starts_with("outline.vert has been changed from the starter, but it still displaces no vertex, as the starter does"),
        "{outline}"
    );
    assert_eq!(
        item(lena, "outline.vert has been modified in some way")["awarded"],
        3
    );
    for name in [
        "Outlines are displayed on the mesh",
        "Only silhouette edges are outlined",
    ] {
        assert_eq!(item(lena, name)["awarded"], 0, "{name}");
    }
    assert_eq!(lena["score"], 23);

    let hank = row(&g, "hank");
    assert_eq!(hank["status"], "timed out", "{hank}");
    assert_eq!(hank["problem"], format!("timed out after {TIMEOUT} s"));
    assert_eq!(hank["score"], 0);
    let secs = hank["seconds"].as_f64().unwrap();
    assert!(
        (45.0..60.0).contains(&secs),
        "killed at the timeout: {secs} s"
    );

    bad_input(row(&g, "dave"), "none of the six files (phong.vert, phong.frag, artsy.vert, artsy.frag, outline.vert, outline.frag) is in it");
    bad_input(
        row(&g, "eve"),
        "2 folders hold the six files: first/shaders and second",
    );
    bad_input(
        row(&g, "gina"),
        "archive holds a path that climbs out of its folder: ../phong.frag",
    );
    bad_input(row(&g, "henry"), "archive holds a link: shaders/notes.txt");
    bad_input(row(&g, "ivan"), "archive is corrupt: ");
    bad_input(
        row(&g, "jack"),
        "archive is too large: it unpacks to more than 64 MiB",
    );
    assert!(
        !out.join("unpacked/gina.tar.gz").exists(),
        "a refused archive leaves nothing"
    );
    assert!(!out.join("unpacked/henry.tar.gz").exists());

    let summary = g["summary"].as_str().unwrap();
    assert!(
        summary.starts_with("13 submissions, 2 passing every check; 6 bad input, 1 timed out; passing: phong.vert 5, phong.frag 4, artsy.vert 6, artsy.frag 6, outline.vert 4, outline.frag 6; checks passed: shading-kernel 4, fragments 4, edges 4, frames 2;"),
        "{summary}"
    );
    assert!(summary.contains("half-vector-from-one (1)"), "{summary}");
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    assert_eq!(csv.lines().count(), 14, "{csv}");
    // For spreadsheets: a byte order mark, short headers with the rubric's wording in a
    // legend, and the reason beside every item not awarded.
    let csv = csv
        .strip_prefix('\u{feff}')
        .expect("a UTF-8 byte order mark");
    let header = csv_fields(csv.lines().next().unwrap());
    assert!(header.iter().all(|h| h.len() <= 16), "{header:?}");
    let legend = std::fs::read_to_string(out.join("grades-legend.csv")).unwrap();
    assert!(
        legend.contains("item 1,3,phong.frag has been modified in some way"),
        "{legend}"
    );
    for line in csv.lines().skip(1) {
        let fields = csv_fields(line);
        assert_eq!(fields.len(), header.len(), "{line}");
        for (k, h) in header.iter().enumerate() {
            if h.starts_with("item ") && !h.ends_with("why") && fields[k] == "0" {
                assert!(
                    fields.get(k + 1).is_some_and(|why| !why.is_empty()),
                    "{h} not awarded without a reason: {line}"
                );
            }
        }
    }
    assert!(
        csv.lines()
            .nth(1)
            .unwrap()
            .starts_with("alice,graded,30,30,pass,"),
        "{csv}"
    );

    // The class report in a browser: every row, the diagnosis, the links.
    let dom = dom_of(&out.join("index.html"), &root.join("profile"));
    assert!(dom.contains("data-rows=\"13\""), "{dom}");
    assert!(dom.contains("the half vector adds 1 where it should add l"));
    assert!(dom.contains("href=\"reports/alice/index.html\""));
    assert!(dom.contains("timed out after 45 s"));
    assert!(dom.contains("13 submissions, 2 passing every check"));

    // Again, without the seed: the previous grading's is taken, and nothing changed.
    let again = grade_in(&root, &[&[c][..], &common[..]].concat());
    let g2 = parse(&again);
    assert_eq!(
        (g2["graded"].as_u64(), g2["unchanged"].as_u64()),
        (Some(0), Some(13))
    );
    assert_eq!(g2["seed"], 7);
    assert_eq!(g2["rows"], g["rows"]);
    assert!(String::from_utf8_lossy(&again.stderr).contains("0 graded, 13 unchanged"));

    // Another rubric scores the same rows again, without grading.
    let rubric = root.join("rubric.toml");
    std::fs::write(&rubric, "[[item]]\nname = \"The half vector\"\npoints = 4\nfile = \"phong.frag\"\nrequires = [\"phong.frag is not does not compile\", \"phong.frag has no slip half-vector-from-one\"]\n").unwrap();
    let mut with_rubric = vec![c, "--rubric", rubric.to_str().unwrap()];
    with_rubric.extend(common);
    let g3 = parse(&grade_in(&root, &with_rubric));
    assert_eq!(g3["graded"], 0);
    assert_eq!(g3["max_score"], 4);
    assert_eq!(row(&g3, "alice")["score"], 4);
    assert_eq!(row(&g3, "bob")["score"], 0);
    assert_eq!(row(&g3, "carol")["score"], 0);

    // Bob mends his file: only he is graded again.
    write_submission(&class.join("bob"), "course", None);
    let g4 = parse(&grade_in(&root, &[&[c][..], &common[..]].concat()));
    assert_eq!(
        (g4["graded"].as_u64(), g4["unchanged"].as_u64()),
        (Some(1), Some(12))
    );
    all_pass(row(&g4, "bob"));
    assert_eq!(row(&g4, "alice"), row(&g, "alice"));
}

/// What students send, read as a grader would: a zip made on Windows (backslashes in its
/// names), a plain `.tar`, a `.tar.bz2` (not read: the row says which formats are), a student's
/// folder holding only their zip, two identical copies of the six files (one graded, with a
/// note), and one student's two entries (both graded, each row saying so).
#[test]
fn grade_reads_what_students_send() {
    use std::io::Write;
    let root = temp_dir("grade-sent");
    let class = root.join("class");
    let scratch = root.join("scratch");
    std::fs::create_dir_all(&class).unwrap();
    let files = |name: &str| {
        let dir = scratch.join(name);
        write_submission(&dir, "course", None);
        dir
    };
    // Windows: `Assignment5\shaders\phong.frag`.
    let src = files("win");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(class.join("win.zip")).unwrap());
    for f in [
        "phong.vert",
        "phong.frag",
        "artsy.vert",
        "artsy.frag",
        "outline.vert",
        "outline.frag",
    ] {
        zip.start_file(
            format!("Assignment5\\shaders\\{f}"),
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        zip.write_all(&std::fs::read(src.join(f)).unwrap()).unwrap();
    }
    zip.finish().unwrap();
    // A plain tar.
    let src = files("tarred");
    let mut tar = tar::Builder::new(std::fs::File::create(class.join("tarred.tar")).unwrap());
    tar.append_dir_all("a5", &src).unwrap();
    tar.finish().unwrap();
    // A format not read.
    std::fs::write(class.join("bz.tar.bz2"), b"BZh91AY&SY").unwrap();
    // The student's folder holding only the student's zip.
    let src = files("inner");
    std::fs::create_dir_all(class.join("inner")).unwrap();
    zip_folder(&src, &class.join("inner/inner.zip"), "a5");
    // Two identical copies.
    let src = files("twice");
    for at in ["twice/project/shaders", "twice/project/build/shaders"] {
        std::fs::create_dir_all(class.join(at)).unwrap();
        for e in std::fs::read_dir(&src).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), class.join(at).join(e.file_name())).unwrap();
        }
    }
    // A repository of the WebGL2 course (files of our own), its packages not read.
    let shaders = class.join("webgl-repo/src/shaders");
    std::fs::create_dir_all(&shaders).unwrap();
    std::fs::write(
        shaders.join("toon.frag"),
        "#version 300 es\nout vec4 fragColor;\nvoid main() {}\n",
    )
    .unwrap();
    std::fs::write(
        shaders.join("outline.vert"),
        "#version 300 es\nin vec3 leftNormal;\nvoid main() {}\n",
    )
    .unwrap();
    write_submission(&class.join("webgl-repo/node_modules/pkg"), "course", None);
    // One student, two entries.
    let src = files("alice");
    zip_folder(&src, &class.join("alice.zip"), "a5");
    write_submission(&class.join("alice"), "course", None);

    let out = root.join("grades");
    let run = grade(&[
        class.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--cases",
        "5",
        "--seed",
        "3",
        "--jobs",
        "2",
        "--timeout",
        TIMEOUT,
        "--backend",
        "vulkan",
        "--json",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let g: Value = serde_json::from_slice(&run.stdout).unwrap();
    let rows = g["rows"].as_array().unwrap();
    let row = |entry: &str| {
        rows.iter()
            .find(|r| r["entry"] == entry)
            .unwrap_or_else(|| panic!("no row of {entry}: {g}"))
    };
    for entry in [
        "win.zip",
        "tarred.tar",
        "inner",
        "twice",
        "alice",
        "alice.zip",
    ] {
        let r = row(entry);
        assert_eq!(r["status"], "graded", "{entry}: {r}");
        assert_eq!(r["score"], 30, "{entry}: {r}");
    }
    assert_eq!(row("win.zip")["found"], "Assignment5/shaders");
    assert_eq!(row("inner")["found"], "inner.zip in a5");
    let twice = row("twice")["found"].as_str().unwrap();
    assert!(
        twice.starts_with("project/shaders (")
            && twice.contains("project/build/shaders holds an identical copy"),
        "{twice}"
    );
    let bz = row("bz.tar.bz2");
    assert_eq!(bz["status"], "bad input");
    assert!(
        bz["problem"].as_str().unwrap().contains("a .tar.bz2 archive, which is not read: grade reads folders, .zip, .tar, .tar.gz and .tgz archives"),
        "{bz}"
    );
    // The WebGL2 repository in a class of the C++ course: read as its own term, scored by
    // its term's rubric, and said so; its packages are not read.
    let webgl = row("webgl-repo");
    assert_eq!(webgl["status"], "graded", "{webgl}");
    assert_eq!(webgl["term"], "spring-2022", "{webgl}");
    assert_eq!(webgl["found"], "src/shaders", "{webgl}");
    assert_eq!(
        verdicts(webgl),
        [
            "phong.frag unjudged",
            "toon.frag does not compile",
            "outline.vert starter"
        ],
        "{webgl}"
    );
    assert_eq!(webgl["max"], 30, "{webgl}");
    // The missing phong.frag is not counted as modified; the toon.frag that does not compile is.
    let missing = &webgl["files"][0]["sentence"];
    assert_eq!(
        missing, "phong.frag: not in the submission's folder, so not judged",
        "{webgl}"
    );
    assert_eq!(webgl["items"][0]["awarded"], 0, "{webgl}");
    assert_eq!(webgl["items"][3]["awarded"], 3, "{webgl}");
    assert!(
        webgl["notes"].to_string().contains("read as Spring 2022 (WebGL2), while most of the class is the C++ course: verified and scored as Spring 2022 (WebGL2)"),
        "{webgl}"
    );
    for entry in ["alice", "alice.zip"] {
        let notes = row(entry)["notes"].to_string();
        assert!(
            notes.contains("2 entries for alice: alice and alice.zip"),
            "{entry}: {notes}"
        );
    }
}

#[test]
fn bad_options_are_one_line_and_exit_2() {
    let root = temp_dir("grade-options");
    let class = root.join("class");
    write_submission(&class.join("alice"), "course", None);
    let c = class.to_str().unwrap();
    let rubric = root.join("r.toml");
    std::fs::write(&rubric, "[[item]]\nname = \"x\"\npoints = \"three\"\n").unwrap();
    let o = root.join("out");
    let inside = class.join("grades");
    let nowhere = root.join("nowhere");
    let cases: [(Vec<&str>, String); 4] = [
        (
            vec![
                c,
                "-o",
                o.to_str().unwrap(),
                "--rubric",
                rubric.to_str().unwrap(),
            ],
            format!("artrender: {}:3: ", rubric.display()),
        ),
        (
            vec![c, "-o", inside.to_str().unwrap()],
            format!(
                "artrender: {}: the output folder is inside the submissions folder",
                class.join("grades").display()
            ),
        ),
        (
            vec![nowhere.to_str().unwrap()],
            format!(
                "artrender: {}: cannot read: ",
                root.join("nowhere").display()
            ),
        ),
        (
            vec![c, "-o", o.to_str().unwrap(), "--dialect", "klingon"],
            "artrender: ".to_string(),
        ),
    ];
    for (args, start) in cases {
        let out = grade(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with(&start), "{args:?}: {err}");
    }
    assert!(!class.join("grades").exists());
    assert_eq!(std::fs::read_dir(&class).unwrap().count(), 1);
}

/// The fields of one CSV line (RFC 4180 quoting).
fn csv_fields(line: &str) -> Vec<String> {
    let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                field.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(std::mem::take(&mut field)),
            (c, _) => field.push(c),
        }
    }
    fields.push(field);
    fields
}
