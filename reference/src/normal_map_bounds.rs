//! The interval each GPU result of [`crate::normal_map`] may lie in, function by function
//! under the same names, in [`crate::interval`] arithmetic.
//!
//! Products of matrices and vectors are bounded in any association ([`iv::mat4_chain_vec4`]).
//! The tangent may be normalised before Gram-Schmidt or not (the result is normalised after,
//! so only rounding differs: [`crate::inflate_bounds::any_scale`]); the bitangent may be
//! normalised or not (N × T of unit orthogonal vectors is unit up to rounding: the hull). The
//! TBN matrix may be `transpose(mat3(T, B, N))` or `inverse(mat3(T, B, N))`: each row is
//! widened by [`INVERSE_ALLOWANCE`], which holds the inverse of a matrix within 10⁻⁶ of
//! orthonormal.
//!
//! [`tangent_outputs_with`] also bounds what a slip computes ([`TangentSlip`]), for the
//! diagnosis.

use crate::inflate_bounds::any_scale;
use crate::interval::{self as iv, Interval};
use crate::normal_map::{TangentBy, TangentVertex};

/// How far a row of `inverse(mat3(T, B, N))` may lie from the transpose's, per component: its
/// cofactors (two products and a difference, 2γ₂ of entries at most 1), its determinant (γ₃ of
/// three products, within 10⁻⁶ of 1), the division (2.5 ULP) and the inverse's departure from
/// the transpose of a matrix whose rows are within 10⁻⁶ of orthonormal (at most three times
/// that), with room to spare.
pub const INVERSE_ALLOWANCE: f64 = 4e-6;

/// A slip of `normal.vert`: what a shader computes instead.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentSlip {
    /// mat3(T, B, N) itself, which takes tangent space to world space, not its transpose.
    NotTransposed,
    /// T and N from the attributes as they are, in object space.
    InObjectSpace,
    /// The tangent not made orthogonal to the normal.
    NoGramSchmidt,
    /// The bitangent T × N, reversed.
    BitangentReversed,
    /// The normal taken to world space by the model matrix.
    NormalByModel,
    /// The position left in world space.
    PositionInWorld,
    /// The position taken to tangent space from object space (the model matrix left out).
    ObjectPosition,
    /// The eye left in world space.
    EyeInWorld,
    /// The lights left in world space.
    LightsInWorld,
    /// The TBN matrix left the identity (the starter's placeholder): every vector stays in
    /// world space.
    Identity,
}

/// `(a, w)`.
fn point(a: [Interval; 3], w: f32) -> [Interval; 4] {
    [a[0], a[1], a[2], Interval::point(w)]
}

/// The first three.
fn xyz(a: [Interval; 4]) -> [Interval; 3] {
    [a[0], a[1], a[2]]
}

/// `normalize(a)`, or `None` where `a` may be zero.
fn unit(a: [Interval; 3]) -> Option<[Interval; 3]> {
    (iv::length(a).lo > 0.0).then(|| iv::normalize(a))
}

/// Bounds of `world_position(v)`.
pub fn world_position(v: &TangentVertex) -> [Interval; 3] {
    xyz(iv::mat4_chain_vec4(
        &[&v.model],
        point(iv::vec(v.position), 1.0),
    ))
}

/// Bounds of `world_normal(v)` (taken by `matrix`: the normal matrix, or a slip's).
fn normal_by(v: &TangentVertex, matrix: &[[f32; 4]; 4]) -> Option<[Interval; 3]> {
    unit(xyz(iv::mat4_chain_vec4(
        &[matrix],
        point(iv::vec(v.normal), 0.0),
    )))
}

/// Bounds of `world_normal(v)`.
pub fn world_normal(v: &TangentVertex) -> Option<[Interval; 3]> {
    normal_by(v, &v.normal_matrix)
}

/// Bounds of `world_tangent(v, by)` up to a common positive factor.
pub fn world_tangent(v: &TangentVertex, by: TangentBy) -> [Interval; 3] {
    let matrix = match by {
        TangentBy::Model => &v.model,
        TangentBy::NormalMatrix => &v.normal_matrix,
    };
    any_scale(xyz(iv::mat4_chain_vec4(
        &[matrix],
        point(iv::vec(v.tangent), 0.0),
    )))
}

/// Bounds of `gram_schmidt(t, n)`: t − (t·n)·n, each component a product and a difference
/// (fused or not), normalised.
pub fn gram_schmidt(t: [Interval; 3], n: [Interval; 3]) -> Option<[Interval; 3]> {
    let d = iv::dot(t, n);
    unit(std::array::from_fn(|k| t[k].sub(d.mul(n[k]))))
}

/// Bounds of N × T (or a reversed order's), normalised or not: each component two products
/// and a difference.
pub fn bitangent(n: [Interval; 3], t: [Interval; 3]) -> [Interval; 3] {
    let c = |a: usize, b: usize| n[a].mul(t[b]).sub(n[b].mul(t[a]));
    let b = [c(1, 2), c(2, 0), c(0, 1)];
    match unit(b) {
        Some(u) => std::array::from_fn(|k| b[k].hull(u[k])),
        None => b,
    }
}

/// Bounds of `tbn(v, by)` with `slip` made: its rows, each widened by [`INVERSE_ALLOWANCE`].
/// `None` where a vector normalised may be zero.
pub fn tbn(
    v: &TangentVertex,
    by: TangentBy,
    slip: Option<TangentSlip>,
) -> Option<[[Interval; 3]; 3]> {
    use TangentSlip::*;
    if slip == Some(Identity) {
        let [o, z] = [1.0, 0.0].map(Interval::point);
        return Some([[o, z, z], [z, o, z], [z, z, o]]);
    }
    let (n, t) = match slip {
        Some(InObjectSpace) => (unit(iv::vec(v.normal))?, any_scale(iv::vec(v.tangent))),
        Some(NormalByModel) => (normal_by(v, &v.model)?, world_tangent(v, by)),
        _ => (world_normal(v)?, world_tangent(v, by)),
    };
    let t = match slip {
        Some(NoGramSchmidt) => unit(t)?,
        _ => gram_schmidt(t, n)?,
    };
    let b = match slip {
        Some(BitangentReversed) => bitangent(t, n),
        _ => bitangent(n, t),
    };
    Some([t, b, n].map(|row| row.map(|c| c.widen(INVERSE_ALLOWANCE))))
}

/// Bounds of `to_tangent(rows, x)`: each component a dot product of three; with `transposed`
/// (the slip), mat3(T, B, N) · x instead.
pub fn to_tangent(rows: &[[Interval; 3]; 3], x: [Interval; 3], transposed: bool) -> [Interval; 3] {
    std::array::from_fn(|i| {
        let row = if transposed {
            [rows[0][i], rows[1][i], rows[2][i]]
        } else {
            rows[i]
        };
        iv::dot(row, x)
    })
}

/// The bounds of what `normal.vert` writes for one vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct TangentBounds {
    /// The tangent-space position.
    pub position: [Interval; 3],
    /// The tangent-space eye.
    pub eye: [Interval; 3],
    /// Each light's tangent-space position (or direction).
    pub lights: Vec<[Interval; 3]>,
    /// The clip position.
    pub clip: [Interval; 4],
}

/// What `normal.vert` is given beside its vertex: the camera and the lights, world space.
#[derive(Clone, Copy, Debug)]
pub struct TangentScene<'a> {
    /// The camera's position.
    pub eye: [f32; 3],
    /// The lights' positions (directions for directional lights), up to `numLights`.
    pub lights: &'a [[f32; 3]],
    /// `viewMatrix`.
    pub view: &'a [[f32; 4]; 4],
    /// `projectionMatrix`.
    pub projection: &'a [[f32; 4]; 4],
}

/// Bounds of what `normal.vert` writes for `v` in `scene`, the tangent taken as `by` says.
pub fn tangent_outputs(
    v: &TangentVertex,
    scene: &TangentScene,
    by: TangentBy,
) -> Option<TangentBounds> {
    tangent_outputs_with(v, scene, by, None)
}

/// [`tangent_outputs`] with `slip` made.
pub fn tangent_outputs_with(
    v: &TangentVertex,
    scene: &TangentScene,
    by: TangentBy,
    slip: Option<TangentSlip>,
) -> Option<TangentBounds> {
    use TangentSlip::*;
    let rows = tbn(v, by, slip)?;
    let transposed = slip == Some(NotTransposed);
    let to = |x: [Interval; 3]| to_tangent(&rows, x, transposed);
    let world = world_position(v);
    let position = match slip {
        Some(PositionInWorld) => world,
        Some(ObjectPosition) => to(iv::vec(v.position)),
        _ => to(world),
    };
    let eye = match slip {
        Some(EyeInWorld) => iv::vec(scene.eye),
        _ => to(iv::vec(scene.eye)),
    };
    let lights = scene
        .lights
        .iter()
        .map(|l| match slip {
            Some(LightsInWorld) => iv::vec(*l),
            _ => to(iv::vec(*l)),
        })
        .collect();
    let clip = iv::mat4_chain_vec4(
        &[scene.projection, scene.view, &v.model],
        point(iv::vec(v.position), 1.0),
    );
    Some(TangentBounds {
        position,
        eye,
        lights,
        clip,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normal_map as scalar;
    use glam::{DMat4, DQuat, DVec3, Vec3};

    /// The scalar reference lies in its bounds for stretched models, tangents orthogonal to
    /// the normal or not, with either way of taking the tangent.
    #[test]
    fn the_scalar_reference_lies_in_its_bounds() {
        let mut x = 0.377_f64;
        let mut r = |lo: f64, hi: f64| {
            x = (x * 9301.0 + 0.49297).fract();
            lo + (hi - lo) * x
        };
        let view = DMat4::look_at_rh(DVec3::new(1.0, 2.0, 4.0), DVec3::ZERO, DVec3::Y)
            .as_mat4()
            .to_cols_array_2d();
        let projection = DMat4::perspective_rh_gl(1.0, 1.5, 0.1, 100.0)
            .as_mat4()
            .to_cols_array_2d();
        for k in 0..2000 {
            let model = DMat4::from_scale_rotation_translation(
                DVec3::new(r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0)),
                DQuat::from_axis_angle(
                    DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), 1.0).normalize(),
                    r(-3.0, 3.0),
                ),
                DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)),
            );
            let n = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)).normalize();
            let other = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
            let t = if k % 2 == 0 { n.cross(other) } else { other };
            let v = TangentVertex {
                position: [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)].map(|c| c as f32),
                normal: n.as_vec3().into(),
                tangent: t.as_vec3().into(),
                model: model.as_mat4().to_cols_array_2d(),
                normal_matrix: model.inverse().transpose().as_mat4().to_cols_array_2d(),
            };
            let lights = [[r(-4.0, 4.0), r(-4.0, 4.0), r(-4.0, 4.0)].map(|c| c as f32)];
            let scene = TangentScene {
                eye: [0.5, 1.5, 3.0],
                lights: &lights,
                view: &view,
                projection: &projection,
            };
            for by in crate::normal_map::TANGENT_BY {
                let Some(b) = tangent_outputs(&v, &scene, by) else {
                    continue;
                };
                let rows = scalar::tbn(&v, by);
                let inside = |i: &[Interval; 3], x: Vec3| (0..3).all(|c| i[c].contains(x[c]));
                assert!(
                    inside(
                        &b.position,
                        scalar::to_tangent(&rows, scalar::world_position(&v))
                    ),
                    "{k}"
                );
                assert!(
                    inside(&b.eye, scalar::to_tangent(&rows, Vec3::from(scene.eye))),
                    "{k}"
                );
                assert!(
                    inside(
                        &b.lights[0],
                        scalar::to_tangent(&rows, Vec3::from(lights[0]))
                    ),
                    "{k}"
                );
                let clip = scalar::clip_position(&v, &view, &projection);
                assert!((0..4).all(|c| b.clip[c].contains(clip[c])), "{k}");
            }
        }
    }
}
