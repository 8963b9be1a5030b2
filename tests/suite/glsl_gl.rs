//! The course's GLSL against a real GL compiler: Mesa's (llvmpipe), through EGL with no window
//! (the surfaceless platform), in a desktop GL 3.3 core context as the course app makes.
//!
//! - Every construct of `glsl_fixtures` that artrender accepts, GL compiles and links; every one
//!   artrender refuses, GL refuses too (the fixtures' exact verdicts are `tests/suite/glsl.rs`'s).
//! - The sphere drawn by GL from the course's files and drawn by artrender through the
//!   translation are the same picture, within the tolerance derived at [`compare`]: the
//!   translation means what GL means, checked against a GL driver and not only against naga.

use crate::common;
use crate::glsl_fixtures;
use crate::gpu_test;

use std::path::Path;

use artrender::assets::ramps::{resolve_ramp, RampRole};
use artrender::assets::resolve_model;
use artrender::glsl::dialect::{Dialect, Meaning, COURSE, COURSE_2018};
use artrender::glsl::GlslSources;
use artrender::gpu::program::ShaderSet;
use artrender::gpu::render::{FrameRequest, Renderer, Style};
use artrender::gpu::Gpu;
use artrender::reference::ramp::Ramp;
use artrender::reference::scene::Scene;
use glow::HasContext;
use khronos_egl as egl;

use glsl_fixtures::FIXTURES;

/// `EGL_PLATFORM_SURFACELESS_MESA` (EGL_MESA_platform_surfaceless): a display with no window
/// system, whose contexts draw only into framebuffer objects.
const PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;

/// The API of a context.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Api {
    /// Desktop GL 3.3 core, as the C++ course's app makes.
    Core33,
    /// OpenGL ES 3.0, whose shaders are GLSL ES 3.00 as WebGL2's.
    Es30,
}

/// A current GL context on this thread.
pub(crate) struct Gl {
    gl: glow::Context,
    egl: egl::DynamicInstance<egl::EGL1_5>,
    display: egl::Display,
    context: egl::Context,
}

impl Gl {
    fn new() -> Gl {
        Gl::with(Api::Core33)
    }

    /// A context of `api`.
    pub(crate) fn with(api: Api) -> Gl {
        // SAFETY: libEGL is the system's EGL, which implements the EGL 1.5 API it reports.
        let egl = unsafe { egl::DynamicInstance::<egl::EGL1_5>::load_required() }
            .expect("libEGL.so.1 (install libegl-mesa0)");
        // SAFETY: the surfaceless platform takes no native display.
        let display = unsafe {
            egl.get_platform_display(
                PLATFORM_SURFACELESS_MESA,
                egl::DEFAULT_DISPLAY,
                &[egl::ATTRIB_NONE],
            )
        }
        .expect("an EGL surfaceless display (Mesa's EGL)");
        egl.initialize(display).expect("EGL initialises");
        let (bind, bit) = match api {
            Api::Core33 => (egl::OPENGL_API, egl::OPENGL_BIT),
            Api::Es30 => (egl::OPENGL_ES_API, egl::OPENGL_ES3_BIT),
        };
        egl.bind_api(bind).expect("the API through EGL");
        let config = egl
            .choose_first_config(
                display,
                // EGL's default surface type is a window, which a surfaceless display has not.
                &[
                    egl::RENDERABLE_TYPE,
                    bit,
                    egl::SURFACE_TYPE,
                    egl::PBUFFER_BIT,
                    egl::NONE,
                ],
            )
            .expect("EGL configs")
            .expect("a config of the API");
        let attributes: &[egl::Int] = match api {
            Api::Core33 => &[
                egl::CONTEXT_MAJOR_VERSION,
                3,
                egl::CONTEXT_MINOR_VERSION,
                3,
                egl::CONTEXT_OPENGL_PROFILE_MASK,
                egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
                egl::NONE,
            ],
            Api::Es30 => &[
                egl::CONTEXT_MAJOR_VERSION,
                3,
                egl::CONTEXT_MINOR_VERSION,
                0,
                egl::NONE,
            ],
        };
        let context = egl
            .create_context(display, config, None, attributes)
            .expect("a context of the API");
        egl.make_current(display, None, None, Some(context))
            .expect("a current context without a surface (EGL_KHR_surfaceless_context)");
        // SAFETY: the context is current on this thread; the loader returns its functions.
        let gl = unsafe {
            glow::Context::from_loader_function(|name| {
                egl.get_proc_address(name)
                    .map_or(std::ptr::null(), |f| f as *const _)
            })
        };
        Gl {
            gl,
            egl,
            display,
            context,
        }
    }

    /// The context, current again: wgpu's GL backend, in the same process, makes its own
    /// context current on this thread while it works and none after.
    pub(crate) fn current(&self) -> &glow::Context {
        self.egl
            .make_current(self.display, None, None, Some(self.context))
            .expect("the context made current again");
        &self.gl
    }

    /// Compiles and links `vert` and `frag` (`name` for messages); GL's log where it refuses.
    pub(crate) fn program(
        &self,
        name: &str,
        vert: &str,
        frag: &str,
    ) -> Result<glow::Program, String> {
        let gl = self.current();
        // SAFETY: plain GL calls on the current context, with objects it created.
        unsafe {
            let program = gl.create_program()?;
            for (kind, source) in [(glow::VERTEX_SHADER, vert), (glow::FRAGMENT_SHADER, frag)] {
                let shader = gl.create_shader(kind)?;
                gl.shader_source(shader, source);
                gl.compile_shader(shader);
                if !gl.get_shader_compile_status(shader) {
                    return Err(format!("{name}: {}", gl.get_shader_info_log(shader)));
                }
                gl.attach_shader(program, shader);
            }
            gl.link_program(program);
            if !gl.get_program_link_status(program) {
                return Err(format!("{name} link: {}", gl.get_program_info_log(program)));
            }
            Ok(program)
        }
    }
}

/// The course app's three programs of the six files in `dir`; GL's first refusal.
fn link_all(gl: &Gl, dir: &Path) -> Result<Vec<glow::Program>, String> {
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    ["phong", "artsy", "outline"]
        .iter()
        .map(|p| gl.program(p, &read(&format!("{p}.vert")), &read(&format!("{p}.frag"))))
        .collect()
}

#[test]
fn gl_accepts_exactly_the_constructs_artrender_accepts() {
    let gl = Gl::new();
    let root = common::cli::temp_dir("glsl-gl-fixtures");
    for dialect in [&COURSE, &COURSE_2018] {
        let dir = root.join(dialect.name);
        GlslSources::solution_in(dialect).export(&dir).unwrap();
        link_all(&gl, &dir).unwrap_or_else(|e| panic!("{}: {e}", dialect.name));
    }
    let mut disagreements = Vec::new();
    for fixture in FIXTURES {
        let dir = fixture.write(&root);
        let ours = GlslSources::from_dir(&dir).and_then(|s| s.check());
        let theirs = link_all(&gl, &dir);
        assert_eq!(
            ours.is_ok(),
            fixture.accepted(),
            "{}: artrender says {ours:?}",
            fixture.name
        );
        if ours.is_ok() != theirs.is_ok() {
            disagreements.push(format!(
                "{}: artrender {}, GL {}",
                fixture.name,
                ours.map_or_else(|e| format!("refuses ({e})"), |()| "accepts".into()),
                theirs.map_or_else(|e| format!("refuses ({})", e.trim()), |_| "accepts".into())
            ));
        }
    }
    assert!(disagreements.is_empty(), "{disagreements:#?}");
}

/// The size of the pictures compared.
pub(crate) const SIZE: (u32, u32) = (160, 120);

/// Draws the sphere with `program` (the course app's state: depth test, back faces culled,
/// counter-clockwise front faces) into an RGBA8 framebuffer, read back top row first.
fn gl_draw(gl: &Gl, program: glow::Program, dialect: &Dialect, ramps: &[Ramp; 2]) -> Vec<u8> {
    let g = gl.current();
    let mesh = resolve_model("sphere").unwrap();
    let scene = Scene::course_default();
    let (w, h) = SIZE;
    let t = scene.transforms(w as f32 / h as f32);
    let shading = scene.shading();
    let name = |m: Meaning| dialect.name_of(m);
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
        for (location, data) in [(0, &mesh.positions), (1, &mesh.normals)] {
            let vbo = g.create_buffer().unwrap();
            g.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            g.buffer_data_u8_slice(
                glow::ARRAY_BUFFER,
                bytemuck::cast_slice(data.as_slice()),
                glow::STATIC_DRAW,
            );
            g.enable_vertex_attrib_array(location);
            g.vertex_attrib_pointer_f32(location, 3, glow::FLOAT, false, 12, 0);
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
        let at = |m: Meaning| g.get_uniform_location(program, name(m));
        for (m, mat) in [
            (Meaning::ModelViewMatrix, t.model_view),
            (Meaning::NormalMatrix, t.normal_matrix),
            (Meaning::ProjectionMatrix, t.proj),
        ] {
            g.uniform_matrix_4_f32_slice(at(m).as_ref(), false, &mat.to_cols_array());
        }
        let l = shading.light_in_eye_space;
        g.uniform_3_f32(at(Meaning::Light).as_ref(), l[0], l[1], l[2]);
        for (m, v) in [
            (Meaning::AmbientLight, shading.ia),
            (Meaning::DiffuseLight, shading.id),
            (Meaning::SpecularLight, shading.is),
            (Meaning::Ambient, shading.ka),
            (Meaning::Diffuse, shading.kd),
            (Meaning::Specular, shading.ks),
        ] {
            g.uniform_4_f32(at(m).as_ref(), v[0], v[1], v[2], v[3]);
        }
        g.uniform_1_f32(at(Meaning::Shininess).as_ref(), shading.shininess);
        g.uniform_1_i32(at(Meaning::DiffuseRamp).as_ref(), 0);
        g.uniform_1_i32(at(Meaning::SpecularRamp).as_ref(), 1);
        g.viewport(0, 0, w as i32, h as i32);
        let c = scene.clear_color;
        g.clear_color(c[0], c[1], c[2], c[3]);
        g.clear_depth_f64(1.0);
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

/// The same frame through artrender's translation on `gpu`.
fn translated_draw(gpu: &Gpu, dir: &Path, style: Style, ramps: &[Ramp; 2]) -> Vec<u8> {
    let sources = GlslSources::from_dir(dir).unwrap();
    let renderer = Renderer::from_set(gpu, &ShaderSet::Glsl(sources.compile().unwrap())).unwrap();
    let model = renderer.upload_model(&resolve_model("sphere").unwrap());
    let gpu_ramps = renderer.upload_ramps(&ramps[0], &ramps[1]);
    let scene = Scene::course_default();
    renderer
        .render(
            &model,
            &gpu_ramps,
            &FrameRequest {
                maps: None,
                style,
                outline: None,
                width: SIZE.0,
                height: SIZE.1,
                scene: &scene,
            },
        )
        .unwrap()
        .into_raw()
}

/// Compares two RGBA8 pictures of the sphere on the clear colour `background`, by the tolerance
/// `harness::es_frames` derives: both draw the same triangles with the same f32 maths on
/// llvmpipe, through two compilers (Mesa's of the student's text; naga's of the translation,
/// then the driver's), which may order or fuse the operations differently. Returns (pixels
/// compared, pixels one step apart, outline pixels that differ in coverage), or the first pixel
/// out of tolerance.
pub(crate) fn compare(
    a: &[u8],
    b: &[u8],
    background: [u8; 4],
) -> Result<(usize, usize, usize), String> {
    let c = artrender::harness::es_frames::compare_frames(a, b, SIZE, background);
    match c.first {
        Some(first) => Err(first),
        None => Ok((c.compared as usize, c.one_step as usize, c.outline as usize)),
    }
}

/// The sphere, Phong and artsy, drawn by GL from the files of `fixture` and by artrender
/// through the translation on `gpu`, in both dialects.
fn pictures_agree(gpu: &Gpu) {
    let gl = Gl::new();
    let ramps = [
        resolve_ramp(RampRole::Diffuse, "toon").unwrap(),
        resolve_ramp(RampRole::Specular, "toon").unwrap(),
    ];
    let root = common::cli::temp_dir(&format!("glsl-gl-pictures-{}", common_slug(gpu)));
    // The solution in both dialects, the artsy shader written with texture2D, and the Phong
    // files with GLSL 1.20's `varying`.
    let texture2d = FIXTURES.iter().find(|f| f.name == "texture2D").unwrap();
    let mut cases = Vec::new();
    for dialect in [&COURSE, &COURSE_2018] {
        let dir = root.join(dialect.name);
        GlslSources::solution_in(dialect).export(&dir).unwrap();
        cases.push((dialect, dir));
    }
    cases.push((&COURSE, texture2d.write(&root)));
    let varying = FIXTURES.iter().find(|f| f.name == "varying").unwrap();
    cases.push((&COURSE, varying.write(&root)));
    for (dialect, dir) in &cases {
        let programs = link_all(&gl, dir).unwrap();
        for (style, program) in [(Style::Phong, programs[0]), (Style::Artsy, programs[1])] {
            let ours = gl_draw(&gl, program, dialect, &ramps);
            let theirs = translated_draw(gpu, dir, style, &ramps);
            // The corner is background in both (the sphere sits in the middle of the view).
            let background = [ours[0], ours[1], ours[2], ours[3]];
            assert_eq!(background, [theirs[0], theirs[1], theirs[2], theirs[3]]);
            let (compared, one_step, outline) = compare(&ours, &theirs, background)
                .unwrap_or_else(|e| panic!("{} {style:?}: {e}", dir.display()));
            let sphere = ours.chunks(4).filter(|p| *p != background).count();
            eprintln!(
                "{} {style:?}: {compared} pixels compared ({sphere} on the sphere), {one_step} one step apart, {outline} outline pixels covered in one only",
                dir.display()
            );
            let total = (SIZE.0 * SIZE.1) as usize;
            assert!(
                sphere > total / 10 && sphere < total / 2,
                "the sphere is drawn: {sphere} pixels"
            );
        }
    }
    // The comparison can fail: the diffuse term without its clamp (a wrong variant of
    // tests/suite/glsl.rs) drawn through the translation, against GL's drawing of the solution.
    let (_, dir) = &cases[0];
    let wrong = root.join("unclamped");
    GlslSources::solution().export(&wrong).unwrap();
    common::cli::edit_file(
        &wrong,
        "phong.frag",
        "float diffuse = max(dot(n, l), 0.0);",
        "float diffuse = abs(dot(n, l));",
    );
    let programs = link_all(&gl, dir).unwrap();
    let ours = gl_draw(&gl, programs[0], &COURSE, &ramps);
    let theirs = translated_draw(gpu, &wrong, Style::Phong, &ramps);
    let background = [ours[0], ours[1], ours[2], ours[3]];
    let e = compare(&ours, &theirs, background).unwrap_err();
    eprintln!("the wrong variant: {e}");
}

fn common_slug(gpu: &Gpu) -> String {
    artrender::gpu::slug(&gpu.info)
}

gpu_test!(
    the_sphere_drawn_by_gl_matches_the_translation,
    super::pictures_agree
);
