//! `artrender verify`: the whole suite on one adapter, with a summary and a report.
//!
//! The checks, in order: the shading kernel on random samples, the real fragment stages per
//! pixel, and edge classification from the kernel and the real outline vertex stage, each a
//! seeded property (the same seed gives the same cases). After every check the report is
//! written again, marked incomplete until the last one is done, so an interrupted run can never
//! be mistaken for a complete one.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use serde_json::{json, Value};

use crate::checks::{CASE_SCALES, GLSL_SHADING_BATCH};
use crate::error::{Error, Result};
use crate::glsl::kernel::GlslKernel;
use crate::gpu::program::ShaderSet;
use crate::gpu::render::Renderer;
use crate::gpu::{slug, Gpu};
use crate::harness::capture::Capture;
use crate::harness::diagnose::FileDiagnosis;
use crate::harness::failures;
use crate::harness::kernels::Kernels;
use crate::harness::properties::{
    edge_property, fragment_property, shading_property, Models, PropertyConfig, PropertyFailure,
    ShadingRunner,
};
use crate::reference::mesh::Mesh;
use crate::report::write_report;
pub use crate::summary::{CheckSummary, ShaderFiles, StoppedFile, Summary};

/// What to verify and how much.
#[derive(Clone, Debug)]
pub struct VerifyOptions {
    /// The scale of the run: proptest cases per property (see [`CASE_SCALES`]).
    pub cases: u32,
    /// The seed of every property.
    pub seed: u64,
    /// The models (name, mesh) the camera properties use.
    pub models: Vec<(String, Mesh)>,
    /// The models (name, mesh) whole frames are checked on.
    pub frame_models: Vec<(String, Mesh)>,
    /// The shaders under test: artrender's WGSL interface, or the course's GLSL.
    pub shaders: ShaderSet,
    /// A description of where the shaders came from.
    pub shader_origin: String,
    /// The report folder.
    pub report: PathBuf,
    /// Whether to draw progress on the terminal.
    pub progress: bool,
}

/// The largest share of a frame's pixels that may be ambiguous (within the sub-pixel precision
/// of an edge, or where depths or silhouette decisions could go either way).
pub const MAX_AMBIGUOUS_FRAME_SHARE: f64 = 0.01;

/// The size of the frames `frames` checks.
pub const FRAME_SIZE: (u32, u32) = (256, 192);

/// Models with more triangles than this are checked at [`LARGE_FRAME_SIZE`], with a tenth of the
/// views: at 256 × 192 their triangles are smaller than a pixel, so nearly every pixel lies
/// within the sub-pixel precision of an edge and the frame would be mostly ambiguous.
pub const LARGE_MODEL_TRIANGLES: usize = 50_000;

/// The size of the frames of large models.
pub const LARGE_FRAME_SIZE: (u32, u32) = (1024, 768);

/// (views per model, frame size) for a model of `triangles` triangles.
fn frame_plan(cases: u32, triangles: usize) -> (usize, (u32, u32)) {
    let views = (cases / 10).max(1) as usize;
    if triangles > LARGE_MODEL_TRIANGLES {
        ((views / 10).max(1), LARGE_FRAME_SIZE)
    } else {
        (views, FRAME_SIZE)
    }
}

/// The largest share of ambiguous silhouette decisions a run may have and still pass.
pub const MAX_AMBIGUOUS_EDGE_SHARE: f64 = 0.01;

struct Progress {
    enabled: bool,
}

impl Progress {
    fn callback(
        &self,
        index: usize,
        total: usize,
        name: &str,
        cases: u32,
    ) -> Option<crate::harness::properties::Progress> {
        if !self.enabled {
            return None;
        }
        let name = name.to_string();
        Some(Arc::new(move |done: u32| {
            let width = 30;
            let filled = (done as usize * width) / cases.max(1) as usize;
            eprint!(
                "\r[{}/{}] {:<16} [{}{}] {}/{}",
                index + 1,
                total,
                name,
                "#".repeat(filled),
                " ".repeat(width - filled.min(width)),
                done,
                cases
            );
            let _ = std::io::stderr().flush();
        }))
    }

    fn done(&self, index: usize, total: usize, c: &CheckSummary) {
        let verdict = if c.failures == 0 { "ok" } else { "FAILED" };
        let line = format!(
            "[{}/{}] {:<16} {:>29} checked, {} ambiguous, {:.1} s: {verdict}",
            index + 1,
            total,
            c.name,
            crate::summary::counted(c.checked, &c.unit),
            c.ambiguous,
            c.seconds
        );
        if self.enabled {
            eprintln!("\r{line}{}", " ".repeat(20));
        } else {
            eprintln!("{line}");
        }
    }
}

fn outcome(
    name: &str,
    unit: &str,
    start: Instant,
    r: std::result::Result<(u64, u64), PropertyFailure>,
) -> CheckSummary {
    let seconds = start.elapsed().as_secs_f64();
    match r {
        Ok((checked, ambiguous)) => CheckSummary {
            name: name.into(),
            unit: unit.into(),
            checked,
            failures: 0,
            ambiguous,
            message: None,
            record: None,
            failure: None,
            seconds,
        },
        Err(f) => CheckSummary {
            name: name.into(),
            unit: unit.into(),
            checked: f.checked,
            failures: 1,
            ambiguous: 0,
            message: Some(f.message),
            failure: f
                .record
                .as_ref()
                .and_then(|p| std::fs::read_to_string(p).ok())
                .and_then(|text| serde_json::from_str(&text).ok()),
            record: f.record,
            seconds,
        },
    }
}

/// Normal mapping of artrender's WGSL (the C++ course's files have none): `k_tangent` on
/// `cases` × 200 random vertices and `k_normal_mapped` on as many tangent-space cases, each
/// held to the reference's bounds; returns how many were judged.
fn normal_mapping(
    gpu: &Gpu,
    shaders: &ShaderSet,
    cases: u32,
    seed: Option<u64>,
) -> std::result::Result<u64, PropertyFailure> {
    use crate::harness::normal_map::{check_normal_mapped, check_tangents};
    use crate::reference::normal_map::TangentBy;
    let ShaderSet::Wgsl(sources) = shaders else {
        return Ok(0);
    };
    let n = cases as usize * 200;
    let seed = seed.unwrap_or(0) ^ 0x6e6d;
    let fail = |message: String| PropertyFailure {
        message,
        record: None,
        checked: 0,
    };
    let vertices = check_tangents(gpu, sources, seed, n).map_err(|e| fail(e.to_string()))?;
    if vertices.by != Some(TangentBy::Model) {
        let why = vertices.failure.unwrap_or_default();
        return Err(fail(format!(
            "normal_map.wgsl: {} of {n} vertices of the normal-mapped surface fail: {why}",
            vertices.failing
        )));
    }
    let colours = check_normal_mapped(gpu, sources, seed, n).map_err(|e| fail(e.to_string()))?;
    if colours.failing > 0 {
        return Err(fail(format!(
            "normal_map.wgsl: {} of {n} normal-mapped fragments fail: {}",
            colours.failing,
            colours.first.unwrap_or_default()
        )));
    }
    Ok(2 * n as u64)
}

/// The kernels that shade the cases of `shading-kernel`.
enum ShadingKernel {
    /// artrender's compute kernels (which classify edges too).
    Wgsl(Kernels),
    /// The student's fragment shaders drawn as a full-screen kernel.
    Glsl(GlslKernel),
}

/// Runs the suite on `gpu`, writing the report after every check. Fails only for errors that
/// stop the run (shaders that do not compile, a lost device); failing checks are in the summary.
pub fn verify(gpu: &Gpu, opts: &VerifyOptions) -> Result<Summary> {
    let mut summary = Summary {
        complete: false,
        passed: false,
        unverified: Vec::new(),
        adapter: failures::adapter(&gpu.info),
        seed: opts.seed,
        cases: opts.cases,
        shaders: opts.shader_origin.clone(),
        shader_files: ShaderFiles::of(&opts.shaders),
        models: opts.frame_models.iter().map(|(n, _)| n.clone()).collect(),
        checks: Vec::new(),
        not_run: CASE_SCALES.iter().map(|(n, _, _)| n.to_string()).collect(),
        warnings: opts.shaders.warnings(),
        stopped: stopped_files(&opts.shaders),
        diagnosis: Vec::new(),
    };
    summary.settle();
    // Records and pictures of an earlier run's failures would sit beside this run's verdict.
    failures::remove_written(&opts.report.join("failures"))?;
    write_report(&opts.report, &summary)?;
    let renderer = Renderer::from_set(gpu, &opts.shaders)?;
    let capture = Capture::from_set(&renderer, &opts.shaders)?;
    // The shading kernel: artrender's compute kernels, or the student's own fragment shaders
    // drawn as a full-screen kernel (GLSL has no function boundary the harness could call).
    let shading_kernel = match &opts.shaders {
        ShaderSet::Wgsl(s) => ShadingKernel::Wgsl(Kernels::new(gpu, s)?),
        ShaderSet::Glsl(s) => ShadingKernel::Glsl(GlslKernel::new(gpu, s)?),
    };
    let (shading, kernels): (ShadingRunner, Option<&Kernels>) = match &shading_kernel {
        ShadingKernel::Wgsl(k) => (k.into(), Some(k)),
        ShadingKernel::Glsl(g) => (g.into(), None),
    };
    let upload = |list: &[(String, Mesh)]| {
        let meshes: Vec<Mesh> = list.iter().map(|(_, m)| m.clone()).collect();
        Models::from_meshes(&renderer, &meshes)
    };
    let models = upload(&opts.models);
    let frame_models = upload(&opts.frame_models);
    let progress = Progress {
        enabled: opts.progress && std::io::stderr().is_terminal(),
    };
    let total = CASE_SCALES.len();
    for (index, (name, per, batch)) in CASE_SCALES.iter().enumerate() {
        set_watch(&opts.shaders, name, gpu);
        if opts.shaders.stopped_by(name).is_some() {
            // It would check the stand-in of a file that did not compile: it stays not run.
            continue;
        }
        let cases = per * opts.cases;
        let batch = match (&opts.shaders, *name) {
            (ShaderSet::Glsl(_), "shading-kernel") => GLSL_SHADING_BATCH,
            _ => *batch,
        };
        let mut cfg =
            PropertyConfig::new(format!("{name}-{}", slug(&gpu.info)), cases, batch, None);
        cfg.seed = Some(opts.seed.wrapping_add(index as u64));
        cfg.failures = opts.report.join("failures");
        let steps = if *name == "frames" {
            let stages = frame_stages(&renderer).len() as u32;
            opts.frame_models
                .iter()
                .map(|(_, m)| frame_plan(opts.cases, m.triangles.len()).0 as u32 * stages)
                .sum()
        } else {
            cases
        };
        cfg.progress = progress.callback(index, total, name, steps);
        let start = Instant::now();
        let check = match *name {
            "shading-kernel" => outcome(
                name,
                "samples",
                start,
                shading_property(shading, &cfg).and_then(|n| {
                    let mapped = normal_mapping(gpu, &opts.shaders, opts.cases, cfg.seed)?;
                    Ok((n + mapped, 0))
                }),
            ),
            "fragments" => outcome(
                name,
                "pixels",
                start,
                fragment_property(&capture, &renderer, &models, &cfg).map(|n| (n, 0)),
            ),
            "frames" => outcome(
                name,
                "frame pixels",
                start,
                whole_frames(&renderer, &frame_models, opts, &cfg),
            ),
            _ => {
                let result = edge_property(kernels, &capture, &models, &cfg).and_then(|s| {
                    // Ambiguity is counted, not hidden: a run where too many decisions could go
                    // either way has not checked anything.
                    let share = s.ambiguous as f64 / s.vertices.max(1) as f64;
                    if share > MAX_AMBIGUOUS_EDGE_SHARE {
                        Err(PropertyFailure {
                            message: format!("{:.2} % of silhouette decisions were ambiguous (at most {:.0} % allowed)", share * 100.0, MAX_AMBIGUOUS_EDGE_SHARE * 100.0),
                            record: None,
                            checked: s.vertices as u64,
                        })
                    } else {
                        Ok((s.vertices as u64, s.ambiguous as u64))
                    }
                });
                outcome(name, "edge-quad vertices", start, result)
            }
        };
        progress.done(index, total, &check);
        summary.checks.push(check);
        summary.not_run.retain(|n| n != name);
        summary.settle();
        write_report(&opts.report, &summary)?;
        // A device lost during a check fails it with GPU errors; stop the run as an
        // environment error, with the report showing what ran and what did not.
        // So does work that ran past the time limit: the GPU may still be running it.
        if gpu.timed_out() {
            return Err(Error::TooSlow(too_slow(&opts.shaders, name, gpu)));
        }
        gpu.check_alive()?;
    }
    if summary.any_check_failed() || !summary.stopped.is_empty() {
        summary.diagnosis = diagnose(gpu, opts, &renderer, shading, &capture, &models)?;
        if let ShaderSet::Glsl(p) = &opts.shaders {
            // The catalogue speaks the course's names; the student reads their own.
            let ours = crate::glsl::dialect::Dialect::by_name(p.dialect)
                .unwrap_or(&crate::glsl::dialect::COURSE);
            let theirs = |text: &str| ours.rename_from(&crate::glsl::dialect::COURSE, text);
            for d in &mut summary.diagnosis {
                d.sentence = theirs(&d.sentence);
                d.terms = d.terms.iter().map(|t| theirs(t)).collect();
            }
        }
        // A file that did not compile was replaced by a stand-in: say so, not what the
        // stand-in did.
        for d in &mut summary.diagnosis {
            if let Some(s) = summary.stopped.iter().find(|s| s.file == d.file) {
                *d = FileDiagnosis {
                    file: d.file.clone(),
                    verdict: "does not compile",
                    slips: Vec::new(),
                    alternatives: Vec::new(),
                    sentence: s.error.clone(),
                    terms: Vec::new(),
                    pictures: None,
                };
            }
        }
    }
    summary.complete = true;
    summary.settle();
    write_report(&opts.report, &summary)?;
    Ok(summary)
}

/// The sentence a watchdog says where the GPU runs past the time limit during the check
/// `name` (see [`watch`]).
static WATCHED: std::sync::Mutex<String> = std::sync::Mutex::new(String::new());

fn set_watch(set: &ShaderSet, name: &str, gpu: &Gpu) {
    if let Ok(mut w) = WATCHED.lock() {
        *w = too_slow(set, name, gpu);
    }
}

/// Watches `gpu` from a thread of its own while `verify` runs: where the GPU has had work for
/// longer than its readback time limit (a driver that runs the work inside the call that
/// waits for it cannot time out there), prints why, naming the check's files, and exits with
/// 2 at once: the GPU is still running that work, and releasing the device would wait for it.
pub fn watch(gpu: &Gpu) {
    let gpu = gpu.clone();
    std::thread::spawn(move || loop {
        std::thread::sleep(std::time::Duration::from_millis(100));
        if gpu
            .busy_for()
            .is_some_and(|d| d > gpu.readback_timeout() + std::time::Duration::from_secs(1))
        {
            let sentence = WATCHED.lock().map(|w| w.clone()).unwrap_or_default();
            eprintln!("artrender: {sentence}");
            std::process::exit(2);
        }
    });
}

/// What ran past the time limit, in the user's words: the files the check `name` runs, and
/// what to look at.
fn too_slow(set: &ShaderSet, name: &str, gpu: &Gpu) -> String {
    let files = match set {
        ShaderSet::Glsl(_) => {
            let files: Vec<&str> = crate::glsl::GlslFile::ALL
                .into_iter()
                .filter(|f| f.checks().contains(&name))
                // The shading kernel draws the fragment stages alone.
                .filter(|f| name != "shading-kernel" || f.file_name().ends_with(".frag"))
                .map(|f| f.file_name())
                .collect();
            match files.split_last() {
                Some((last, [])) => last.to_string(),
                Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
                None => "the shaders".to_string(),
            }
        }
        ShaderSet::Wgsl(_) => "the shaders".to_string(),
    };
    format!(
        "{files} took longer than {} s for one draw of the {name} check; does a loop run too long? (`--timeout SECS` sets the limit)",
        gpu.readback_timeout().as_secs_f64()
    )
}

/// The files of `set` that did not compile, with the checks each stopped.
fn stopped_files(set: &ShaderSet) -> Vec<StoppedFile> {
    match set {
        ShaderSet::Wgsl(_) => Vec::new(),
        ShaderSet::Glsl(p) => p
            .stopped
            .iter()
            .map(|s| StoppedFile {
                file: s.file.clone(),
                error: s.error.clone(),
                checks: s.checks.clone(),
            })
            .collect(),
    }
}

/// The diagnosis of a failed run: each colour's fragment shader and the outline vertex stage,
/// on the diagnostic batch, named as the user's files.
fn diagnose(
    gpu: &Gpu,
    opts: &VerifyOptions,
    renderer: &Renderer,
    shading: ShadingRunner<'_>,
    capture: &Capture,
    models: &Models,
) -> Result<Vec<FileDiagnosis>> {
    use crate::harness::diagnose::{diagnose_outline, diagnose_shading, diagnose_surface};
    let (fragments, outline, surface) = match &opts.shaders {
        ShaderSet::Glsl(_) => (
            ["phong.frag", "artsy.frag"],
            "outline.vert",
            ["phong.vert", "artsy.vert"],
        ),
        // WGSL's stages share their functions: name them by entry point.
        ShaderSet::Wgsl(_) => (
            ["fs_phong", "fs_artsy"],
            "vs_outline",
            ["vs_surface (Phong)", "vs_surface (artsy)"],
        ),
    };
    // Whether a file's text was changed from the handout's starter (WGSL has no starter).
    let edited = |file: &str| match &opts.shaders {
        ShaderSet::Glsl(p) => Some(!p.starters.iter().any(|s| s == file)),
        ShaderSet::Wgsl(_) => None,
    };
    let bits = crate::harness::sub_texel_bits(&gpu.info);
    let mut found = diagnose_shading(shading, bits, opts.seed, fragments, fragments.map(edited))?;
    if capture.can_capture_outline() && !models.is_empty() {
        found.push(diagnose_outline(
            capture,
            models,
            opts.seed,
            outline,
            edited(outline),
        )?);
    }
    // outline.frag on its own pixels, whatever the other files do (WGSL's fs_unlit and
    // fs_outline are the built-in functions' to judge).
    if matches!(opts.shaders, ShaderSet::Glsl(_)) && !models.is_empty() {
        let mut views = crate::harness::diagnose::outline_views(opts.seed ^ 0xB1AC, models.len());
        views.truncate(3);
        found.push(crate::harness::outline_colour::diagnose_outline_colour(
            renderer,
            models,
            &views,
            "outline.frag",
        )?);
    }
    if !models.is_empty() {
        let fragment_wrong = [0, 1].map(|k| (found[k].verdict != "pass").then_some(fragments[k]));
        found.extend(diagnose_surface(
            renderer,
            models,
            opts.seed,
            surface,
            fragment_wrong,
        )?);
    }
    // The course's scene with each failing file, beside the reference's picture: the stage of
    // the handout where that file shows.
    for d in &mut found {
        if d.verdict == "pass" || d.verdict == "unjudged" {
            continue;
        }
        let stage = if d.file == fragments[0] || d.file == surface[0] {
            1
        } else if d.file == outline {
            4
        } else if d.file == "outline.frag" {
            0
        } else {
            3
        };
        d.pictures = Some(course_pictures(
            renderer,
            opts,
            &crate::stages::STAGES[stage],
        )?);
    }
    Ok(found)
}

/// The size of the course's scene in the report: large enough to see a highlight or an
/// outline go wrong.
pub const COURSE_PICTURE_SIZE: (u32, u32) = (512, 384);

/// Draws the sphere at the course's scene with the shaders under test and the reference, and
/// writes the pictures into the report's failure folder; returns their stem.
fn course_pictures(
    renderer: &Renderer,
    opts: &VerifyOptions,
    stage: &crate::stages::Stage,
) -> Result<String> {
    use crate::harness::frames::check_stage_frame;
    use crate::reference::edge_mesh::EdgeMesh;
    use crate::reference::scene::Scene;
    let mesh = crate::assets::models::builtin("sphere").expect("the built-in sphere");
    let edges = EdgeMesh::build(&mesh);
    let model = renderer.upload_model_with_edges(&mesh, &edges);
    let (width, height) = COURSE_PICTURE_SIZE;
    let scene = Scene::course_default();
    let (image, check) = check_stage_frame(
        renderer, &model, &mesh, &edges, &scene, stage, width, height,
    )?;
    let stem = format!("course-{}", stage.file.trim_end_matches(".png"));
    failures::write_images_in(
        &opts.report.join("failures"),
        &stem,
        &image,
        &check.reference,
        &check.verdicts,
    )?;
    Ok(stem)
}

/// The stages the frames check draws: the handout's five, and where the shaders have the
/// pipelines (WGSL; the C++ course's GLSL files have none) the toon stage with the inflated
/// outline and the two stages of a WebGL2 term's scene, lit by random lights.
fn frame_stages(renderer: &Renderer) -> Vec<&'static crate::stages::Stage> {
    use crate::gpu::render::OutlineStyle;
    use crate::stages::{INFLATED_OUTLINE_STAGE, STAGES, WORLD_LIT_STAGES};
    let inflated = renderer.cannot_draw(OutlineStyle::Inflated).is_none();
    let world = inflated && renderer.cannot_draw_world().is_none();
    STAGES
        .iter()
        .chain(inflated.then_some(&INFLATED_OUTLINE_STAGE))
        .chain(WORLD_LIT_STAGES.iter().filter(|_| world))
        .collect()
}

/// Whole frames: every model × every stage of [`frame_stages`] × `cases / 10` random views (at
/// least one; see [`frame_plan`] for large models), each
/// rendered on the GPU and judged pixel by pixel against the reference rasterizer. Stops at the
/// first failing frame and records it. Returns (pixels checked, ambiguous pixels).
fn whole_frames(
    renderer: &Renderer,
    models: &Models,
    opts: &VerifyOptions,
    cfg: &PropertyConfig,
) -> std::result::Result<(u64, u64), PropertyFailure> {
    use proptest::strategy::{Strategy, ValueTree};
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

    use crate::harness::frames::check_stage_frame;
    use crate::harness::lights::random_world_lighting;
    use crate::harness::properties::views;
    use crate::reference::scene::Scene;
    use crate::stages::WORLD_LIT_STAGES;

    let fail = |message: String| PropertyFailure {
        message,
        record: None,
        checked: 0,
    };
    let mut seed = [0u8; 32];
    seed[..8].copy_from_slice(&cfg.seed.unwrap_or(0).to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed),
    );
    let stages = frame_stages(renderer);
    let total: u32 = opts
        .frame_models
        .iter()
        .map(|(_, m)| frame_plan(opts.cases, m.triangles.len()).0 as u32 * stages.len() as u32)
        .sum();
    let (mut pixels, mut ambiguous, mut done) = (0u64, 0u64, 0u32);
    for m in 0..models.len() {
        let (mesh, edges, gpu_model) = models.get(m);
        let (per_model, (width, height)) = frame_plan(opts.cases, mesh.triangles.len());
        for k in 0..per_model {
            let mut view = views(1)
                .new_tree(&mut runner)
                .map_err(|e| fail(e.to_string()))?
                .current();
            if mesh.triangles.len() > LARGE_MODEL_TRIANGLES {
                // Keep a large model within the frame's height: seen closer, its sub-pixel
                // triangles leave most covered pixels within the sub-pixel precision of an edge
                // (measured on blob at 1024 × 768: 0.1–0.7 % of the frame ambiguous this way,
                // up to 0.84 % and rising as it overfills the frame).
                let fit = 1.0 / (view.fovy * 0.5).to_radians().tan();
                view.distance = view.distance.max(fit);
            }
            let scene = view.scene();
            // The lights of the world-lit stages, this view's own.
            let world_lit = Scene {
                world_lighting: Some(
                    random_world_lighting(cfg.seed.unwrap_or(0) ^ (m as u64) << 32 ^ k as u64, 1)
                        [0],
                ),
                ..scene
            };
            for stage in stages.iter().copied() {
                let scene = match WORLD_LIT_STAGES.contains(stage) {
                    true => &world_lit,
                    false => &scene,
                };
                let (image, check) = check_stage_frame(
                    renderer, gpu_model, mesh, edges, scene, stage, width, height,
                )
                .map_err(|e| fail(e.to_string()))?;
                let too_ambiguous = check.ambiguous_share() > MAX_AMBIGUOUS_FRAME_SHARE;
                if !check.passed() || too_ambiguous {
                    let context = json!({ "model": opts.frame_models[m].0, "view": view.to_json(), "view_index": k, "stage": stage.file });
                    let record = check
                        .write_failure_in(
                            &cfg.failures,
                            &cfg.name,
                            &image,
                            &renderer.gpu.info,
                            context,
                        )
                        .ok();
                    let why = if too_ambiguous {
                        format!(
                            "more than {:.0} % of the frame ambiguous: ",
                            MAX_AMBIGUOUS_FRAME_SHARE * 100.0
                        )
                    } else {
                        String::new()
                    };
                    return Err(PropertyFailure {
                        message: format!(
                            "the {} frame of {}, view {k} ({}): {why}{}",
                            stage.file,
                            opts.frame_models[m].0,
                            view.describe(),
                            check.summary()
                        ),
                        record,
                        checked: pixels,
                    });
                }
                pixels += check.counts.pixels as u64;
                ambiguous += check.counts.ambiguous as u64;
                done += 1;
                if let Some(p) = &cfg.progress {
                    p(done.min(total));
                }
            }
        }
    }
    Ok((pixels, ambiguous))
}

/// The summary as one JSON value.
pub fn summary_json(summary: &Summary) -> Value {
    json!(summary)
}
