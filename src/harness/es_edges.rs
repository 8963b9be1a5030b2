//! Spring 2022's outline (`outline.vert`): the C++ course's Card & Mitchell edge mesh in the
//! WebGL2 course's names (`position normal leftNormal rightNormal`, `modelViewMatrix` = V·M,
//! `normalMatrix` its inverse transpose), held to the same reference as the C++ course's
//! outline ([`crate::harness::edges`]).
//!
//! The file, compiled as per-vertex kernels that write `gl_Position`
//! ([`crate::harness::es_outline::outline_kernel`]), runs every edge-quad vertex of the
//! built-in models in random views (orbits, fields of view, model transforms with non-uniform
//! scale, thicknesses), each view's matrices set as the term's table names them. Every
//! vertex's clip position is judged as the C++ course's `outline.vert` is, from the clip
//! position alone ([`check_edges_by_clip`]): it must follow from the vertex staying put or
//! from its displacement, and where the two are told apart, the one it follows must be the
//! reference's silhouette decision.

use crate::error::Result;
use crate::glsl::terms::{Role, Term};
use crate::harness::diagnose::{diagnose_outline_by, FileDiagnosis};
use crate::harness::edges::{check_edges_by_clip, EdgeStats};
use crate::harness::es_shading::EsKernel;
use crate::harness::lights::CASE_WORDS;
use crate::harness::properties::View;
use crate::harness::shading::Rng;
use crate::reference::cases::OutlineResult;
use crate::reference::edge_mesh::{EdgeMesh, EdgeVertex};
use crate::reference::ramp::Ramp;
use crate::reference::scene::{Frame, Scene};

/// The word of a case that holds the thickness (as [`crate::harness::es_outline`]'s).
const THICKNESS_WORD: usize = 145;

/// The aspect of the views' frames.
const ASPECT: f32 = 64.0 / 48.0;

/// Writes edge-quad vertex `v` seen in `frame` in the per-vertex kernel's layout
/// ([`crate::glsl::es::translate::VERTEX_CASE_VEC4S`]): the thickness, the model-view matrix
/// in the model matrix's place, the identity as the view, the projection, the model-view's
/// normal matrix in the normal matrix's place, then the four attributes.
fn write(frame: &Frame, v: &EdgeVertex, slot: &mut [u32]) {
    slot[..CASE_WORDS].fill(0);
    slot[THICKNESS_WORD] = frame.thickness.to_bits();
    let identity = glam::Mat4::IDENTITY.to_cols_array_2d();
    let mut at = CASE_WORDS;
    for m in [
        &frame.model_view,
        &identity,
        &frame.proj,
        &frame.normal_matrix,
    ] {
        for x in m.iter().flatten() {
            slot[at] = x.to_bits();
            at += 1;
        }
    }
    for attribute in [v.position, v.normal, v.left_normal, v.right_normal] {
        for (k, x) in attribute.iter().enumerate() {
            slot[at + k] = x.to_bits();
        }
        slot[at + 3] = 0;
        at += 4;
    }
}

/// The clip position the kernel writes for each of `vertices` seen in `frame`, as outline
/// results (only `clip` is read), for each value of what GLSL leaves undefined.
fn clips(
    kernel: &EsKernel,
    frame: &Frame,
    vertices: &[EdgeVertex],
) -> Result<Vec<Vec<OutlineResult>>> {
    let ramp = Ramp::grey([0, 255]);
    let fill = |i: usize, slot: &mut [u32]| write(frame, &vertices[i], slot);
    let runs = kernel.run_with(vertices.len(), &fill, (&ramp, &ramp))?;
    Ok(runs
        .into_iter()
        .map(|clips| {
            clips
                .into_iter()
                .map(|clip| OutlineResult {
                    clip,
                    displaced: [0.0; 3],
                    silhouette: 0,
                })
                .collect()
        })
        .collect())
}

/// `n` random views of `models` models from `seed`: the C++ edge check's ranges.
fn random_views(seed: u64, models: usize, n: usize) -> Vec<View> {
    let mut rng = Rng::new(seed ^ 0x00ed_6e5a);
    let mut r = |lo: f32, hi: f32| lo + (hi - lo) * rng.unit();
    (0..n)
        .map(|k| View {
            model: k % models,
            yaw: r(-180.0, 180.0),
            pitch: r(-85.0, 85.0),
            distance: r(2.5, 8.0),
            fovy: r(15.0, 70.0),
            scale: [r(0.4, 2.0), r(0.4, 2.0), r(0.4, 2.0)],
            rotation: (
                [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)],
                r(0.0, std::f32::consts::TAU),
            ),
            translation: [r(-0.3, 0.3), r(-0.3, 0.3), r(-0.3, 0.3)],
            thickness: r(0.002, 0.05),
        })
        .collect()
}

/// What the edge check found.
#[derive(Clone, Debug, Default)]
pub struct EdgeVerdict {
    /// The counts over every view.
    pub stats: EdgeStats,
    /// Views run.
    pub views: usize,
    /// The first failure, in words.
    pub failure: Option<String>,
}

/// Judges Spring 2022's `outline.vert`, compiled as `kernel`, on `views` random views of
/// `models` (name and edge mesh) from `seed`.
pub fn check_edge_outline(
    kernel: &EsKernel,
    models: &[(&str, EdgeMesh)],
    seed: u64,
    views: usize,
) -> Result<EdgeVerdict> {
    let mut verdict = EdgeVerdict {
        views,
        ..EdgeVerdict::default()
    };
    for view in random_views(seed, models.len(), views) {
        let (name, edges) = &models[view.model];
        let frame = view.scene().frame(ASPECT);
        let mut failing: Vec<usize> = Vec::new();
        for (u, results) in clips(kernel, &frame, &edges.vertices)?.iter().enumerate() {
            let mut stats = check_edges_by_clip(&frame, &edges.vertices, results);
            if u > 0 {
                // The second run only adds the vertices that fail where GLSL's undefined
                // results are a number.
                stats = EdgeStats {
                    mismatches: stats
                        .mismatches
                        .into_iter()
                        .filter(|m| !failing.contains(&m.vertex))
                        .collect(),
                    ..EdgeStats::default()
                };
            }
            failing.extend(stats.mismatches.iter().map(|m| m.vertex));
            if let (None, Some(m)) = (&verdict.failure, stats.mismatches.first()) {
                let undefined = if u > 0 {
                    format!(
                        " only where what GLSL leaves undefined ({}) is {}",
                        crate::glsl::translate::UNDEFINED_RESULTS,
                        crate::glsl::translate::Undefined::Half.words()
                    )
                } else {
                    String::new()
                };
                verdict.failure = Some(format!(
                    "edge-quad vertex {} of {} (edge {}) of the {name}: {}{undefined}; at {}",
                    m.vertex,
                    edges.vertices.len(),
                    m.vertex / 4,
                    m.error,
                    view.describe()
                ));
            }
            verdict.stats.merge(stats);
        }
    }
    Ok(verdict)
}

/// Diagnoses a failing Spring 2022 `outline.vert` of `term`, compiled as `kernel`, as the C++
/// course's is ([`crate::harness::diagnose::diagnose_outline`]), on the views of its
/// diagnosis; the sentence in the term's names.
pub fn diagnose_edge_outline(
    kernel: &EsKernel,
    term: &Term,
    models: &[(&str, EdgeMesh)],
    (file, seed): (&str, u64),
    edited: Option<bool>,
) -> Result<FileDiagnosis> {
    let edges: Vec<&EdgeMesh> = models.iter().map(|(_, e)| e).collect();
    let run = |model: usize, scene: &Scene| -> Result<Vec<OutlineResult>> {
        let frame = scene.frame(ASPECT);
        Ok(clips(kernel, &frame, &models[model].1.vertices)?.swap_remove(0))
    };
    let mut d = diagnose_outline_by(&edges, &run, seed, file, edited)?;
    d.sentence = in_term_names(&d.sentence, term, file);
    Ok(d)
}

/// A sentence of the C++ course's catalogue in the names `file` of `term` declares.
fn in_term_names(sentence: &str, term: &Term, file: &str) -> String {
    let name = |role: Role, fallback: &'static str| term.name_in(file, role).unwrap_or(fallback);
    let model_view = name(Role::ModelViewMatrix, "modelViewMatrix");
    let position = name(Role::PositionAttribute, "position");
    sentence
        .replace(
            "model_view_matrix · vertex",
            &format!("{model_view} · {position}"),
        )
        .replace(
            "position_in_eye_space",
            &format!("({model_view} · {position})"),
        )
        .replace("model_view_matrix", model_view)
        .replace("left_normal", name(Role::LeftNormal, "leftNormal"))
        .replace("right_normal", name(Role::RightNormal, "rightNormal"))
}
