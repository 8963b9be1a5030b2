//! The cheap first test of a shading sample: for each output a point and a radius *proved* to
//! lie inside the interval [`crate::bounds`] gives, so a GPU value within the radius of the
//! point passes at once, and only the rest goes to the full analysis (the approach of filtered
//! predicates: Shewchuk's adaptive predicates, CGAL's filtered kernels).
//!
//! **Why the radii lie inside.** The full analysis encloses every value the WGSL accuracy
//! rules allow. The CPU's own f32 evaluation of the lighting terms (`normalize` as
//! x · (1/√(x·x)) with correctly rounded operations, well within the 2 ULP of `inverseSqrt`
//! and the 2.5 ULP divisions `normalize` inherits) is one allowed evaluation, so its unit
//! vectors n̂, l̂, ĥ are allowed intermediates. From them each output's *own* allowance, which
//! the analysis adds around every value its inputs may take, gives a set of allowed values
//! around a point computed here in f64:
//!
//! - `dot(a, b)` of f32 vectors: the exact Σaᵢbᵢ ± γ₃·Σ|aᵢbᵢ| (any order, fused or not).
//! - `0.5·x + 0.5`: the exact value ± γ₂·(0.5|x| + 0.5), for every x in x's set.
//! - `pow(x, s)` = exp2(s·log2 x): log2 may be off by a (2⁻²¹ absolute on [0.5, 2], else
//!   3 ULP), exp2 by 3 + 2|y| ULP of its result, for every x in h·n's set: from x^s ± the
//!   lower of the two sides, `x^s · (1 − e^(−t)(1 − ε))` with t = ln2·s·(a + r/(x ln 2))
//!   for an x-set of radius r around x, ε = (3 + 2|y|)·2⁻²⁴ (an ULP is at least 2⁻²⁴ of
//!   the value). (1 − e^(−t) ≥ t − t²/2 keeps transcendentals out of the radius.)
//! - a filtered lookup: the exact bilinear value at the coordinate ± 1/255 (one unit of the
//!   8-bit format).
//! - a colour Σ of products with non-negative factors: the exact sum ± γ₄·Σ|terms| for every
//!   value its factors may take; its factors' radii add, scaled by their coefficients.
//!
//! Each set is an interval of the real line, not a set of scattered f32 values: the rules
//! allow any value within their bounds, and where an input moves by one f32 step the band
//! around the result is wider than the step (checked per rule in the comments below). Every
//! radius is cut by 2⁻³⁰ of itself and by 2⁻⁴⁰ of the magnitudes involved, which is far more
//! than the rounding of the few f64 operations here. Where a rule's premise fails (h·n below
//! 2⁻⁶⁰ but not clearly at most 0, a specular intensity between 2⁻¹²⁷ and 2⁻¹²⁰) the radius
//! is negative: that output always goes to the full analysis.
//!
//! The argument is checked, not only made: `shading::tests` set each output of millions of
//! random and adversarial samples at and beside both radii and both interval ends and require
//! the filtered judge to give the full analysis's verdict every time.

use glam::Vec3;

use crate::interval::{F32_UNIT_ROUNDOFF, LOG2_ABS_ERROR};
use crate::ramp::Ramp;
use crate::scene::Shading;

/// The outputs of a sample, in the order of `ShadingResult` (n·l, h·n, the specular intensity,
/// both ramp coordinates, the Phong colour, the artsy colour).
pub const OUTPUTS: usize = 11;

/// Points and radii of the eleven outputs; a negative radius says the output has no inner
/// bound here.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inner {
    /// The point of each output.
    pub point: [f64; OUTPUTS],
    /// The radius about it inside which every value is allowed (negative: none).
    pub radius: [f64; OUTPUTS],
}

impl Inner {
    /// Whether `value` lies within output `k`'s radius of its point.
    #[inline(always)]
    pub fn accepts(&self, k: usize, value: f32) -> bool {
        (f64::from(value) - self.point[k]).abs() <= self.radius[k]
    }
}

/// The least h·n (less its radius) the specular rule takes: far above f32's denormals.
const SMALLEST_BASE: f64 = 1.0 / (1u64 << 60) as f64;

/// The least specular intensity the relative rule takes: the point and its radius stay normal
/// f32s, where the CPU's powf is within 1 ULP.
const SMALLEST_POINT: f64 = 1.0 / (1u128 << 120) as f64;

/// Below this the specular intensity is one a GPU may flush to 0 (the analysis allows 2⁻¹²⁶
/// absolute there): the set [0, 2⁻¹²⁷] is allowed.
const FLUSHED: f64 = 1.0 / (1u128 << 127) as f64;

/// γₙ = n·u / (1 − n·u), as the analysis takes it.
#[inline(always)]
fn gamma(n: f64) -> f64 {
    n * F32_UNIT_ROUNDOFF / (1.0 - n * F32_UNIT_ROUNDOFF)
}

/// A radius cut for the f64 arithmetic that made it and its point.
#[inline(always)]
fn cut(radius: f64, magnitude: f64) -> f64 {
    const REL: f64 = 1.0 / (1u64 << 30) as f64;
    const ABS: f64 = 1.0 / (1u64 << 40) as f64;
    radius * (1.0 - REL) - ABS * magnitude
}

/// The exact dot product of two f32 vectors (products exact in f64, the two sums within 2⁻⁵²
/// of Σ|aᵢbᵢ|) and Σ|aᵢbᵢ|.
#[inline(always)]
fn dot64(a: Vec3, b: Vec3) -> (f64, f64) {
    let p = [
        f64::from(a.x) * f64::from(b.x),
        f64::from(a.y) * f64::from(b.y),
        f64::from(a.z) * f64::from(b.z),
    ];
    (p[0] + p[1] + p[2], p[0].abs() + p[1].abs() + p[2].abs())
}

/// The CPU's `normalize`: x · (1/√(x·x)) in f32 (glam's), an allowed evaluation.
#[inline(always)]
fn unit(v: Vec3) -> Vec3 {
    v * (1.0 / v.dot(v).sqrt())
}

/// The exact bilinear lookup of `ramp` at coordinate `u` (clamped at the edges), per channel.
#[inline(always)]
fn lookup(ramp: &Ramp, u: f64) -> [f64; 3] {
    let x = u * ramp.width() as f64 - 0.5;
    let left = x.floor();
    let w = x - left;
    let (a, b) = (ramp.bytes(left as i64), ramp.bytes(left as i64 + 1));
    std::array::from_fn(|c| (f64::from(a[c]) * (1.0 - w) + f64::from(b[c]) * w) / 255.0)
}

/// The inner bounds of one sample's outputs (preconditions as for the lighting terms).
/// Inlined, so that the judge's AVX2 copy compiles it for AVX2 too.
#[inline(always)]
pub fn shading_inner(
    position_eye: [f32; 3],
    normal_eye: [f32; 3],
    light_eye: [f32; 3],
    m: &Shading,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
) -> Inner {
    let p = Vec3::from_array(position_eye);
    let n = unit(Vec3::from_array(normal_eye));
    let l = unit(Vec3::from_array(light_eye) - p);
    let v = unit(-p);
    let h = unit(l + v);
    let mut point = [0.0; OUTPUTS];
    let mut radius = [-1.0; OUTPUTS];
    // n·l and h·n: the dot products' own allowance about the exact dot of the CPU's vectors.
    let (nl, nl_abs) = dot64(n, l);
    let (hn, hn_abs) = dot64(h, n);
    let r_nl = cut(gamma(3.0) * nl_abs, nl_abs);
    let r_hn = cut(gamma(3.0) * hn_abs, hn_abs);
    (point[0], radius[0]) = (nl, r_nl);
    (point[1], radius[1]) = (hn, r_hn);
    // The specular intensity (and the specular ramp coordinate, the same function), for h·n
    // clearly positive. An f32 step of x moves x^s by about s·2⁻²³ of it, less than the band
    // 2·s·a·ln2 of log2's allowance (a ≥ 2⁻²¹ on [0.5, 2]; below 0.5, a = 3 ULP of
    // |log2 x| ≥ 1 is at least 3·2⁻²⁴ · |log2 x|), so the set is an interval.
    let s = f64::from(m.shininess);
    let spec = if hn - r_hn > SMALLEST_BASE && s.is_finite() && s >= 1.0 {
        // The anchor: x^s at the f32 nearest the exact h·n, itself in h·n's set; x's set
        // about it still has radius r.
        let x = hn as f32;
        let r = r_hn - (f64::from(x) - hn).abs();
        // The CPU's powf is within 1 ULP (2⁻²³ of the value): taken off the radius below.
        let value = f64::from(x.powf(m.shininess));
        // |log2 x| from below without a logarithm: x < 2^(e+1) for x's binary exponent e.
        let exponent = ((x.to_bits() >> 23) & 0xff) as i32 - 127;
        let log2_below = f64::from(-exponent - 1).max(0.0);
        let x = f64::from(x);
        let a = if (0.5..=2.0).contains(&x) {
            LOG2_ABS_ERROR
        } else {
            3.0 * F32_UNIT_ROUNDOFF * log2_below
        };
        let t = (std::f64::consts::LN_2 * s * a + s * r / x).min(1.0);
        let eps = (3.0 + 2.0 * s * log2_below) * F32_UNIT_ROUNDOFF;
        let rel = (t - 0.5 * t * t) + eps * (1.0 - t) - 2.0 * F32_UNIT_ROUNDOFF;
        if value > SMALLEST_POINT && rel > 0.0 {
            Some((value, cut(value * rel, value)))
        } else if value < FLUSHED * (1.0 - 1e-6) {
            // x^s below 2⁻¹²⁷ (powf is within 2⁻¹⁴⁹ there): the ball [0, 2⁻¹²⁷].
            Some((0.5 * FLUSHED, 0.5 * FLUSHED))
        } else {
            None
        }
    } else {
        None
    };
    // Where h·n's whole set is at most 0 the analysis gives exactly 0.
    let zero = (hn + r_hn <= 0.0).then_some((0.0, 0.0));
    if let Some((value, r)) = spec.or(zero) {
        (point[2], radius[2]) = (value, r);
        (point[4], radius[4]) = (value, r);
    }
    // The diffuse ramp coordinate 0.5·n·l + 0.5: n·l's radius halved, plus its own γ₂ band at
    // the smallest magnitude n·l's set holds (a step of n·l moves it by half a step; the
    // band is wider).
    let dc = 0.5 * nl + 0.5;
    radius[3] = cut(
        0.5 * r_nl + gamma(2.0) * (0.5 * (nl.abs() - r_nl).max(0.0) + 0.5),
        1.0,
    );
    point[3] = dc;
    // The colours: Σ of three products with non-negative coefficients (ka·Ia, kd·Id, ks·Is are
    // exact in f64). Each factor's set is an interval about its point; their radii add,
    // scaled, and the γ₄ band is taken at the smallest terms the factors allow.
    let colour = |c: usize, d: Option<(f64, f64)>, sp: Option<(f64, f64)>| -> (f64, f64) {
        let ambient = f64::from(m.ka[c]) * f64::from(m.ia[c]);
        let kd = f64::from(m.kd[c]) * f64::from(m.id[c]);
        let ks = f64::from(m.ks[c]) * f64::from(m.is[c]);
        match (d, sp) {
            (Some((d, rd)), Some((sv, rs))) if kd >= 0.0 && ks >= 0.0 && ambient >= 0.0 => {
                let sum = ambient + kd * d + ks * sv;
                let least = ambient + kd * (d - rd).max(0.0) + ks * (sv - rs).max(0.0);
                (sum, cut(kd * rd + ks * rs + gamma(4.0) * least, sum))
            }
            _ => (0.0, -1.0),
        }
    };
    // Phong: max(n·l, 0) is n·l where its whole set is positive, 0 where it is negative,
    // and takes every value of [0, n·l + r] where the set straddles 0; the specular
    // intensity is 0 where h·n's whole set is at most 0.
    let diffuse = if nl - r_nl > 0.0 {
        (nl, r_nl)
    } else if nl + r_nl < 0.0 {
        (0.0, 0.0)
    } else {
        (0.5 * (nl + r_nl), 0.5 * (nl + r_nl))
    };
    let specular = zero.or(spec);
    for c in 0..3 {
        (point[5 + c], radius[5 + c]) = colour(c, Some(diffuse), specular);
    }
    // Artsy: the lookups at the coordinates' points ± 1/255 each.
    let unorm = cut(1.0 / 255.0, 1.0);
    let d = lookup(diffuse_ramp, dc);
    let s_lookup = specular.map(|(u, _)| lookup(specular_ramp, u));
    for c in 0..3 {
        (point[8 + c], radius[8 + c]) =
            colour(c, Some((d[c], unorm)), s_lookup.map(|sv| (sv[c], unorm)));
    }
    Inner { point, radius }
}
