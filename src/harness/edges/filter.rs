//! The edge checks' filter: a point evaluation of the outline vertex stage in f64 with radii
//! proved to lie inside (or, for the clip-only check's "not there", outside) the intervals of
//! [`crate::reference::bounds::outline_vertex`] and [`OutlineBounds::clip_of`], in the manner
//! of filtered geometric predicates. What the filter settles, the full interval analysis would
//! settle the same way; everything else goes to the full analysis, which also writes every
//! error, so the filter only ever accepts at once.
//!
//! **The radii.** Every interval of the full analysis is a sum of exact products widened by
//! γₙ·Σ|terms| (n = 4 for a matrix row, 3 for a dot product, 2 for position + thickness·normal,
//! γₙ = n·2⁻²⁴/(1 − n·2⁻²⁴)) and then rounded outward (2⁻²⁴ + 2⁻⁵⁰ relative, and up to 2⁻¹²⁶
//! absolute where a bound is flushed to zero). The point evaluation here takes the same
//! products of the same f32 inputs, exact in f64, summed in f64; its own error and the full
//! analysis's f64 rounding are each below 2⁻⁵³ of the magnitudes per operation, a few dozen
//! operations in all, so a margin of 2⁻⁴⁰ of the magnitudes covers both.
//!
//! - *Inner radius* (accept at once): the full interval reaches at least γₙ·Σ|terms| of its
//!   last stage beyond the exact value on either side, plus, through each earlier stage, that
//!   stage's widening times the magnitude of the later coefficients (a linear map of a box
//!   around x holds the image of x widened by Σ|coefficient|·radius). Less the 2⁻⁴⁰ margin.
//! - *Outer radius* (a sign settled, or a clip position certainly not within an interval):
//!   each stage widens by at most γₙ + 2⁻²⁴ + 2⁻⁵⁰ < 2⁻²¹ of its magnitudes, taken as 2⁻²¹ a
//!   stage (2⁻¹⁹ for the two stages and either association of the clip position), plus the
//!   earlier stages' radii times the later coefficients' magnitudes, plus 2⁻¹¹⁰ absolute for
//!   flushed bounds.
//!
//! `tests/suite/edge_filter.rs` holds the filter to the full analysis's verdict on more than 10 M
//! random and adversarial samples (GPU values at, one f32 inside and one outside every
//! interval end; dot products next to 0; zero displacements).

use crate::reference::cases::OutlineResult;
use crate::reference::edge_mesh::EdgeVertex;
use crate::reference::scene::Frame;

#[cfg(doc)]
use crate::reference::bounds::OutlineBounds;

/// 2⁻ⁿ.
const fn two_to_minus(n: i32) -> f64 {
    f64::from_bits(((1023 - n) as u64) << 52)
}

/// γₙ as the full analysis computes it.
fn gamma(n: u32) -> f64 {
    let nu = f64::from(n) * two_to_minus(24);
    nu / (1.0 - nu)
}

/// The margin for f64 rounding, relative to the magnitudes.
const MARGIN: f64 = two_to_minus(40);
/// One stage's widening at most, relative to its magnitudes.
const STAGE: f64 = two_to_minus(21);
/// Flushed bounds, absolute, through the later stages.
const FLUSHED: f64 = two_to_minus(110);

/// A matrix's rows in f64, with their absolute values.
#[derive(Clone, Copy, Debug)]
struct Rows {
    m: [[f64; 4]; 4],
    abs: [[f64; 4]; 4],
}

impl Rows {
    /// From WGSL's column-major layout (`m[column][row]`).
    fn new(columns: &[[f32; 4]; 4]) -> Rows {
        let m = std::array::from_fn(|r| std::array::from_fn(|c| f64::from(columns[c][r])));
        let abs = m.map(|row: [f64; 4]| row.map(f64::abs));
        Rows { m, abs }
    }

    /// Row `r` times (x, w): the value, and the sum of the terms' magnitudes.
    fn row(&self, r: usize, x: [f64; 3], w: f64) -> (f64, f64) {
        let m = &self.m[r];
        let value = 0.0 + m[0] * x[0] + m[1] * x[1] + m[2] * x[2] + m[3] * w;
        let a = &self.abs[r];
        let abs = a[0] * x[0].abs() + a[1] * x[1].abs() + a[2] * x[2].abs() + a[3] * w.abs();
        (value, abs)
    }
}

/// The filter's constants for one frame.
#[derive(Clone, Copy, Debug)]
pub struct EdgeFilter {
    model_view: Rows,
    normal_matrix: Rows,
    proj: Rows,
    thickness: f64,
    /// Σⱼ |proj_ij|·|model_view_jk| for each row i and column k: how a radius in object
    /// space grows on its way to clip space.
    proj_model_view_abs: [[f64; 4]; 4],
    /// Σⱼ |proj_ij|, for each row i.
    proj_abs_sum: [f64; 4],
}

/// Whether the stage's decision is certain, and if so which.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Sign {
    Positive,
    Negative,
    Unknown,
}

/// A clip position against one candidate's interval: certainly inside, certainly outside on
/// some axis, or not known without the full analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Within {
    Yes,
    No,
    Unknown,
}

/// The point evaluation of one candidate position (the vertex itself or displaced) up to
/// clip space, with the radii.
#[derive(Clone, Copy, Debug)]
struct ClipPoint {
    value: [f64; 4],
    inner: [f64; 4],
    outer: [f64; 4],
}

/// What the filter knows of one end of an edge. An EdgeMesh gives both vertices at an end of
/// an edge the same position and face normals (one stays on the edge, the other is
/// displaced), so their silhouette decision, which follows from those alone, and the clip
/// point of the position staying put, which follows from the position alone, are made once
/// for both. Kept for the inputs' bits: a vertex with other inputs starts afresh.
#[derive(Clone, Debug, Default)]
pub struct EdgeEnd {
    /// The bits of the position, the left and the right normal this holds for.
    key: Option<[u32; 9]>,
    decision: Option<bool>,
    stay: Option<ClipPoint>,
}

impl EdgeEnd {
    /// The decision for `v`, made afresh unless this end was `v`'s already.
    fn decision(&mut self, filter: &EdgeFilter, v: &EdgeVertex) -> Option<bool> {
        let mut key = [0; 9];
        for (k, c) in [v.position, v.left_normal, v.right_normal]
            .iter()
            .flatten()
            .enumerate()
        {
            key[k] = c.to_bits();
        }
        if self.key != Some(key) {
            *self = EdgeEnd {
                key: Some(key),
                decision: filter.decision(v),
                stay: None,
            };
        }
        self.decision
    }

    /// The clip point of this end's position staying put (the position of the vertex last
    /// given to [`EdgeEnd::decision`]).
    fn stay(&mut self, filter: &EdgeFilter) -> ClipPoint {
        let key = self
            .key
            .expect("an edge end's decision is made before its clip point");
        *self.stay.get_or_insert_with(|| {
            let p = [0, 1, 2].map(|k| f64::from(f32::from_bits(key[k])));
            filter.clip(p, [0.0; 3], [0.0; 3])
        })
    }
}

impl EdgeFilter {
    /// The constants for `frame`.
    pub fn new(frame: &Frame) -> EdgeFilter {
        let (model_view, proj) = (Rows::new(&frame.model_view), Rows::new(&frame.proj));
        let proj_model_view_abs = std::array::from_fn(|i| {
            std::array::from_fn(|k| (0..4).map(|j| proj.abs[i][j] * model_view.abs[j][k]).sum())
        });
        EdgeFilter {
            model_view,
            normal_matrix: Rows::new(&frame.normal_matrix),
            proj,
            thickness: f64::from(frame.thickness),
            proj_model_view_abs,
            proj_abs_sum: proj.abs.map(|row| row.iter().sum()),
        }
    }

    /// The sign of n·e for the eye-space normal of `n` and e = −(eye-space position), where
    /// `e` and `e_radius` are e and its outer radius per component.
    fn sign(&self, n: [f32; 3], e: [f64; 3], e_radius: [f64; 3]) -> Sign {
        let n = n.map(f64::from);
        let (mut d, mut t, mut sigma) = (0.0, 0.0, 0.0);
        for i in 0..3 {
            let (ni, abs) = self.normal_matrix.row(i, n, 0.0);
            let ni_radius = STAGE * abs + two_to_minus(125);
            d += ni * e[i];
            t += (ni * e[i]).abs();
            sigma += ni.abs() * e_radius[i] + e[i].abs() * ni_radius + ni_radius * e_radius[i];
        }
        let outer = (1.0 + two_to_minus(20)) * sigma + STAGE * (t + sigma) + two_to_minus(124);
        if d > outer {
            Sign::Positive
        } else if d < -outer {
            Sign::Negative
        } else {
            Sign::Unknown
        }
    }

    /// The silhouette decision where the filter proves it: `None` where the full analysis
    /// must judge (a dot product too close to 0 for the point evaluation to settle, which
    /// includes every decision the full analysis finds ambiguous).
    pub fn decision(&self, v: &EdgeVertex) -> Option<bool> {
        let p = v.position.map(f64::from);
        let mut e = [0.0; 3];
        let mut e_radius = [0.0; 3];
        for i in 0..3 {
            let (value, abs) = self.model_view.row(i, p, 1.0);
            e[i] = -value;
            e_radius[i] = STAGE * abs + two_to_minus(125);
        }
        let left = self.sign(v.left_normal, e, e_radius);
        let right = self.sign(v.right_normal, e, e_radius);
        if left == Sign::Unknown || right == Sign::Unknown {
            return None;
        }
        Some(left != right)
    }

    /// position + thickness·normal per component, with its inner and outer radii.
    fn displaced(&self, v: &EdgeVertex) -> [(f64, f64, f64); 3] {
        std::array::from_fn(|k| {
            let p = f64::from(v.position[k]);
            let tn = self.thickness * f64::from(v.normal[k]);
            let value = 0.0 + p + tn;
            let abs = p.abs() + tn.abs();
            let inner = gamma(2) * abs - MARGIN * abs;
            (value, inner, STAGE * abs + two_to_minus(125))
        })
    }

    /// The clip position of `x` (an object-space point with inner and outer radii per
    /// component, zero for an exact input) and its radii.
    fn clip(&self, x: [f64; 3], inner: [f64; 3], outer: [f64; 3]) -> ClipPoint {
        let mut eye = [0.0; 4];
        let mut eye_abs = [0.0; 4];
        for (j, (e, a)) in eye.iter_mut().zip(&mut eye_abs).enumerate() {
            (*e, *a) = self.model_view.row(j, x, 1.0);
        }
        let mut out = ClipPoint {
            value: [0.0; 4],
            inner: [0.0; 4],
            outer: [0.0; 4],
        };
        for i in 0..4 {
            let (value, t) = self.proj.row(i, [eye[0], eye[1], eye[2]], eye[3]);
            let pa = &self.proj.abs[i];
            // Σⱼ |proj_ij|·Σₖ|model_view_jk·x_k|: the first stage's magnitudes, carried on.
            let b: f64 = (0..4).map(|j| pa[j] * eye_abs[j]).sum();
            let through = |r: [f64; 3]| -> f64 {
                (0..3).map(|k| self.proj_model_view_abs[i][k] * r[k]).sum()
            };
            out.value[i] = value;
            out.inner[i] = gamma(4) * (t + b) + through(inner) - MARGIN * (t + b);
            out.outer[i] = 4.0 * STAGE * (t + b)
                + (1.0 + two_to_minus(19)) * through(outer)
                + FLUSHED * (1.0 + self.proj_abs_sum[i] + through([1.0; 3]));
        }
        out
    }

    /// Whether `gpu` lies within the inner radius on every axis, outside the outer radius on
    /// one, or neither.
    fn within(point: &ClipPoint, gpu: [f32; 4]) -> Within {
        let mut all_inside = true;
        for (i, &g) in gpu.iter().enumerate() {
            // |fl(g − v)| ≥ (1 − 2⁻⁵³)|g − v|: the comparisons allow for it.
            let d = (f64::from(g) - point.value[i]).abs();
            if d > point.outer[i] * (1.0 + two_to_minus(50)) {
                return Within::No;
            }
            all_inside &= d <= point.inner[i] * (1.0 - two_to_minus(50));
        }
        if all_inside {
            Within::Yes
        } else {
            Within::Unknown
        }
    }

    /// Whether the filter accepts one vertex's GPU result at once, as
    /// [`super::check_vertex`] would: the decision proved and equal to the GPU's, the
    /// displaced position exact off the silhouette or within its inner radius on it, and the
    /// clip position within its inner radius. `false`: the full analysis must judge.
    pub fn accepts(&self, v: &EdgeVertex, gpu: &OutlineResult) -> bool {
        self.accepts_at(v, gpu, &mut EdgeEnd::default())
    }

    /// [`EdgeFilter::accepts`], with what `end` knows of the vertex's end of the edge.
    pub fn accepts_at(&self, v: &EdgeVertex, gpu: &OutlineResult, end: &mut EdgeEnd) -> bool {
        let decided = match gpu.silhouette {
            0 => false,
            1 => true,
            _ => return false,
        };
        if end.decision(self, v) != Some(decided) {
            return false;
        }
        let point = if decided {
            let d = self.displaced(v);
            for (k, &(value, inner, _)) in d.iter().enumerate() {
                let off = (f64::from(gpu.displaced[k]) - value).abs();
                // A NaN is never within.
                let within = off <= inner * (1.0 - two_to_minus(50));
                if !within {
                    return false;
                }
            }
            self.clip(d.map(|c| c.0), d.map(|c| c.1), [0.0; 3])
        } else {
            // select() returns the position itself: exactly (−0.0 and 0.0 alike).
            if (0..3).any(|k| f64::from(gpu.displaced[k]) != f64::from(v.position[k])) {
                return false;
            }
            end.stay(self)
        };
        Self::within(&point, gpu.clip) == Within::Yes
    }

    /// What [`super::check_vertex_clip`] returns, where the filter proves it: `Some(decision)`
    /// when the clip position is within the staying or the displaced position's interval and
    /// certainly outside the other's (or within both: `Some(None)`), and the silhouette
    /// decision is proved and agrees. `None`: the full analysis must judge.
    pub fn judges_clip(&self, v: &EdgeVertex, clip: [f32; 4]) -> Option<Option<bool>> {
        self.judges_clip_at(v, clip, &mut EdgeEnd::default())
    }

    /// [`EdgeFilter::judges_clip`], with what `end` knows of the vertex's end of the edge.
    pub fn judges_clip_at(
        &self,
        v: &EdgeVertex,
        clip: [f32; 4],
        end: &mut EdgeEnd,
    ) -> Option<Option<bool>> {
        let expected = end.decision(self, v)?;
        let stay = Self::within(&end.stay(self), clip);
        let d = self.displaced(v);
        let moved = self.clip(d.map(|c| c.0), d.map(|c| c.1), d.map(|c| c.2));
        let moved = Self::within(&moved, clip);
        match (stay, moved) {
            (Within::Yes, Within::Yes) => Some(None),
            (Within::Yes, Within::No) if !expected => Some(Some(false)),
            (Within::No, Within::Yes) if expected => Some(Some(true)),
            _ => None,
        }
    }
}
