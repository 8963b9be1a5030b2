//! The cheap first test of a shading sample: for each output a point and a radius *proved* to
//! lie inside the interval [`crate::bounds`] gives, so a GPU value within the radius of the
//! point passes at once, and only the rest goes to the full analysis (the approach of filtered
//! predicates: Shewchuk's adaptive predicates, CGAL's filtered kernels).
//!
//! **Why the radii lie inside.** The judge's verdict is the full analysis's, so each inner set
//! must lie inside the analysis's interval (which itself encloses every value the WGSL accuracy
//! rules allow). The analysis applies each rule to every value its inputs' intervals hold, so
//! an output's inner set lies inside when it is made, by that output's *own* rule, from sets
//! inside the analysis's intervals of the inputs:
//!
//! - n·l and h·n: the analysis's own midpoint ([`crate::ball`]'s unit vectors are f64
//!   evaluations, reproduced here operation for operation, so the point is its midpoint bit
//!   for bit; the interval analysis the frame checks use is centred on the same value within
//!   the f64 rounding the cuts below absorb) and a radius below the analysis's own. That
//!   radius is at least Σ(|aᵢ|·ρ(bᵢ) + |bᵢ|·ρ(aᵢ)) + γ₃·Σ|aᵢbᵢ| over the unit vectors, and
//!   each unit vector's component c has ρ ≥ 10·2⁻²⁴·|c| in every form of the analysis (ball,
//!   its interval fallback, intervals): the length's 2 ULP inverseSqrt and 2.5 ULP division
//!   with a rounding each (6.5·2⁻²⁴, an ULP being at least 2⁻²⁴ of the value), then the
//!   component's 2.5 ULP division and rounding. So (20 + 3)·2⁻²⁴·Σ|aᵢbᵢ| lies inside.
//! - `0.5·x + 0.5`: the exact value ± γ₂·(0.5|x| + 0.5), for every x in x's set.
//! - `pow(x, s)` = exp2(s·log2 x): log2 may be off by a (2⁻²¹ absolute on [0.5, 2], else
//!   3 ULP), exp2 by 3 + 2|y| ULP of its result, for every x in h·n's set: from x^s ± the
//!   lower of the two sides, `x^s · (1 − e^(−t)(1 − ε))` with t = ln2·s·(a + r/(x ln 2))
//!   for an x-set of radius r around x, ε = (3 + 2|y|)·2⁻²⁴ (an ULP is at least 2⁻²⁴ of
//!   the value). (1 − e^(−t) ≥ t − t²/2 keeps transcendentals out of the radius.) x^s itself
//!   comes from [`pow_pos`], an f64 evaluation whose error bound [`pow_error`] is taken off.
//! - a filtered lookup: the exact bilinear value at the coordinate ± 1/255 (one unit of the
//!   8-bit format).
//! - a colour Σ of products with non-negative factors: the exact sum ± γ₄·Σ|terms| for every
//!   value its factors may take; its factors' radii add, scaled by their coefficients.
//!
//! Each set is an interval of the real line, not a set of scattered f32 values: the analysis
//! encloses the rules over real intervals of its inputs, and where an input moves by one f32
//! step the band around the result is wider than the step (checked per rule in the comments
//! below). Every
//! radius is cut by 2⁻³⁰ of itself and by 2⁻⁴⁰ of the magnitudes involved, which is far more
//! than the rounding of the few f64 operations here. Where a rule's premise fails (h·n below
//! 2⁻⁶⁰ but not clearly at most 0, a specular intensity between 2⁻¹²⁷ and 2⁻¹²⁰) the radius
//! is negative: that output always goes to the full analysis.
//!
//! The argument is checked, not only made: `shading::tests` set each output of millions of
//! random and adversarial samples at and beside both radii and both interval ends and require
//! the filtered judge to give the full analysis's verdict every time.
//!
//! **Lanes.** [`shading_inner_lanes`] takes `N` independent samples and computes each stage
//! for all of them in turn, branch-free, so that the judge's four-lane copy fills vector
//! registers; every lane is bit for bit [`shading_inner`] of its sample (a test checks that).

use crate::cases::ShadingColumns;
use crate::interval::{F32_UNIT_ROUNDOFF, LOG2_ABS_ERROR};
use crate::lanes::{each, each3};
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

/// [`Inner`] of `N` samples at once: output `k` of lane `i` is `point[k][i] ± radius[k][i]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InnerLanes<const N: usize> {
    /// The point of each output, lane by lane.
    pub point: [[f64; N]; OUTPUTS],
    /// The radius of each output, lane by lane (negative: none).
    pub radius: [[f64; N]; OUTPUTS],
}

impl<const N: usize> InnerLanes<N> {
    /// Lane `i` as one sample's [`Inner`].
    pub fn lane(&self, i: usize) -> Inner {
        Inner {
            point: std::array::from_fn(|k| self.point[k][i]),
            radius: std::array::from_fn(|k| self.radius[k][i]),
        }
    }
}

/// The radius of n·l and h·n about the analysis's midpoint, per unit of Σ|aᵢbᵢ| over the
/// midpoints of the two unit vectors: a bound below the analysis's own radius (see the module
/// documentation), 10 units of roundoff for each vector and 3 (below γ₃) for the dot product.
const TERM_RADIUS: f64 = 20.0 * F32_UNIT_ROUNDOFF + 3.0 * F32_UNIT_ROUNDOFF;

/// The least h·n (less its radius) the specular rule takes: far above f32's denormals.
const SMALLEST_BASE: f64 = 1.0 / (1u64 << 60) as f64;

/// The least specular intensity the relative rule takes: the point and its radius stay normal
/// f32s.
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

/// `x^s` for `x` in [2⁻⁶¹, 2] and `s` in [1, 2¹⁶], in f64 arithmetic alone (no library call,
/// no branch, so that lanes of it share vector registers), within [`pow_error`] of the
/// exact value relative to it. Other arguments give some finite or NaN value, never a trap.
///
/// log2 x = e + log2 m with m in [√½, √2], and log2 m = (2/ln 2)·atanh z with
/// z = (m − 1)/(m + 1), |z| ≤ 0.1716, by its odd series to z⁹: the rest is below
/// |z|¹¹/(11(1 − z²)) < 3.6·10⁻¹⁰, 1.1·10⁻⁹ of log2 once scaled. exp2 y = 2ᵏ·e^(f ln 2)
/// with k = y rounded to an integer, |f| ≤ ½, by Taylor's series to the 8th power: the rest
/// is below 0.347⁹/9!·e^0.347 < 2.9·10⁻¹⁰ of the value. Both series are summed in Estrin's
/// scheme (powers of the argument squared, pairs of terms summed at once), which shortens the
/// chain of dependent operations from one a term to about two a doubling. Far more precision
/// than the filter needs: its radii are at least 10⁻⁷ of the value. y = s·log2 x is clamped
/// to ±1000, far outside the range the callers use.
#[inline(always)]
pub fn pow_pos(x: f64, s: f64) -> f64 {
    pow_pos_lanes([x], [s])[0]
}

/// [`pow_pos`] of `N` pairs, each step for every lane in turn.
#[inline(always)]
pub fn pow_pos_lanes<const N: usize>(x: [f64; N], s: [f64; N]) -> [f64; N] {
    const MANTISSA: u64 = (1 << 52) - 1;
    const ONE: u64 = 1023 << 52;
    // The exponent e and the mantissa m in [1, 2); then m in [√½, √2).
    let bits: [u64; N] = each(|i| x[i].to_bits());
    let m: [f64; N] = each(|i| f64::from_bits((bits[i] & MANTISSA) | ONE));
    let high: [bool; N] = each(|i| m[i] > std::f64::consts::SQRT_2);
    let m: [f64; N] = each(|i| if high[i] { 0.5 * m[i] } else { m[i] });
    // The exponent as an f64, exactly: its 11 bits in the mantissa of 2⁵².
    const TWO_POW_52: f64 = (1u64 << 52) as f64;
    let e: [f64; N] = each(|i| {
        let biased = f64::from_bits(((bits[i] >> 52) & 0x7ff) | TWO_POW_52.to_bits()) - TWO_POW_52;
        biased - 1023.0 + if high[i] { 1.0 } else { 0.0 }
    });
    let z: [f64; N] = each(|i| (m[i] - 1.0) / (m[i] + 1.0));
    // atanh z / z = 1 + w/3 + w²/5 + w³/7 + w⁴/9 with w = z², as
    // (1 + w/3) + w²·((1/5 + w/7) + w²/9).
    let w: [f64; N] = each(|i| z[i] * z[i]);
    let w2: [f64; N] = each(|i| w[i] * w[i]);
    let series: [f64; N] = each(|i| {
        let low = 1.0 + w[i] * (1.0 / 3.0);
        let high = (1.0 / 5.0 + w[i] * (1.0 / 7.0)) + w2[i] * (1.0 / 9.0);
        low + w2[i] * high
    });
    let y: [f64; N] = each(|i| {
        let log2 = e[i] + (2.0 / std::f64::consts::LN_2) * z[i] * series[i];
        (s[i] * log2).clamp(-1000.0, 1000.0)
    });
    let k: [f64; N] = each(|i| y[i].round_ties_even());
    let g: [f64; N] = each(|i| (y[i] - k[i]) * std::f64::consts::LN_2);
    // e^g = Σ gᵏ/k! to k = 8, as ((1 + g) + g²(1/2 + g/6)) + g⁴(((1/24 + g/120)
    // + g²(1/720 + g/5040)) + g⁴/40320).
    let p: [f64; N] = each(|i| {
        let g = g[i];
        let (g2, g4) = (g * g, (g * g) * (g * g));
        let low = (1.0 + g) + g2 * (1.0 / 2.0 + g * (1.0 / 6.0));
        let high = ((1.0 / 24.0 + g * (1.0 / 120.0)) + g2 * (1.0 / 720.0 + g * (1.0 / 5_040.0)))
            + g4 * (1.0 / 40_320.0);
        low + g4 * high
    });
    // 2^k as two factors, each a normal f64 for |k| ≤ 1000: 2^j from the bits of j + 1023
    // placed in the exponent, by adding 2⁵² to it as an f64 (exact) and shifting.
    let scale = |j: f64| f64::from_bits(((j + 1023.0 + TWO_POW_52).to_bits() & 0x7ff) << 52);
    let half: [f64; N] = each(|i| (0.5 * k[i]).round_ties_even());
    each(|i| p[i] * scale(half[i]) * scale(k[i] - half[i]))
}

/// A bound on [`pow_pos`]'s error relative to the exact x^s, for x in [2^e, 2^(e+1)):
/// 2⁻²⁸·(1 + s) + 2⁻⁴⁸·s·(|e| + 2). The error of y = s·log2 x is below s·(1.1·10⁻⁹ +
/// 12 roundings of 2⁻⁵³ of |log2 x| ≤ |e| + 1) and moves the value by ln 2 of it; exp2's
/// own part is below 3·10⁻¹⁰. The bound is over four times that (a test compares `pow_pos`
/// with the library's `pow` on millions of arguments). The filter's specular radius before
/// it is taken off is at least (1.8 + 2.4·s)·10⁻⁷ of the value (exp2's 3 ULP, and ln 2·s
/// times log2's allowance), so it takes off under 2 % of that radius.
#[inline(always)]
pub fn pow_error(s: f64, e: f64) -> f64 {
    const TWO_POW_MINUS_28: f64 = 1.0 / (1u64 << 28) as f64;
    const TWO_POW_MINUS_48: f64 = 1.0 / (1u64 << 48) as f64;
    TWO_POW_MINUS_28 * (1.0 + s) + TWO_POW_MINUS_48 * s * (e.abs() + 2.0)
}

/// The inner bounds of one sample's outputs (preconditions as for the lighting terms):
/// [`shading_inner_lanes`] of one lane.
#[inline(always)]
pub fn shading_inner(
    position_eye: [f32; 3],
    normal_eye: [f32; 3],
    light_eye: [f32; 3],
    m: &Shading,
    diffuse_ramp: &RampTable,
    specular_ramp: &RampTable,
) -> Inner {
    let one = |v: &[f32]| [[v[0]], [v[1]], [v[2]]];
    let input = ShadingColumns {
        position_eye: one(&position_eye),
        normal_eye: one(&normal_eye),
        light_in_eye_space: one(&light_eye),
        ka: one(&m.ka),
        kd: one(&m.kd),
        ks: one(&m.ks),
        ia: one(&m.ia),
        id: one(&m.id),
        is: one(&m.is),
        shininess: [m.shininess],
    };
    shading_inner_lanes(&input, diffuse_ramp, specular_ramp).lane(0)
}

/// The inner bounds of `N` samples' outputs, lane `i` from lane `i` of `input`. Each step
/// runs for every lane in turn, without branches, so that the compiler packs the lanes into
/// vector registers. Inlined, so that the judge's AVX2 copy compiles it for AVX2 too.
#[inline(always)]
pub fn shading_inner_lanes<const N: usize>(
    input: &ShadingColumns<N>,
    diffuse_ramp: &RampTable,
    specular_ramp: &RampTable,
) -> InnerLanes<N> {
    let mut point = [[0.0; N]; OUTPUTS];
    let mut radius = [[-1.0; N]; OUTPUTS];
    shading_inner_each(input, diffuse_ramp, specular_ramp, |k, p, r| {
        (point[k], radius[k]) = (p, r);
    });
    InnerLanes { point, radius }
}

/// [`shading_inner_lanes`], each output's points and radii handed to `out(k, point, radius)`
/// as soon as they are made, once for each output `k`: the judge compares the GPU's values
/// there and then, which keeps fewer of them in memory (3–4 ns a sample less than comparing
/// the eleven outputs after all are made, on the 2-core machine).
#[inline(always)]
pub fn shading_inner_each<const N: usize>(
    input: &ShadingColumns<N>,
    diffuse_ramp: &RampTable,
    specular_ramp: &RampTable,
    mut out: impl FnMut(usize, [f64; N], [f64; N]),
) {
    // n·l and h·n: the full analysis's own midpoints (its unit vectors' midpoints are f64
    // evaluations, reproduced here operation for operation), with a radius below its own.
    let p = widen(&input.position_eye);
    let n = unit(widen(&input.normal_eye));
    let light = widen(&input.light_in_eye_space);
    let l = unit(each3(|c, i| light[c][i] - p[c][i]));
    let v: [[f64; N]; 3] = unit(each3(|c, i| -p[c][i]));
    let h = unit(each3(|c, i| l[c][i] + v[c][i]));
    let (nl, nl_abs) = dot64(n, l);
    let (hn, hn_abs) = dot64(h, n);
    let r_nl: [f64; N] = each(|i| cut(TERM_RADIUS * nl_abs[i], nl_abs[i]));
    let r_hn: [f64; N] = each(|i| cut(TERM_RADIUS * hn_abs[i], hn_abs[i]));
    out(0, nl, r_nl);
    out(1, hn, r_hn);
    // The specular intensity (and the specular ramp coordinate, the same function), for h·n
    // clearly positive. An f32 step of x moves x^s by about s·2⁻²³ of it, less than the band
    // 2·s·a·ln2 of log2's allowance (a ≥ 2⁻²¹ on [0.5, 2]; below 0.5, a = 3 ULP of
    // |log2 x| ≥ 1 is at least 3·2⁻²⁴ · |log2 x|), so the set is an interval. Every lane is
    // computed; `has_spec` says where the rule applies.
    let s: [f64; N] = each(|i| f64::from(input.shininess[i]));
    // The anchor: x^s at the f32 nearest h·n's point, itself in h·n's set; x's set about it
    // still has radius r.
    let anchor: [f32; N] = each(|i| hn[i] as f32);
    let x: [f64; N] = each(|i| f64::from(anchor[i]));
    let value = pow_pos_lanes(x, s);
    // |log2 x| from below without a logarithm: x < 2^(e+1) for x's binary exponent e.
    let exponent: [f64; N] = each(|i| f64::from(((anchor[i].to_bits() >> 23) & 0xff) as i32 - 127));
    let log2_below: [f64; N] = each(|i| (-exponent[i] - 1.0).max(0.0));
    let rel: [f64; N] = each(|i| {
        let (s, x) = (s[i], x[i]);
        let r = r_hn[i] - (x - hn[i]).abs();
        // Both comparisons made and joined with `&`: `contains` joins them with `&&`, a
        // branch that keeps the lanes apart.
        #[allow(clippy::manual_range_contains)]
        let a = if (x >= 0.5) & (x <= 2.0) {
            LOG2_ABS_ERROR
        } else {
            3.0 * F32_UNIT_ROUNDOFF * log2_below[i]
        };
        let t = (std::f64::consts::LN_2 * s * a + s * r / x).min(1.0);
        let eps = (3.0 + 2.0 * s * log2_below[i]) * F32_UNIT_ROUNDOFF;
        (t - 0.5 * t * t) + eps * (1.0 - t) - pow_error(s, exponent[i])
    });
    // (`&` and `|` rather than `&&` and `||` on the lanes' flags: no branches.)
    let applies: [bool; N] =
        each(|i| (hn[i] - r_hn[i] > SMALLEST_BASE) & s[i].is_finite() & (s[i] >= 1.0));
    let relative: [bool; N] = each(|i| (value[i] > SMALLEST_POINT) & (rel[i] > 0.0));
    // x^s below 2⁻¹²⁷: the ball [0, 2⁻¹²⁷].
    let flushed: [bool; N] = each(|i| value[i] < FLUSHED * (1.0 - 1e-6));
    let has_spec: [bool; N] = each(|i| applies[i] & (relative[i] | flushed[i]));
    // Where h·n's whole set is at most 0 the analysis gives exactly 0.
    let zero: [bool; N] = each(|i| hn[i] + r_hn[i] <= 0.0);
    // The specular outputs take the rule where it applies, else 0 where that holds.
    let sv: [f64; N] = each(|i| {
        let v = if relative[i] { value[i] } else { 0.5 * FLUSHED };
        if has_spec[i] {
            v
        } else {
            0.0
        }
    });
    let sr: [f64; N] = each(|i| {
        let r = if relative[i] {
            cut(value[i] * rel[i], value[i])
        } else {
            0.5 * FLUSHED
        };
        if has_spec[i] {
            r
        } else {
            0.0
        }
    });
    // The point is `sv` either way (0 where neither holds); the radius says whether it is known.
    let known: [bool; N] = each(|i| has_spec[i] | zero[i]);
    let sr_known: [f64; N] = each(|i| if known[i] { sr[i] } else { -1.0 });
    out(2, sv, sr_known);
    out(4, sv, sr_known);
    // The colours take 0 first.
    let sp: [f64; N] = each(|i| if zero[i] { 0.0 } else { sv[i] });
    let spr: [f64; N] = each(|i| if zero[i] { 0.0 } else { sr[i] });
    // The diffuse ramp coordinate 0.5·n·l + 0.5: n·l's radius halved, plus its own γ₂ band at
    // the smallest magnitude n·l's set holds (a step of n·l moves it by half a step; the band
    // is wider).
    let dc: [f64; N] = each(|i| 0.5 * nl[i] + 0.5);
    let r_dc = each(|i| {
        cut(
            0.5 * r_nl[i] + gamma(2.0) * (0.5 * (nl[i].abs() - r_nl[i]).max(0.0) + 0.5),
            1.0,
        )
    });
    out(3, dc, r_dc);
    // Phong: max(n·l, 0) is n·l where its whole set is positive, 0 where it is negative, and
    // takes every value of [0, n·l + r] where the set straddles 0.
    let (dp, dr): ([f64; N], [f64; N]) = {
        let positive: [bool; N] = each(|i| nl[i] - r_nl[i] > 0.0);
        let negative: [bool; N] = each(|i| nl[i] + r_nl[i] < 0.0);
        let straddle: [f64; N] = each(|i| 0.5 * (nl[i] + r_nl[i]));
        let pick = |set: [f64; N]| -> [f64; N] {
            each(|i| {
                let other = if negative[i] { 0.0 } else { straddle[i] };
                if positive[i] {
                    set[i]
                } else {
                    other
                }
            })
        };
        (pick(nl), pick(r_nl))
    };
    // Artsy: the lookups at the coordinates' points ± 1/255 each.
    let unorm = cut(1.0 / 255.0, 1.0);
    let dl = lookup(diffuse_ramp, dc);
    let sl = lookup(specular_ramp, sp);
    // The colours: Σ of three products with non-negative coefficients (ka·Ia, kd·Id, ks·Is are
    // exact in f64). Each factor's set is an interval about its point; their radii add,
    // scaled, and the γ₄ band is taken at the sum less that spread: at most the least sum
    // the factors allow (every term's factor at the low end of its set), so the band, and the
    // radius, are at most those at the least sum.
    let product = |a: &[[f32; N]; 3], b: &[[f32; N]; 3]| -> [[f64; N]; 3] {
        let (a, b) = (widen(a), widen(b));
        each3(|c, i| a[c][i] * b[c][i])
    };
    let ambient3 = product(&input.ka, &input.ia);
    let kd3 = product(&input.kd, &input.id);
    let ks3 = product(&input.ks, &input.is);
    for c in 0..3 {
        let (ambient, kd, ks) = (ambient3[c], kd3[c], ks3[c]);
        let ok: [bool; N] =
            each(|i| known[i] & (kd[i] >= 0.0) & (ks[i] >= 0.0) & (ambient[i] >= 0.0));
        let colour = |d: [f64; N], rd: [f64; N], sv: [f64; N], rs: [f64; N]| {
            let sum: [f64; N] = each(|i| ambient[i] + kd[i] * d[i] + ks[i] * sv[i]);
            let r: [f64; N] = each(|i| {
                let spread = kd[i] * rd[i] + ks[i] * rs[i];
                let r = cut(spread + gamma(4.0) * (sum[i] - spread), sum[i]);
                if ok[i] {
                    r
                } else {
                    -1.0
                }
            });
            (each(|i| if ok[i] { sum[i] } else { 0.0 }), r)
        };
        let (p, r) = colour(dp, dr, sp, spr);
        out(5 + c, p, r);
        let (p, r) = colour(dl[c], [unorm; N], sl[c], [unorm; N]);
        out(8 + c, p, r);
    }
}

/// The lanes of each component in f64 (exact).
#[inline(always)]
fn widen<const N: usize>(v: &[[f32; N]; 3]) -> [[f64; N]; 3] {
    each3(|c, i| f64::from(v[c][i]))
}

/// The full analysis's midpoint of `normalize` in each lane ([`crate::ball::normalize`]):
/// c · (1/√(c·c)) in f64, c·c summed left to right.
#[inline(always)]
fn unit<const N: usize>(v: [[f64; N]; 3]) -> [[f64; N]; 3] {
    let inv: [f64; N] =
        each(|i| 1.0 / (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]).sqrt());
    each3(|c, i| v[c][i] * inv[i])
}

/// The full analysis's midpoint of `dot(a, b)` in each lane, (a₀b₀ + a₁b₁) + a₂b₂ in f64,
/// and Σ|aᵢbᵢ|.
#[inline(always)]
fn dot64<const N: usize>(a: [[f64; N]; 3], b: [[f64; N]; 3]) -> ([f64; N], [f64; N]) {
    let p: [[f64; N]; 3] = each3(|c, i| a[c][i] * b[c][i]);
    (
        each(|i| p[0][i] + p[1][i] + p[2][i]),
        each(|i| p[0][i].abs() + p[1][i].abs() + p[2][i].abs()),
    )
}

/// A ramp's texels as unorm values in f64, one array per channel, padded so that a lookup's
/// two texels need no clamping: entry k is texel clamp(k − 1, 0, width − 1), for k in
/// 0 ..= width + 2.
#[derive(Clone, Debug, PartialEq)]
pub struct RampTable {
    width: f64,
    /// Entry k: the red, green and blue of padded texel k, and 0 (one 32-byte load a texel).
    texels: Vec<[f64; 4]>,
}

impl RampTable {
    /// The table of `ramp`.
    pub fn new(ramp: &Ramp) -> RampTable {
        let w = ramp.width() as i64;
        let unorm = |k: i64, c: usize| f64::from(ramp.bytes(k - 1)[c]) / 255.0;
        RampTable {
            width: w as f64,
            texels: (0..w + 3)
                .map(|k| [unorm(k, 0), unorm(k, 1), unorm(k, 2), 0.0])
                .collect(),
        }
    }
}

/// The exact bilinear lookup of the ramp at coordinate `u` (clamped at the edges) in each lane,
/// per channel, within a few f64 roundings.
#[inline(always)]
fn lookup<const N: usize>(ramp: &RampTable, u: [f64; N]) -> [[f64; N]; 3] {
    let x: [f64; N] = each(|i| u[i] * ramp.width - 0.5);
    let left: [f64; N] = each(|i| x[i].floor());
    let w: [f64; N] = each(|i| x[i] - left[i]);
    // Texel left + 1 of the padded table, left clamped to [-1, width] (a NaN coordinate takes
    // texel 0, with a NaN weight); the `min` tells the compiler the two texels are in range.
    // (Through i32: x86-64 converts four f64s to i32s in one instruction, to u64s in many.)
    let t = &ramp.texels[..];
    assert!(t.len() >= 3, "a padded ramp table has width + 3 texels");
    let j: [usize; N] =
        each(|i| (((left[i].max(-1.0).min(ramp.width) + 1.0) as i32) as usize).min(t.len() - 2));
    let texels: [([f64; 4], [f64; 4]); N] = each(|i| (t[j[i]], t[j[i] + 1]));
    each3(|c, i| texels[i].0[c] * (1.0 - w[i]) + texels[i].1[c] * w[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::counter::{key_of, mix32, shading_case_at};

    /// A uniform f64 in [0, 1) from two hashed words.
    fn unit_at(i: u32, salt: u32) -> f64 {
        let hi = u64::from(mix32(i ^ salt));
        let lo = u64::from(mix32(i.wrapping_mul(0x9e37_79b9) ^ salt ^ 0x5bd1_e995));
        ((hi << 21) ^ lo) as f64 / (1u64 << 53) as f64
    }

    /// `pow_pos` lies within a quarter of `pow_error` of the library's `pow` (itself within
    /// an ULP, 2⁻⁵² of the value) on 4,000,000 pairs: f32 bases log-uniform over [2⁻⁶¹, 1],
    /// a quarter of them within 2⁻¹⁰ of 1 and some just above 1, and shininess log-uniform
    /// over [1, 2¹⁶] where the result stays a normal f64.
    #[test]
    fn pow_pos_is_within_its_error_bound() {
        let mut worst = 0.0f64;
        for i in 0..4_000_000u32 {
            let (u, w) = (unit_at(i, 1), unit_at(i, 2));
            let x = match i % 4 {
                0 => 1.0 - u / 1024.0,
                1 => 1.0 + u / (1u64 << 22) as f64,
                _ => (-61.0 * u).exp2(),
            } as f32;
            let s = (16.0 * w).exp2();
            let (x, e) = (
                f64::from(x),
                f64::from(((x.to_bits() >> 23) & 0xff) as i32 - 127),
            );
            let exact = x.powf(s);
            if !(1e-290..1e290).contains(&exact) {
                continue;
            }
            let error = (pow_pos(x, s) - exact).abs() / exact;
            let bound = pow_error(s, e);
            assert!(
                error <= bound / 4.0,
                "{x}^{s}: relative error {error:e}, bound {bound:e}"
            );
            worst = worst.max(error / bound);
        }
        eprintln!("worst error: {worst:.2e} of the bound");
    }

    /// Every lane of a four-lane filter is bit for bit the one-sample filter of its sample.
    #[test]
    fn lanes_are_the_one_sample_filter() {
        let key = key_of(91, 0);
        let d = RampTable::new(&Ramp::new(vec![
            [0, 0, 0, 255],
            [90, 160, 255, 255],
            [255; 4],
        ]));
        let s = RampTable::new(&Ramp::new(vec![[0, 0, 0, 255], [255; 4]]));
        let xyz = |v: [f32; 4]| [v[0], v[1], v[2]];
        for q in 0..200_000u32 {
            let cases: [_; 4] = std::array::from_fn(|k| shading_case_at(key, 4 * q + k as u32));
            let lanes = shading_inner_lanes(
                &ShadingColumns::of_cases([0, 1, 2, 3].map(|k| &cases[k])),
                &d,
                &s,
            );
            for (k, c) in cases.iter().enumerate() {
                let one = shading_inner(
                    xyz(c.position_eye),
                    xyz(c.normal_eye),
                    xyz(c.shading.light_in_eye_space),
                    &c.shading,
                    &d,
                    &s,
                );
                let bits = |v: [f64; OUTPUTS]| v.map(f64::to_bits);
                let lane = lanes.lane(k);
                assert_eq!(
                    bits(lane.point),
                    bits(one.point),
                    "case {}",
                    4 * q + k as u32
                );
                assert_eq!(
                    bits(lane.radius),
                    bits(one.radius),
                    "case {}",
                    4 * q + k as u32
                );
            }
        }
    }
}
