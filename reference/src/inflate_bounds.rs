//! The interval each GPU result of [`crate::inflate`] may lie in, function by function under
//! the same names, in [`crate::interval`] arithmetic.
//!
//! Every product of matrices and a vector is bounded in any association and order
//! ([`iv::mat4_chain_vec4`]): `projectionMatrix * viewMatrix * x` multiplies the matrices
//! first, `projectionMatrix * (viewMatrix * x)` does not, and both are correct. A normal may be
//! normalised on its way or not (the starter normalises the world normal; the direction is
//! normalised at the end, so a scale in between changes nothing but rounding): where a
//! shader may normalise, each component is widened by the relative error `normalize` adds to
//! it beyond the common factor ([`any_scale`]).
//!
//! [`inflated_clip_with`] also bounds what a slip of the catalogue computes
//! ([`InflateSlip`]), for the diagnosis.

use crate::inflate::InflatedVertex;
use crate::interval::{self as iv, Interval};

/// A slip of `outline.vert`: what a shader computes instead of the inflation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InflateSlip {
    /// The view normal's z left in: the direction is the whole view normal, normalised. The
    /// same as the world position moved along the unit world normal (the view turns and moves
    /// but does not stretch).
    ZKept,
    /// `normalize(d);` with its result thrown away: the direction is the flattened view normal
    /// of the unit world normal, not normalised.
    NotNormalised,
    /// The normal taken to view space as a point (w = 1), so that the view's translation moves
    /// it.
    NormalAsPoint,
    /// The position moved after the projection: the clip position's x and y moved by thickness
    /// along the direction.
    MovedInClipSpace,
    /// `viewMatrix * normalMatrix * vec4(n, 0)`: the normal matrix's fourth row (the model's
    /// move, in an inverse transpose) makes w not 0, which the view's translation then adds.
    ViewTimesNormalMatrix,
    /// The world normal's x and y used as the direction in view space.
    WorldNormalAsViewNormal,
    /// The object-space position moved along the unit object normal, then transformed:
    /// inflated in object space.
    InflatedInObjectSpace,
}

/// `(a, w)`.
fn point(a: [Interval; 3], w: f32) -> [Interval; 4] {
    [a[0], a[1], a[2], Interval::point(w)]
}

/// The first three.
fn xyz(a: [Interval; 4]) -> [Interval; 3] {
    [a[0], a[1], a[2]]
}

/// A vector that a shader may normalise or not, up to a common factor: each component widened
/// by 4 ULP of its magnitude, which holds `normalize`'s 2.5 ULP per component
/// (`x / length(x)`) and the rounding of its result, beyond the factor common to all three.
pub fn any_scale(v: [Interval; 3]) -> [Interval; 3] {
    v.map(|c| c.widen(4.0 * iv::ulp(c.mag())).round_out())
}

/// Bounds of `view_position(v)`: view · model · (p, 1), in any association.
pub fn view_position(v: &InflatedVertex) -> [Interval; 4] {
    iv::mat4_chain_vec4(&[&v.view, &v.model], point(iv::vec(v.position), 1.0))
}

/// Bounds of the world normal, (normalMatrix · (n, 0)).xyz, up to a common factor.
pub fn world_normal(v: &InflatedVertex) -> [Interval; 3] {
    any_scale(xyz(iv::mat4_chain_vec4(
        &[&v.normal_matrix],
        point(iv::vec(v.normal), 0.0),
    )))
}

/// Bounds of `view_normal(v)` up to a common positive factor, which the direction does not
/// see: the world normal, normalised or not, through the view matrix as a vector (w = 0),
/// normalised or not after.
///
/// Not `viewMatrix * normalMatrix * vec4(n, 0)`: the 4 × 4 inverse transpose of a model
/// matrix that moves has the move in its fourth row, so (normalMatrix · (n, 0)).w is not 0,
/// and the product carries it through the view's translation ([`InflateSlip::ViewTimesNormalMatrix`]).
pub fn view_normal(v: &InflatedVertex) -> [Interval; 3] {
    any_scale(xyz(iv::mat4_chain_vec4(
        &[&v.view],
        point(world_normal(v), 0.0),
    )))
}

/// Bounds of `inflate_direction(view_normal)`: the view normal's x and y normalised, z 0.
/// `None` where they may both be 0 (the direction undefined) or so near it that rounding may
/// turn the direction anywhere.
pub fn inflate_direction(view_normal: [Interval; 3]) -> Option<[Interval; 3]> {
    let flat = [view_normal[0], view_normal[1]];
    if flat.iter().all(|c| c.contains_zero()) || iv::length(flat).lo <= 0.0 {
        return None;
    }
    let [x, y] = iv::normalize(flat);
    Some([x, y, Interval::point(0.0)])
}

/// Bounds of `inflated_clip(v)`, or `None` where the direction is undefined.
pub fn inflated_clip(v: &InflatedVertex) -> Option<[Interval; 4]> {
    inflated_clip_with(v, None)
}

/// Bounds of the clip position where [`inflate_direction`] is undefined (`None`): the view
/// normal's x and y within rounding of 0. Rounding leaves them a tiny vector, which
/// `normalize` makes some unit vector in the screen's plane, so the vertex lies within the
/// thickness of its view position across the screen: the direction's x and y are each in
/// [−1, 1]. Or both are exactly 0, and 0/0 is NaN on GPUs (x · inverseSqrt(x · x) = 0 · ∞),
/// which the rasterizer discards with the primitive; the caller allows for that.
pub fn inflated_clip_undefined(v: &InflatedVertex) -> [Interval; 4] {
    let any = Interval::new(-1.0, 1.0);
    let position = view_position(v);
    let p = moved(xyz(position), v.thickness, [any, any, Interval::point(0.0)]);
    iv::mat4_chain_vec4(&[&v.projection], [p[0], p[1], p[2], position[3]])
}

/// `p + t · d`, each component correctly rounded (or fused).
fn moved(p: [Interval; 3], t: f32, d: [Interval; 3]) -> [Interval; 3] {
    std::array::from_fn(|k| p[k].add(Interval::point(t).mul(d[k])))
}

/// Bounds of the clip position `outline.vert` writes for `v` with `slip` made (none: the
/// inflation), or `None` where the direction it normalises may be zero.
pub fn inflated_clip_with(v: &InflatedVertex, slip: Option<InflateSlip>) -> Option<[Interval; 4]> {
    use InflateSlip::*;
    let t = v.thickness;
    let project = |p: [Interval; 4]| iv::mat4_chain_vec4(&[&v.projection], p);
    let unit = |a: [Interval; 3]| -> Option<[Interval; 3]> {
        (iv::length(a).lo > 0.0).then(|| iv::normalize(a))
    };
    let world_unit = || unit(world_normal(v));
    let position = view_position(v);
    let direction = match slip {
        None | Some(MovedInClipSpace) => inflate_direction(view_normal(v))?,
        Some(ZKept) => unit(view_normal(v))?,
        Some(NotNormalised) => {
            let n = iv::mat4_chain_vec4(&[&v.view], point(world_unit()?, 0.0));
            [n[0], n[1], Interval::point(0.0)]
        }
        Some(NormalAsPoint) => {
            let n = iv::mat4_chain_vec4(&[&v.view], point(world_unit()?, 1.0));
            inflate_direction(xyz(n))?
        }
        Some(ViewTimesNormalMatrix) => {
            let n =
                iv::mat4_chain_vec4(&[&v.view, &v.normal_matrix], point(iv::vec(v.normal), 0.0));
            inflate_direction(any_scale(xyz(n)))?
        }
        Some(WorldNormalAsViewNormal) => inflate_direction(world_normal(v))?,
        Some(InflatedInObjectSpace) => {
            let n = unit(iv::vec(v.normal))?;
            let moved = moved(iv::vec(v.position), t, n);
            return Some(iv::mat4_chain_vec4(
                &[&v.projection, &v.view, &v.model],
                point(moved, 1.0),
            ));
        }
    };
    if slip == Some(MovedInClipSpace) {
        let clip = project(position);
        let xy = moved([clip[0], clip[1], clip[2]], t, direction);
        return Some([xy[0], xy[1], clip[2], clip[3]]);
    }
    let p = moved(xyz(position), t, direction);
    Some(project([p[0], p[1], p[2], position[3]]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DMat4, DQuat, DVec3};

    /// Vertices with stretched models, turned views and perspective projections.
    fn vertices() -> Vec<InflatedVertex> {
        let mut out = Vec::new();
        let mut x = 0.123_f64;
        let mut r = |lo: f64, hi: f64| {
            x = (x * 9301.0 + 0.49297).fract();
            lo + (hi - lo) * x
        };
        for _ in 0..2000 {
            let axis = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(0.5, 1.0)).normalize();
            let model = DMat4::from_scale_rotation_translation(
                DVec3::new(r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0)),
                DQuat::from_axis_angle(axis, r(-3.0, 3.0)),
                DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)),
            );
            let eye = DVec3::new(r(-3.0, 3.0), r(-3.0, 3.0), r(2.0, 5.0));
            // A target off the origin: a view that looks at the origin moves a point along
            // its z alone, which the inflation drops.
            let target = DVec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
            let f = |m: DMat4| m.as_mat4().to_cols_array_2d();
            out.push(InflatedVertex {
                position: [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)].map(|c| c as f32),
                normal: [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)].map(|c| c as f32),
                model: f(model),
                normal_matrix: f(model.inverse().transpose()),
                view: f(DMat4::look_at_rh(eye, target, DVec3::Y)),
                projection: f(DMat4::perspective_rh_gl(1.0, 1.5, 0.1, 100.0)),
                thickness: r(0.0, 0.05) as f32,
            });
        }
        out
    }

    #[test]
    fn the_scalar_reference_lies_in_its_bounds() {
        for v in vertices() {
            let (Some(clip), Some(b)) = (crate::inflate::inflated_clip(&v), inflated_clip(&v))
            else {
                continue;
            };
            for k in 0..4 {
                assert!(b[k].contains(clip[k]), "{k}: {} not in {:?}", clip[k], b[k]);
            }
        }
    }

    #[test]
    fn the_bounds_are_tight_enough_to_tell_the_slips_apart() {
        let mut apart = [0usize; 7];
        let slips = [
            InflateSlip::ViewTimesNormalMatrix,
            InflateSlip::ZKept,
            InflateSlip::NotNormalised,
            InflateSlip::NormalAsPoint,
            InflateSlip::MovedInClipSpace,
            InflateSlip::WorldNormalAsViewNormal,
            InflateSlip::InflatedInObjectSpace,
        ];
        let vs = vertices();
        for v in &vs {
            let Some(right) = inflated_clip(v) else {
                continue;
            };
            for (k, slip) in slips.iter().enumerate() {
                if let Some(b) = inflated_clip_with(v, Some(*slip)) {
                    if (0..4).any(|c| b[c].hi < right[c].lo || b[c].lo > right[c].hi) {
                        apart[k] += 1;
                    }
                }
            }
        }
        for (k, n) in apart.iter().enumerate() {
            assert!(*n > vs.len() / 2, "{:?}: apart at {n} vertices", slips[k]);
        }
    }
}
