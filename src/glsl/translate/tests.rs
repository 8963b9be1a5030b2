//! The translation step, on the course's own declarations.

use super::*;

const VERT: &str = "#version 330\n\
    layout(location = 0) in vec3 vertex;\n\
    in vec3 normal; // no location: the course app's\n\
    uniform mat4 model_view_matrix, normal_matrix, proj_matrix;\n\
    out vec3 position_in_eye_space;\n\
    out vec3 extra, normal_in_eye_space;\n\
    void main() { gl_Position = proj_matrix * model_view_matrix * vec4(vertex, 1.0); }\n";

fn vert() -> Translated {
    translate(VERT, Stage::Vertex, Mode::Render, &[]).unwrap()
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
        "layout(set = 0, binding = 0, std140) uniform ArtrenderFrame { mat4 model_view_matrix; mat4 normal_matrix; mat4 proj_matrix; float artrender_unused_thickness; };"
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
    let f = translate(frag, Stage::Fragment, Mode::Render, &t.outputs).unwrap();
    assert!(f.text.contains("layout(location = 2) in vec3 extra;"));
    assert!(f.text.contains("layout(location = 0) out vec4 color;"));
}

#[test]
fn a_combined_sampler_is_split_and_its_name_kept() {
    let frag = "#version 330\n/* ramps */ uniform sampler2D diffuse_ramp;\nuniform float s;\nout vec4 color;\nvoid main() { color = texture(diffuse_ramp, vec2(s, 0.5)); }\n";
    let t = translate(frag, Stage::Fragment, Mode::Render, &[]).unwrap();
    assert!(t.text.contains(
        "layout(set = 1, binding = 0) uniform texture2D artrender_diffuse_ramp_texture;"
    ));
    assert!(t.text.contains(
        "#define diffuse_ramp sampler2D(artrender_diffuse_ramp_texture, artrender_ramp_sampler)"
    ));
    assert!(t.text.contains("float s;"), "s goes into the Shading block");
    assert!(!t.text.contains("uniform sampler2D"));
}

#[test]
fn the_course_dialect_is_enforced_with_the_students_line() {
    let bad = |src: &str, stage: Stage| translate(src, stage, Mode::Render, &[]).unwrap_err();
    let e = bad(
        "#version 330\n\nuniform vec4 light;\nvoid main() {}\n",
        Stage::Fragment,
    );
    assert_eq!((e.line, e.column), (3, 14));
    assert!(
        e.message.contains("`light` is not one the course app sets"),
        "{e}"
    );
    let e = bad(
        "#version 330\nuniform mat3 normal_matrix;\nvoid main() {}\n",
        Stage::Vertex,
    );
    assert_eq!(e.line, 2);
    assert!(
        e.message.contains("the course app sets it as `mat4`"),
        "{e}"
    );
    let e = bad(
        "#version 330\nin vec3 n;\nout vec4 color;\nvoid main() {}\n",
        Stage::Fragment,
    );
    assert!(
        e.message
            .contains("`n` is not an output of the vertex shader"),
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
    let c = translate(frag, Stage::Fragment, Mode::Capture, &vert().outputs).unwrap();
    assert!(c.text.contains("#define main artrender_student_main"));
    assert!(c.text.contains("artrender_color = floatBitsToUint(color);"));
    assert!(
        c.text.contains("\nvec4 color;"),
        "the output becomes a plain variable"
    );
    let k = translate(frag, Stage::Fragment, Mode::Kernel { width: 64 }, &[]).unwrap();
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
