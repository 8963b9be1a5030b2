//! Interval arithmetic over WGSL's f32 operations, with the accuracy the WGSL specification
//! allows for each (gpuweb, "Floating Point Accuracy"):
//!
//! | operation | accuracy | here |
//! |---|---|---|
//! | `+`, `-`, `*` | correctly rounded | [`Interval::add`], [`Interval::sub`], [`Interval::mul`] |
//! | sums and dot products | correctly rounded per operation, but reassociation and fusing (FMA) are allowed | [`dot`]: bound γₙ·Σ\|aᵢbᵢ\| that holds for any order |
//! | `x / y` | 2.5 ULP for \|y\| in [2⁻¹²⁶, 2¹²⁶] | [`Interval::div`] |
//! | `inverseSqrt` | 2 ULP | [`Interval::inverse_sqrt`] |
//! | `sqrt` | inherited from 1 / inverseSqrt | [`Interval::sqrt`] |
//! | `length`, `normalize` | inherited from sqrt(dot(x, x)) and x / length(x) | [`length`], [`normalize`] |
//! | `exp2` | 3 + 2·\|x\| ULP | [`Interval::exp2`] |
//! | `log2` | absolute 2⁻²¹ on [0.5, 2], 3 ULP elsewhere | [`Interval::log2`] |
//! | `pow(x, y)` | inherited from exp2(y · log2(x)) | [`Interval::pow`] |
//! | denormals | may be flushed to zero | every result that reaches below 2⁻¹²⁶ also admits 0 |
//!
//! Bounds are computed in f64 and rounded outward to f32: any f32 an implementation may return
//! for an input inside the operand intervals lies inside the result. Inputs where the spec leaves
//! the result undefined (NaN, infinity, division by an interval containing zero, log2 of a
//! non-positive number) are the caller's to keep out; these functions assert against them in
//! debug builds.

/// The unit roundoff of f32: half the distance from 1 to the next f32.
pub const F32_UNIT_ROUNDOFF: f64 = 1.0 / (1u64 << 24) as f64;
/// The smallest positive normal f32, 2⁻¹²⁶: below it results may be flushed to zero.
pub const F32_MIN_NORMAL: f64 = f32::MIN_POSITIVE as f64;
/// log2's absolute error bound on [0.5, 2].
pub const LOG2_ABS_ERROR: f64 = 1.0 / (1u64 << 21) as f64;

/// The distance between adjacent f32 values at magnitude `x` (2⁻¹⁴⁹ in the denormal range).
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if a < F32_MIN_NORMAL {
        return f64::from(f32::from_bits(1));
    }
    if !a.is_finite() {
        return f64::INFINITY;
    }
    // 2^(exponent of x − 23), built from the exponent bits (this runs for every operation).
    let exponent = (a.to_bits() >> 52) as i64 - 1023;
    f64::from_bits(((exponent - 23 + 1023) as u64) << 52)
}

/// A closed interval of reals that an f32 result may take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// The lower bound.
    pub lo: f64,
    /// The upper bound.
    pub hi: f64,
}

impl Interval {
    /// The exact value of an f32 input.
    pub fn point(x: f32) -> Interval {
        debug_assert!(x.is_finite(), "undefined input {x}");
        Interval {
            lo: x as f64,
            hi: x as f64,
        }
    }

    /// The interval [lo, hi].
    pub fn new(lo: f64, hi: f64) -> Interval {
        debug_assert!(lo <= hi, "[{lo}, {hi}]");
        Interval { lo, hi }
    }

    /// The smallest interval holding both.
    pub fn hull(self, other: Interval) -> Interval {
        Interval::new(self.lo.min(other.lo), self.hi.max(other.hi))
    }

    /// Whether the f32 value lies inside.
    pub fn contains(self, x: f32) -> bool {
        let x = f64::from(x);
        x >= self.lo && x <= self.hi
    }

    /// Whether 0 lies inside.
    pub fn contains_zero(self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    /// The largest magnitude inside.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// The width.
    pub fn width(self) -> f64 {
        self.hi - self.lo
    }

    /// Widened by `abs` on both sides.
    pub fn widen(self, abs: f64) -> Interval {
        Interval::new(self.lo - abs, self.hi + abs)
    }

    /// Widened by `n` ULP of its largest magnitude on both sides.
    pub fn widen_ulps(self, n: f64) -> Interval {
        self.widen(n * ulp(self.mag()))
    }

    /// Widened to hold the f32 rounding of any real inside, admitting 0 where a bound is in
    /// the denormal range (flush to zero).
    ///
    /// Correct rounding moves a normal x by at most half an f32 ULP, which is at most
    /// |x|·2⁻²⁴; 2⁻⁵⁰ more covers the f64 arithmetic that computed the bounds. (Rounding each
    /// bound to its neighbouring f32 exactly would be up to one ULP tighter and several times
    /// slower; this runs for every operation of every sample.)
    pub fn round_out(self) -> Interval {
        const REL: f64 = 1.0 / (1u64 << 24) as f64 + 1.0 / (1u64 << 50) as f64;
        let mut lo = self.lo - self.lo.abs() * REL;
        let mut hi = self.hi + self.hi.abs() * REL;
        if lo < F32_MIN_NORMAL && lo > -F32_MIN_NORMAL {
            lo = if lo > 0.0 { 0.0 } else { -F32_MIN_NORMAL };
        }
        if hi < F32_MIN_NORMAL && hi > -F32_MIN_NORMAL {
            hi = if hi < 0.0 { 0.0 } else { F32_MIN_NORMAL };
        }
        Interval { lo, hi }
    }

    /// `self + other`, correctly rounded.
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, other: Interval) -> Interval {
        Interval::new(self.lo + other.lo, self.hi + other.hi).round_out()
    }

    /// `self - other`, correctly rounded.
    #[allow(clippy::should_implement_trait)]
    pub fn sub(self, other: Interval) -> Interval {
        Interval::new(self.lo - other.hi, self.hi - other.lo).round_out()
    }

    /// `-self`, exact.
    #[allow(clippy::should_implement_trait)]
    pub fn neg(self) -> Interval {
        Interval::new(-self.hi, -self.lo)
    }

    fn mul_exact(self, other: Interval) -> Interval {
        let p = [
            self.lo * other.lo,
            self.lo * other.hi,
            self.hi * other.lo,
            self.hi * other.hi,
        ];
        Interval::new(
            p.iter().copied().fold(f64::INFINITY, f64::min),
            p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// `self * other`, correctly rounded.
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, other: Interval) -> Interval {
        self.mul_exact(other).round_out()
    }

    /// `self / other`, 2.5 ULP. `other` must not contain 0.
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, other: Interval) -> Interval {
        debug_assert!(!other.contains_zero(), "division by {other:?}");
        let exact = if other.lo > 0.0 {
            // The common case (divisions by lengths): the extremes are at known corners.
            let lo = self.lo / if self.lo >= 0.0 { other.hi } else { other.lo };
            let hi = self.hi / if self.hi >= 0.0 { other.lo } else { other.hi };
            Interval { lo, hi }
        } else {
            self.mul_exact(Interval::new(1.0 / other.hi, 1.0 / other.lo))
        };
        exact.widen_ulps(2.5).round_out()
    }

    /// `max(self, other)`, exact.
    pub fn max(self, other: Interval) -> Interval {
        Interval::new(self.lo.max(other.lo), self.hi.max(other.hi))
    }

    /// `inverseSqrt(self)`, 2 ULP. `self` must be positive.
    pub fn inverse_sqrt(self) -> Interval {
        debug_assert!(self.lo > 0.0, "inverseSqrt of {self:?}");
        Interval::new(1.0 / self.hi.sqrt(), 1.0 / self.lo.sqrt())
            .widen_ulps(2.0)
            .round_out()
    }

    /// `sqrt(self)`, inherited from 1 / inverseSqrt(self).
    pub fn sqrt(self) -> Interval {
        Interval::point(1.0).div(self.inverse_sqrt())
    }

    /// `exp2(self)`, 3 + 2·|x| ULP.
    pub fn exp2(self) -> Interval {
        self.exp2_of(Interval::new(self.lo.exp2(), self.hi.exp2()))
    }

    /// [`Interval::exp2`] from `exact`, an interval holding exp2 of every point inside (which
    /// `exp2` takes from the two ends): the same widening.
    pub fn exp2_of(self, exact: Interval) -> Interval {
        exact.widen_ulps(3.0 + 2.0 * self.mag()).round_out()
    }

    /// `log2(self)`: absolute error 2⁻²¹ on [0.5, 2], 3 ULP elsewhere. `self` must be positive.
    pub fn log2(self) -> Interval {
        debug_assert!(self.lo > 0.0, "log2 of {self:?}");
        self.log2_of(Interval::new(self.lo.log2(), self.hi.log2()))
    }

    /// [`Interval::log2`] from `exact`, an interval holding log2 of every point inside (which
    /// `log2` takes from the two ends): the same widening.
    pub fn log2_of(self, exact: Interval) -> Interval {
        let inside = self.lo >= 0.5 && self.hi <= 2.0;
        let outside = self.hi < 0.5 || self.lo > 2.0;
        let widened = if inside {
            exact.widen(LOG2_ABS_ERROR)
        } else if outside {
            exact.widen_ulps(3.0)
        } else {
            exact.widen(LOG2_ABS_ERROR.max(3.0 * ulp(exact.mag())))
        };
        widened.round_out()
    }

    /// `pow(self, y)`, inherited from exp2(y · log2(self)). `self` must be positive.
    pub fn pow(self, y: Interval) -> Interval {
        y.mul(self.log2()).exp2()
    }
}

/// γₙ = n·u / (1 − n·u): the relative bound on a sum of n rounded terms in any order.
fn gamma(n: usize) -> f64 {
    let nu = n as f64 * F32_UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// `dot(a, b)`: the exact range of Σ aᵢbᵢ widened by γₙ·Σ|aᵢbᵢ|, which bounds the rounding of
/// n products and n − 1 sums in any order, fused or not (Higham, "Accuracy and Stability of
/// Numerical Algorithms", §3.1).
pub fn dot<const N: usize>(a: [Interval; N], b: [Interval; N]) -> Interval {
    let mut sum = Interval::new(0.0, 0.0);
    let mut abs = 0.0;
    for i in 0..N {
        let p = a[i].mul_exact(b[i]);
        sum = Interval::new(sum.lo + p.lo, sum.hi + p.hi);
        abs += p.mag();
    }
    sum.widen(gamma(N) * abs).round_out()
}

/// A vector of intervals from f32 components.
pub fn vec<const N: usize>(v: [f32; N]) -> [Interval; N] {
    v.map(Interval::point)
}

/// `length(v)` = sqrt(dot(v, v)).
pub fn length<const N: usize>(v: [Interval; N]) -> Interval {
    dot(v, v).sqrt()
}

/// `normalize(v)` = v / length(v). `v` must be bounded away from zero.
pub fn normalize<const N: usize>(v: [Interval; N]) -> [Interval; N] {
    let len = length(v);
    debug_assert!(len.lo > 0.0, "normalize of {v:?}");
    // c / len for every real c and len inside is c × [1/len.hi, 1/len.lo]: one pair of
    // divisions serves every component; each quotient then gets division's 2.5 ULP.
    let recip = Interval {
        lo: 1.0 / len.hi,
        hi: 1.0 / len.lo,
    };
    v.map(|c| c.mul_exact(recip).widen_ulps(2.5).round_out())
}

/// Component-wise `a + b`.
pub fn add<const N: usize>(a: [Interval; N], b: [Interval; N]) -> [Interval; N] {
    std::array::from_fn(|i| a[i].add(b[i]))
}

/// Component-wise `a - b`.
pub fn sub<const N: usize>(a: [Interval; N], b: [Interval; N]) -> [Interval; N] {
    std::array::from_fn(|i| a[i].sub(b[i]))
}

/// Component-wise `a * b`.
pub fn mul<const N: usize>(a: [Interval; N], b: [Interval; N]) -> [Interval; N] {
    std::array::from_fn(|i| a[i].mul(b[i]))
}

/// `m * v` for a column-major 4 × 4 matrix: each row a dot product of four.
pub fn mat4_mul_vec4(m: &[[f32; 4]; 4], v: [Interval; 4]) -> [Interval; 4] {
    std::array::from_fn(|row| dot(std::array::from_fn(|col| Interval::point(m[col][row])), v))
}

/// `m₁ · m₂ · … · v` for column-major 4 × 4 matrices of f32 and a vector of intervals, in any
/// association a shader may write (`P * V * x` is `(P · V) · x` in GLSL, `P * (V * x)` another
/// order), each sum in any order, fused or not.
///
/// The bound is the exact product's range widened by ((1 + γ₄)ᵏ − 1)·|m₁|·…·|mₖ|·|v| for k
/// matrices: a product of two factors each within (1 + γ₄)ᵃ − 1 and (1 + γ₄)ᵇ − 1 of its exact
/// value, relative to the product of the absolute values, is within (1 + γ₄)ᵃ⁺ᵇ⁺¹ − 1 once
/// rounded (Higham, §3.5), whatever tree the products form. The exact range is computed in f64
/// (2⁻⁴⁰ of the magnitude more covers its own rounding), and every result may lose 2⁻¹²⁶ per
/// operation where it passes through the denormal range.
pub fn mat4_chain_vec4(matrices: &[&[[f32; 4]; 4]], v: [Interval; 4]) -> [Interval; 4] {
    let mut exact = v;
    let mut magnitude = v.map(Interval::mag);
    for m in matrices.iter().rev() {
        exact = std::array::from_fn(|row| {
            let mut sum = Interval::new(0.0, 0.0);
            for (col, column) in m.iter().enumerate() {
                let p = Interval::point(column[row]).mul_exact(exact[col]);
                sum = Interval::new(sum.lo + p.lo, sum.hi + p.hi);
            }
            sum
        });
        magnitude = std::array::from_fn(|row| {
            (0..4)
                .map(|col| f64::from(m[col][row]).abs() * magnitude[col])
                .sum()
        });
    }
    let k = matrices.len() as i32;
    let relative = (1.0 + gamma(4)).powi(k) - 1.0 + 1.0 / (1u64 << 40) as f64;
    let floor = F32_MIN_NORMAL * 8.0 * f64::from(k);
    std::array::from_fn(|i| exact[i].widen(relative * magnitude[i] + floor).round_out())
}

/// How far `x` lies outside the interval, in ULP of the nearer bound (0 inside).
pub fn ulps_outside(i: Interval, x: f32) -> f64 {
    let x = f64::from(x);
    if x.is_nan() {
        return f64::INFINITY;
    }
    if x < i.lo {
        (i.lo - x) / ulp(i.lo)
    } else if x > i.hi {
        (x - i.hi) / ulp(i.hi)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulp_of_one_is_2_pow_minus_23() {
        assert_eq!(ulp(1.0), (-23f64).exp2());
        assert_eq!(ulp(1.5), (-23f64).exp2());
        assert_eq!(ulp(0.75), (-24f64).exp2());
    }

    #[test]
    fn rounded_ops_contain_the_f32_result() {
        let (a, b) = (0.1f32, 0.7f32);
        assert!(Interval::point(a).add(Interval::point(b)).contains(a + b));
        assert!(Interval::point(a).mul(Interval::point(b)).contains(a * b));
        assert!(Interval::point(a).div(Interval::point(b)).contains(a / b));
        assert!(Interval::point(b).sqrt().contains(b.sqrt()));
        assert!(Interval::point(b)
            .pow(Interval::point(50.0))
            .contains(b.powf(50.0)));
    }

    #[test]
    fn dot_bounds_any_summation_order() {
        let a = [1e8f32, 1.0, -1e8];
        let b = [1.0f32, 1.0, 1.0];
        let d = dot(vec(a), vec(b));
        // Left to right in f32 gives 0 (1e8 + 1 rounds to 1e8); the exact value is 1.
        assert!(d.contains(0.0) && d.contains(1.0));
    }

    #[test]
    fn a_wrong_value_lies_outside() {
        let i = Interval::point(0.5).pow(Interval::point(2.0));
        assert!(i.contains(0.25));
        assert!(!i.contains(0.2501));
        assert!(ulps_outside(i, 0.2501) > 100.0);
    }

    #[test]
    fn tiny_results_admit_flush_to_zero() {
        let i = Interval::point(0.5).pow(Interval::point(140.0));
        assert!(i.contains(0.0));
    }
}
