//! A student's normal-mapping vertex shader (`normal.vert`, Fall 2022 on) per vertex: the
//! tangent-space position, eye and lights it passes on, and its clip position, held to the
//! reference's bounds ([`crate::reference::normal_map_bounds`]).
//!
//! The file, compiled as per-vertex kernels that write [`TANGENT_PARTS`] results a vertex
//! ([`VertexOutput::Tangent`]), runs one random vertex per case: its object-space position,
//! normal and tangent (half the tangents orthogonal to the normal, half not, as the app's
//! averaged tangents are not), a model matrix that moves, turns and stretches it, its inverse
//! transpose as the normal matrix, a random view and projection, and the lights and eye of
//! [`crate::harness::lights`]'s cases. The course accepts the world tangent by the model
//! matrix or by the normal matrix ([`TangentBy`]), so a file passes when every vertex holds to
//! one of the two.

use glam::{DMat4, DQuat, DVec3};

use crate::error::Result;
use crate::glsl::es::translate::TANGENT_PARTS;
use crate::glsl::es::VertexOutput;
use crate::glsl::terms::Term;
use crate::harness::es_diagnose::EsDiagnosis;
use crate::harness::es_shading::{
    checked_vertex_kernel, draw_in_halves, run_and_judge_halves, EsKernel,
};
use crate::harness::lights::{case_stream, LightsCase, CASE_WORDS};
use crate::harness::shading::Rng;
use crate::reference::interval::Interval;
use crate::reference::normal_map::{TangentBy, TangentVertex, TANGENT_BY};
use crate::reference::normal_map_bounds::{
    tangent_outputs_with, TangentBounds, TangentScene, TangentSlip,
};
use crate::reference::ramp::Ramp;

/// One vertex: the lights and eye of `case`, the vertex, and the camera's matrices.
#[derive(Clone, Debug, PartialEq)]
pub struct TangentCase {
    /// The lights (`numLights` of them), the eye and the vertex colour.
    pub case: LightsCase,
    /// The vertex and its model's matrices.
    pub vertex: TangentVertex,
    /// The view matrix, column-major.
    pub view: [[f32; 4]; 4],
    /// The projection matrix, column-major.
    pub projection: [[f32; 4]; 4],
}

impl TangentCase {
    /// Writes the case's words in [`crate::glsl::es::translate::VERTEX_CASE_VEC4S`]'s layout:
    /// the lights case, the model, view, projection and normal matrices, then the position,
    /// normal and tangent attributes.
    pub fn write(&self, slot: &mut [u32]) {
        slot[..CASE_WORDS].copy_from_slice(&self.case.words());
        let v = &self.vertex;
        let mut at = CASE_WORDS;
        for m in [&v.model, &self.view, &self.projection, &v.normal_matrix] {
            for x in m.iter().flatten() {
                slot[at] = x.to_bits();
                at += 1;
            }
        }
        for attribute in [v.position, v.normal, v.tangent] {
            for (k, x) in attribute.iter().enumerate() {
                slot[at + k] = x.to_bits();
            }
            slot[at + 3] = 0;
            at += 4;
        }
    }

    /// The bounds of what the vertex shader writes, the tangent taken as `by` says, with
    /// `slip` made.
    fn bounds(&self, by: TangentBy, slip: Option<TangentSlip>) -> Option<TangentBounds> {
        let lights: Vec<[f32; 3]> = self.case.lights[..self.case.count]
            .iter()
            .map(|l| l.position)
            .collect();
        let scene = TangentScene {
            eye: self.case.eye_position,
            lights: &lights,
            view: &self.view,
            projection: &self.projection,
        };
        tangent_outputs_with(&self.vertex, &scene, by, slip)
    }

    /// The case in words: the vertex, its model matrix, the eye and the lights.
    pub fn describe(&self) -> String {
        let v3 = |a: [f32; 3]| format!("({:.4}, {:.4}, {:.4})", a[0], a[1], a[2]);
        let v = &self.vertex;
        let rows: Vec<String> = (0..3)
            .map(|r| {
                let m = &v.model;
                format!(
                    "({:.4}, {:.4}, {:.4}, {:.4})",
                    m[0][r], m[1][r], m[2][r], m[3][r]
                )
            })
            .collect();
        let lights: Vec<String> = self.case.lights[..self.case.count]
            .iter()
            .map(|l| v3(l.position))
            .collect();
        format!(
            "the vertex at {} with normal {} and tangent {} in object space, the model matrix's rows {} (the normal matrix its inverse transpose); the eye at {}, the lights at {} (world space)",
            v3(v.position),
            v3(v.normal),
            v3(v.tangent),
            rows.join(", "),
            v3(self.case.eye_position),
            lights.join(", "),
        )
    }
}

/// `n` random vertices from `seed` (see the module's description).
pub fn random_tangent_cases(seed: u64, n: usize) -> Vec<TangentCase> {
    let mut rng = Rng::new(seed ^ 0x7461_6e67);
    case_stream(seed)
        .take(n)
        .enumerate()
        .map(|(i, case)| {
            let mut r = |lo: f64, hi: f64| lo + (hi - lo) * f64::from(rng.unit());
            let axis = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0) + 1.5).normalize();
            let model = DMat4::from_scale_rotation_translation(
                DVec3::new(r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0)),
                DQuat::from_axis_angle(axis, r(-3.1, 3.1)),
                DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)),
            );
            let normal = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0))
                .normalize_or(DVec3::Z)
                * r(0.5, 1.5);
            let other = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
            // Half the tangents orthogonal to the normal; the others at least 20° from it.
            let tangent = if i % 2 == 0 {
                normal.cross(other).normalize_or(DVec3::X) * r(0.5, 1.5)
            } else {
                let t = other.normalize_or(DVec3::X);
                if t.dot(normal.normalize()).abs() > 0.94 {
                    normal.any_orthonormal_vector() + 0.3 * t
                } else {
                    t
                }
            };
            let eye = DVec3::new(r(-3.0, 3.0), r(-3.0, 3.0), r(2.0, 5.0));
            let target = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
            let f32s = |m: DMat4| m.as_mat4().to_cols_array_2d();
            let v3 = |v: DVec3| v.as_vec3().to_array();
            TangentCase {
                case,
                vertex: TangentVertex {
                    position: [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)].map(|c| c as f32),
                    normal: v3(normal),
                    tangent: v3(tangent),
                    model: f32s(model),
                    normal_matrix: f32s(model.inverse().transpose()),
                },
                view: f32s(DMat4::look_at_rh(eye, target, DVec3::Y)),
                projection: f32s(DMat4::perspective_rh_gl(
                    r(0.5, 1.5),
                    r(0.5, 2.0),
                    0.1,
                    100.0,
                )),
            }
        })
        .collect()
}

/// The term's `normal.vert` (`source`, read from `origin`) compiled to be drawn (GLSL ES's own
/// rules), then as per-vertex kernels that write the tangent-space vectors.
pub fn tangent_kernel(
    gpu: &crate::gpu::Gpu,
    term: &Term,
    (file, origin, source): (&str, &str, &str),
) -> Result<EsKernel> {
    checked_vertex_kernel(gpu, term, (file, origin, source), VertexOutput::Tangent)
}

/// Each case's results, [`TANGENT_PARTS`] of them, for each value of what GLSL leaves
/// undefined.
fn run(kernel: &EsKernel, cases: &[TangentCase]) -> Result<Vec<Vec<[f32; 4]>>> {
    let ramp = Ramp::grey([0, 255]);
    let fill = |i: usize, slot: &mut [u32]| cases[i].write(slot);
    kernel.run_with(cases.len(), &fill, (&ramp, &ramp))
}

/// Where the results of one vertex (`parts`, [`TANGENT_PARTS`] of them) lie outside `b`: the
/// output and a sentence.
fn outside(b: &TangentBounds, parts: &[[f32; 4]]) -> Option<String> {
    let axes = ["x", "y", "z", "w"];
    let vec3 = |name: String, i: &[Interval; 3], got: [f32; 4]| {
        (0..3).find(|&k| !i[k].contains(got[k])).map(|k| {
            format!(
                "{name}'s {} is {:.6}, and the reference allows {:.6} to {:.6}",
                axes[k], got[k], i[k].lo, i[k].hi
            )
        })
    };
    vec3("the tangent-space position".into(), &b.position, parts[0])
        .or_else(|| vec3("the tangent-space eye".into(), &b.eye, parts[1]))
        .or_else(|| {
            b.lights.iter().enumerate().find_map(|(k, l)| {
                vec3(
                    format!("light {k}'s tangent-space position"),
                    l,
                    parts[2 + k],
                )
            })
        })
        .or_else(|| {
            let clip = parts[TANGENT_PARTS as usize - 1];
            (0..4).find(|&k| !b.clip[k].contains(clip[k])).map(|k| {
                format!(
                    "the clip position's {} is {:.6}, and the reference allows {:.6} to {:.6}",
                    axes[k], clip[k], b.clip[k].lo, b.clip[k].hi
                )
            })
        })
}

/// What the per-vertex check found.
#[derive(Clone, Debug, PartialEq)]
pub struct TangentVerdict {
    /// Vertices run.
    pub checked: usize,
    /// The way of taking the tangent every vertex holds to, `None` where the file fails.
    pub by: Option<TangentBy>,
    /// Under the way it comes closest to: the failing vertices and the first, in words.
    pub failing: usize,
    /// The first failure.
    pub failure: Option<String>,
}

/// The way `by` in words.
pub fn tangent_words(by: TangentBy) -> &'static str {
    match by {
        TangentBy::Model => "the tangent taken to world space by the model matrix",
        TangentBy::NormalMatrix => "the tangent taken to world space by the normal matrix",
    }
}

/// Judges `cases` under each way of taking the tangent: failing counts and first failures.
fn judge(cases: &[TangentCase], results: &[Vec<[f32; 4]>]) -> [(usize, Option<String>); 2] {
    let parts = TANGENT_PARTS as usize;
    let mut out: [(usize, Option<String>); 2] = Default::default();
    for (i, case) in cases.iter().enumerate() {
        for (w, by) in TANGENT_BY.iter().enumerate() {
            let Some(b) = case.bounds(*by, None) else {
                continue;
            };
            let wrong = results
                .iter()
                .find_map(|r| outside(&b, &r[i * parts..(i + 1) * parts]));
            if let Some(words) = wrong {
                out[w].0 += 1;
                out[w].1.get_or_insert_with(|| {
                    format!("{words} ({}); at {}", tangent_words(*by), case.describe())
                });
            }
        }
    }
    out
}

/// Judges `normal.vert`, compiled as `kernel` ([`tangent_kernel`]), on `n` random vertices of
/// `seed`, drawn and judged in two halves on two cores.
pub fn check_tangent_vertex(kernel: &EsKernel, seed: u64, n: usize) -> Result<TangentVerdict> {
    let halves: Vec<Vec<TangentCase>> = draw_in_halves(seed, n, random_tangent_cases);
    let judged = run_and_judge_halves(&halves, |half| run(kernel, half), judge)?;
    Ok(verdict(n, &judged))
}

/// The verdict on `cases` of a vertex stage that wrote `results` for them, [`TANGENT_PARTS`]
/// a case (one run, nothing undefined in it: artrender's WGSL `normal_map.wgsl`).
pub fn judge_results(cases: &[TangentCase], results: Vec<[f32; 4]>) -> TangentVerdict {
    verdict(cases.len(), &[judge(cases, &[results])])
}

/// The verdict of `n` vertices from the judgements of their parts: the way of taking the
/// tangent every vertex holds to, or the way that comes closest and its first failure.
fn verdict(n: usize, judged: &[[(usize, Option<String>); 2]]) -> TangentVerdict {
    let mut total: [(usize, Option<String>); 2] = Default::default();
    for j in judged {
        for w in 0..2 {
            total[w].0 += j[w].0;
            if total[w].1.is_none() {
                total[w].1 = j[w].1.clone();
            }
        }
    }
    let passing = (0..2).find(|&w| total[w].0 == 0);
    let closest = passing.unwrap_or(if total[0].0 <= total[1].0 { 0 } else { 1 });
    TangentVerdict {
        checked: n,
        by: passing.map(|w| TANGENT_BY[w]),
        failing: if passing.is_some() {
            0
        } else {
            total[closest].0
        },
        failure: if passing.is_some() {
            None
        } else {
            total[closest].1.clone()
        },
    }
}

/// The slips of `normal.vert`: name, sentence (`{role}` placeholders stand for the term's
/// names) and what it computes.
const SLIPS: &[(&str, &str, TangentSlip)] = &[
    (
        "the TBN matrix left the identity",
        "the TBN matrix is still the identity, as the starter has it, so every vector stays in world space: build it from the world tangent and normal, transpose(mat3(T, B, N))",
        TangentSlip::Identity,
    ),
    (
        "the TBN matrix not transposed",
        "the TBN matrix is mat3(T, B, N), which takes tangent space to world space: world vectors go to tangent space by its transpose, transpose(mat3(T, B, N))",
        TangentSlip::NotTransposed,
    ),
    (
        "the TBN matrix built in object space",
        "the TBN matrix is built from {tangent} and {normal} as they are, in object space: take them to world space first, the normal by {normal_matrix}",
        TangentSlip::InObjectSpace,
    ),
    (
        "the tangent not made orthogonal",
        "the tangent is not made orthogonal to the normal (the app's tangents are averaged and are not): T = normalize(T - dot(T, N) * N) before the bitangent",
        TangentSlip::NoGramSchmidt,
    ),
    (
        "the bitangent reversed",
        "the bitangent points the wrong way: it is cross(N, T)",
        TangentSlip::BitangentReversed,
    ),
    (
        "the normal through the model matrix",
        "the normal is taken to world space by {model}, which turns it wrongly where the model is stretched: normalize(({normal_matrix} * vec4({normal}, 0.0)).xyz)",
        TangentSlip::NormalByModel,
    ),
    (
        "the position left in world space",
        "{position_out} is the world position: take it to tangent space, tbn * worldPosition",
        TangentSlip::PositionInWorld,
    ),
    (
        "the position from object space",
        "{position_out} is the object-space position through the TBN matrix: the world position is ({model} * vec4({position}, 1)).xyz",
        TangentSlip::ObjectPosition,
    ),
    (
        "the eye left in world space",
        "{eye_out} is the world-space eye: take it to tangent space, tbn * {eye}",
        TangentSlip::EyeInWorld,
    ),
    (
        "the lights left in world space",
        "{lights_out} are the world-space lights: take each to tangent space, tbn * {lights}[i]",
        TangentSlip::LightsInWorld,
    ),
];

/// The names of the slips the diagnosis can name.
pub fn slip_names() -> Vec<&'static str> {
    SLIPS.iter().map(|s| s.0).collect()
}

/// What is wrong with a failing `normal.vert` of `term`, compiled as `kernel`: the slips whose
/// bounds hold every vertex of a batch of `seed` under one way of taking the tangent.
pub fn diagnose_tangent_vertex(
    kernel: &EsKernel,
    term: &Term,
    file: &str,
    seed: u64,
) -> Result<EsDiagnosis> {
    use crate::glsl::terms::Role;
    let cases = random_tangent_cases(seed ^ 0xd1a6_7a6e, 1024);
    let results = &run(kernel, &cases)?[0];
    let parts = TANGENT_PARTS as usize;
    let name = |role: Role, fallback: &'static str| term.name_in(file, role).unwrap_or(fallback);
    let mut slips = Vec::new();
    let mut sentences = Vec::new();
    for (slip, text, computes) in SLIPS {
        let explains = TANGENT_BY.iter().any(|by| {
            cases.iter().enumerate().all(|(i, c)| {
                c.bounds(*by, Some(*computes))
                    .is_none_or(|b| outside(&b, &results[i * parts..(i + 1) * parts]).is_none())
            })
        });
        if explains {
            slips.push(*slip);
            sentences.push(
                text.replace("{tangent}", name(Role::TangentAttribute, "tangent"))
                    .replace("{normal_matrix}", name(Role::NormalMatrix, "normalMatrix"))
                    .replace("{normal}", name(Role::NormalAttribute, "normal"))
                    .replace("{model}", name(Role::ModelMatrix, "modelMatrix"))
                    .replace(
                        "{position_out}",
                        name(Role::TangentPosition, "tangentVertPosition"),
                    )
                    .replace("{position}", name(Role::PositionAttribute, "position"))
                    .replace(
                        "{eye_out}",
                        name(Role::TangentEyePosition, "tangentEyePosition"),
                    )
                    .replace("{eye}", name(Role::EyePosition, "eyePosition"))
                    .replace(
                        "{lights_out}",
                        name(Role::TangentLightPositions, "tangentLightPositions"),
                    )
                    .replace("{lights}", name(Role::LightPositions, "lightPositions")),
            );
        }
    }
    let sentence = match sentences.as_slice() {
        [] => format!(
            "none of the known slips explains it: compare it with the solution `artrender shaders export DIR --glsl --course {}` writes",
            term.name
        ),
        [one] => one.clone(),
        _ => format!("one of these explains it equally well: {}", slips.join("; ")),
    };
    Ok(EsDiagnosis { slips, sentence })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::normal_map as scalar;

    /// Every random vertex's scalar outputs lie in its bounds under either way of taking the
    /// tangent, and half the tangents are orthogonal to the normal.
    #[test]
    fn random_vertices_are_in_their_own_bounds() {
        for (i, c) in random_tangent_cases(9, 2000).iter().enumerate() {
            for by in TANGENT_BY {
                let b = c.bounds(by, None).expect("defined");
                let rows = scalar::tbn(&c.vertex, by);
                let p = scalar::to_tangent(&rows, scalar::world_position(&c.vertex));
                assert!((0..3).all(|k| b.position[k].contains(p[k])), "{i}");
            }
            let v = &c.vertex;
            let (n, t) = (glam::Vec3::from(v.normal), glam::Vec3::from(v.tangent));
            assert_eq!(
                n.normalize().dot(t.normalize()).abs() < 1e-5,
                i % 2 == 0,
                "{i}"
            );
        }
    }
}
