//! Every input of the shader interface varies in at least one check of `verify`: for each
//! uniform and vertex attribute, at each place the shipped shaders read it, a variant that reads
//! the course's value (for an attribute: another attribute) instead must fail `verify`, through
//! WGSL (`--shader`) and through the course's GLSL (`--glsl`), on every adapter. An input that
//! no check varies would let a shader that ignores it pass.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::cli_test;
use artrender::reference::scene::Scene;
use common::cli::{artrender, failed_checks, temp_dir, verify};

/// One variant: `input` read as `to` instead of `from` in `file`.
struct Variant {
    input: &'static str,
    file: &'static str,
    from: &'static str,
    to: String,
}

fn variant(input: &'static str, file: &'static str, from: &'static str, to: &str) -> Variant {
    Variant {
        input,
        file,
        from,
        to: to.to_string(),
    }
}

/// A column-major matrix as a constructor call, `mat4x4f(...)` or `mat4(...)`.
fn matrix(constructor: &str, columns: [[f32; 4]; 4]) -> String {
    let values: Vec<String> = columns.iter().flatten().map(|v| format!("{v:?}")).collect();
    format!("{constructor}({})", values.join(", "))
}

/// The course's matrices, for a 4:3 target: (model-view, normal matrix, projection).
fn course_matrices() -> [[[f32; 4]; 4]; 3] {
    let frame = Scene::course_default().frame(4.0 / 3.0);
    [frame.model_view, frame.normal_matrix, frame.proj]
}

/// The course's light in eye space, as `vec3f(...)` / `vec3(...)`.
fn course_light(constructor: &str) -> String {
    let l = Scene::course_default().shading().light_in_eye_space;
    format!("{constructor}({:?}, {:?}, {:?})", l[0], l[1], l[2])
}

fn wgsl_variants() -> Vec<Variant> {
    let [mv, nm, proj] = course_matrices().map(|m| matrix("mat4x4f", m));
    let light = course_light("vec3f");
    let mut v = Vec::new();
    for file in ["surface.wgsl", "silhouette.wgsl"] {
        v.push(variant("model_view", file, "frame.model_view", &mv));
        v.push(variant("normal_matrix", file, "frame.normal_matrix", &nm));
        v.push(variant("proj", file, "frame.proj", &proj));
    }
    v.push(variant(
        "thickness",
        "silhouette.wgsl",
        "frame.thickness",
        "0.01",
    ));
    for file in ["phong.wgsl", "artsy.wgsl"] {
        v.push(variant(
            "light_in_eye_space",
            file,
            "shading.light_in_eye_space.xyz",
            &light,
        ));
    }
    let materials = [
        ("Ia", "m.ia.rgb", "vec3f(0.3)"),
        ("Id", "m.id.rgb", "vec3f(0.7)"),
        ("Is", "m.is.rgb", "vec3f(1.0)"),
        ("ka", "m.ka.rgb", "vec3f(1.0, 0.4, 0.4)"),
        ("kd", "m.kd.rgb", "vec3f(1.0, 0.4, 0.4)"),
        ("ks", "m.ks.rgb", "vec3f(0.6)"),
        ("s", "m.shininess", "50.0"),
    ];
    for file in ["blinn_phong.wgsl", "ramp.wgsl"] {
        for (input, from, to) in materials {
            v.push(variant(input, file, from, to));
        }
    }
    let call = "artsy(t, shading, diffuse_ramp, specular_ramp,";
    v.push(variant(
        "diffuse_ramp",
        "artsy.wgsl",
        call,
        "artsy(t, shading, specular_ramp, specular_ramp,",
    ));
    v.push(variant(
        "specular_ramp",
        "artsy.wgsl",
        call,
        "artsy(t, shading, diffuse_ramp, diffuse_ramp,",
    ));
    v.push(variant(
        "position",
        "surface.wgsl",
        "vec4f(v.position, 1.0)",
        "vec4f(v.normal, 1.0)",
    ));
    v.push(variant(
        "normal",
        "surface.wgsl",
        "vec4f(v.normal, 0.0)",
        "vec4f(v.position, 0.0)",
    ));
    // The inflated outline, which the frames check draws beside the five stages.
    let world = Scene::course_default().world_frame(4.0 / 3.0);
    for (input, from, to) in [
        ("model", "f.model", world.model),
        ("normal_matrix", "f.normal_matrix", world.normal_matrix),
        ("view", "f.view", world.view),
        ("projection", "f.projection", world.projection),
    ] {
        v.push(variant(input, "inflate.wgsl", from, &matrix("mat4x4f", to)));
    }
    v.push(variant("thickness", "inflate.wgsl", "f.thickness", "0.01"));
    let inflated = "inflated_clip(world_frame, v.position, v.normal)";
    for (input, to) in [
        ("position", "inflated_clip(world_frame, v.normal, v.normal)"),
        (
            "normal",
            "inflated_clip(world_frame, v.position, v.position)",
        ),
    ] {
        v.push(variant(input, "outline.wgsl", inflated, to));
    }
    // A WebGL2 term's scene (frames) and normal mapping (the shading check's kernels).
    let identity = matrix("mat4x4f", glam::Mat4::IDENTITY.to_cols_array_2d());
    for (input, from) in [("model", "f.model"), ("normal_matrix", "f.normal_matrix")] {
        v.push(variant(input, "world.wgsl", from, &identity));
        v.push(variant(input, "normal_map.wgsl", from, &identity));
    }
    v.push(variant(
        "tangent",
        "normal_map.wgsl",
        "vec4f(tangent, 0.0)",
        "vec4f(0.0, 0.0, 1.0, 0.0)",
    ));
    v.push(variant(
        "normal map texel",
        "normal_map.wgsl",
        "mapped_normal(texel.rgb)",
        "mapped_normal(vec3f(0.5, 0.5, 1.0))",
    ));
    let edge = "v.position, v.normal, v.left_normal, v.right_normal";
    for (input, to) in [
        (
            "position",
            "v.normal, v.normal, v.left_normal, v.right_normal",
        ),
        (
            "normal",
            "v.position, v.left_normal, v.left_normal, v.right_normal",
        ),
        (
            "left_normal",
            "v.position, v.normal, v.right_normal, v.right_normal",
        ),
        (
            "right_normal",
            "v.position, v.normal, v.left_normal, v.left_normal",
        ),
    ] {
        v.push(variant(input, "outline.wgsl", edge, to));
    }
    v
}

/// GLSL variants replace a name inside the student's `main` only (its declaration stays), as a
/// student who writes `0.01 * normal` for `thickness * normal` would.
fn glsl_variants() -> Vec<Variant> {
    let [mv, nm, proj] = course_matrices().map(|m| matrix("mat4", m));
    let light = course_light("vec3");
    let mut v = Vec::new();
    for file in ["phong.vert", "artsy.vert", "outline.vert"] {
        v.push(variant("model_view_matrix", file, "model_view_matrix", &mv));
        v.push(variant("normal_matrix", file, "normal_matrix", &nm));
        v.push(variant("proj_matrix", file, "proj_matrix", &proj));
    }
    for file in ["phong.vert", "artsy.vert"] {
        v.push(variant("vertex", file, "vertex", "normal"));
        v.push(variant("normal", file, "normal", "vertex"));
    }
    v.push(variant("thickness", "outline.vert", "thickness", "0.01"));
    v.push(variant("vertex", "outline.vert", "vertex", "normal"));
    v.push(variant("normal", "outline.vert", "normal", "left_normal"));
    v.push(variant(
        "left_normal",
        "outline.vert",
        "left_normal",
        "right_normal",
    ));
    v.push(variant(
        "right_normal",
        "outline.vert",
        "right_normal",
        "left_normal",
    ));
    let materials = [
        ("Ia", "vec4(0.3)"),
        ("Id", "vec4(0.7)"),
        ("Is", "vec4(1.0)"),
        ("ka", "vec4(1.0, 0.4, 0.4, 1.0)"),
        ("kd", "vec4(1.0, 0.4, 0.4, 1.0)"),
        ("ks", "vec4(0.6)"),
        ("s", "50.0"),
    ];
    for file in ["phong.frag", "artsy.frag"] {
        v.push(variant(
            "light_in_eye_space",
            file,
            "light_in_eye_space",
            &light,
        ));
        for (input, to) in materials {
            v.push(variant(input, file, input, to));
        }
    }
    v.push(variant(
        "diffuse_ramp",
        "artsy.frag",
        "diffuse_ramp",
        "specular_ramp",
    ));
    v.push(variant(
        "specular_ramp",
        "artsy.frag",
        "specular_ramp",
        "diffuse_ramp",
    ));
    v
}

/// `text` with every whole-word `name` after `void main()` replaced by `to`.
fn replace_in_main(text: &str, name: &str, to: &str) -> String {
    let start = text.find("void main()").expect("a main function");
    let (head, body) = text.split_at(start);
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let mut out = String::from(head);
    let mut rest = body;
    let mut replaced = 0;
    while let Some(at) = rest.find(name) {
        let before = rest[..at].chars().next_back();
        let after = rest[at + name.len()..].chars().next();
        out.push_str(&rest[..at]);
        if before.is_some_and(word) || after.is_some_and(word) {
            out.push_str(name);
        } else {
            out.push_str(to);
            replaced += 1;
        }
        rest = &rest[at + name.len()..];
    }
    out.push_str(rest);
    assert!(replaced > 0, "main never reads {name}");
    out
}

/// Writes the variant into a fresh folder and returns the folder `verify` takes.
fn write_variant(v: &Variant, glsl: bool, tag: &str) -> PathBuf {
    let dir = temp_dir(&format!("input-{tag}"));
    if glsl {
        let out = artrender(&["shaders", "export", "--glsl", dir.to_str().unwrap()]);
        assert!(out.status.success());
        let path = dir.join(v.file);
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, replace_in_main(&text, v.from, &v.to)).unwrap();
    } else {
        let text = std::fs::read_to_string(Path::new("shaders").join(v.file)).unwrap();
        assert!(text.contains(v.from), "{} lacks {:?}", v.file, v.from);
        std::fs::write(dir.join(v.file), text.replace(v.from, &v.to)).unwrap();
    }
    dir
}

/// Runs every variant through `verify` on `backend`; each must exit 1.
fn every_variant_fails(variants: Vec<Variant>, glsl: bool, backend: &str) {
    let flag = if glsl { "--glsl" } else { "--shader" };
    let mut passed = Vec::new();
    for (k, v) in variants.iter().enumerate() {
        let dir = write_variant(v, glsl, &format!("{flag}-{backend}-{k}"));
        let report = temp_dir(&format!("input-report-{flag}-{backend}-{k}"));
        let start = Instant::now();
        // Three models: on the sphere a vertex's position is its normal.
        let (out, s) = verify(
            backend,
            &report,
            &[
                "--cases",
                "10",
                "--seed",
                "5",
                "--model",
                "sphere",
                "--model",
                "cube",
                "--model",
                "torus",
                flag,
                dir.to_str().unwrap(),
            ],
        );
        let caught = failed_checks(&s);
        eprintln!(
            "{backend}: {} in {} read as {}: exit {:?}, caught by {caught:?}, {:.1} s",
            v.input,
            v.file,
            v.to,
            out.status.code(),
            start.elapsed().as_secs_f64()
        );
        if out.status.code() != Some(1) {
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}: {}",
                v.file,
                String::from_utf8_lossy(&out.stderr)
            );
            passed.push(format!("{} in {}", v.input, v.file));
        }
    }
    assert!(
        passed.is_empty(),
        "{backend}: no check sees these inputs (a variant that ignores them passed): {}",
        passed.join("; ")
    );
}

cli_test!(every_wgsl_input_varies_in_some_check, |backend| {
    super::every_variant_fails(super::wgsl_variants(), false, backend)
});
cli_test!(every_glsl_input_varies_in_some_check, |backend| {
    super::every_variant_fails(super::glsl_variants(), true, backend)
});
