//! A student's inflated outline (`outline.vert`, Fall 2022 on) per vertex: the clip position
//! it writes, held to the reference's bounds ([`crate::reference::inflate_bounds`]).
//!
//! The file, compiled as per-vertex kernels that write `gl_Position`
//! ([`crate::glsl::es::compile_vertex_kernels`]), runs one random vertex per pixel of a
//! full-screen draw: its object-space position and normal (of any length), a model matrix that
//! moves, turns and stretches it (non-uniformly, so that the normal matrix is not the model
//! matrix), a view from a random eye towards a random target (a view that looks at the origin
//! moves a normal taken as a point along z alone, which the inflation drops), a perspective
//! projection, and a thickness from 0 to 0.3 (the app's slider reaches 0.05).
//!
//! A share of the vertices have normals that face the camera: the view normal's x and y are
//! 10⁻⁴ to 10⁻¹·⁵ of its length, where the direction turns fast with rounding and the bounds
//! follow it; a smaller share face it exactly (x and y 0 in every order of the arithmetic),
//! where the course's formula normalises a zero vector, which GLSL ES leaves undefined: any
//! position is accepted there, as the reference gives none ([`crate::reference::inflate`]).

use glam::{DMat4, DQuat, DVec3, DVec4};

use crate::error::Result;
use crate::glsl::terms::Term;
use crate::harness::es_shading::{
    checked_vertex_kernel, draw_in_halves, run_and_judge_halves, EsKernel,
};
use crate::harness::lights::CASE_WORDS;
use crate::harness::shading::Rng;
use crate::reference::inflate::{self, InflatedVertex};
use crate::reference::inflate_bounds::{inflated_clip, inflated_clip_with, InflateSlip};
use crate::reference::interval::Interval;
use crate::reference::ramp::Ramp;

/// The word of a case that holds the thickness (the `y` of the `vec4` after the texture flag).
const THICKNESS_WORD: usize = 145;

/// One vertex of the outline and the camera it is seen with.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlineCase {
    /// The vertex, its matrices and the thickness.
    pub vertex: InflatedVertex,
    /// Where the camera is, world space.
    pub eye: [f32; 3],
    /// What it looks at.
    pub target: [f32; 3],
}

impl OutlineCase {
    /// Writes the case's words in [`crate::glsl::es::translate::VERTEX_CASE_VEC4S`]'s layout:
    /// a lights case's words (unused but the thickness), the model, view, projection and
    /// normal matrices, then the position and normal attributes.
    pub fn write(&self, slot: &mut [u32]) {
        let v = &self.vertex;
        slot[..CASE_WORDS].fill(0);
        slot[THICKNESS_WORD] = v.thickness.to_bits();
        let mut at = CASE_WORDS;
        for m in [&v.model, &v.view, &v.projection, &v.normal_matrix] {
            for x in m.iter().flatten() {
                slot[at] = x.to_bits();
                at += 1;
            }
        }
        for attribute in [v.position, v.normal] {
            for (k, x) in attribute.iter().enumerate() {
                slot[at + k] = x.to_bits();
            }
            slot[at + 3] = 0;
            at += 4;
        }
    }

    /// The case in words: the vertex in object space, the model matrix, the camera, the
    /// thickness, and where the reference puts the vertex and its normal in view space.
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
        let position = inflate::view_position(v).truncate().into();
        let normal = inflate::view_normal(v).into();
        format!(
            "the vertex at {} with normal {} in object space, the model matrix's rows {} (the normal matrix its inverse transpose), the camera at {} looking at {}, thickness {:.4}; in view space the vertex is at {} with normal {}",
            v3(v.position),
            v3(v.normal),
            rows.join(", "),
            v3(self.eye),
            v3(self.target),
            v.thickness,
            v3(position),
            v3(normal),
        )
    }
}

/// `n` random outline vertices from `seed` (see the module's description).
pub fn random_outline_cases(seed: u64, n: usize) -> Vec<OutlineCase> {
    let mut rng = Rng::new(seed ^ 0x6f75_746c_696e);
    (0..n)
        .map(|i| {
            let mut r = |lo: f64, hi: f64| lo + (hi - lo) * f64::from(rng.unit());
            let exactly_facing = i % 50 == 7;
            let facing = i % 10 == 3;
            let (model, eye, target) = if exactly_facing {
                // No turn, and a camera looking straight down -z: the view's turn is exactly
                // the identity, so a normal along z stays along z in every order.
                let model = DMat4::from_scale_rotation_translation(
                    DVec3::new(r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0)),
                    DQuat::IDENTITY,
                    DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)),
                );
                let (x, y) = (r(-1.0, 1.0), r(-1.0, 1.0));
                (model, DVec3::new(x, y, r(2.0, 5.0)), DVec3::new(x, y, 0.0))
            } else {
                let axis = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0) + 1.5).normalize();
                let model = DMat4::from_scale_rotation_translation(
                    DVec3::new(r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0)),
                    DQuat::from_axis_angle(axis, r(-3.1, 3.1)),
                    DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)),
                );
                let eye = DVec3::new(r(-3.0, 3.0), r(-3.0, 3.0), r(2.0, 5.0));
                let target = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
                (model, eye, target)
            };
            let view = DMat4::look_at_rh(eye, target, DVec3::Y);
            let length = r(0.3, 2.0);
            let normal = if exactly_facing {
                DVec3::new(0.0, 0.0, if r(0.0, 1.0) < 0.5 { -length } else { length })
            } else if facing {
                // The view normal (ε cos φ, ε sin φ, ±1), back to object space: the world
                // normal through the view's inverse turn, then through the model's transpose,
                // which the normal matrix undoes.
                let epsilon = 10f64.powf(r(-4.0, -1.5));
                let phi = r(0.0, std::f64::consts::TAU);
                let z = if r(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
                let in_view = DVec3::new(epsilon * phi.cos(), epsilon * phi.sin(), z);
                let world = view.inverse().transform_vector3(in_view);
                model.transpose().transform_vector3(world).normalize() * length
            } else {
                DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)).normalize_or(DVec3::Z) * length
            };
            let thickness = match i % 16 {
                0 => 0.0,
                1 | 2 => r(0.05, 0.3),
                _ => r(0.0, 0.05),
            };
            let projection = DMat4::perspective_rh_gl(r(0.5, 1.5), r(0.5, 2.0), 0.1, 100.0);
            let f32s = |m: DMat4| m.as_mat4().to_cols_array_2d();
            let v3 = |v: DVec3| v.as_vec3().to_array();
            OutlineCase {
                vertex: InflatedVertex {
                    position: [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)].map(|c| c as f32),
                    normal: v3(normal),
                    model: f32s(model),
                    normal_matrix: f32s(model.inverse().transpose()),
                    view: f32s(view),
                    projection: f32s(projection),
                    thickness: thickness as f32,
                },
                eye: v3(eye),
                target: v3(target),
            }
        })
        .collect()
}

/// The term's `outline.vert` (`source`, read from `origin`) compiled as per-vertex kernels
/// that write the clip position, and their pipelines; first compiled to be drawn, which holds
/// it to GLSL ES's own rules.
pub fn outline_kernel(
    gpu: &crate::gpu::Gpu,
    term: &Term,
    (file, origin, source): (&str, &str, &str),
) -> Result<EsKernel> {
    checked_vertex_kernel(
        gpu,
        term,
        (file, origin, source),
        crate::glsl::es::VertexOutput::Position,
    )
}

/// The clip position of each case, for each value of what GLSL leaves undefined.
fn run(kernel: &EsKernel, cases: &[OutlineCase]) -> Result<Vec<Vec<[f32; 4]>>> {
    // No lookup in a vertex shader: the ramps are bound only because the layout has them.
    let ramp = Ramp::grey([0, 255]);
    let fill = |i: usize, slot: &mut [u32]| cases[i].write(slot);
    kernel.run_with(cases.len(), &fill, (&ramp, &ramp))
}

/// What the per-vertex check found.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlineVerdict {
    /// Vertices run.
    pub checked: usize,
    /// Of them, those whose direction the course's formula leaves undefined (any position is
    /// accepted).
    pub undefined: usize,
    /// Vertices whose clip position lies outside the reference's bounds.
    pub failing: usize,
    /// The first of them, in words.
    pub failure: Option<String>,
}

/// Where `clip` lies outside `bounds`: the component and a sentence.
fn outside(bounds: &[Interval; 4], clip: [f32; 4]) -> Option<String> {
    let k = (0..4).find(|&k| !bounds[k].contains(clip[k]))?;
    Some(format!(
        "the clip position's {} is {:.6}, and the reference allows {:.6} to {:.6}",
        ["x", "y", "z", "w"][k],
        clip[k],
        bounds[k].lo,
        bounds[k].hi
    ))
}

/// Judges `cases` from their clip positions, one list for each value of what GLSL leaves
/// undefined.
fn judge(cases: &[OutlineCase], clips: &[Vec<[f32; 4]>]) -> OutlineVerdict {
    let mut verdict = OutlineVerdict {
        checked: cases.len(),
        undefined: 0,
        failing: 0,
        failure: None,
    };
    for (i, case) in cases.iter().enumerate() {
        let Some(bounds) = inflated_clip(&case.vertex) else {
            verdict.undefined += 1;
            continue;
        };
        let wrong = clips
            .iter()
            .enumerate()
            .find_map(|(u, c)| Some((u, outside(&bounds, c[i])?)));
        if let Some((u, words)) = wrong {
            verdict.failing += 1;
            if verdict.failure.is_none() {
                let undefined = if u > 0 {
                    format!(
                        " only where what GLSL leaves undefined ({}) is {}",
                        crate::glsl::translate::UNDEFINED_RESULTS,
                        crate::glsl::translate::Undefined::Half.words()
                    )
                } else {
                    String::new()
                };
                verdict.failure = Some(format!("{words}{undefined}; at {}", case.describe()));
            }
        }
    }
    verdict
}

/// Judges `outline.vert`, compiled as `kernel` ([`outline_kernel`]), on `n` random vertices of
/// `seed`, drawn and judged in two halves on two cores.
pub fn check_outline_vertex(kernel: &EsKernel, seed: u64, n: usize) -> Result<OutlineVerdict> {
    let halves: Vec<Vec<OutlineCase>> = draw_in_halves(seed, n, random_outline_cases);
    let verdicts = run_and_judge_halves(&halves, |half| run(kernel, half), judge)?;
    let mut total = OutlineVerdict {
        checked: 0,
        undefined: 0,
        failing: 0,
        failure: None,
    };
    for v in verdicts {
        total.checked += v.checked;
        total.undefined += v.undefined;
        total.failing += v.failing;
        total.failure = total.failure.or(v.failure);
    }
    Ok(total)
}

/// How a slip changes what the file computes.
#[derive(Clone, Copy)]
enum Change {
    /// The reference's bounds of the slip.
    Computes(InflateSlip),
    /// The right outline of a changed vertex.
    Vertex(fn(&mut InflatedVertex)),
    /// The right outline with one thickness for every vertex, the value the file's output
    /// shows.
    OneThickness,
}

/// One slip of `outline.vert`: its name, its sentence (`{role}` placeholders stand for the
/// term's names: [`sentence`]) and how it changes the position.
const SLIPS: &[(&str, &str, Change)] = &[
    (
        "the view normal's z left in",
        "the vertex moves along the whole normal, towards the camera too (the view-space normal's z is left in, or the mesh is inflated in world space, which is the same): set the view-space normal's z to 0 before normalising, so that the outline grows across the screen",
        Change::Computes(InflateSlip::ZKept),
    ),
    (
        "the direction not normalised",
        "the direction is not normalised (a `normalize(v);` on its own throws its result away: v = normalize(v)), so each vertex moves by less than {thickness}",
        Change::Computes(InflateSlip::NotNormalised),
    ),
    (
        "the normal taken to view space as a point",
        "the normal is taken to view space with w = 1, so the view's translation moves it: a direction has w = 0, ({view} * vec4(worldNormal, 0.0)).xyz",
        Change::Computes(InflateSlip::NormalAsPoint),
    ),
    (
        "the normal through viewMatrix * normalMatrix",
        "the normal goes through {view} * {normal_matrix} at once, but the normal matrix's fourth row holds the model's translation, which the product carries into the view's: take the world normal first, ({normal_matrix} * vec4({normal}, 0.0)).xyz, then ({view} * vec4(worldNormal, 0.0)).xyz",
        Change::Computes(InflateSlip::ViewTimesNormalMatrix),
    ),
    (
        "the vertex moved after the projection",
        "the vertex is moved in clip space, after {projection}: move the view-space position by {thickness}, then project it",
        Change::Computes(InflateSlip::MovedInClipSpace),
    ),
    (
        "the world normal used in view space",
        "the world-space normal is used as the direction in view space: take it to view space first, ({view} * vec4(worldNormal, 0.0)).xyz",
        Change::Computes(InflateSlip::WorldNormalAsViewNormal),
    ),
    (
        "the mesh inflated in object space",
        "the mesh is inflated in object space, before the transforms: move the position in view space, along the view-space normal with its z set to 0",
        Change::Computes(InflateSlip::InflatedInObjectSpace),
    ),
    (
        "the normal through the model matrix",
        "the normal is taken to world space by {model}, which turns it wrongly where the model is stretched: the world normal is ({normal_matrix} * vec4({normal}, 0.0)).xyz",
        Change::Vertex(|v| v.normal_matrix = v.model),
    ),
    (
        "the model matrix left out",
        "the position and normal go to view space from object space: take them to world space first, by {model} and {normal_matrix}",
        Change::Vertex(|v| {
            v.model = glam::Mat4::IDENTITY.to_cols_array_2d();
            v.normal_matrix = v.model;
        }),
    ),
    (
        "the thickness hard-coded",
        "the vertex moves by a constant ({value}), not by {thickness}, which the app sets (its slider changes it)",
        Change::OneThickness,
    ),
];

/// The names of the slips the diagnosis can name.
pub fn slip_names() -> Vec<&'static str> {
    SLIPS.iter().map(|s| s.0).collect()
}

/// `text` with each `{role}` placeholder replaced by the term's name in `file`.
fn sentence(text: &str, term: &Term, file: &str) -> String {
    use crate::glsl::terms::Role;
    let name = |role: Role, fallback: &'static str| term.name_in(file, role).unwrap_or(fallback);
    text.replace("{thickness}", name(Role::Thickness, "thickness"))
        .replace("{view}", name(Role::ViewMatrix, "viewMatrix"))
        .replace("{model}", name(Role::ModelMatrix, "modelMatrix"))
        .replace("{normal_matrix}", name(Role::NormalMatrix, "normalMatrix"))
        .replace(
            "{projection}",
            name(Role::ProjectionMatrix, "projectionMatrix"),
        )
        .replace("{normal}", name(Role::NormalAttribute, "normal"))
}

/// The thickness the clip position shows: how far the view position the inverse projection
/// gives lies from the vertex's own, in view space.
fn shown_thickness(case: &OutlineCase, clip: [f32; 4]) -> f64 {
    let v = &case.vertex;
    let m = |a: &[[f32; 4]; 4]| DMat4::from_cols_array_2d(&a.map(|c| c.map(f64::from)));
    let at = m(&v.projection).inverse() * DVec4::from(clip.map(f64::from));
    let own = m(&v.view) * m(&v.model) * DVec3::from(v.position.map(f64::from)).extend(1.0);
    (at.truncate() - own.truncate()).length()
}

/// `x` to two significant digits, as a constant in a shader is written.
fn two_digits(x: f64) -> f32 {
    if x <= 0.0 {
        return 0.0;
    }
    let scale = 10f64.powi(1 - x.log10().floor() as i32);
    ((x * scale).round() / scale) as f32
}

/// What is wrong with a failing `outline.vert` of `term`, compiled as `kernel`: the slips whose
/// bounds hold every vertex of a batch of `seed`, in the course's words.
pub fn diagnose_outline(
    kernel: &EsKernel,
    term: &Term,
    file: &str,
    seed: u64,
) -> Result<crate::harness::es_diagnose::EsDiagnosis> {
    const BATCH: usize = 2048;
    let cases: Vec<OutlineCase> = random_outline_cases(seed ^ 0x0d1a_6e05, BATCH)
        .into_iter()
        .filter(|c| inflated_clip(&c.vertex).is_some())
        .collect();
    let clips = &run(kernel, &cases)?[0];
    // The thickness shown by the vertices that moved most, to two digits.
    let value = cases
        .iter()
        .zip(clips)
        .filter(|(c, _)| c.vertex.thickness > 0.01)
        .map(|(c, clip)| shown_thickness(c, *clip))
        .find(|t| t.is_finite())
        .map_or(0.0, two_digits);
    let mut found: Vec<(&'static str, String)> = Vec::new();
    for (name, text, change) in SLIPS {
        let explains = cases.iter().zip(clips).all(|(c, clip)| {
            let mut v = c.vertex;
            let bounds = match change {
                Change::Computes(slip) => inflated_clip_with(&v, Some(*slip)),
                Change::Vertex(f) => {
                    f(&mut v);
                    inflated_clip(&v)
                }
                Change::OneThickness => {
                    v.thickness = value;
                    inflated_clip(&v)
                }
            };
            bounds.is_none_or(|b| outside(&b, *clip).is_none())
        });
        if explains {
            let text = text.replace("{value}", &value.to_string());
            found.push((name, sentence(&text, term, file)));
        }
    }
    let slips: Vec<&'static str> = found.iter().map(|(n, _)| *n).collect();
    let sentence = match found.as_slice() {
        [] => format!(
            "none of the known slips explains it: compare it with the solution `artrender shaders export DIR --glsl --course {}` writes",
            term.name
        ),
        [(_, one)] => one.clone(),
        _ => format!("one of these explains it equally well: {}", slips.join("; ")),
    };
    Ok(crate::harness::es_diagnose::EsDiagnosis { slips, sentence })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every random vertex's reference position lies in its bounds, the facing ones have tiny
    /// view x and y, and the exactly facing ones have no direction.
    #[test]
    fn random_vertices_are_in_their_own_bounds() {
        let cases = random_outline_cases(5, 3000);
        let mut undefined = 0;
        for (i, c) in cases.iter().enumerate() {
            match (inflate::inflated_clip(&c.vertex), inflated_clip(&c.vertex)) {
                (Some(clip), Some(b)) => {
                    for k in 0..4 {
                        assert!(
                            b[k].contains(clip[k]),
                            "{i} {k}: {} not in {:?}",
                            clip[k],
                            b[k]
                        );
                    }
                }
                (_, None) => undefined += 1,
                (None, Some(b)) => panic!("{i}: no scalar direction, bounds {b:?}"),
            }
            if i % 10 == 3 && i % 50 != 7 {
                let n = inflate::view_normal(&c.vertex);
                assert!(n.truncate().length() < 0.05 * n.length(), "{i}: {n}");
            }
        }
        assert_eq!(undefined, cases.len() / 50, "only the exactly facing ones");
    }

    #[test]
    fn constants_are_read_to_two_digits() {
        assert_eq!(two_digits(0.019_999_4), 0.02);
        assert_eq!(two_digits(0.012_51), 0.013);
        assert_eq!(two_digits(0.0), 0.0);
    }
}
