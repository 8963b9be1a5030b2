//! The translation step, on the course's own declarations.

use super::*;
use crate::glsl::dialect::{COURSE, COURSE_2018};

fn link(outputs: &[(String, u32)]) -> Link<'_> {
    Link {
        varyings: outputs,
        vertex_file: "phong.vert",
    }
}

const VERT: &str = "#version 330\n\
    layout(location = 0) in vec3 vertex;\n\
    in vec3 normal; // no location: the course app's\n\
    uniform mat4 model_view_matrix, normal_matrix, proj_matrix;\n\
    out vec3 position_in_eye_space;\n\
    out vec3 extra, normal_in_eye_space;\n\
    void main() { gl_Position = proj_matrix * model_view_matrix * vec4(vertex, 1.0); }\n";

fn vert() -> Translated {
    translate(VERT, Stage::Vertex, Mode::Render, &COURSE, Link::default()).unwrap()
}

#[test]
fn every_line_of_the_student_keeps_its_number() {
    let t = vert();
    let lines: Vec<&str> = t.text.lines().collect();
    assert_eq!(lines[0], "#version 450");
    for (k, original) in VERT.lines().enumerate().skip(1) {
        let n = k as u32 + 1;
        let at = (1..=lines.len() as u32)
            .find(|l| t.original_line(*l) == Some(n))
            .unwrap();
        if original.contains("main") {
            assert_eq!(lines[at as usize - 1], original, "line {n} is unchanged");
        }
    }
    // The inserted lines map to no line of the student's.
    assert_eq!(t.original_line(2), None);
    assert_eq!(t.original_line(1), Some(1));
}

#[test]
fn loose_uniforms_become_a_block_in_the_layout_of_frame() {
    let t = vert();
    assert!(t.text.contains(
        "layout(set = 0, binding = 0, std140) uniform ArtrenderFrame { mat4 model_view_matrix; mat4 normal_matrix; mat4 proj_matrix; float artrender_unused_3; };"
    ), "{}", t.text);
    assert!(!t.text.contains("uniform mat4 model_view_matrix,"));
    assert!(
        !t.text.contains("ArtrenderShading"),
        "no Shading block without its uniforms"
    );
}

#[test]
fn locations_are_assigned_by_name() {
    let t = vert();
    assert!(t.text.contains("layout(location = 1) in vec3 normal;"));
    assert!(t.text.contains("layout(location = 0) in vec3 vertex;"));
    assert!(t
        .text
        .contains("layout(location = 0) out vec3 position_in_eye_space;"));
    assert!(t.text.contains(
        "layout(location = 2) out vec3 extra; layout(location = 1) out vec3 normal_in_eye_space;"
    ));
    assert_eq!(
        t.outputs,
        [
            ("position_in_eye_space".to_string(), 0),
            ("extra".to_string(), 2),
            ("normal_in_eye_space".to_string(), 1)
        ]
    );
    let frag = "#version 330\nin vec3 extra;\nout vec4 color;\nvoid main() { color = vec4(extra, 1.0); }\n";
    let f = translate(
        frag,
        Stage::Fragment,
        Mode::Render,
        &COURSE,
        link(&t.outputs),
    )
    .unwrap();
    assert!(f.text.contains("layout(location = 2) in vec3 extra;"));
    assert!(f.text.contains("layout(location = 0) out vec4 color;"));
}

#[test]
fn a_combined_sampler_is_split_and_its_name_kept() {
    let frag = "#version 330\n/* ramps */ uniform sampler2D diffuse_ramp;\nuniform float s;\nout vec4 color;\nvoid main() { color = texture(diffuse_ramp, vec2(s, 0.5)); }\n";
    let t = translate(
        frag,
        Stage::Fragment,
        Mode::Render,
        &COURSE,
        Link::default(),
    )
    .unwrap();
    assert!(t
        .text
        .contains("layout(set = 1, binding = 0) uniform texture2D artrender_ramp_0;"));
    assert!(t
        .text
        .contains("#define diffuse_ramp sampler2D(artrender_ramp_0, artrender_ramp_sampler)"));
    assert!(t.text.contains("float s;"), "s goes into the Shading block");
    assert!(!t.text.contains("uniform sampler2D"));
}

#[test]
fn the_course_dialect_is_enforced_with_the_students_line() {
    let bad = |src: &str, stage: Stage| {
        translate(src, stage, Mode::Render, &COURSE, link(&[])).unwrap_err()
    };
    // What the course app does not set, GL leaves zero: read as zero, with a warning.
    let warned = |src: &str, stage: Stage| {
        let t = translate(src, stage, Mode::Render, &COURSE, link(&[])).unwrap();
        t.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>()
    };
    assert_eq!(
        warned("#version 330\n\nuniform vec4 light;\nout vec4 color;\nvoid main() { color = light; }\n", Stage::Fragment),
        ["3:14: uniform `light` is not one the course app sets (it sets model_view_matrix, normal_matrix, proj_matrix, thickness, light_in_eye_space, Ia, Id, Is, ka, kd, ks, s, diffuse_ramp, specular_ramp), so GL leaves it zero: read as zero"]
    );
    assert_eq!(
        warned("#version 330\nuniform mat3 normal_matrix;\nvoid main() {}\n", Stage::Vertex),
        ["2:14: uniform `normal_matrix` is declared `mat3`; the course app sets it as `mat4`, so GL leaves it zero: read as zero"]
    );
    // A texture has no zero.
    let e = bad(
        "#version 330\nuniform sampler2D normal_map;\nout vec4 color;\nvoid main() { color = vec4(1.0); }\n",
        Stage::Fragment,
    );
    assert_eq!((e.line, e.column), (2, 19));
    assert!(
        e.message
            .starts_with("uniform `normal_map` is not one the course app sets"),
        "{e}"
    );
    let e = bad(
        "#version 330\nin vec3 texcoord;\nvoid main() {}\n",
        Stage::Vertex,
    );
    assert!(
        e.message.contains("not one of the course app's attributes"),
        "{e}"
    );
    let e = bad("void main() {}\n", Stage::Vertex);
    assert!(e.message.contains("no #version"), "{e}");
    let e = bad("#version 120\nvoid main() {}\n", Stage::Vertex);
    assert!(e.message.contains("#version 330"), "{e}");
    let e = bad(
        "#version 330\nout vec4 a;\nout vec4 b;\nvoid main() {}\n",
        Stage::Fragment,
    );
    assert_eq!(e.line, 3);
    let e = bad(
        "#version 330\nuniform Block { float s; };\nvoid main() {}\n",
        Stage::Vertex,
    );
    assert!(
        e.message
            .contains("blocks are not part of the course's dialect"),
        "{e}"
    );
}

#[test]
fn capture_and_kernel_modes_wrap_the_students_main() {
    let frag = PHONG_FRAG;
    let c = translate(
        frag,
        Stage::Fragment,
        Mode::Capture,
        &COURSE,
        link(&vert().outputs),
    )
    .unwrap();
    assert!(c.text.contains("#define main artrender_student_main"));
    assert!(c.text.contains("artrender_color = floatBitsToUint(color);"));
    assert!(
        c.text.contains("\nvec4 color;"),
        "the output becomes a plain variable"
    );
    let k = translate(
        frag,
        Stage::Fragment,
        Mode::Kernel {
            width: 64,
            undefined: Undefined::Nan,
        },
        &COURSE,
        Link::default(),
    )
    .unwrap();
    assert!(k
        .text
        .contains("[uint(gl_FragCoord.y) * 64u + uint(gl_FragCoord.x)]"));
    assert!(k.text.contains("    Ia = c.ia;"));
    assert!(k.text.contains("    light_in_eye_space = c.light.xyz;"));
    assert!(k.text.contains("    s = c.shininess;"));
    assert!(!k.text.contains("ArtrenderShading"));
}

/// The course's declarations of phong.frag, as students receive them.
const PHONG_FRAG: &str = "#version 330\n\
    in vec3 position_in_eye_space;\n\
    in vec3 normal_in_eye_space;\n\
    uniform vec3 light_in_eye_space;\n\
    uniform vec4 Ia, Id, Is;\n\
    uniform vec4 ka, kd, ks;\n\
    uniform float s;\n\
    out vec4 color;\n\
    void main() { color = ka * Ia; }\n";

#[test]
fn an_unread_input_nobody_writes_is_fed_zero_with_a_warning() {
    let frag =
        "#version 330\nin vec2 tex_coords;\nout vec4 color;\nvoid main() { color = vec4(1.0); }\n";
    let t = translate(
        frag,
        Stage::Fragment,
        Mode::Render,
        &COURSE,
        link(&vert().outputs),
    )
    .unwrap();
    assert!(
        t.text.contains("\nvec2 tex_coords = vec2(0);\n"),
        "{}",
        t.text
    );
    assert_eq!(
        t.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        ["2:9: fragment input `tex_coords` is not written by phong.vert and never read: fed zero (GL links it; remove the declaration)"]
    );
    // A member access is a use: GL links it too (Mesa does), its value undefined.
    let t = translate(
        &frag.replace("vec4(1.0)", "vec4(tex_coords.xy, 0.0, 1.0)"),
        Stage::Fragment,
        Mode::Render,
        &COURSE,
        link(&vert().outputs),
    )
    .unwrap();
    assert_eq!(
        t.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        ["2:9: fragment input `tex_coords` is read, but phong.vert does not write it (it writes `position_in_eye_space`, `extra` and `normal_in_eye_space`, which this file does not declare: GL links a varying by its name, the same in both files): its value is undefined in GL (Mesa links it, GL ES refuses it); read as zero"]
    );
}

#[test]
fn old_texture_lookups_are_renamed_in_place_with_a_warning() {
    let frag = "#version 330\nuniform sampler2D diffuse_ramp;\nout vec4 color;\nvoid main() { color = texture2D(diffuse_ramp, vec2(0.5)) + texture2DLod (diffuse_ramp, vec2(0.5), 0.0); }\n";
    let t = translate(
        frag,
        Stage::Fragment,
        Mode::Render,
        &COURSE,
        Link::default(),
    )
    .unwrap();
    assert!(
        t.text
            .contains("color = texture  (diffuse_ramp, vec2(0.5)) + textureLod   (diffuse_ramp"),
        "{}",
        t.text
    );
    let w: Vec<String> = t.warnings.iter().map(|w| w.to_string()).collect();
    assert_eq!(w.len(), 2);
    assert_eq!(w[0], "4:23: `texture2D` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as `texture` (write `texture`: drivers need not compile `texture2D`)");
    assert!(w[1].starts_with("4:60: `texture2DLod`"), "{}", w[1]);
    // Not a call: left alone. At #version 420, gone.
    let e = translate(
        &frag.replace("330", "420"),
        Stage::Fragment,
        Mode::Render,
        &COURSE,
        Link::default(),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "4:23: `texture2D` is a GLSL 1.x lookup that GLSL 420 and later no longer have (at #version 420): use `texture`");
}

#[test]
fn the_2018_names_mean_the_same() {
    let vert = COURSE_2018.rename_from(&COURSE, VERT);
    assert!(vert.contains("uniform mat4 modelViewMatrix, normalMatrix, projectionMatrix;"));
    let t = translate(
        &vert,
        Stage::Vertex,
        Mode::Render,
        &COURSE_2018,
        Link::default(),
    )
    .unwrap();
    assert!(
        t.text.contains("layout(location = 0) out vec3 Position;"),
        "{}",
        t.text
    );
    assert!(
        t.text.contains("layout(location = 1) out vec3 Normal;"),
        "{}",
        t.text
    );
    let frag = COURSE_2018.rename_from(&COURSE, PHONG_FRAG);
    let k = translate(
        &frag,
        Stage::Fragment,
        Mode::Kernel {
            width: 64,
            undefined: Undefined::Nan,
        },
        &COURSE_2018,
        Link::default(),
    )
    .unwrap();
    assert!(
        k.text.contains("    lightPosition = c.light.xyz;"),
        "{}",
        k.text
    );
    assert!(
        k.text.contains("    Normal = c.normal_eye.xyz;"),
        "{}",
        k.text
    );
    // The course's names are unknown in the 2018 dialect, and the message says whose they are.
    let e = translate(
        PHONG_FRAG,
        Stage::Fragment,
        Mode::Render,
        &COURSE_2018,
        Link::default(),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "4:14: uniform `light_in_eye_space` is not one the course app sets (it sets modelViewMatrix, normalMatrix, projectionMatrix, thickness, lightPosition, Ia, Id, Is, ka, kd, ks, s, diffuseRamp, specularRamp); `light_in_eye_space` is a name of the course dialect, and these files are read in the course-2018 dialect (--dialect chooses)");
}

#[test]
fn versions_and_profiles() {
    let v = |line: &str| {
        translate(
            &format!("{line}\nvoid main() {{}}\n"),
            Stage::Vertex,
            Mode::Render,
            &COURSE,
            Link::default(),
        )
    };
    assert!(v("#version 330 core").is_ok());
    assert!(v("#version 330").is_ok());
    assert_eq!(
        v("#version 300 es").unwrap_err().to_string(),
        "1:1: #version 300 es: the course's dialect is #version 330 (330 to 460 are taken)"
    );
    assert_eq!(v("#version 330 compatibility").unwrap_err().to_string(), "1:1: #version 330 compatibility: the course app's GL context is a core profile, which compiles no compatibility-profile shader: write #version 330 or #version 330 core");
    assert_eq!(v("").unwrap_err().to_string(), "1:1: no #version line: GL reads a file without one as GLSL 1.10, where global `in` and `out` variables do not exist (the course's files start with #version 330)");
}
