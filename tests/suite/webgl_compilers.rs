//! The WebGL2 course's GLSL against the real compilers: every fixture of `webgl_fixtures`, as the
//! term's build delivers it (`glsl::es::build`), linked with artrender's vertex shader of the
//! term, is compiled and linked by Chromium's WebGL2 (headless, ANGLE on SwiftShader: what
//! students run) and by Mesa's OpenGL ES 3.0 (llvmpipe, through EGL). artrender accepts exactly
//! the fixtures Chromium accepts, and so does Mesa but where [`MESA_ACCEPTS`] says why it takes
//! what WebGL2 refuses. Some fixtures are also drawn, by Mesa's GLES and through artrender's
//! translation, to the same picture of the course's scene.

use std::path::Path;
use std::process::Command;

use artrender::assets::resolve_model;
use artrender::glsl::es::build::course_build;
use artrender::glsl::es::{
    compile_kernels, compile_program, compile_stage, compile_vertex_kernels, VertexOutput,
};
use artrender::glsl::terms::Role;
use artrender::glsl::translate::Stage;
use artrender::harness::diagnose::diagnostic_ramps;
use artrender::harness::es_render::{course_scene, draw};
use artrender::reference::lights::{Light, LightKind};
use artrender::reference::ramp::Ramp;

use crate::glsl_gl::{compare, Api, Gl, SIZE};
use crate::webgl_fixtures::{Expect, Fixture, FIXTURES};

/// Fixtures Mesa's GLES compiles and WebGL2 refuses, and why. WebGL2 is the rule, as students
/// run it; the test also holds Mesa to these, so the list stays true.
const MESA_ACCEPTS: &[(&str, &str)] = &[
    (
        "texture2D",
        "Mesa takes GLSL ES 1.00's texture2D at #version 300 es; ANGLE, as the specification, does not",
    ),
    (
        "a block comment before #version, kept by Spring 2022's build",
        "GLSL ES allows comments before #version; WebGL2 wants it on the first line",
    ),
];

/// A fixture's two stages as the browser receives them.
fn built(f: &Fixture) -> (String, String) {
    let build = f.term().build;
    (
        course_build(&f.vertex(), build),
        course_build(&f.fragment(), build),
    )
}

/// `text` as a JavaScript string literal.
fn js_string(text: &str) -> String {
    serde_json::to_string(text).expect("a string")
}

/// Each fixture's verdict in Chromium's WebGL2: `None` where it compiles and links, else the
/// log. One page compiles them all.
fn chromium_verdicts(dir: &Path) -> Vec<Option<String>> {
    let pairs: Vec<String> = FIXTURES
        .iter()
        .map(|f| {
            let (vert, frag) = built(f);
            format!("[{}, {}]", js_string(&vert), js_string(&frag))
        })
        .collect();
    let page = format!(
        r#"<!doctype html><html><body><pre id="out">no result</pre><script>
const pairs = [{}];
// In one context, the fixture with a global `const vec3` beside a local array made the next
// fixture's compile fail with an empty log (Chromium 156, ANGLE on SwiftShader): a refusal
// with no log is tried again in a new context.
const fresh = () => document.createElement('canvas').getContext('webgl2');
const verdictIn = (gl, vs, fs) => {{
  const program = gl.createProgram();
  const shaders = [];
  const verdict = (() => {{
    for (const [kind, source] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {{
      const s = gl.createShader(kind);
      shaders.push(s);
      gl.shaderSource(s, source);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) return 'compile: ' + gl.getShaderInfoLog(s);
      gl.attachShader(program, s);
    }}
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) return 'link: ' + gl.getProgramInfoLog(program);
    return null;
  }})();
  for (const s of shaders) gl.deleteShader(s);
  gl.deleteProgram(program);
  return verdict;
}};
let gl = fresh();
const results = pairs.map(([vs, fs]) => {{
  if (!gl) return 'no WebGL2';
  let v = verdictIn(gl, vs, fs);
  if (v === 'compile: ' || v === 'link: ') {{
    gl = fresh();
    if (!gl) return 'no WebGL2';
    v = verdictIn(gl, vs, fs);
  }}
  return v;
}});
document.getElementById('out').textContent = encodeURIComponent(JSON.stringify(results));
</script></body></html>"#,
        pairs.join(",\n")
    );
    let file = dir.join("fixtures.html");
    let _ = std::fs::remove_dir_all(dir.join("profile"));
    std::fs::write(&file, page).expect("the page written");
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "chromium".into());
    let out = Command::new(&chromium)
        .args([
            "--headless=new",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--no-sandbox",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            &format!("--user-data-dir={}", dir.join("profile").display()),
            "--dump-dom",
            &format!("file://{}", file.display()),
        ])
        .output()
        .unwrap_or_else(|e| panic!("cannot start {chromium} (apt-get install chromium): {e}"));
    let dom = String::from_utf8_lossy(&out.stdout);
    let encoded = dom
        .split("<pre id=\"out\">")
        .nth(1)
        .and_then(|rest| rest.split("</pre>").next())
        .unwrap_or_else(|| panic!("no result in Chromium's page: {dom}"));
    let json = percent_decode(encoded);
    serde_json::from_str(&json).unwrap_or_else(|e| panic!("Chromium's results {json:?}: {e}"))
}

/// `%XX` escapes decoded (what `encodeURIComponent` writes).
fn percent_decode(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut k = 0;
    while k < b.len() {
        if b[k] == b'%' && k + 2 < b.len() {
            if let Ok(v) = u8::from_str_radix(&text[k + 1..k + 3], 16) {
                out.push(v);
                k += 3;
                continue;
            }
        }
        out.push(b[k]);
        k += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[test]
fn chromium_mesa_and_artrender_accept_the_same_fixtures() {
    let dir = std::env::temp_dir().join(format!("artrender-webgl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    // Chromium's GPU process may not start in time on a loaded machine: the page again.
    let mut chromium = chromium_verdicts(&dir);
    for _ in 0..2 {
        if chromium.iter().all(|v| v.as_deref() != Some("no WebGL2")) {
            break;
        }
        chromium = chromium_verdicts(&dir);
    }
    assert_eq!(chromium.len(), FIXTURES.len());
    assert!(
        chromium.iter().all(|v| v.as_deref() != Some("no WebGL2")),
        "Chromium has no WebGL2 here"
    );
    let gles = Gl::with(Api::Es30);
    let mut disagreements = Vec::new();
    for (f, browser) in FIXTURES.iter().zip(&chromium) {
        let (vert, frag) = built(f);
        let mesa = gles.program(f.name, &vert, &frag).err();
        let ours = if f.is_vertex() {
            let text = f.text();
            compile_stage(f.term(), (f.file, f.file, &text), Stage::Vertex)
                .and_then(|_| {
                    let output = if f.is_normal_mapping() {
                        VertexOutput::Tangent
                    } else {
                        VertexOutput::Position
                    };
                    compile_vertex_kernels(f.term(), (f.file, f.file, &text), 256, output)
                })
                .err()
        } else {
            compile_kernels(f.term(), f.file, f.file, &f.text(), 256).err()
        };
        let refused = matches!(f.expect, Expect::Refused(_));
        let line = format!(
            "{}: expected {}; Chromium {}; Mesa {}; artrender {}",
            f.name,
            if refused { "refused" } else { "accepted" },
            browser.as_deref().unwrap_or("accepts"),
            mesa.as_deref().unwrap_or("accepts"),
            ours.as_ref()
                .map_or("accepts".to_string(), |e| e.to_string()),
        );
        let mesa_refuses = refused && !MESA_ACCEPTS.iter().any(|(n, _)| *n == f.name);
        if browser.is_some() != refused
            || ours.is_some() != refused
            || mesa.is_some() != mesa_refuses
        {
            disagreements.push(line);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        disagreements.is_empty(),
        "{} of {} fixtures:\n{}",
        disagreements.len(),
        FIXTURES.len(),
        disagreements.join("\n")
    );
}

/// Draws the sphere with `program` (linked from the fixture's stages) over the term's scene in
/// Mesa's GLES, as GopherGfx draws it (depth test, back faces culled), the ramps on units 0 and
/// 1; RGBA8, top row first.
fn gles_draw(gl: &Gl, program: glow::Program, f: &Fixture, ramps: [&Ramp; 2]) -> Vec<u8> {
    use glow::HasContext;
    let g = gl.current();
    let term = f.term();
    let mesh = resolve_model("sphere").expect("the sphere");
    let (w, h) = SIZE;
    let scene = course_scene(&term.scene.expect("the term's scene"), w as f32 / h as f32);
    let name = |role: Role| {
        let vert = f.file.replace(".frag", ".vert");
        term.name_in(f.file, role)
            .or_else(|| term.name_in(&vert, role))
            .expect("a name")
    };
    let u = &scene.uniforms;
    // SAFETY: plain GL calls on the current context, with objects it created and slices that
    // outlive each call.
    unsafe {
        let fbo = g.create_framebuffer().unwrap();
        g.bind_framebuffer(glow::FRAMEBUFFER, Some(fbo));
        for (format, attachment) in [
            (glow::RGBA8, glow::COLOR_ATTACHMENT0),
            (glow::DEPTH_COMPONENT32F, glow::DEPTH_ATTACHMENT),
        ] {
            let rb = g.create_renderbuffer().unwrap();
            g.bind_renderbuffer(glow::RENDERBUFFER, Some(rb));
            g.renderbuffer_storage(glow::RENDERBUFFER, format, w as i32, h as i32);
            g.framebuffer_renderbuffer(glow::FRAMEBUFFER, attachment, glow::RENDERBUFFER, Some(rb));
        }
        assert_eq!(
            g.check_framebuffer_status(glow::FRAMEBUFFER),
            glow::FRAMEBUFFER_COMPLETE
        );
        let vao = g.create_vertex_array().unwrap();
        g.bind_vertex_array(Some(vao));
        let n = mesh.positions.len();
        let colours = vec![[1.0f32; 4]; n];
        let attributes: [(Role, &[u8], i32); 3] = [
            (
                Role::PositionAttribute,
                bytemuck::cast_slice(&mesh.positions),
                3,
            ),
            (
                Role::NormalAttribute,
                bytemuck::cast_slice(&mesh.normals),
                3,
            ),
            (Role::ColourAttribute, bytemuck::cast_slice(&colours), 4),
        ];
        for (role, data, size) in attributes {
            let Some(at) = g.get_attrib_location(program, name(role)) else {
                continue;
            };
            let vbo = g.create_buffer().unwrap();
            g.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            g.buffer_data_u8_slice(glow::ARRAY_BUFFER, data, glow::STATIC_DRAW);
            g.enable_vertex_attrib_array(at);
            g.vertex_attrib_pointer_f32(at, size, glow::FLOAT, false, size * 4, 0);
        }
        let ibo = g.create_buffer().unwrap();
        g.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(ibo));
        g.buffer_data_u8_slice(
            glow::ELEMENT_ARRAY_BUFFER,
            bytemuck::cast_slice(mesh.triangles.as_slice()),
            glow::STATIC_DRAW,
        );
        for (unit, ramp) in ramps.iter().enumerate() {
            let tex = g.create_texture().unwrap();
            g.active_texture(glow::TEXTURE0 + unit as u32);
            g.bind_texture(glow::TEXTURE_2D, Some(tex));
            g.tex_image_2d(
                glow::TEXTURE_2D,
                0,
                glow::RGBA8 as i32,
                ramp.texels.len() as i32,
                1,
                0,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelUnpackData::Slice(Some(bytemuck::cast_slice(&ramp.texels))),
            );
            for (p, v) in [
                (glow::TEXTURE_MIN_FILTER, glow::LINEAR),
                (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
                (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
                (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
            ] {
                g.tex_parameter_i32(glow::TEXTURE_2D, p, v as i32);
            }
        }
        g.use_program(Some(program));
        let at = |role: Role| g.get_uniform_location(program, name(role));
        for (role, m) in [
            (Role::ModelMatrix, scene.model),
            (Role::ViewMatrix, scene.view),
            (Role::ProjectionMatrix, scene.projection),
            (Role::NormalMatrix, scene.normal),
        ] {
            g.uniform_matrix_4_f32_slice(at(role).as_ref(), false, &m.to_cols_array());
        }
        let m = &u.material;
        for (role, v) in [
            (Role::AmbientReflectance, m.ambient),
            (Role::DiffuseReflectance, m.diffuse),
            (Role::SpecularReflectance, m.specular),
            (Role::EyePosition, u.eye_position),
        ] {
            g.uniform_3_f32(at(role).as_ref(), v[0], v[1], v[2]);
        }
        g.uniform_1_f32(at(Role::Shininess).as_ref(), m.shininess);
        g.uniform_1_i32(at(Role::LightCount).as_ref(), u.count as i32);
        let lights = &u.lights[..u.count];
        let types: Vec<i32> = lights
            .iter()
            .map(|l| i32::from(l.kind == LightKind::Directional))
            .collect();
        g.uniform_1_i32_slice(at(Role::LightTypes).as_ref(), &types);
        for (role, of) in [
            (
                Role::LightPositions,
                (|l: &Light| l.position) as fn(&Light) -> [f32; 3],
            ),
            (Role::LightAmbient, |l: &Light| l.ambient),
            (Role::LightDiffuse, |l: &Light| l.diffuse),
            (Role::LightSpecular, |l: &Light| l.specular),
        ] {
            let values: Vec<f32> = lights.iter().flat_map(of).collect();
            g.uniform_3_f32_slice(at(role).as_ref(), &values);
        }
        for (unit, role) in [(0, Role::DiffuseRamp), (1, Role::SpecularRamp)] {
            if let Some(name) = term.name_in(f.file, role) {
                g.uniform_1_i32(g.get_uniform_location(program, name).as_ref(), unit);
            }
        }
        g.viewport(0, 0, w as i32, h as i32);
        g.clear_color(0.7, 0.7, 0.7, 1.0);
        g.clear_depth_f32(1.0);
        g.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
        g.enable(glow::DEPTH_TEST);
        g.depth_func(glow::LESS);
        g.enable(glow::CULL_FACE);
        g.cull_face(glow::BACK);
        g.front_face(glow::CCW);
        g.draw_elements(
            glow::TRIANGLES,
            mesh.triangles.len() as i32 * 3,
            glow::UNSIGNED_INT,
            0,
        );
        let mut pixels = vec![0u8; (w * h * 4) as usize];
        g.read_pixels(
            0,
            0,
            w as i32,
            h as i32,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelPackData::Slice(Some(&mut pixels)),
        );
        assert_eq!(g.get_error(), glow::NO_ERROR);
        // GL's rows run bottom up.
        let row = (w * 4) as usize;
        pixels.chunks(row).rev().flatten().copied().collect()
    }
}

/// The fixtures drawn in both: Spring 2022's Phong and toon, in several styles, and a slip.
const DRAWN: &[&str] = &[
    "the solution",
    "the toon solution",
    "the half vector",
    "a helper function per light",
    "the point light's vector for both types",
];

/// The sphere, drawn with the fixtures' stages by Mesa's GLES from their text and by artrender
/// through the translation on `gpu`, is the same picture within `glsl_gl::compare`'s
/// tolerance (derived there): the translation means what a GLSL ES compiler means.
fn gles_and_translation_draw_the_same(gpu: &artrender::gpu::Gpu) {
    let gles = Gl::with(Api::Es30);
    let (d, s) = diagnostic_ramps();
    let mesh = resolve_model("sphere").expect("the sphere");
    for name in DRAWN {
        let f = FIXTURES
            .iter()
            .find(|f| f.name == *name)
            .expect("a fixture");
        let term = f.term();
        // At highp: Mesa's GLES evaluates `mediump` in 16 bits on llvmpipe (GLSL ES lets it:
        // a relative precision of 2^-10), which pow(x, 50) makes two steps of 1/255 apart;
        // artrender evaluates every float in 32 bits, as WebGL2 does on desktop GPUs.
        let (vert, frag) = built(f);
        let (vert, frag) = (
            vert.replace("mediump", "highp"),
            frag.replace("mediump", "highp"),
        );
        let program = gles.program(f.name, &vert, &frag).expect("GLES links it");
        let theirs = gles_draw(&gles, program, f, [&d, &s]);
        let vert_file = f.file.replace(".frag", ".vert");
        let es = compile_program(
            term,
            (&vert_file, &vert_file, &f.vertex()),
            (f.file, f.file, &f.text()),
        )
        .unwrap_or_else(|e| panic!("{}: {e}", f.name));
        let scene = course_scene(&term.scene.expect("a scene"), SIZE.0 as f32 / SIZE.1 as f32);
        let ours = draw(
            gpu,
            &es,
            &mesh,
            &scene,
            (&d, &s),
            SIZE,
            [0.7, 0.7, 0.7, 1.0],
        )
        .unwrap_or_else(|e| panic!("{}: {e}", f.name));
        let background = [179, 179, 179, 255];
        let (compared, one_step, outline) =
            compare(&theirs, &ours, background).unwrap_or_else(|e| panic!("{}: {e}", f.name));
        // The sphere covers a good part of the picture: the comparison is of something.
        assert!(
            theirs.chunks(4).filter(|p| *p != background).count() > 2000,
            "{}: the sphere is not in GLES's picture",
            f.name
        );
        assert!(
            compared > 0 && one_step + outline < compared / 10,
            "{}: {one_step} one step apart, {outline} at the outline",
            f.name
        );
    }
}

crate::gpu_test!(
    gles_and_the_translation_draw_the_same_sphere,
    super::gles_and_translation_draw_the_same
);
