//! `verify --glsl` of a WebGL2 term's folder: each Phong and toon fragment shader the term's
//! students write, run as a shading kernel on random cases over several lights
//! ([`crate::harness::es_shading`]), judged against the reference, into the same
//! [`Summary`] the C++ course's run makes (the terminal table, `--json` and the report); the
//! vertex shaders beside them and the Gouraud pair by whole frames and per vertex; the outline
//! and normal mapping by the checks of `outline_normal.rs`. What it is given is `options.rs`'s,
//! which both use.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::error::Result;
use crate::glsl::terms::Term;
use crate::gpu::Gpu;
use crate::harness::diagnose::{diagnostic_ramps, FileDiagnosis};
use crate::harness::es_diagnose::{diagnose, EsDiagnosis};
use crate::harness::es_frames::{check_frames, FramesOutcome};
use crate::harness::es_shading::{
    judge, judge_on_two_cores, model_words, EsKernel, EsVerdict, Shading, Tally, WIDTH,
};
use crate::harness::lights::{random_cases, LightsCase};
use crate::reference::ramp::Ramp;
use crate::summary::{in_words, CheckSummary, StoppedFile, Summary};

mod options;
mod outline_normal;

pub use options::{WebglOptions, CASES_PER_UNIT};
use outline_normal::{
    checks_edge_outline, checks_inflated_outline, edge_outline, normal_fragment, normal_vertex,
    outline, NORMAL_FRAGMENT, NORMAL_VERTEX, OUTLINE,
};

/// The cases of one of `files` files' check: `--cases` × [`CASES_PER_UNIT`] shared among
/// the files, drawn in two halves on two cores and kept apart (one copy of hundreds of
/// megabytes fewer); every case's texture off where the term has no texture.
fn cases_for(opts: &WebglOptions, file_index: u64, files: usize) -> Vec<Vec<LightsCase>> {
    use crate::glsl::terms::Role;
    let n = (opts.cases as usize * CASES_PER_UNIT).div_ceil(files.max(1));
    let textured = opts.term.name_of(Role::SurfaceTexture).is_some();
    let seed = opts.seed ^ (file_index << 40);
    let halves = [n.div_ceil(2), n / 2];
    std::thread::scope(|scope| {
        let jobs: Vec<_> = halves
            .iter()
            .enumerate()
            .map(|(k, &m)| {
                scope.spawn(move || {
                    let mut cases = random_cases(seed ^ ((k as u64) << 32), m);
                    if !textured {
                        for c in &mut cases {
                            c.texture = None;
                        }
                    }
                    cases
                })
            })
            .collect();
        jobs.into_iter()
            .map(|j| j.join().expect("a case-drawing thread"))
            .collect()
    })
}

/// The ramps a toon shader is judged with: the diagnosis's (smooth, strictly increasing, each
/// its own) and the course's toon ramps.
fn ramp_pairs() -> Result<Vec<(Ramp, Ramp)>> {
    use crate::assets::ramps::{resolve_ramp, RampRole};
    Ok(vec![
        diagnostic_ramps(),
        (
            resolve_ramp(RampRole::Diffuse, "toon")?,
            resolve_ramp(RampRole::Specular, "toon")?,
        ),
    ])
}

/// Runs and judges one compiled file on `parts` of its cases (the halves [`cases_for`] drew),
/// each with the next of the ramp pairs in turn, judged on both cores.
fn run_file(
    gpu: &Gpu,
    kernel: &EsKernel,
    file: &str,
    shading: Shading,
    parts: &[Vec<LightsCase>],
    ramps: &[(Ramp, Ramp)],
) -> Result<EsVerdict> {
    let bits = crate::harness::sub_texel_bits(&gpu.info);
    let mut runs = Vec::new();
    for (part, (d, s)) in parts.iter().zip(ramps.iter().cycle()) {
        runs.push((part, (d, s), kernel.run(part, (d, s))?));
    }
    let pass = |full: bool| -> Tally {
        let mut tally = Tally::default();
        for (part, ramps, colours) in &runs {
            let ramps = *ramps;
            tally.add(judge_on_two_cores(part, colours, &|chunk, colours| {
                judge(chunk, colours, shading, ramps, bits, full)
            }));
        }
        tally
    };
    Ok(Tally::of(pass).verdict(file))
}

/// Verifies the term's files in `opts.dir` on `gpu`.
pub fn verify_webgl(gpu: &Gpu, opts: &WebglOptions) -> Result<Summary> {
    let term = opts.term;
    let mut summary = Summary::empty(opts.seed, opts.cases);
    summary.adapter = serde_json::json!({
        "name": gpu.info.name,
        "backend": format!("{:?}", gpu.info.backend),
        "driver": gpu.info.driver,
        "driver_info": gpu.info.driver_info,
    });
    summary.shaders = format!("GLSL ES {} ({})", opts.dir.display(), term.title);
    summary.models = vec!["sphere".into()];
    let checked_files: Vec<&str> = term
        .writes
        .iter()
        .copied()
        .filter(|f| Shading::of_file(f).is_some())
        .collect();
    summary.not_run = checked_files.iter().map(|f| f.to_string()).collect();
    let gouraud_written = term.writes.contains(&GOURAUD_VERTEX);
    if gouraud_written {
        summary.not_run.push(GOURAUD_VERTEX.into());
    }
    let outline_written = checks_inflated_outline(term);
    let edge_outline_written = checks_edge_outline(term);
    let normal_written = term.writes.contains(&NORMAL_FRAGMENT);
    if normal_written {
        summary.not_run.push(NORMAL_FRAGMENT.into());
    }
    let tangent_written = term.writes.contains(&NORMAL_VERTEX);
    if tangent_written {
        summary.not_run.push(NORMAL_VERTEX.into());
    }
    if outline_written || edge_outline_written {
        summary.not_run.push(OUTLINE.into());
    }
    summary.not_run.push("frames".into());
    // The cases are shared among the fragment shaders, the Gouraud vertex shader and the
    // outline.
    let shares = checked_files.len()
        + usize::from(gouraud_written)
        + usize::from(outline_written)
        + usize::from(normal_written)
        + usize::from(tangent_written);
    let ramps = ramp_pairs()?;
    let mut frames = CheckSummary {
        name: "frames".into(),
        unit: "frame pixels".into(),
        checked: 0,
        failures: 0,
        ambiguous: 0,
        message: None,
        record: None,
        failure: None,
        seconds: 0.0,
    };
    let mut vertex_diagnoses: Vec<FileDiagnosis> = Vec::new();
    for (index, file) in checked_files.iter().enumerate() {
        let path = opts.dir.join(file);
        let shading = Shading::of_file(file).expect("a shading file");
        let origin = path.display().to_string();
        let started = Instant::now();
        let source = match std::fs::read_to_string(&path) {
            Ok(s) => s,
            Err(e) => {
                summary.stopped.push(StoppedFile {
                    file: file.to_string(),
                    error: format!("{origin}: cannot be read: {e}"),
                    checks: vec![file.to_string()],
                });
                continue;
            }
        };
        summary.shader_files.yours.push(origin.clone());
        let compiled = crate::glsl::es::compile_kernels(term, file, &origin, &source, WIDTH)
            .and_then(|k| Ok((EsKernel::new(gpu, &k)?, k.warnings)));
        let (kernel, warnings) = match compiled {
            Ok(k) => k,
            Err(e) => {
                summary.stopped.push(StoppedFile {
                    file: file.to_string(),
                    error: e.to_string(),
                    checks: vec![file.to_string()],
                });
                continue;
            }
        };
        summary
            .warnings
            .extend(warnings.iter().map(|w| w.to_string()));
        let cases = cases_for(opts, index as u64, shares);
        if opts.progress {
            let n: usize = cases.iter().map(Vec::len).sum();
            eprintln!("{file}: {n} cases");
        }
        let ramps_used = if shading == Shading::Toon {
            &ramps[..]
        } else {
            &ramps[..1]
        };
        let verdict = run_file(gpu, &kernel, file, shading, &cases, ramps_used)?;
        summary.not_run.retain(|n| n != file);
        summary.checks.push(CheckSummary {
            name: file.to_string(),
            unit: "cases".into(),
            checked: verdict.checked as u64,
            failures: u64::from(verdict.failing > 0),
            ambiguous: 0,
            message: verdict.failure.as_ref().map(|f| {
                format!(
                    "{} of {} cases fail; of those with the fewest lights, the first: {f}",
                    verdict.failing, verdict.checked
                )
            }),
            record: None,
            failure: None,
            seconds: started.elapsed().as_secs_f64(),
        });
        let found = match verdict.model {
            Some(_) => None,
            None => Some(diagnose(
                &kernel,
                term,
                file,
                shading,
                (&ramps[0].0, &ramps[0].1),
                opts.seed,
            )?),
        };
        let mut fragment_diagnosis = diagnosis(file, &verdict, found);
        // Whole frames of the course's scene with the pair.
        let started = Instant::now();
        let pair = frames_of_pair(gpu, opts, file, &source, &verdict, &ramps[1])?;
        frames.checked += pair.outcome.pixels;
        frames.seconds += started.elapsed().as_secs_f64();
        let wrote_vertex = term.writes.contains(&pair.vertex.as_str());
        if let Some((light, what, stem)) = &pair.outcome.failure {
            let words = format!(
                "the course's scene with {} and {file}, {light}: {what}",
                pair.vertex
            );
            frames.message.get_or_insert(words.clone());
            frames.failures = 1;
            fragment_diagnosis.pictures = Some(stem.clone());
            if verdict.model.is_some() {
                let blamed = if wrote_vertex {
                    &pair.vertex
                } else {
                    &file.to_string()
                };
                let sentence = format!(
                    "{blamed}: right on every shading case of {file}, but the frames differ from the expected ones: {words}"
                );
                if wrote_vertex {
                    vertex_diagnoses.push(FileDiagnosis {
                        file: pair.vertex.clone(),
                        verdict: "fail",
                        slips: Vec::new(),
                        alternatives: Vec::new(),
                        sentence,
                        terms: Vec::new(),
                        pictures: Some(stem.clone()),
                    });
                } else {
                    fragment_diagnosis.verdict = "fail";
                    fragment_diagnosis.sentence = sentence;
                }
            }
        } else if wrote_vertex && verdict.model.is_some() {
            vertex_diagnoses.push(FileDiagnosis {
                file: pair.vertex.clone(),
                verdict: "pass",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!(
                    "{}: the course's scene drawn with it and {file} is the expected one with each of the app's lights, and with the model moved, turned and stretched, in colours",
                    pair.vertex
                ),
                terms: Vec::new(),
                pictures: None,
            });
        }
        if wrote_vertex && verdict.model.is_none() {
            vertex_diagnoses.push(FileDiagnosis {
                file: pair.vertex.clone(),
                verdict: "unjudged",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!("{}: not judged until {file} passes", pair.vertex),
                terms: Vec::new(),
                pictures: None,
            });
        }
        if !pair.origin.starts_with("artrender's") {
            summary.shader_files.yours.push(pair.origin.clone());
        }
        summary.diagnosis.push(fragment_diagnosis);
    }
    if term.writes.contains(&"mygouraud.frag") {
        let started = Instant::now();
        match gouraud(gpu, opts, &ramps[1])? {
            Err(stopped) => summary.stopped.push(stopped),
            Ok((pixels, diagnoses, failure)) => {
                for file in ["mygouraud.vert", "mygouraud.frag"] {
                    summary
                        .shader_files
                        .yours
                        .push(opts.dir.join(file).display().to_string());
                }
                frames.checked += pixels;
                if let Some(words) = failure {
                    frames.message.get_or_insert(words);
                    frames.failures = 1;
                }
                frames.seconds += started.elapsed().as_secs_f64();
                let mut diagnoses = diagnoses;
                per_vertex(gpu, opts, shares, &mut summary, &mut diagnoses)?;
                vertex_diagnoses.extend(diagnoses);
            }
        }
    }
    summary.diagnosis.extend(vertex_diagnoses);
    if outline_written {
        outline(gpu, opts, shares, &mut summary)?;
    }
    if edge_outline_written {
        edge_outline(gpu, opts, &mut summary)?;
    }
    if normal_written {
        normal_fragment(gpu, opts, shares, &mut summary)?;
    }
    if tangent_written {
        normal_vertex(gpu, opts, shares, &mut summary)?;
    }
    for d in &mut summary.diagnosis {
        mark_starter(d, opts);
    }
    if frames.checked > 0 || frames.failures > 0 {
        summary.not_run.retain(|n| n != "frames");
        summary.checks.push(frames);
    }
    summary.complete = true;
    summary.settle();
    let checked = self::checked_files(term);
    let others: Vec<String> = term
        .writes
        .iter()
        .filter(|f| !checked.contains(f))
        .map(|f| f.to_string())
        .collect();
    if !others.is_empty() {
        summary.unverified.push(format!(
            "{} not checked: {}",
            in_words(&others),
            not_checked_because(&others)
        ));
        summary.passed = false;
    }
    Ok(summary)
}

/// The files of `term`'s students that `verify --glsl` checks: each Phong and toon fragment
/// shader by its shading cases, the vertex shader beside it and the Gouraud pair by whole
/// frames, the outline per vertex (inflated, or Spring 2022's edge mesh), normal mapping's
/// fragment shader by its shading cases and its vertex shader per vertex: every file a term's
/// students write.
pub fn checked_files(term: &Term) -> Vec<&'static str> {
    term.writes
        .iter()
        .copied()
        .filter(|f| {
            Shading::of_file(f).is_some()
                || Shading::of_file(&f.replace(".vert", ".frag")).is_some()
                || f.starts_with("mygouraud.")
                || *f == OUTLINE
                || *f == NORMAL_FRAGMENT
                || *f == NORMAL_VERTEX
        })
        .collect()
}

/// Why `files` (of the files a term's students write, those [`checked_files`] leaves out) are
/// not checked, in words: "artrender does not check normal mapping yet".
pub fn not_checked_because(files: &[String]) -> String {
    let what = if files.iter().all(|f| f == "normal.vert") {
        "normal mapping's vertex shader"
    } else {
        "these files"
    };
    format!("artrender does not check {what} yet")
}

/// The Gouraud vertex shader the per-vertex check runs.
const GOURAUD_VERTEX: &str = "mygouraud.vert";

/// The per-vertex check of the Gouraud vertex shader ([`check_gouraud_vertex`]) on its share of
/// the cases, as a check of the summary; where it fails, the file's diagnosis (of `diagnoses`,
/// the frames') is its failure, whatever the frames found.
fn per_vertex(
    gpu: &Gpu,
    opts: &WebglOptions,
    shares: usize,
    summary: &mut Summary,
    diagnoses: &mut [FileDiagnosis],
) -> Result<()> {
    use crate::harness::es_diagnose::diagnose_vertex;
    use crate::harness::es_gouraud::{check_gouraud_vertex, gouraud_kernel};
    let path = opts.dir.join(GOURAUD_VERTEX);
    let origin = path.display().to_string();
    let Ok(source) = std::fs::read_to_string(&path) else {
        // The frames said it cannot be read.
        return Ok(());
    };
    let started = Instant::now();
    let n = (opts.cases as usize * CASES_PER_UNIT).div_ceil(shares.max(1));
    let seed = opts.seed ^ ((shares as u64) << 40);
    if opts.progress {
        eprintln!("{GOURAUD_VERTEX}: {n} vertices");
    }
    let kernel = match gouraud_kernel(gpu, opts.term, GOURAUD_VERTEX, &origin, &source) {
        Ok(k) => k,
        Err(e) => {
            summary.stopped.push(StoppedFile {
                file: GOURAUD_VERTEX.into(),
                error: e.to_string(),
                checks: vec![GOURAUD_VERTEX.into()],
            });
            return Ok(());
        }
    };
    let verdict = check_gouraud_vertex(&kernel, GOURAUD_VERTEX, seed, n)?;
    let found = match verdict.model {
        Some(_) => None,
        None => Some(diagnose_vertex(&kernel, opts.term, GOURAUD_VERTEX, seed)?),
    };
    summary.not_run.retain(|c| c != GOURAUD_VERTEX);
    let message = verdict.failure.as_ref().map(|f| {
        format!(
            "{} of {} vertices carry a colour outside the reference's bounds by either specular model; of those with the fewest lights, the first: {f}",
            verdict.failing, verdict.checked
        )
    });
    summary.checks.push(CheckSummary {
        name: GOURAUD_VERTEX.into(),
        unit: "vertices".into(),
        checked: verdict.checked as u64,
        failures: u64::from(verdict.failing > 0),
        ambiguous: 0,
        message: message.clone(),
        record: None,
        failure: None,
        seconds: started.elapsed().as_secs_f64(),
    });
    let Some(d) = diagnoses.iter_mut().find(|d| d.file == GOURAUD_VERTEX) else {
        return Ok(());
    };
    match (message, found) {
        (_, Some(found)) if !found.slips.is_empty() => {
            d.verdict = "fail";
            d.slips = found.slips;
            d.sentence = format!("{GOURAUD_VERTEX}: {}", found.sentence);
        }
        (Some(message), _) => {
            d.verdict = "fail";
            d.sentence =
                format!("{GOURAUD_VERTEX}: the lit colour a vertex carries is wrong: {message}");
        }
        (None, _) if d.verdict == "pass" => {
            let rest = d
                .sentence
                .strip_prefix(&format!("{GOURAUD_VERTEX}: "))
                .unwrap_or(&d.sentence)
                .to_string();
            d.sentence = format!(
                "{GOURAUD_VERTEX}: the lit colour each of {} random vertices carries is within the reference's bounds, and {rest}",
                verdict.checked
            );
        }
        (None, _) => {}
    }
    Ok(())
}

/// One pair's frames: its vertex file's name and what its frames showed.
struct PairFrames {
    vertex: String,
    /// Where the vertex shader came from: the folder's path, or artrender's.
    origin: String,
    outcome: FramesOutcome,
}

/// The frames of the fragment shader `file` (`source`) with its vertex shader: the folder's,
/// or where the folder has none (the course gives it), artrender's; the expected frames with
/// the specular model the file holds to (or comes closest to), the toon ramps the app's.
fn frames_of_pair(
    gpu: &Gpu,
    opts: &WebglOptions,
    file: &str,
    source: &str,
    verdict: &EsVerdict,
    ramps: &(Ramp, Ramp),
) -> Result<PairFrames> {
    let vertex = file.replace(".frag", ".vert");
    let path = opts.dir.join(&vertex);
    let (vertex_source, vertex_origin) = match std::fs::read_to_string(&path) {
        Ok(s) => (s, path.display().to_string()),
        Err(_) => (
            crate::glsl::es::solution(opts.term, &vertex).unwrap_or_default(),
            format!("artrender's {vertex}"),
        ),
    };
    let origin = opts.dir.join(file).display().to_string();
    let mesh = crate::assets::resolve_model("sphere")?;
    let outcome = check_frames(
        gpu,
        opts.term,
        (&vertex, &vertex_origin, &vertex_source),
        (file, &origin, source),
        verdict.closest,
        &mesh,
        (&ramps.0, &ramps.1),
        Some(&opts.report.join("failures")),
    )?;
    Ok(PairFrames {
        vertex,
        origin: vertex_origin,
        outcome,
    })
}

/// The Gouraud pair's frames: pixels compared, each file's diagnosis, and the first frame that
/// differs in words; or the file that cannot be read or compiled. The pair passes with either
/// specular model; where it fails, each file is drawn beside artrender's other one to tell
/// which is wrong.
#[allow(clippy::type_complexity)]
fn gouraud(
    gpu: &Gpu,
    opts: &WebglOptions,
    ramps: &(Ramp, Ramp),
) -> Result<std::result::Result<(u64, Vec<FileDiagnosis>, Option<String>), StoppedFile>> {
    use crate::reference::lights::SpecularModel;
    let (vert, frag) = ("mygouraud.vert", "mygouraud.frag");
    let mut read = Vec::new();
    for file in [vert, frag] {
        let path = opts.dir.join(file);
        match std::fs::read_to_string(&path) {
            Ok(text) => read.push((path.display().to_string(), text)),
            Err(e) => {
                return Ok(Err(StoppedFile {
                    file: file.to_string(),
                    error: format!("{}: cannot be read: {e}", path.display()),
                    checks: vec!["frames".to_string()],
                }))
            }
        }
    }
    let mesh = crate::assets::resolve_model("sphere")?;
    let solution = |file: &str| crate::glsl::es::solution(opts.term, file).unwrap_or_default();
    let (theirs_v, theirs_f) = (solution(vert), solution(frag));
    let failures = opts.report.join("failures");
    let mut pixels = 0;
    // The pair (a vertex and a fragment text) against artrender's, by either model: the first
    // frame that differs, by the reflection vector's solution, or none.
    let mut pictures = true;
    let mut pass = |v: (&str, &str), f: (&str, &str)| -> Result<Option<(String, String, String)>> {
        let mut first = None;
        for model in [SpecularModel::Reflection, SpecularModel::HalfVector] {
            // Pictures of the whole pair by the reflection vector's solution only, which the
            // message quotes.
            let dir = std::mem::take(&mut pictures).then_some(failures.as_path());
            let outcome = check_frames(
                gpu,
                opts.term,
                (vert, v.0, v.1),
                (frag, f.0, f.1),
                model,
                &mesh,
                (&ramps.0, &ramps.1),
                dir,
            )?;
            pixels += outcome.pixels;
            match outcome.failure {
                None => return Ok(None),
                Some(f) => {
                    first.get_or_insert(f);
                }
            }
        }
        Ok(first)
    };
    let (v, f) = (&read[0], &read[1]);
    let whole = match pass((&v.0, &v.1), (&f.0, &f.1)) {
        Ok(r) => r,
        Err(e) => {
            return Ok(Err(StoppedFile {
                file: "mygouraud.vert, mygouraud.frag".into(),
                error: e.to_string(),
                checks: vec!["frames".to_string()],
            }))
        }
    };
    let diagnosis = |file: &str, verdict: &'static str, sentence: String, pictures| FileDiagnosis {
        file: file.to_string(),
        verdict,
        slips: Vec::new(),
        alternatives: Vec::new(),
        sentence: format!("{file}: {sentence}"),
        terms: Vec::new(),
        pictures,
    };
    let Some((light, what, stem)) = whole else {
        let right = "the course's scene drawn with mygouraud.vert and mygouraud.frag is the expected one with each of the app's lights, and with the model moved, turned and stretched, in colours";
        return Ok(Ok((
            pixels,
            vec![
                diagnosis(vert, "pass", right.into(), None),
                diagnosis(frag, "pass", right.into(), None),
            ],
            None,
        )));
    };
    let words =
        format!("the course's scene with mygouraud.vert and mygouraud.frag, {light}: {what}");
    // Each file beside artrender's other one.
    let vert_right = pass((&v.0, &v.1), ("artrender's mygouraud.frag", &theirs_f))?.is_none();
    let frag_right = pass(("artrender's mygouraud.vert", &theirs_v), (&f.0, &f.1))?.is_none();
    let verdict = |right: bool, file: &str, other: &str| {
        if right {
            diagnosis(
                file,
                "pass",
                format!("right: drawn with artrender's {other}, the frames are the expected ones"),
                None,
            )
        } else {
            diagnosis(
                file,
                "fail",
                format!("the frames differ from the expected ones: {words}"),
                Some(stem.clone()),
            )
        }
    };
    Ok(Ok((
        pixels,
        vec![
            verdict(vert_right && !frag_right, vert, frag),
            verdict(frag_right && !vert_right, frag, vert),
        ],
        Some(words.clone()),
    )))
}

/// A file that is not right and is still the course's starter ([`crate::glsl::es::is_starter`],
/// from its text) is the starter: the rubric's "modified in some way" is not awarded.
fn mark_starter(d: &mut FileDiagnosis, opts: &WebglOptions) {
    if d.verdict == "pass" {
        return;
    }
    let Ok(text) = std::fs::read_to_string(opts.dir.join(&d.file)) else {
        return;
    };
    if crate::glsl::es::is_starter(opts.term, &d.file, &text) == Some(true) {
        let does = if d.file.ends_with(".frag") {
            "its main writes the vertex colour or one colour, whatever the lights and material"
        } else {
            "its main computes none of what it passes on"
        };
        d.verdict = "starter";
        d.slips.clear();
        d.alternatives.clear();
        d.sentence = format!(
            "{}: {does}: it looks like the unmodified starter file",
            d.file
        );
    }
}

/// The diagnosis line of one file: which specular model it computes, or what is wrong.
fn diagnosis(file: &str, v: &EsVerdict, found: Option<EsDiagnosis>) -> FileDiagnosis {
    use crate::reference::lights::SpecularModel;
    let (verdict, slips, sentence) = match (v.model, found) {
        (Some(m), _) => (
            "pass",
            Vec::new(),
            format!(
                "right on every case, with the specular term by {} (the course accepts it and the {})",
                model_words(m),
                match m {
                    SpecularModel::Reflection => "half vector",
                    SpecularModel::HalfVector => "reflection vector",
                }
            ),
        ),
        (None, Some(d)) => ("fail", d.slips, d.sentence),
        (None, None) => (
            "fail",
            Vec::new(),
            format!(
                "{} of {} cases are outside the reference's bounds by either specular model",
                v.failing, v.checked
            ),
        ),
    };
    FileDiagnosis {
        file: file.to_string(),
        verdict,
        slips,
        alternatives: Vec::new(),
        sentence: format!("{file}: {sentence}"),
        terms: Vec::new(),
        pictures: None,
    }
}

/// Whether `dir` needs the WebGL2 run: `course` names a WebGL2 term, or the folder's files show
/// one. The folder of the files, the term and why it was chosen.
pub fn webgl_term(
    dir: &Path,
    course: Option<&'static Term>,
) -> Option<(PathBuf, &'static Term, String)> {
    use crate::glsl::terms::Era;
    match course {
        Some(t) if t.era == Era::WebGl2 => {
            let found = crate::glsl::terms::find_webgl(dir).map(|(d, _, _)| d);
            Some((
                found.unwrap_or_else(|| dir.to_path_buf()),
                t,
                "chosen with --course".into(),
            ))
        }
        Some(_) => None,
        None => crate::glsl::terms::find_webgl(dir),
    }
}
