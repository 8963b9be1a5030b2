//! `artrender grade` of a class of the WebGL2 course: each submission a student's whole
//! repository (the shaders under `src/shaders/`, beside `node_modules/`, `dist/` and `.git/`
//! holding copies that must not be read, and a link npm makes), built from artrender's Fall
//! 2024 solutions with edits of our own: a correct one, slips the diagnosis names, the starter,
//! a Gouraud pair with a wrong vertex shader, a zipped repository, one of Spring 2022 in the
//! class, two folders that differ and two identical copies. Every row's verdicts, the rubric's
//! items awarded, not awarded and left to the grader, and the class's columns are asserted from
//! `grades.json` and `grades.csv`; a second run grades nothing.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output};

use artrender::glsl::es::solution;
use artrender::glsl::terms::{by_name, Role, Term};
use serde_json::Value;

use crate::common::cli::temp_dir;

/// A file of ours for a file artrender has no solution of (Spring 2022's `outline.frag`, which
/// the course gives): it only needs to be there, as in a student's repository.
const UNCHECKED: &str = "#version 300 es\nprecision mediump float;\nvoid main() {\n    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);\n}\n";

/// Writes `term`'s files into `dir`: artrender's solution of each file the students write (the
/// others ours), then `edits` of one file (each of which must apply).
fn write_shaders(dir: &Path, term: &Term, edits: &[(&str, &str, &str)]) {
    std::fs::create_dir_all(dir).unwrap();
    for file in term.files {
        let mut text = solution(term, file).unwrap_or_else(|| {
            // Spring 2022's outline.vert is told by its edge-mesh attribute.
            match term
                .name_in(file, Role::LeftNormal)
                .filter(|_| *file == "outline.vert")
            {
                Some(left) => {
                    UNCHECKED.replace("void main", &format!("in vec3 {left};\nvoid main"))
                }
                None => UNCHECKED.to_string(),
            }
        });
        for (f, from, to) in edits.iter().filter(|(f, _, _)| f == file) {
            assert!(text.contains(from), "{f} has no {from:?}");
            text = text.replace(from, to);
        }
        std::fs::write(dir.join(file), text).unwrap();
    }
}

/// A student's repository at `repo`: the shaders in `src/shaders/`, and what a repository of
/// the course holds besides: packages with the library's shaders and a link, a build, a history.
fn write_repo(repo: &Path, term: &Term, edits: &[(&str, &str, &str)]) {
    write_shaders(&repo.join("src/shaders"), term, edits);
    let broken = "this is not GLSL\n";
    for copy in [
        "node_modules/gophergfx/src/shaders",
        "dist/assets",
        ".git/refs",
    ] {
        std::fs::create_dir_all(repo.join(copy)).unwrap();
        std::fs::write(repo.join(copy).join("myphong.frag"), broken).unwrap();
        std::fs::write(repo.join(copy).join("toon.frag"), broken).unwrap();
    }
    std::fs::create_dir_all(repo.join("node_modules/.bin")).unwrap();
    std::os::unix::fs::symlink("../vite/bin/vite.js", repo.join("node_modules/.bin/vite")).unwrap();
    std::fs::write(
        repo.join("package.json"),
        "{\"name\": \"artistic-rendering\"}\n",
    )
    .unwrap();
}

/// Zips the repository at `src` into `dest` under `prefix/`, its link kept as a link (as `zip
/// -y` makes it).
fn zip_repo(src: &Path, dest: &Path, prefix: &str) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(dest).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let mut entries: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            let rel = path
                .strip_prefix(src)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let name = format!("{prefix}/{rel}");
            let meta = std::fs::symlink_metadata(&path).unwrap();
            if meta.file_type().is_symlink() {
                let target = std::fs::read_link(&path).unwrap();
                zip.add_symlink(name, target.to_string_lossy(), opts)
                    .unwrap();
            } else if meta.is_dir() {
                stack.push(path);
            } else {
                zip.start_file(name, opts).unwrap();
                zip.write_all(&std::fs::read(&path).unwrap()).unwrap();
            }
        }
    }
    zip.finish().unwrap();
}

fn grade(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_artrender"))
        .arg("grade")
        .args(args)
        .output()
        .expect("run artrender grade")
}

fn row<'a>(class: &'a Value, name: &str) -> &'a Value {
    class["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no row of {name}"))
}

fn verdict<'a>(row: &'a Value, file: &str) -> &'a str {
    row["files"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["file"] == file)
        .and_then(|f| f["verdict"].as_str())
        .unwrap_or_else(|| panic!("no verdict of {file}: {row}"))
}

/// The names of the row's items that were awarded, not awarded, and left to the grader.
fn items(row: &Value) -> (Vec<String>, Vec<String>, Vec<String>) {
    let (mut got, mut missed, mut by_hand) = (Vec::new(), Vec::new(), Vec::new());
    for i in row["items"].as_array().unwrap() {
        let name = i["name"].as_str().unwrap().to_string();
        if i["left_to_grader"] == true {
            assert_eq!(i["awarded"], 0, "{i}");
            by_hand.push(name);
        } else if i["awarded"] == i["points"] {
            got.push(name);
        } else {
            missed.push(name);
        }
    }
    (got, missed, by_hand)
}

/// The outline rows (Spring 2023's).
const OUTLINE_ROWS: [&str; 2] = [
    "Calculate the vertex position and normal in view space",
    "Displace the view space position by the correct direction and distance",
];

#[test]
fn grade_a_class_of_webgl2_repositories() {
    let root = temp_dir("grade-webgl");
    let class = root.join("class");
    let f24 = by_name("fall-2024").unwrap();
    write_repo(&class.join("ana/artistic-rendering"), f24, &[]);
    write_repo(
        &class.join("ben"),
        f24,
        &[("myphong.frag", "i < numLights", "i < MAX_LIGHTS")],
    );
    // The starter's shape: main writes one colour and one position.
    write_repo(&class.join("cai"), f24, &[]);
    let shaders = class.join("cai/src/shaders");
    for (file, body) in [
        ("myphong.frag", "fragColor = vec4(0, 0, 0, 1);"),
        ("myphong.vert", "gl_Position = vec4(0, 0, 0, 1);"),
    ] {
        let text = std::fs::read_to_string(shaders.join(file)).unwrap();
        let head = &text[..text.find("void main").unwrap()];
        std::fs::write(
            shaders.join(file),
            format!("{head}void main()\n{{\n    {body}\n}}\n"),
        )
        .unwrap();
    }
    write_repo(&root.join("dee"), f24, &[]);
    zip_repo(
        &root.join("dee"),
        &class.join("dee.zip"),
        "artistic-rendering",
    );
    write_repo(
        &class.join("eve"),
        f24,
        &[(
            "toon.frag",
            "if (lightTypes[i] == DIRECTIONAL_LIGHT)",
            "if (lightTypes[i] == 7)",
        )],
    );
    write_repo(
        &class.join("fay"),
        f24,
        &[
            (
                "mygouraud.vert",
                "interpColor.rgb *= illumination;",
                "interpColor.rbg *= illumination;",
            ),
            ("outline.vert", "    viewNormal.z = 0.0;\n", ""),
        ],
    );
    write_repo(&class.join("gus"), by_name("spring-2022").unwrap(), &[]);
    write_repo(&class.join("hal"), f24, &[]);
    write_shaders(
        &class.join("hal/old/shaders"),
        f24,
        &[("myphong.frag", "i < numLights", "i < MAX_LIGHTS")],
    );
    write_repo(&class.join("ivy"), f24, &[]);
    write_shaders(&class.join("ivy/backup/src/shaders"), f24, &[]);

    let out = root.join("grades");
    let args = [
        class.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--cases",
        "5",
        "--seed",
        "11",
        "--backend",
        "vulkan",
        "--json",
    ];
    let run = grade(&args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let g: Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(g["term"], "fall-2024", "the class's term: {stderr}");
    let max = g["max_score"].as_u64().unwrap();
    // Right: every item is awarded (no term has a normal-mapping row). The
    // copies in node_modules, dist and .git are not read, and the link is not followed.
    for name in ["ana", "dee", "ivy"] {
        let r = row(&g, name);
        assert_eq!(r["status"], "graded", "{r}");
        assert_eq!(r["passed"], true, "{r}");
        let (got, missed, by_hand) = items(r);
        assert!(missed.is_empty(), "{name}: {missed:?}");
        assert!(by_hand.is_empty(), "{name}: {by_hand:?}");
        assert_eq!(r["score"].as_u64().unwrap(), max, "{name}: {r}");
        assert!(!got.is_empty());
        for file in [
            "myphong.vert",
            "myphong.frag",
            "mygouraud.vert",
            "mygouraud.frag",
            "toon.vert",
            "toon.frag",
            "outline.vert",
            "normal.vert",
            "normal.frag",
        ] {
            assert_eq!(verdict(r, file), "pass", "{name} {file}");
        }
    }
    assert_eq!(row(&g, "ana")["found"], "artistic-rendering/src/shaders");
    assert_eq!(row(&g, "dee")["found"], "artistic-rendering/src/shaders");
    assert!(
        !out.join("unpacked/dee.zip/artistic-rendering/node_modules")
            .exists(),
        "node_modules is left packed"
    );
    let ivy = row(&g, "ivy")["found"].as_str().unwrap().to_string();
    assert!(
        ivy.starts_with("src/shaders (")
            && ivy.contains("backup/src/shaders holds an identical copy"),
        "{ivy}"
    );

    // The loop over MAX_LIGHTS: named, Phong's item not awarded in its words, the light
    // vectors' item awarded (no light-vector slip), the vertex shader not judged.
    let ben = row(&g, "ben");
    assert_eq!(verdict(ben, "myphong.frag"), "fail");
    assert_eq!(verdict(ben, "myphong.vert"), "unjudged");
    assert!(
        ben["files"]
            .to_string()
            .contains("the loop over MAX_LIGHTS"),
        "{ben}"
    );
    let (got, missed, _) = items(ben);
    assert_eq!(
        missed,
        [
            "Phong: per-pixel illumination",
            "Phong shader functions properly after camera manipulation"
        ]
    );
    assert!(got.contains(&"Phong: correctly compute different values of l to support both point and directional lights".to_string()));

    // The starter: not modified, no point for the light vectors either.
    let cai = row(&g, "cai");
    assert_eq!(verdict(cai, "myphong.frag"), "starter", "{cai}");
    assert_eq!(verdict(cai, "myphong.vert"), "starter", "{cai}");
    let (_, missed, _) = items(cai);
    assert!(
        missed.contains(&"myphong.frag has been modified in some way".to_string()),
        "{missed:?}"
    );
    assert!(missed.contains(&"Phong: correctly compute different values of l to support both point and directional lights".to_string()), "{missed:?}");

    // The point light's vector for both types in toon.frag: named, and both toon items lost.
    let eve = row(&g, "eve");
    assert_eq!(verdict(eve, "toon.frag"), "fail");
    let (_, missed, _) = items(eve);
    assert_eq!(
        missed,
        [
            "Toon: the diffuse and specular intensities looked up in the ramps",
            "Toon: correctly compute different values of l to support both point and directional lights",
            "Toon shader functions properly after camera manipulation",
        ],
        "{eve}"
    );

    // A wrong Gouraud vertex shader: it fails, its fragment shader passes. A wrong outline:
    // named, and both outline rows lost.
    let fay = row(&g, "fay");
    assert_eq!(verdict(fay, "mygouraud.vert"), "fail", "{fay}");
    assert_eq!(verdict(fay, "mygouraud.frag"), "pass", "{fay}");
    assert_eq!(verdict(fay, "outline.vert"), "fail", "{fay}");
    assert!(
        fay["files"]
            .to_string()
            .contains("the view normal's z left in"),
        "{fay}"
    );
    let mut lost = vec!["Gouraud: per-vertex illumination, both light types"];
    lost.extend(OUTLINE_ROWS);
    assert_eq!(items(fay).1, lost);

    // Spring 2022's repository in a Fall 2024 class: its own term, rubric and note.
    let gus = row(&g, "gus");
    assert_eq!(gus["term"], "spring-2022", "{gus}");
    assert_eq!(gus["max"], 30, "{gus}");
    assert!(
        gus["notes"]
            .to_string()
            .contains("read as Spring 2022 (WebGL2), while most of the class is Fall 2024"),
        "{gus}"
    );
    assert_eq!(verdict(gus, "phong.frag"), "pass", "{gus}");

    // Two folders whose files differ: bad input, naming both.
    let hal = row(&g, "hal");
    assert_eq!(hal["status"], "bad input", "{hal}");
    assert!(
        hal["problem"].as_str().unwrap().contains("2 folders hold the Fall 2024 and Fall 2025 (WebGL2) course's files: old/shaders and src/shaders"),
        "{hal}"
    );

    // The class's columns are the term's files; no row of the term's rubric is the grader's.
    let csv = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.contains("myphong.vert,myphong.frag,mygouraud.vert,mygouraud.frag,toon.vert,toon.frag,outline.vert,normal.vert,normal.frag"),
        "{header}"
    );
    let summary = g["summary"].as_str().unwrap();
    assert!(!summary.contains("left to the grader"), "{summary}");
    assert!(summary.contains("of 36"), "{summary}");
    assert!(summary.contains("checks passed: myphong.frag"), "{summary}");

    // Again: nothing changed, nothing graded.
    let again = grade(&args);
    assert!(again.status.success());
    let g2: Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(
        (g2["graded"].as_u64(), g2["unchanged"].as_u64()),
        (Some(0), Some(9)),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(g2["rows"], g["rows"]);
}

#[test]
fn an_unknown_course_is_one_line_and_exit_2() {
    let root = temp_dir("grade-webgl-course");
    std::fs::create_dir_all(root.join("class")).unwrap();
    let run = grade(&[
        root.join("class").to_str().unwrap(),
        "-o",
        root.join("out").to_str().unwrap(),
        "--course",
        "fall-2019",
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("unknown course term `fall-2019`: the terms are"),
        "{stderr}"
    );
    assert!(!root.join("out").exists(), "nothing written");
}
