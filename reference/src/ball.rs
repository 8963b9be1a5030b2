//! Midpoint-radius ("ball") arithmetic over WGSL's f32 operations: the accuracy rules of
//! [`crate::interval`] (its table, from gpuweb's "Floating Point Accuracy"), for the inputs the
//! shading kernel's checks see, exact f32 values.
//!
//! A [`Ball`] holds every real within `rad` of `mid`. An operation propagates the radius through
//! the exact operation (a bound on how far the exact result can move when the operands move
//! within their radii), then adds the error the WGSL rule allows. That is a few f64 operations
//! where [`crate::interval::Interval`] needs the four corner products and their minimum and
//! maximum; for the narrow operands of exact inputs the two agree to first order in the radius
//! (balls can be slightly wider, never narrower than the rules allow).
//!
//! The bounds are computed in f64 with round-to-nearest, which is off by at most 2⁻⁵³ of each
//! operation's result. Three slack terms absorb that, each named where it is added:
//!
//! - every ball's radius grows by [`F64_SLACK`] (2⁻⁴⁸) of its magnitude |mid| + rad whenever it
//!   is rounded. A radius is a sum of products of non-negative numbers (no cancellation), and a
//!   midpoint is one correctly rounded operation on earlier midpoints (whose own errors are in
//!   their radii), so between two slack terms the f64 error is at most 32·2⁻⁵³ of the magnitude;
//! - sums of several products (dot products, the colour sums) may cancel, so their midpoint's
//!   f64 error is bounded relative to the sum of the terms' magnitudes instead, and the slack is
//!   taken of that sum;
//! - divisions and square roots take the fast path only while the divisor or argument stays at
//!   least half its midpoint away from 0 (so its lower end has the relative f64 error of its
//!   midpoint); elsewhere they fall back to [`Interval`] arithmetic, which is exact in the ends.
//!
//! Denormals may be flushed to zero, and a result in the denormal range is rounded to a multiple
//! of 2⁻¹⁴⁹: either moves a value by less than 2⁻¹²⁶, which every rounding adds absolutely.

use crate::interval::{Interval, F32_MIN_NORMAL, F32_UNIT_ROUNDOFF};

/// The relative slack for the f64 arithmetic that computes a bound: 2⁻⁴⁸, 32 f64 roundings of
/// 2⁻⁵³ each (see the module documentation).
pub const F64_SLACK: f64 = 1.0 / (1u64 << 48) as f64;

/// Round-to-nearest f32 moves a normal result by at most 2⁻²⁴ of it; plus [`F64_SLACK`].
const ROUNDING: f64 = F32_UNIT_ROUNDOFF + F64_SLACK;

/// [`crate::interval::ulp`] of a non-negative magnitude, without branches: the f32 ULP at
/// magnitudes in [2ᵉ, 2ᵉ⁺¹) is 2ᵉ⁻²³ (the exponent bits alone give 2ᵉ), and 2⁻¹⁴⁹ below 2⁻¹²⁶.
#[inline]
fn ulp(mag: f64) -> f64 {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    const TWO_POW_MINUS_23: f64 = 1.0 / (1u64 << 23) as f64;
    f64::from_bits(mag.max(F32_MIN_NORMAL).to_bits() & EXPONENT) * TWO_POW_MINUS_23
}

/// The reals within `rad` of `mid`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// The midpoint.
    pub mid: f64,
    /// The radius, never negative.
    pub rad: f64,
}

impl Ball {
    /// The exact value of an f32 input.
    #[inline]
    pub fn point(x: f32) -> Ball {
        debug_assert!(x.is_finite(), "undefined input {x}");
        Ball {
            mid: x as f64,
            rad: 0.0,
        }
    }

    /// The smallest ball holding the interval (slightly larger: the midpoint's and radius's
    /// f64 rounding is covered by [`F64_SLACK`] of the larger end's magnitude).
    #[inline]
    pub fn from_interval(i: Interval) -> Ball {
        let mid = 0.5 * (i.lo + i.hi);
        let rad = (i.hi - mid).max(mid - i.lo) + i.mag() * F64_SLACK;
        Ball { mid, rad }
    }

    /// An interval holding the ball: the ends get [`F64_SLACK`] of the magnitude, which covers
    /// the rounding of `mid ± rad`.
    #[inline]
    pub fn interval(self) -> Interval {
        let w = self.rad + self.mag() * F64_SLACK;
        Interval {
            lo: self.mid - w,
            hi: self.mid + w,
        }
    }

    /// The largest magnitude inside (an upper bound).
    #[inline]
    pub fn mag(self) -> f64 {
        self.mid.abs() + self.rad
    }

    /// The ball holding the f32 rounding of every real inside: 2⁻²⁴ of the magnitude for
    /// round-to-nearest of normal values, 2⁻¹²⁶ absolutely for denormal results and flushing
    /// to zero, and [`F64_SLACK`] for the f64 arithmetic (see the module documentation).
    #[inline]
    pub fn round(self) -> Ball {
        Ball {
            mid: self.mid,
            rad: self.rad + self.mag() * ROUNDING + F32_MIN_NORMAL,
        }
    }

    /// Widened by `n` ULP of its largest magnitude. The magnitude is taken [`F64_SLACK`] larger
    /// so that its f64 rounding can never drop it below a power of two, where the ULP halves.
    #[inline]
    pub fn widen_ulps(self, n: f64) -> Ball {
        Ball {
            mid: self.mid,
            rad: self.rad + n * ulp(self.mag() * (1.0 + F64_SLACK)),
        }
    }

    /// `-self`, exact.
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn neg(self) -> Ball {
        Ball {
            mid: -self.mid,
            rad: self.rad,
        }
    }

    /// `self + other`, correctly rounded.
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, other: Ball) -> Ball {
        Ball {
            mid: self.mid + other.mid,
            rad: self.rad + other.rad,
        }
        .round()
    }

    /// `self - other`, correctly rounded.
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn sub(self, other: Ball) -> Ball {
        Ball {
            mid: self.mid - other.mid,
            rad: self.rad + other.rad,
        }
        .round()
    }

    /// The exact product's ball: |xy − ab| ≤ |a|·r_y + |b|·r_x + r_x·r_y for x within r_x of a
    /// and y within r_y of b.
    #[inline]
    fn mul_exact(self, other: Ball) -> Ball {
        Ball {
            mid: self.mid * other.mid,
            rad: self.mid.abs() * other.rad + other.mid.abs() * self.rad + self.rad * other.rad,
        }
    }

    /// `self * other`, correctly rounded.
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, other: Ball) -> Ball {
        self.mul_exact(other).round()
    }

    /// `self / other`, 2.5 ULP. `other` must be positive throughout.
    ///
    /// For x within r_x of a and y within r_y of b > r_y: |x/y − a/b| ≤ (r_x + |a/b|·r_y) /
    /// (b − r_y).
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, other: Ball) -> Ball {
        debug_assert!(other.mid > other.rad, "division by {other:?}");
        if other.rad > 0.5 * other.mid {
            return self.div_wide(other);
        }
        let q = self.mid / other.mid;
        Ball {
            mid: q,
            rad: (self.rad + q.abs() * other.rad) / (other.mid - other.rad),
        }
        .widen_ulps(2.5)
        .round()
    }

    /// `inverseSqrt(self)`, 2 ULP. `self` must be positive throughout.
    ///
    /// With ε = r/m ≤ 1/2, x = m(1 + t) for |t| ≤ ε, and the mean value theorem on (1 + t)^(−1/2)
    /// (derivative at most ½(1 − ε)^(−3/2) ≤ ½(1 − ε)^(−2) in magnitude):
    /// |x^(−1/2) − m^(−1/2)| ≤ m^(−1/2)·ε / (2(1 − ε)²).
    #[inline]
    pub fn inverse_sqrt(self) -> Ball {
        debug_assert!(self.mid > self.rad, "inverseSqrt of {self:?}");
        if self.rad > 0.5 * self.mid {
            return self.inverse_sqrt_wide();
        }
        let mid = 1.0 / self.mid.sqrt();
        let eps = self.rad / self.mid;
        let one_minus = 1.0 - eps;
        Ball {
            mid,
            rad: mid * (0.5 * eps) / (one_minus * one_minus),
        }
        .widen_ulps(2.0)
        .round()
    }

    /// [`Ball::div`] for a divisor wider than half its midpoint, in interval arithmetic.
    #[cold]
    #[inline(never)]
    fn div_wide(self, other: Ball) -> Ball {
        Ball::from_interval(self.interval().div(other.interval()))
    }

    /// [`Ball::inverse_sqrt`] for an argument wider than half its midpoint, in interval
    /// arithmetic.
    #[cold]
    #[inline(never)]
    fn inverse_sqrt_wide(self) -> Ball {
        Ball::from_interval(self.interval().inverse_sqrt())
    }

    /// `sqrt(self)`, inherited from 1 / inverseSqrt(self).
    #[inline]
    pub fn sqrt(self) -> Ball {
        Ball::point(1.0).div(self.inverse_sqrt())
    }

    /// `max(self, 0)`, exact: the ball itself, 0, or a ball over [0, upper end] when it
    /// straddles 0 (its radius [`F64_SLACK`] larger to cover the rounding of the upper end).
    #[inline]
    pub fn max0(self) -> Ball {
        if self.mid >= self.rad {
            self
        } else if self.mid + self.rad <= 0.0 {
            Ball::point(0.0)
        } else {
            let half = 0.5 * (self.mid + self.rad);
            Ball {
                mid: half,
                rad: half * (1.0 + F64_SLACK),
            }
        }
    }
}

/// γₙ = n·u / (1 − n·u): the relative bound on a sum of n rounded terms in any order.
#[inline]
pub(crate) fn gamma(n: usize) -> f64 {
    let nu = n as f64 * F32_UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// `dot(a, b)` of two 3-vectors: the exact product balls summed, widened by γₙ·Σ|aᵢbᵢ| for the rounding of n
/// products and n − 1 sums in any order, fused or not (Higham, §3.1; as [`crate::interval::dot`]),
/// and by [`F64_SLACK`] of the same sum for the f64 midpoint sum, which may cancel.
#[inline]
pub fn dot(a: [Ball; 3], b: [Ball; 3]) -> Ball {
    let (p0, p1, p2) = (
        a[0].mul_exact(b[0]),
        a[1].mul_exact(b[1]),
        a[2].mul_exact(b[2]),
    );
    let abs = a[0].mag() * b[0].mag() + a[1].mag() * b[1].mag() + a[2].mag() * b[2].mag();
    Ball {
        mid: p0.mid + p1.mid + p2.mid,
        rad: p0.rad + p1.rad + p2.rad + (gamma(3) + F64_SLACK) * abs,
    }
    .round()
}

/// A vector of balls from f32 components.
#[inline]
pub fn vec(v: [f32; 3]) -> [Ball; 3] {
    [Ball::point(v[0]), Ball::point(v[1]), Ball::point(v[2])]
}

/// `length(v)` = sqrt(dot(v, v)).
#[inline]
pub fn length(v: [Ball; 3]) -> Ball {
    dot(v, v).sqrt()
}

/// `normalize(v)` = v / length(v) with length(v) = 1 / inverseSqrt(dot(v, v)): the three
/// rules in turn (inverseSqrt 2 ULP, the division giving the length 2.5 ULP, each component's
/// division 2.5 ULP), as [`Ball::inverse_sqrt`], [`Ball::sqrt`] and [`Ball::div`] give them,
/// but with one square root and two divisions in all instead of one and seven. `v` must be
/// bounded away from zero.
///
/// With m ± r the squared length, s = √m and i = 1/s:
/// - inverseSqrt: midpoint i, radius i·r·m / (2(m − r)²) (as [`Ball::inverse_sqrt`], whose
///   ε/(2(1 − ε)²) this is with ε = r/m), then 2 ULP and rounding: i ± ρᵢ;
/// - length = 1 / (i ± ρᵢ): midpoint s (1/i within two f64 roundings), radius
///   s·ρᵢ / (i − ρᵢ) ≤ s²·ρᵢ·(1 + 2δ) with δ = ρᵢ·s ≤ ½, since 1/(1 − δ) ≤ 1 + 2δ there;
///   then 2.5 ULP and rounding: s ± ρₗ;
/// - component c ± ρ over the length: midpoint c·i, radius (ρ + |c·i|·ρₗ) / (s − ρₗ) ≤
///   (ρ + |c·i|·ρₗ)·i·(1 + 2δ') with δ' = ρₗ·i ≤ ½; then 2.5 ULP and rounding.
///
/// Outside those conditions (an argument wider than a quarter of its midpoint), the three
/// operations are done one by one.
#[inline]
pub fn normalize(v: [Ball; 3]) -> [Ball; 3] {
    let d = dot(v, v);
    debug_assert!(d.mid > d.rad, "normalize of {v:?}");
    if d.rad > 0.25 * d.mid {
        return normalize_wide(v);
    }
    let s = d.mid.sqrt();
    let i = 1.0 / s;
    let gap = d.mid - d.rad;
    let isq = Ball {
        mid: i,
        rad: i * (0.5 * d.rad * d.mid) / (gap * gap),
    }
    .widen_ulps(2.0)
    .round();
    let delta = isq.rad * s;
    let len = Ball {
        mid: s,
        rad: s * s * isq.rad * (1.0 + 2.0 * delta),
    }
    .widen_ulps(2.5)
    .round();
    let delta_len = len.rad * i;
    if delta > 0.5 || delta_len > 0.5 {
        return normalize_wide(v);
    }
    let over = i * (1.0 + 2.0 * delta_len);
    let component = |c: Ball| {
        let q = c.mid * i;
        Ball {
            mid: q,
            rad: (c.rad + q.abs() * len.rad) * over,
        }
        .widen_ulps(2.5)
        .round()
    };
    [component(v[0]), component(v[1]), component(v[2])]
}

/// [`normalize`] one operation at a time, for wide arguments.
#[cold]
#[inline(never)]
fn normalize_wide(v: [Ball; 3]) -> [Ball; 3] {
    let len = length(v);
    [v[0].div(len), v[1].div(len), v[2].div(len)]
}

/// Component-wise `a + b`.
#[inline]
pub fn add(a: [Ball; 3], b: [Ball; 3]) -> [Ball; 3] {
    [a[0].add(b[0]), a[1].add(b[1]), a[2].add(b[2])]
}

/// Component-wise `a - b`.
#[inline]
pub fn sub(a: [Ball; 3], b: [Ball; 3]) -> [Ball; 3] {
    [a[0].sub(b[0]), a[1].sub(b[1]), a[2].sub(b[2])]
}

/// Component-wise `-a`.
#[inline]
pub fn neg(a: [Ball; 3]) -> [Ball; 3] {
    [a[0].neg(), a[1].neg(), a[2].neg()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interval::{self as iv};

    /// Ordinary f32 values and values a few ULP around them lie inside.
    #[test]
    fn operations_contain_the_f32_results() {
        let (a, b) = (0.1f32, 0.7f32);
        let (ba, bb) = (Ball::point(a), Ball::point(b));
        assert!(ba.add(bb).interval().contains(a + b));
        assert!(ba.sub(bb).interval().contains(a - b));
        assert!(ba.mul(bb).interval().contains(a * b));
        assert!(ba.div(bb).interval().contains(a / b));
        assert!(bb.sqrt().interval().contains(b.sqrt()));
        assert!(bb.inverse_sqrt().interval().contains(1.0 / b.sqrt()));
        let v = [0.3f32, -0.5, 0.9];
        let n = normalize(vec(v));
        let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        for i in 0..3 {
            assert!(n[i].interval().contains(v[i] / len));
        }
    }

    /// A wide divisor or argument takes the interval path and still holds every value.
    #[test]
    fn wide_operands_fall_back_to_intervals() {
        let wide = Ball {
            mid: 1.0,
            rad: 0.75,
        };
        let q = Ball::point(1.0).div(wide).interval();
        assert!(q.contains(1.0 / 1.75) && q.contains(1.0 / 0.25));
        let s = wide.inverse_sqrt().interval();
        assert!(s.contains(1.0 / 1.75f32.sqrt()) && s.contains(2.0));
    }

    /// The fused normalize holds what the operations one at a time give.
    #[test]
    fn fused_normalize_holds_the_stepwise_one() {
        for v in [[0.3f32, -0.5, 0.9], [1e-3, 2e-3, -4e-3], [30.0, 0.0, 1e-6]] {
            for rad in [0.0, 1e-7, 1e-4] {
                let b = vec(v).map(|c| Ball { mid: c.mid, rad });
                let (fused, stepwise) = (normalize(b), normalize_wide(b));
                for k in 0..3 {
                    let (f, s) = (fused[k].interval(), stepwise[k].interval());
                    assert!(f.lo <= s.lo + 1e-15 && f.hi >= s.hi - 1e-15, "{f:?} {s:?}");
                    // Wider only by second-order terms (5 % at a radius a tenth of the value).
                    assert!(f.width() <= 1.1 * s.width() + 1e-30, "{f:?} {s:?}");
                }
            }
        }
    }

    /// The balls of the operations agree with the intervals of the same operations to first
    /// order: never narrower than a hair below, never more than a little wider.
    #[test]
    fn balls_match_intervals_for_exact_inputs() {
        let v = [0.3f32, -0.5, 0.9];
        let w = [2.0f32, 1.0e-3, -7.0];
        let ball = normalize(sub(vec(w), vec(v)));
        let int = iv::normalize(iv::sub(iv::vec(w), iv::vec(v)));
        for i in 0..3 {
            let (b, i) = (ball[i].interval(), int[i]);
            assert!(b.width() >= 0.99 * i.width(), "{b:?} {i:?}");
            assert!(b.width() <= 1.5 * i.width(), "{b:?} {i:?}");
        }
        let d = dot(ball, vec(v)).interval();
        let di = iv::dot(int, iv::vec(v));
        assert!(d.width() >= 0.99 * di.width() && d.width() <= 1.5 * di.width());
    }

    #[test]
    fn branchless_ulp_matches_the_interval_ulp() {
        for x in [
            0.0, 1e-45, 1e-40, 1.2e-38, 1e-20, 0.75, 1.0, 1.5, 2.0, 3.9, 1e30, 3e38,
        ] {
            assert_eq!(ulp(x), crate::interval::ulp(x), "{x}");
        }
        assert_eq!(ulp(f64::INFINITY), f64::INFINITY);
    }

    #[test]
    fn max0_covers_both_sides() {
        let b = Ball {
            mid: -0.1,
            rad: 0.3,
        }
        .max0()
        .interval();
        assert!(b.contains(0.0) && b.contains(0.19));
        assert_eq!(
            Ball {
                mid: -1.0,
                rad: 0.5
            }
            .max0(),
            Ball::point(0.0)
        );
    }

    #[test]
    fn tiny_results_admit_flush_to_zero() {
        let t = Ball::point(1e-30).mul(Ball::point(1e-10)).interval();
        assert!(t.contains(0.0));
    }
}
