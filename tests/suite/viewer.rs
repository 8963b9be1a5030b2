//! The interactive viewer (`artrender view`) in a real window under Xvfb, driven by `--script`:
//! the style buttons, the trackball and its momentum, the keys, the screenshot, resizing, a
//! dropped model, and hot reload of shaders and ramps.
//!
//! Each test starts its own Xvfb (`-displayfd` picks a free display), runs the viewer on it
//! with the backend under test and checks the frames the script captured. A missing Xvfb or
//! adapter fails the test; `ARTRENDER_TEST_BACKENDS` (default `vulkan,gl`) says which
//! backends must run, as for the other GPU tests.

use crate::common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use artrender::assets::models::builtin;
use artrender::assets::ramps::{builtin_ramp, ramp_image, RampRole};
use artrender::glsl::{GlslFile, GlslSources};
use artrender::gpu::render::{FrameRequest, OutlineStyle, Renderer, Style};
use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::{BackendChoice, Gpu};
use artrender::harness::es_render::scene_named;
use artrender::reference::scene::{rgb, Scene};
use artrender::viewer::state::ViewState;
use glam::Vec3;
use image::RgbaImage;

/// One viewer at a time: two software-rendered windows on two cores would only slow each other.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The longest a scripted session may take before it is killed and the test fails.
const SESSION_LIMIT: Duration = Duration::from_secs(60);

/// A private X server, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        let mut child = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x1024x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!("cannot start Xvfb ({e}): install it (apt-get install xvfb)")
            });
        // Xvfb writes the display number it took once it accepts connections.
        let stdout = child.stdout.take().expect("piped");
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut line = String::new();
            let _ = BufReader::new(stdout).read_line(&mut line);
            let _ = tx.send(line);
        });
        let line = rx.recv_timeout(Duration::from_secs(20)).unwrap_or_default();
        let number = line.trim();
        if number.is_empty() || !number.chars().all(|c| c.is_ascii_digit()) {
            let _ = child.kill();
            panic!("Xvfb did not report a display: {line:?}");
        }
        Xvfb {
            child,
            display: format!(":{number}"),
        }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// What a scripted session left.
struct Session {
    dir: PathBuf,
    stdout: String,
    stderr: String,
}

impl Session {
    /// Removes the session's folder: only a failing test leaves its frames behind.
    fn passed(self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }

    fn image(&self, name: &str) -> RgbaImage {
        image::open(self.dir.join(name))
            .unwrap_or_else(|e| panic!("{name}: {e}\n{}", self.stderr))
            .to_rgba8()
    }
}

fn backend_name(backend: BackendChoice) -> &'static str {
    match backend {
        BackendChoice::Gl => "gl",
        _ => "vulkan",
    }
}

/// A fresh folder for one session.
fn session_dir(name: &str, backend: BackendChoice) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "artrender-viewer-{name}-{}-{}",
        backend_name(backend),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("xdg")).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(dir.join("xdg"), std::fs::Permissions::from_mode(0o700)).unwrap();
    }
    dir
}

/// Runs `artrender view` in `dir` with `script`, on its own X server, and requires exit 0.
fn run_viewer(dir: &Path, backend: BackendChoice, args: &[&str], script: &str) -> Session {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let x = Xvfb::start();
    std::fs::write(dir.join("script.txt"), script).unwrap();
    let out = std::fs::File::create(dir.join("stdout.txt")).unwrap();
    let err = std::fs::File::create(dir.join("stderr.txt")).unwrap();
    let started = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_artrender"))
        .arg("-v")
        .arg("view")
        .args(["--backend", backend_name(backend), "--script", "script.txt"])
        .args(["--screenshot-dir", "."])
        .args(args)
        .current_dir(dir)
        .env("DISPLAY", &x.display)
        // winit must take X11, where Xvfb is.
        .env_remove("WAYLAND_DISPLAY")
        .env("XDG_RUNTIME_DIR", dir.join("xdg"))
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .spawn()
        .expect("artrender starts");
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if started.elapsed() > SESSION_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            let stderr = std::fs::read_to_string(dir.join("stderr.txt")).unwrap_or_default();
            panic!(
                "the viewer ran past {SESSION_LIMIT:?} in {}:\n{stderr}",
                dir.display()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let session = Session {
        dir: dir.to_path_buf(),
        stdout: std::fs::read_to_string(dir.join("stdout.txt")).unwrap(),
        stderr: std::fs::read_to_string(dir.join("stderr.txt")).unwrap(),
    };
    eprintln!(
        "{} session: {:.1} s\n{}",
        backend_name(backend),
        started.elapsed().as_secs_f64(),
        session.stderr
    );
    assert!(
        status.success(),
        "the viewer exited with {status}:\n{}",
        session.stderr
    );
    session
}

/// The headless frame of the course scene, through `Renderer::render`.
fn headless(
    backend: BackendChoice,
    model: &str,
    style: Style,
    width: u32,
    height: u32,
) -> RgbaImage {
    headless_in(
        backend,
        model,
        style,
        None,
        &Scene::course_default(),
        (width, height),
    )
}

/// The headless frame of `model` in `scene`.
fn headless_in(
    backend: BackendChoice,
    model: &str,
    style: Style,
    outline: Option<OutlineStyle>,
    scene: &Scene,
    (width, height): (u32, u32),
) -> RgbaImage {
    let gpu = Gpu::new(backend).expect("adapter");
    let renderer = Renderer::new(&gpu, &ShaderSources::builtin()).expect("pipelines");
    let model = renderer.upload_model(&builtin(model).unwrap());
    let ramps = renderer.upload_ramps(
        &builtin_ramp(RampRole::Diffuse, "toon").unwrap(),
        &builtin_ramp(RampRole::Specular, "toon").unwrap(),
    );
    let req = FrameRequest {
        maps: None,
        style,
        outline,
        width,
        height,
        scene,
    };
    renderer.render(&model, &ramps, &req).expect("frame")
}

/// The clear colour (0.7 · 255 = 178.5, rounded either way).
fn is_background(p: &[u8]) -> bool {
    p[..3].iter().all(|c| (*c as i32 - 178).abs() <= 1)
}

fn object_pixels(img: &RgbaImage) -> Vec<[u8; 3]> {
    img.pixels()
        .filter(|p| !is_background(&p.0))
        .map(|p| [p.0[0], p.0[1], p.0[2]])
        .collect()
}

/// ka·Ia + kd·Id·d + ks·Is·s in 8 bits, for toon diffuse level d and specular level s.
fn toon_colour(d: f32, s: f32) -> [f32; 3] {
    let m = Scene::course_default().shading();
    let c = rgb(m.ka) * rgb(m.ia) + rgb(m.kd) * rgb(m.id) * d + rgb(m.ks) * rgb(m.is) * s;
    (c.min(Vec3::ONE) * 255.0).to_array()
}

fn near(p: [u8; 3], c: [f32; 3]) -> bool {
    (0..3).all(|i| (p[i] as f32 - c[i]).abs() <= 1.0)
}

/// The share of the model's pixels in each colour of `colours`.
fn shares(img: &RgbaImage, colours: &[[f32; 3]]) -> Vec<f64> {
    let pixels = object_pixels(img);
    assert!(
        pixels.len() > 50_000,
        "the model covers {} pixels",
        pixels.len()
    );
    colours
        .iter()
        .map(|c| pixels.iter().filter(|p| near(**p, *c)).count() as f64 / pixels.len() as f64)
        .collect()
}

/// The course's toon look: the three diffuse bands (76, 31, 31), (183, 73, 73), (255, 102, 102)
/// and the white specular disc on nearly all of the model, each band well represented.
fn assert_toon(img: &RgbaImage, what: &str) {
    let bands = [
        toon_colour(0.0, 0.0),
        toon_colour(152.0 / 255.0, 0.0),
        toon_colour(1.0, 0.0),
    ];
    assert!(near([76, 31, 31], bands[0]) && near([183, 73, 73], bands[1]));
    let mut colours = bands.to_vec();
    colours.push(toon_colour(1.0, 1.0));
    let s = shares(img, &colours);
    let total: f64 = s.iter().sum();
    assert!(
        total >= 0.97,
        "{what}: {:.1} % of the model in toon colours ({s:?})",
        total * 100.0
    );
    for (band, share) in bands.iter().zip(&s) {
        assert!(
            *share > 0.05,
            "{what}: band {band:?} covers {:.1} %",
            share * 100.0
        );
    }
}

/// The centre of the white specular highlight.
fn highlight(img: &RgbaImage) -> (f64, f64) {
    let (mut n, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for (x, y, p) in img.enumerate_pixels() {
        if p.0[..3] == [255, 255, 255] {
            n += 1.0;
            sx += x as f64;
            sy += y as f64;
        }
    }
    assert!(n > 100.0, "no highlight");
    (sx / n, sy / n)
}

fn check_session(backend: BackendChoice) {
    let dir = session_dir("session", backend);
    let s = run_viewer(
        &dir,
        backend,
        &[],
        "wait 3\ncapture start.png\nclick \"Artsy Shading\"\nwait 1\ncapture artsy.png\n\
         move 412 384\npress left\nmove 437 386\nmove 462 388\nmove 487 390\nmove 512 392\n\
         move 537 394\nmove 562 396\nmove 587 398\nmove 612 400\n\
         sleep 300\nrelease left\nwait 2\ncapture turned.png\nwait 2\ncapture turned-still.png\n\
         drag left 412 384 612 404 4\nwait 1\ncapture spin1.png\nwait 2\ncapture spin2.png\n\
         settle\nkey R\nwait 1\ncapture reset.png\nkey S\nwait 1\ncapture shot.png\nquit\n",
    );
    // The window draws through the headless frames' code: the first frame is theirs.
    let start = s.image("start.png");
    assert_eq!((start.width(), start.height()), (1024, 768));
    assert!(
        start == headless(backend, "sphere", Style::Phong, 1024, 768),
        "the window's first frame differs from the headless Phong frame"
    );
    let artsy = s.image("artsy.png");
    assert_toon(&artsy, "Artsy Shading");
    assert!(artsy == headless(backend, "sphere", Style::Artsy, 1024, 768));

    // A drag across the view turns the model: the frame changes and the highlight moves the
    // way of the drag; released still, it stays where it was left.
    let turned = s.image("turned.png");
    assert!(turned != artsy, "the drag changed nothing");
    let (before, after) = (highlight(&artsy), highlight(&turned));
    assert!(
        after.0 - before.0 > 20.0,
        "highlight {before:?} → {after:?}"
    );
    assert!(
        turned == s.image("turned-still.png"),
        "a still release spins"
    );
    // A flick keeps spinning, then comes to rest; R puts the view back.
    assert!(
        s.image("spin1.png") != s.image("spin2.png"),
        "no momentum after a flick"
    );
    assert!(s.image("reset.png") == artsy, "R did not reset the view");

    // S wrote a PNG of the 3D view, equal to the captured frame.
    let shots: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
        .filter(|n| n.starts_with("artrender-") && n.ends_with(".png"))
        .collect();
    assert_eq!(shots, ["artrender-0001.png"], "{}", s.stdout);
    assert!(
        s.stdout.contains("screenshot: ./artrender-0001.png"),
        "{}",
        s.stdout
    );
    assert!(s.image("artrender-0001.png") == s.image("shot.png"));
    assert!(s.image("shot.png") == artsy);
    s.passed();
}

fn check_resize_and_drop(backend: BackendChoice) {
    let dir = session_dir("resize", backend);
    std::fs::write(
        dir.join("tetra.obj"),
        "v 0 0 1\nv 0.94 0 -0.33\nv -0.47 0.82 -0.33\nv -0.47 -0.82 -0.33\n\
         f 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n",
    )
    .unwrap();
    let s = run_viewer(
        &dir,
        backend,
        &[],
        "wait 2\nresize 640 640\nwait 2\ncapture square.png\ndrop tetra.obj\nwait 2\n\
         capture dropped.png\nclick sphere\nwait 1\nclick \"tetra.obj\"\nwait 1\ncapture tetra.png\nquit\n",
    );
    // The aspect follows the window: the sphere stays round, as in a headless square frame.
    let square = s.image("square.png");
    assert_eq!((square.width(), square.height()), (640, 640));
    let (mut lo, mut hi) = ((u32::MAX, u32::MAX), (0, 0));
    for (x, y, p) in square.enumerate_pixels() {
        if !is_background(&p.0) {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
    }
    let (w, h) = (hi.0 - lo.0, hi.1 - lo.1);
    assert!(
        w.abs_diff(h) <= 2 && w > 300,
        "the sphere spans {w} x {h} pixels"
    );
    assert!(square == headless(backend, "sphere", Style::Phong, 640, 640));
    // A dropped .obj is listed and shown.
    let dropped = s.image("dropped.png");
    assert!(dropped != square, "the dropped model is not shown");
    assert!(s.image("tetra.png") == dropped);
    s.passed();
}

fn check_reload(backend: BackendChoice) {
    let dir = session_dir("reload", backend);
    let shaders = dir.join("shaders");
    ShaderSources::builtin().export(&shaders).unwrap();
    let artsy = ShaderFile::Artsy.builtin();
    let body = "return artsy_fragment(in);";
    assert!(artsy.contains(body));
    // A missing semicolon, and a shader that paints everything green.
    std::fs::write(
        dir.join("broken.wgsl"),
        artsy.replace(body, "return artsy_fragment(in)"),
    )
    .unwrap();
    std::fs::write(
        dir.join("green.wgsl"),
        artsy.replace(body, "return vec4f(0.0, 1.0, 0.0, 1.0);"),
    )
    .unwrap();
    let toon = builtin_ramp(RampRole::Diffuse, "toon").unwrap();
    ramp_image(&toon, 4).save(dir.join("ramp.png")).unwrap();
    let flat = image::RgbaImage::from_pixel(16, 1, image::Rgba([255, 255, 255, 255]));
    flat.save(dir.join("flat.png")).unwrap();
    let s = run_viewer(
        &dir,
        backend,
        &["--shaders", "shaders", "--diffuse-ramp", "ramp.png"],
        "wait 3\nclick \"Artsy Shading\"\nwait 1\nexpect-no-error\ncapture toon.png\n\
         copy flat.png ramp.png\nsleep 700\nexpect-no-error\ncapture flat.png\n\
         copy broken.wgsl shaders/artsy.wgsl\nsleep 700\nexpect-error \"artsy.wgsl:\"\n\
         wait 2\ncapture broken.png\ncopy green.wgsl shaders/artsy.wgsl\nsleep 700\n\
         expect-no-error\ncapture green.png\nquit\n",
    );
    assert_toon(&s.image("toon.png"), "the ramp file");
    // The ramp file changed on disk: every lit pixel is now the full diffuse colour.
    let full = shares(
        &s.image("flat.png"),
        &[toon_colour(1.0, 0.0), toon_colour(1.0, 1.0)],
    );
    assert!(
        full.iter().sum::<f64>() > 0.97,
        "after the ramp reload: {full:?}"
    );
    // The broken shader is reported as file:line:col: message, and the last good pipelines
    // keep drawing.
    let line = s
        .stderr
        .lines()
        .find(|l| l.contains("shader error:"))
        .unwrap_or_else(|| panic!("no shader error reported:\n{}", s.stderr));
    let at = line.split("shader error: ").nth(1).unwrap();
    let parts: Vec<&str> = at.splitn(4, ':').collect();
    assert!(
        parts.len() == 4
            && parts[0].ends_with("artsy.wgsl")
            && parts[1].parse::<u32>().is_ok()
            && parts[2].parse::<u32>().is_ok(),
        "not file:line:col: message: {line}"
    );
    assert!(s.image("broken.png") == s.image("flat.png"));
    let green = shares(&s.image("green.png"), &[[0.0, 255.0, 0.0]]);
    assert!(green[0] > 0.99, "after the shader reload: {green:?}");
    s.passed();
}

/// The course's GLSL in the window: the exported solution draws the toon bands; a broken
/// `artsy.frag` is reported at its own line while the last good pipelines keep drawing; a
/// fixed one is picked up.
fn check_glsl_reload(backend: BackendChoice) {
    let dir = session_dir("glsl", backend);
    let glsl = dir.join("glsl");
    GlslSources::solution().export(&glsl).unwrap();
    let artsy = GlslFile::ArtsyFrag.solution();
    let body = "color = vec4(c, 1.0);";
    assert!(artsy.contains(body));
    std::fs::write(
        dir.join("broken.frag"),
        artsy.replace(body, "color = vec4(c, 1.0)"),
    )
    .unwrap();
    std::fs::write(
        dir.join("green.frag"),
        artsy.replace(body, "color = vec4(0.0, 1.0, 0.0, 1.0);"),
    )
    .unwrap();
    let s = run_viewer(
        &dir,
        backend,
        &["--glsl", "glsl"],
        "wait 3\nclick \"Artsy Shading\"\nwait 1\nexpect-no-error\ncapture toon.png\n\
         copy broken.frag glsl/artsy.frag\nsleep 700\nexpect-error \"artsy.frag:\"\n\
         wait 2\ncapture broken.png\ncopy green.frag glsl/artsy.frag\nsleep 700\n\
         expect-no-error\ncapture green.png\nquit\n",
    );
    assert_toon(&s.image("toon.png"), "the GLSL solution");
    let line = artsy.lines().position(|l| l.contains(body)).unwrap() + 1;
    // naga notices the missing semicolon at the closing brace on the next line; the message
    // places it at the end of its own line.
    assert!(
        s.stderr.contains(&format!("artsy.frag:{line}:")),
        "the broken artsy.frag not reported at its line {line}:\n{}",
        s.stderr
    );
    assert!(s.image("broken.png") == s.image("toon.png"));
    let green = shares(&s.image("green.png"), &[[0.0, 255.0, 0.0]]);
    assert!(green[0] > 0.99, "after the shader reload: {green:?}");
    s.passed();
}

/// `$name::vulkan` and `$name::gl`; a backend left out of `ARTRENDER_TEST_BACKENDS` is noted
/// `--scene fall-2022`: the term's camera, lights and material, its outline inflated; the
/// frames are the headless ones of the same scene.
fn check_scene(backend: BackendChoice) {
    let dir = session_dir("scene", backend);
    let s = run_viewer(
        &dir,
        backend,
        &["--scene", "fall-2022"],
        "wait 3\nclick \"Artsy Shading\"\nclick \"Outline\"\nwait 1\ncapture scene.png\nquit\n",
    );
    let named = scene_named("fall-2022").expect("the term's scene");
    let state = ViewState::new(0, glam::Vec2::new(1024.0, 768.0)).in_scene(named);
    assert_eq!(state.outline_style, OutlineStyle::Inflated);
    let expected = headless_in(
        backend,
        "sphere",
        Style::Artsy,
        Some(OutlineStyle::Inflated),
        &state.scene(),
        (1024, 768),
    );
    assert!(
        s.image("scene.png") == expected,
        "the window's frame of Fall 2022's scene differs from the headless one"
    );
    s.passed();
}

/// `--normal-map` on a model with texture coordinates: the headless frame of the same scene
/// and maps.
fn check_normal_map(backend: BackendChoice) {
    let dir = session_dir("normal-map", backend);
    let (obj, png) = (dir.join("uv-sphere.obj"), dir.join("bumps.png"));
    std::fs::write(&obj, crate::normal_mapped::uv_sphere_obj()).unwrap();
    crate::normal_mapped::bumps().save(&png).unwrap();
    let s = run_viewer(
        &dir,
        backend,
        &[
            "--scene",
            "fall-2022",
            "--model",
            obj.to_str().unwrap(),
            "--normal-map",
            png.to_str().unwrap(),
        ],
        "wait 3\ncapture mapped.png\nquit\n",
    );
    let named = scene_named("fall-2022").expect("the term's scene");
    let scene = ViewState::new(0, glam::Vec2::new(1024.0, 768.0))
        .in_scene(named)
        .scene();
    let gpu = Gpu::new(backend).expect("adapter");
    let renderer = Renderer::new(&gpu, &ShaderSources::builtin()).expect("pipelines");
    let mesh = artrender::assets::obj::load_obj(&obj).unwrap();
    let model = renderer.upload_model(&mesh);
    let ramps = renderer.upload_ramps(
        &builtin_ramp(RampRole::Diffuse, "toon").unwrap(),
        &builtin_ramp(RampRole::Specular, "toon").unwrap(),
    );
    let maps = renderer.upload_maps(Some(&crate::normal_mapped::bumps()), None);
    let req = FrameRequest {
        style: Style::Phong,
        outline: None,
        width: 1024,
        height: 768,
        scene: &scene,
        maps: Some(&maps),
    };
    let expected = renderer.render(&model, &ramps, &req).expect("frame");
    assert!(
        s.image("mapped.png") == expected,
        "the window's normal-mapped frame differs from the headless one"
    );
    s.passed();
}

/// and passes, as in the other GPU tests.
macro_rules! window_test {
    ($name:ident, $check:path) => {
        mod $name {
            use artrender::gpu::BackendChoice;
            #[test]
            fn vulkan() {
                super::run_on(BackendChoice::Vulkan, $check);
            }
            #[test]
            fn gl() {
                super::run_on(BackendChoice::Gl, $check);
            }
        }
    };
}

fn run_on(backend: BackendChoice, check: fn(BackendChoice)) {
    if !common::required(backend) {
        eprintln!("note: {backend:?} is not in ARTRENDER_TEST_BACKENDS");
        return;
    }
    check(backend);
}

/// `--present copy`: no surface; each frame read back and put into the window over X11 (for
/// GPU hosts whose driver cannot present to Xvfb). The frames are the headless ones.
fn check_copied(backend: BackendChoice) {
    let dir = session_dir("copied", backend);
    let s = run_viewer(
        &dir,
        backend,
        &["--present", "copy"],
        "wait 3\ncapture start.png\nclick \"Artsy Shading\"\nwait 1\ncapture artsy.png\n\
         resize 640 640\nwait 2\ncapture square.png\nquit\n",
    );
    assert!(
        s.stderr.contains("frames copied into the window over X11"),
        "{}",
        s.stderr
    );
    assert!(s.image("start.png") == headless(backend, "sphere", Style::Phong, 1024, 768));
    let artsy = s.image("artsy.png");
    assert_toon(&artsy, "Artsy Shading");
    assert!(artsy == headless(backend, "sphere", Style::Artsy, 1024, 768));
    assert!(s.image("square.png") == headless(backend, "sphere", Style::Artsy, 640, 640));
    s.passed();
}

window_test!(scripted_session, super::check_session);
window_test!(copied_frames, super::check_copied);
window_test!(resize_and_drop, super::check_resize_and_drop);
window_test!(reload, super::check_reload);
window_test!(glsl_reload, super::check_glsl_reload);
window_test!(term_scene, super::check_scene);
window_test!(normal_map, super::check_normal_map);

/// `artrender view` where no window can open: one line of its own that says why, exit 2, and
/// no panic.
fn no_window(env: &[(&str, &str)], why: &str) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_artrender"));
    command
        .args(["view", "--model", "sphere"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null());
    for (k, v) in env {
        command.env(k, v);
    }
    let out = command.output().expect("artrender starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let ours: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("artrender:"))
        .collect();
    assert_eq!(ours.len(), 1, "{stderr}");
    assert!(
        ours[0].contains("cannot open a window") && ours[0].contains(why),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    // No place in winit's (or artrender's) source: a path of the build machine.
    assert!(!stderr.contains(".rs:"), "{stderr}");
}

#[test]
fn no_display_is_one_line() {
    no_window(&[], "DISPLAY");
}

/// winit panics where the X server's keyboard description cannot be loaded (as on a bare
/// host with a carried Xvfb); the viewer reports it.
#[test]
fn missing_keyboard_description_is_one_line() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let x = Xvfb::start();
    no_window(
        &[
            ("DISPLAY", &x.display),
            ("XKB_CONFIG_ROOT", "/nonexistent-xkb"),
        ],
        "X keyboard description",
    );
}
