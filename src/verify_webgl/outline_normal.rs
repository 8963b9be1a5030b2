//! The checks of the outline's and normal mapping's files of a WebGL2 term, each into the
//! summary as a check and the file's diagnosis: the inflated outline (Fall 2022 on) per
//! vertex, Spring 2022's edge-mesh outline on random views, normal mapping's fragment shader
//! on shading cases and its vertex shader per vertex.

use std::time::Instant;

use super::options::{WebglOptions, CASES_PER_UNIT};
use crate::error::Result;
use crate::glsl::terms::Term;
use crate::gpu::Gpu;
use crate::harness::diagnose::FileDiagnosis;
use crate::harness::es_diagnose::EsDiagnosis;
use crate::harness::es_shading::model_words;
use crate::summary::{CheckSummary, StoppedFile, Summary};

/// The outline's vertex shader.
pub(super) const OUTLINE: &str = "outline.vert";

/// Normal mapping's fragment shader.
pub(super) const NORMAL_FRAGMENT: &str = "normal.frag";

/// Normal mapping's vertex shader.
pub(super) const NORMAL_VERTEX: &str = "normal.vert";

/// The per-vertex check of normal mapping's vertex shader ([`check_tangent_vertex`]) on its
/// share of the cases, as a check of the summary and the file's diagnosis.
///
/// [`check_tangent_vertex`]: crate::harness::es_tangent::check_tangent_vertex
pub(super) fn normal_vertex(
    gpu: &Gpu,
    opts: &WebglOptions,
    shares: usize,
    summary: &mut Summary,
) -> Result<()> {
    use crate::harness::es_tangent::{
        check_tangent_vertex, diagnose_tangent_vertex, tangent_kernel, tangent_words,
    };
    let file = NORMAL_VERTEX;
    let Some((origin, source)) = read_or_stop(opts, file, summary) else {
        return Ok(());
    };
    let started = Instant::now();
    // A vertex writes eleven results: a share of the cases, a fourth as many vertices.
    let n = (opts.cases as usize * CASES_PER_UNIT)
        .div_ceil(shares.max(1))
        .div_ceil(4);
    let seed = opts.seed ^ (((shares + 3) as u64) << 40);
    if opts.progress {
        eprintln!("{file}: {n} vertices");
    }
    let kernel = match tangent_kernel(gpu, opts.term, (file, &origin, &source)) {
        Ok(k) => k,
        Err(e) => {
            stop(summary, file, e.to_string());
            return Ok(());
        }
    };
    let verdict = check_tangent_vertex(&kernel, seed, n)?;
    summary.not_run.retain(|c| c != file);
    let message = verdict.failure.as_ref().map(|f| {
        format!(
            "{} of {} vertices pass on a vector outside the reference's bounds; the first: {f}",
            verdict.failing, verdict.checked
        )
    });
    summary.checks.push(file_check(
        file,
        (verdict.checked, "vertices"),
        0,
        message.clone(),
        started,
    ));
    let diagnosis = match verdict.by {
        Some(by) => verdict_of(file, "pass", Vec::new(), format!(                "{file}: the tangent-space position, eye and lights and the clip position of each of {} random vertices are within the reference's bounds, with {} (the course accepts it and the other)",
                verdict.checked,
                tangent_words(by)
            )),
        None => {
            let found = diagnose_tangent_vertex(&kernel, opts.term, file, seed)?;
            failed(file, message.as_deref().unwrap_or("wrong"), found)
        }
    };
    summary.diagnosis.push(diagnosis);
    Ok(())
}

/// The check of normal mapping's fragment shader ([`check_normal_fragment`]) on its share of
/// the cases, as a check of the summary and the file's diagnosis.
///
/// [`check_normal_fragment`]: crate::harness::es_normal::check_normal_fragment
pub(super) fn normal_fragment(
    gpu: &Gpu,
    opts: &WebglOptions,
    shares: usize,
    summary: &mut Summary,
) -> Result<()> {
    use crate::harness::es_normal::{
        check_normal_fragment, diagnose_normal_fragment, normal_kernel,
    };
    let file = NORMAL_FRAGMENT;
    let Some((origin, source)) = read_or_stop(opts, file, summary) else {
        return Ok(());
    };
    let started = Instant::now();
    let n = (opts.cases as usize * CASES_PER_UNIT).div_ceil(shares.max(1));
    let seed = opts.seed ^ (((shares + 2) as u64) << 40);
    if opts.progress {
        eprintln!("{file}: {n} cases");
    }
    let (kernel, warnings) = match normal_kernel(gpu, opts.term, (file, &origin, &source)) {
        Ok(k) => k,
        Err(e) => {
            stop(summary, file, e.to_string());
            return Ok(());
        }
    };
    summary
        .warnings
        .extend(warnings.iter().map(|w| w.to_string()));
    let verdict = check_normal_fragment(&kernel, file, seed, n)?;
    summary.not_run.retain(|c| c != file);
    let message = verdict.failure.as_ref().map(|f| {
        format!(
            "{} of {} cases fail; of those with the fewest lights, the first: {f}",
            verdict.failing, verdict.checked
        )
    });
    summary.checks.push(file_check(
        file,
        (verdict.checked, "cases"),
        0,
        message.clone(),
        started,
    ));
    let diagnosis = match verdict.model {
        Some(model) => verdict_of(file, "pass", Vec::new(), format!(                "{file}: right on every case, with the normal map on and off, with the specular term by {} (the course accepts it and the half vector)",
                model_words(model)
            )),
        None => {
            let found = diagnose_normal_fragment(&kernel, opts.term, file, seed)?;
            failed(file, message.as_deref().unwrap_or("wrong"), found)
        }
    };
    summary.diagnosis.push(diagnosis);
    Ok(())
}

/// Whether the term's students write Spring 2022's outline, the edge mesh's.
pub(super) fn checks_edge_outline(term: &Term) -> bool {
    use crate::glsl::terms::Role;
    term.writes.contains(&OUTLINE) && term.name_in(OUTLINE, Role::LeftNormal).is_some()
}

/// Whether the term's students write the inflated outline (Fall 2022 on), which the
/// per-vertex check runs; Spring 2022's outline is the edge mesh's.
pub(super) fn checks_inflated_outline(term: &Term) -> bool {
    use crate::glsl::terms::Role;
    term.writes.contains(&OUTLINE) && term.name_in(OUTLINE, Role::LeftNormal).is_none()
}

/// The per-vertex check of the inflated outline ([`check_outline_vertex`]) on its share of the
/// cases, as a check of the summary and the file's diagnosis.
///
/// [`check_outline_vertex`]: crate::harness::es_outline::check_outline_vertex
pub(super) fn outline(
    gpu: &Gpu,
    opts: &WebglOptions,
    shares: usize,
    summary: &mut Summary,
) -> Result<()> {
    use crate::harness::es_outline::{check_outline_vertex, diagnose_outline, outline_kernel};
    let Some((origin, source)) = read_or_stop(opts, OUTLINE, summary) else {
        return Ok(());
    };
    let started = Instant::now();
    let n = (opts.cases as usize * CASES_PER_UNIT).div_ceil(shares.max(1));
    let seed = opts.seed ^ (((shares + 1) as u64) << 40);
    if opts.progress {
        eprintln!("{OUTLINE}: {n} vertices");
    }
    let kernel = match outline_kernel(gpu, opts.term, (OUTLINE, &origin, &source)) {
        Ok(k) => k,
        Err(e) => {
            stop(summary, OUTLINE, e.to_string());
            return Ok(());
        }
    };
    let verdict = check_outline_vertex(&kernel, seed, n)?;
    summary.not_run.retain(|c| c != OUTLINE);
    let message = (verdict.failing > 0).then(|| {
        format!(
            "{} of {} vertices are drawn outside the reference's bounds; the first: {}",
            verdict.failing,
            verdict.checked,
            verdict.failure.as_deref().unwrap_or("")
        )
    });
    summary.checks.push(file_check(
        OUTLINE,
        (verdict.checked, "vertices"),
        verdict.undefined,
        message.clone(),
        started,
    ));
    let diagnosis = match &message {
        None => verdict_of(OUTLINE, "pass", Vec::new(), format!(                "{OUTLINE}: the clip position of each of {} random vertices is within the reference's bounds of the mesh inflated in view space ({} of them face the camera exactly, where the direction is undefined and any position is accepted)",
                verdict.checked, verdict.undefined
            )),
        Some(message) => {
            let found = diagnose_outline(&kernel, opts.term, OUTLINE, seed)?;
            let message = format!("the outline's vertices are in the wrong place: {message}");
            failed(OUTLINE, &message, found)
        }
    };
    summary.diagnosis.push(diagnosis);
    Ok(())
}

/// The edge check of Spring 2022's outline ([`check_edge_outline`]) on 2 × `--cases` random
/// views of the built-in models (the sphere, the cube and the torus), as a check of the
/// summary and the file's diagnosis.
///
/// [`check_edge_outline`]: crate::harness::es_edges::check_edge_outline
pub(super) fn edge_outline(gpu: &Gpu, opts: &WebglOptions, summary: &mut Summary) -> Result<()> {
    use crate::assets::models::{builtin, BUILTIN_MODELS};
    use crate::harness::es_edges::{check_edge_outline, diagnose_edge_outline};
    use crate::harness::es_outline::outline_kernel;
    use crate::reference::edge_mesh::EdgeMesh;
    let Some((origin, source)) = read_or_stop(opts, OUTLINE, summary) else {
        return Ok(());
    };
    let started = Instant::now();
    let views = (opts.cases as usize * 2).max(4);
    if opts.progress {
        eprintln!(
            "{OUTLINE}: {views} views of the sphere's, the cube's and the torus's edge meshes"
        );
    }
    let kernel = match outline_kernel(gpu, opts.term, (OUTLINE, &origin, &source)) {
        Ok(k) => k,
        Err(e) => {
            stop(summary, OUTLINE, e.to_string());
            return Ok(());
        }
    };
    // The blob's edge mesh is two million vertices a view: the others, many views.
    let models: Vec<(&str, EdgeMesh)> = BUILTIN_MODELS
        .iter()
        .filter(|name| **name != "blob")
        .filter_map(|name| Some((*name, EdgeMesh::build(&builtin(name)?))))
        .collect();
    let seed = opts.seed ^ 0xed6e;
    let verdict = check_edge_outline(&kernel, &models, seed, views)?;
    summary.not_run.retain(|c| c != OUTLINE);
    let failing = verdict.stats.mismatches.len();
    let message = verdict.failure.as_ref().map(|f| {
        format!(
            "{failing} of {} edge-quad vertices are drawn outside the reference's bounds; the first: {f}",
            verdict.stats.vertices
        )
    });
    summary.checks.push(file_check(
        OUTLINE,
        (verdict.stats.vertices, "edge-quad vertices"),
        verdict.stats.ambiguous,
        message.clone(),
        started,
    ));
    let diagnosis = match message {
        None => verdict_of(OUTLINE, "pass", Vec::new(), format!(                "{OUTLINE}: every edge-quad vertex of {} random views of the sphere, the cube and the torus is where the reference puts it: displaced by thickness along the normal on the silhouette, left in place elsewhere",
                verdict.views
            )),
        Some(message) => {
            let edited = crate::glsl::es::is_starter(opts.term, OUTLINE, &source).map(|s| !s);
            let mut d =
                diagnose_edge_outline(&kernel, opts.term, &models, (OUTLINE, seed), edited)?;
            if d.verdict == "pass" {
                d.verdict = "fail";
                d.sentence = format!("{OUTLINE}: {message}");
            }
            d
        }
    };
    summary.diagnosis.push(diagnosis);
    Ok(())
}

/// The text of the term's `file` in the folder and the path it was read from; where it cannot
/// be read, the file is stopped in `summary` and `None`.
fn read_or_stop(
    opts: &WebglOptions,
    file: &str,
    summary: &mut Summary,
) -> Option<(String, String)> {
    let path = opts.dir.join(file);
    let origin = path.display().to_string();
    match std::fs::read_to_string(&path) {
        Ok(source) => {
            summary.shader_files.yours.push(origin.clone());
            Some((origin, source))
        }
        Err(e) => {
            stop(summary, file, format!("{origin}: cannot be read: {e}"));
            None
        }
    }
}

/// `file` stopped in `summary` by `error`: its check did not run.
fn stop(summary: &mut Summary, file: &str, error: String) {
    summary.stopped.push(StoppedFile {
        file: file.into(),
        error,
        checks: vec![file.into()],
    });
}

/// A file's check for the summary: `checked` in `unit`, failed where `message` says how.
fn file_check(
    file: &str,
    (checked, unit): (usize, &str),
    ambiguous: usize,
    message: Option<String>,
    started: Instant,
) -> CheckSummary {
    CheckSummary {
        name: file.into(),
        unit: unit.into(),
        checked: checked as u64,
        failures: u64::from(message.is_some()),
        ambiguous: ambiguous as u64,
        message,
        record: None,
        failure: None,
        seconds: started.elapsed().as_secs_f64(),
    }
}

/// A failing file's verdict: the slips the diagnosis `found` names, in its sentence; where
/// none explains it, what the check found (`message`) and the diagnosis's sentence.
fn failed(file: &str, message: &str, found: EsDiagnosis) -> FileDiagnosis {
    let sentence = if found.slips.is_empty() {
        format!("{file}: {message}; {}", found.sentence)
    } else {
        format!("{file}: {}", found.sentence)
    };
    verdict_of(file, "fail", found.slips, sentence)
}

/// A file's verdict, its slips and its sentence for the summary's diagnosis.
fn verdict_of(
    file: &str,
    verdict: &'static str,
    slips: Vec<&'static str>,
    sentence: String,
) -> FileDiagnosis {
    FileDiagnosis {
        file: file.into(),
        verdict,
        slips,
        alternatives: Vec::new(),
        sentence,
        terms: Vec::new(),
        pictures: None,
    }
}
