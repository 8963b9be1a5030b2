//! [`crate::ball`] arithmetic on four independent samples at once, for the lighting terms of the
//! shading checks: the same formulas in the same order, lane by lane, so every lane's ball is
//! bit for bit the ball [`crate::ball`] gives (a test checks that). Four independent chains of
//! square roots and divisions keep the CPU's units busy where one chain waits on each result,
//! and the compiler packs the lanes into vector registers.
//!
//! The fast path of [`crate::ball::normalize`] has conditions (an argument within a quarter of
//! its midpoint, and so on); a lane that fails one is reported in the mask of
//! [`lighting_terms`], and the caller computes that sample with [`crate::ball`] alone.

use crate::ball::{gamma, Ball, F64_SLACK};
use crate::interval::{F32_MIN_NORMAL, F32_UNIT_ROUNDOFF};

/// Lanes per [`Ball4`].
pub const LANES: usize = 4;

type F4 = [f64; LANES];

/// Four balls: lane k holds every real within `rad[k]` of `mid[k]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball4 {
    /// The midpoints.
    pub mid: F4,
    /// The radii.
    pub rad: F4,
}

#[inline(always)]
fn map(f: impl Fn(usize) -> f64) -> F4 {
    [f(0), f(1), f(2), f(3)]
}

/// As [`crate::ball`]'s branchless ULP.
#[inline(always)]
fn ulp(mag: f64) -> f64 {
    const EXPONENT: u64 = 0x7ff0_0000_0000_0000;
    const TWO_POW_MINUS_23: f64 = 1.0 / (1u64 << 23) as f64;
    f64::from_bits(mag.max(F32_MIN_NORMAL).to_bits() & EXPONENT) * TWO_POW_MINUS_23
}

impl Ball4 {
    /// Exact f32 inputs.
    #[inline(always)]
    pub fn point(x: [f32; LANES]) -> Ball4 {
        Ball4 {
            mid: map(|k| x[k] as f64),
            rad: [0.0; LANES],
        }
    }

    /// Lane `k` as a [`Ball`].
    #[inline(always)]
    pub fn lane(&self, k: usize) -> Ball {
        Ball {
            mid: self.mid[k],
            rad: self.rad[k],
        }
    }

    #[inline(always)]
    fn mag(&self) -> F4 {
        map(|k| self.mid[k].abs() + self.rad[k])
    }

    /// As [`Ball::round`].
    #[inline(always)]
    fn round(self) -> Ball4 {
        const ROUNDING: f64 = F32_UNIT_ROUNDOFF + F64_SLACK;
        let mag = self.mag();
        Ball4 {
            mid: self.mid,
            rad: map(|k| self.rad[k] + mag[k] * ROUNDING + F32_MIN_NORMAL),
        }
    }

    /// As [`Ball::widen_ulps`].
    #[inline(always)]
    fn widen_ulps(self, n: f64) -> Ball4 {
        let mag = self.mag();
        Ball4 {
            mid: self.mid,
            rad: map(|k| self.rad[k] + n * ulp(mag[k] * (1.0 + F64_SLACK))),
        }
    }

    /// As [`Ball::neg`].
    #[inline(always)]
    fn neg(self) -> Ball4 {
        Ball4 {
            mid: map(|k| -self.mid[k]),
            rad: self.rad,
        }
    }

    /// As [`Ball::add`].
    #[inline(always)]
    fn add(self, o: Ball4) -> Ball4 {
        Ball4 {
            mid: map(|k| self.mid[k] + o.mid[k]),
            rad: map(|k| self.rad[k] + o.rad[k]),
        }
        .round()
    }

    /// As [`Ball::sub`].
    #[inline(always)]
    fn sub(self, o: Ball4) -> Ball4 {
        Ball4 {
            mid: map(|k| self.mid[k] - o.mid[k]),
            rad: map(|k| self.rad[k] + o.rad[k]),
        }
        .round()
    }
}

type V4 = [Ball4; 3];

/// As [`crate::ball::dot`]: the same operations in the same order, written lane-wise (each
/// quantity a whole [`F4`]) so that the compiler packs the lanes; a loop over lanes with a tuple
/// per term stayed scalar.
#[inline(always)]
fn dot(a: &V4, b: &V4) -> Ball4 {
    let g = gamma(3) + F64_SLACK;
    let term = |i: usize| {
        let (x, y) = (a[i], b[i]);
        (
            map(|k| x.mid[k] * y.mid[k]),
            map(|k| x.mid[k].abs() * y.rad[k] + y.mid[k].abs() * x.rad[k] + x.rad[k] * y.rad[k]),
            map(|k| (x.mid[k].abs() + x.rad[k]) * (y.mid[k].abs() + y.rad[k])),
        )
    };
    let (p0, p1, p2) = (term(0), term(1), term(2));
    Ball4 {
        mid: map(|k| p0.0[k] + p1.0[k] + p2.0[k]),
        rad: map(|k| p0.1[k] + p1.1[k] + p2.1[k] + g * (p0.2[k] + p1.2[k] + p2.2[k])),
    }
    .round()
}

/// As [`crate::ball::normalize`]'s fast path; `ok[k]` is false where lane k needs the wide path.
#[inline(always)]
fn normalize(v: &V4, ok: &mut [bool; LANES]) -> V4 {
    let d = dot(v, v);
    let s = map(|k| d.mid[k].sqrt());
    let i = map(|k| 1.0 / s[k]);
    let isq = Ball4 {
        mid: i,
        rad: map(|k| {
            let gap = d.mid[k] - d.rad[k];
            i[k] * (0.5 * d.rad[k] * d.mid[k]) / (gap * gap)
        }),
    }
    .widen_ulps(2.0)
    .round();
    let delta = map(|k| isq.rad[k] * s[k]);
    let len = Ball4 {
        mid: s,
        rad: map(|k| s[k] * s[k] * isq.rad[k] * (1.0 + 2.0 * delta[k])),
    }
    .widen_ulps(2.5)
    .round();
    let delta_len = map(|k| len.rad[k] * i[k]);
    for k in 0..LANES {
        // The conditions of the fast path, as in `ball::normalize` (NaN fails them too).
        let fast = d.mid[k] > d.rad[k]
            && d.rad[k] <= 0.25 * d.mid[k]
            && delta[k] <= 0.5
            && delta_len[k] <= 0.5;
        ok[k] &= fast;
    }
    let over = map(|k| i[k] * (1.0 + 2.0 * delta_len[k]));
    let component = |c: Ball4| {
        let q = map(|k| c.mid[k] * i[k]);
        Ball4 {
            mid: q,
            rad: map(|k| (c.rad[k] + q[k].abs() * len.rad[k]) * over[k]),
        }
        .widen_ulps(2.5)
        .round()
    };
    [component(v[0]), component(v[1]), component(v[2])]
}

/// The balls of `lighting_terms(p, n, l)`, n·l and h·n, for four samples, as
/// [`crate::bounds::shading_sample`] computes them. Lanes whose mask entry is false took a
/// branch the lanes cannot (a normalisation's wide path): their balls are meaningless and must
/// be computed one sample at a time. Inlined into its caller, so that a caller compiled for
/// wider vectors (the judge's AVX2 variant) packs the lanes into them.
#[inline(always)]
pub fn lighting_terms(
    position_eye: [[f32; LANES]; 3],
    normal_eye: [[f32; LANES]; 3],
    light_eye: [[f32; LANES]; 3],
) -> (Ball4, Ball4, [bool; LANES]) {
    // Arrays written out: `array::map` left a closure call per component here.
    let mut ok = [true; LANES];
    let point = |v: [[f32; LANES]; 3]| [Ball4::point(v[0]), Ball4::point(v[1]), Ball4::point(v[2])];
    let p = point(position_eye);
    let n = normalize(&point(normal_eye), &mut ok);
    let light = point(light_eye);
    let l = normalize(
        &[light[0].sub(p[0]), light[1].sub(p[1]), light[2].sub(p[2])],
        &mut ok,
    );
    let v = normalize(&[p[0].neg(), p[1].neg(), p[2].neg()], &mut ok);
    let h = normalize(&[l[0].add(v[0]), l[1].add(v[1]), l[2].add(v[2])], &mut ok);
    (dot(&n, &l), dot(&h, &n), ok)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ball;

    /// Every lane is bit for bit the scalar ball, and a lane on the wide path is flagged.
    #[test]
    fn lanes_equal_the_scalar_balls() {
        let p = [
            [0.1f32, -1.0, 0.5, 2.0],
            [-0.2, 0.3, 0.0, -1.5],
            [-2.8, -5.0, -1.5, -19.0],
        ];
        let n = [
            [0.3f32, 1.0, 0.0, 1e-20],
            [0.5, 0.0, 0.0, 0.0],
            [0.9, 0.0, 3.9, 0.0],
        ];
        let l = [
            [3.0f32, 0.0, 0.6, -20.0],
            [3.0, 1.0, 0.0, 2.0],
            [0.0, -4.9, -1.4, 30.0],
        ];
        let (nl, hn, ok) = lighting_terms(p, n, l);
        for k in 0..LANES {
            let get = |v: [[f32; LANES]; 3]| [v[0][k], v[1][k], v[2][k]];
            if ok[k] {
                let pk = ball::vec(get(p));
                let nk = ball::normalize(ball::vec(get(n)));
                let lk = ball::normalize(ball::sub(ball::vec(get(l)), pk));
                let vk = ball::normalize(ball::neg(pk));
                let hk = ball::normalize(ball::add(lk, vk));
                assert_eq!(nl.lane(k), ball::dot(nk, lk), "lane {k}");
                assert_eq!(hn.lane(k), ball::dot(hk, nk), "lane {k}");
            }
        }
        // A normal of length 1e-20 squares to below f32's range: its squared length's ball
        // reaches 0 and the lane must be flagged.
        assert_eq!(ok, [true, true, true, false]);
    }

    /// Bit for bit the scalar balls on many random quads, at scales from 1e-3 to 1e3.
    #[test]
    fn random_lanes_equal_the_scalar_balls() {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut unit = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let mut checked = 0;
        for _ in 0..20_000 {
            let scale = 10f32.powf(unit() * 3.0);
            let mut v = || [0; 3].map(|_| [0; LANES].map(|_| unit() * scale));
            let (p, n, l) = (v(), v(), v());
            let (nl, hn, ok) = lighting_terms(p, n, l);
            for k in (0..LANES).filter(|&k| ok[k]) {
                let get = |v: [[f32; LANES]; 3]| ball::vec([v[0][k], v[1][k], v[2][k]]);
                let pk = get(p);
                let nk = ball::normalize(get(n));
                let lk = ball::normalize(ball::sub(get(l), pk));
                let vk = ball::normalize(ball::neg(pk));
                let hk = ball::normalize(ball::add(lk, vk));
                assert_eq!(nl.lane(k), ball::dot(nk, lk));
                assert_eq!(hn.lane(k), ball::dot(hk, nk));
                checked += 1;
            }
        }
        assert!(checked > 70_000, "{checked}");
    }
}
