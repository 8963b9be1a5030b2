//! The interval each GPU result may lie in: the shading and silhouette functions again, in
//! [`crate::interval`] arithmetic, one function per WGSL function under the same name.
//!
//! A GPU value outside its interval is a bug in the shader (or the driver), never rounding:
//! every widening here comes from a rule of the WGSL specification, the sampler's sub-texel
//! precision, or the texel format, and says which.

use crate::ball::{self, Ball};
use crate::edge_mesh::EdgeVertex;
use crate::interval::{self as iv, Interval, F32_UNIT_ROUNDOFF};
use crate::ramp::{filter_position, Ramp};
use crate::scene::{Frame, Shading};

/// The lighting terms as intervals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TermsBounds {
    /// n · l.
    pub n_dot_l: Interval,
    /// h · n.
    pub h_dot_n: Interval,
}

/// Bounds of `lighting_terms(position_eye, normal_eye, light_eye)`.
pub fn lighting_terms(
    position_eye: [f32; 3],
    normal_eye: [f32; 3],
    light_eye: [f32; 3],
) -> TermsBounds {
    lighting_terms_iv(
        iv::vec(position_eye),
        iv::vec(normal_eye),
        iv::vec(light_eye),
    )
}

/// Bounds of `lighting_terms` for inputs known only to lie in intervals (the varyings of a
/// pixel whose sample position and interpolation are uncertain, see [`crate::raster`]).
///
/// Preconditions as for [`lighting_terms`], for every point of the input boxes: the normal,
/// l = light − p, v = −p and l + v bounded away from zero. [`try_lighting_terms_iv`] checks them.
pub fn lighting_terms_iv(
    position_eye: [Interval; 3],
    normal_eye: [Interval; 3],
    light_eye: [Interval; 3],
) -> TermsBounds {
    let p = position_eye;
    let n = iv::normalize(normal_eye);
    let l = iv::normalize(iv::sub(light_eye, p));
    let v = iv::normalize(p.map(Interval::neg));
    let h = iv::normalize(iv::add(l, v));
    TermsBounds {
        n_dot_l: iv::dot(n, l),
        h_dot_n: iv::dot(h, n),
    }
}

/// `normalize(v)`, or `None` where the squared length's interval reaches 0: there the GPU's
/// result is undefined (WGSL gives `normalize` of a zero vector no value), so no bound exists.
fn try_normalize(v: [Interval; 3]) -> Option<[Interval; 3]> {
    (iv::dot(v, v).lo > 0.0).then(|| iv::normalize(v))
}

/// [`lighting_terms_iv`], or `None` where one of its four normalisations may see a zero vector
/// (any colour is then possible, so the caller must not judge the pixel by these bounds).
pub fn try_lighting_terms_iv(
    position_eye: [Interval; 3],
    normal_eye: [Interval; 3],
    light_eye: [Interval; 3],
) -> Option<TermsBounds> {
    let p = position_eye;
    let n = try_normalize(normal_eye)?;
    let l = try_normalize(iv::sub(light_eye, p))?;
    let v = try_normalize(p.map(Interval::neg))?;
    let h = try_normalize(iv::add(l, v))?;
    Some(TermsBounds {
        n_dot_l: iv::dot(n, l),
        h_dot_n: iv::dot(h, n),
    })
}

/// Bounds of `specular_intensity(h_dot_n, s)`: 0 where the clamped base may be 0, else
/// pow(base, s). A denormal base may be flushed to 0, which the hull with 0 covers.
pub fn specular_intensity(h_dot_n: Interval, s: f32) -> Interval {
    specular_with(h_dot_n, s, |x, s| x.pow(Interval::point(s)))
}

/// [`specular_intensity`] with `pow` bounding pow(base, s) for a positive base.
#[inline(always)]
fn specular_with(h_dot_n: Interval, s: f32, pow: impl Fn(Interval, f32) -> Interval) -> Interval {
    let x = h_dot_n.max(Interval::point(0.0));
    if x.hi <= 0.0 {
        return Interval::point(0.0);
    }
    let smallest = f64::from(f32::from_bits(1));
    let positive = Interval::new(x.lo.max(smallest), x.hi);
    let p = pow(positive, s);
    if x.lo <= iv::F32_MIN_NORMAL {
        p.hull(Interval::point(0.0))
    } else {
        p
    }
}

/// How narrow an interval takes the one-call path of [`pow_narrow`]: a width at most 2⁻¹⁰ of
/// its lower end (the tangent bounds are then wider than the ends' values by at most 2⁻¹¹ of the
/// width).
const POW_NARROW: f64 = 1.0 / 1024.0;

/// The relative slack for the f64 operations of one tangent bound in [`pow_narrow`] (the libm
/// call and at most four roundings of 2⁻⁵³ each): 2⁻⁴⁸.
const TANGENT_SLACK: f64 = 1.0 / (1u64 << 48) as f64;

/// `pow(x, s)` as [`Interval::pow`] bounds it, for positive `x`, with one f64 `log2` and one
/// `exp2` where it takes two of each: the upper ends from tangents, which lie above.
///
/// - log2 is concave, so log2(hi) ≤ log2(lo) + (hi − lo) / (lo·ln 2);
/// - exp2(b) = exp2(a)·e^d with d = (b − a)·ln 2, and e^d ≤ 1 + d + d² for 0 ≤ d ≤ 1 (the
///   series' tail from d² on is at most d²·(e − 2)).
///
/// The WGSL rules are then applied as [`Interval::log2`] and [`Interval::exp2`] apply them
/// ([`Interval::log2_of`], [`Interval::exp2_of`]). An interval wider than [`POW_NARROW`] (or an
/// exponent interval whose d exceeds it) takes [`Interval::pow`]'s two calls.
#[inline]
fn pow_narrow(x: Interval, s: f32) -> Interval {
    use std::f64::consts::LN_2;
    let width = x.hi - x.lo;
    if !(x.lo > 0.0 && width <= POW_NARROW * x.lo) {
        return x.pow(Interval::point(s));
    }
    let a = x.lo.log2();
    let c = width / (x.lo * LN_2);
    let log = x.log2_of(Interval::new(a, a + c + (a.abs() + c) * TANGENT_SLACK));
    let t = Interval::point(s).mul(log);
    let d = (t.hi - t.lo) * LN_2;
    if d.is_nan() || d > POW_NARROW {
        return t.exp2();
    }
    let e = t.lo.exp2();
    t.exp2_of(Interval::new(
        e,
        e * (1.0 + d + d * d) * (1.0 + TANGENT_SLACK),
    ))
}

/// [`specular_intensity`] with `pow` bounded from tangents where the base is narrow (one f64
/// `log2` and one `exp2` where [`Interval::pow`] takes two of each): the same interval where
/// the base is wide, an interval holding it (wider by second-order terms of the width) where
/// it is narrow.
#[inline]
pub fn specular_intensity_narrow(h_dot_n: Interval, s: f32) -> Interval {
    specular_with(h_dot_n, s, pow_narrow)
}

/// γₙ = n·u / (1 − n·u).
fn gamma(n: usize) -> f64 {
    let nu = n as f64 * F32_UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// Σₖ Πⱼ xₖⱼ computed in any order, fused or not: the exact range widened by
/// γ(m − 1 + n − 1)·Σ|terms| for n terms of at most m factors (each product is within γ(m − 1)
/// relatively, the sum within γ(n − 1); (1 + γa)(1 + γb) ≤ 1 + γ(a + b)).
pub fn sum_of_products(terms: &[&[Interval]]) -> Interval {
    let mut sum = Interval::new(0.0, 0.0);
    let mut abs = 0.0;
    let mut factors = 1;
    for t in terms {
        let mut p = Interval::point(1.0);
        for f in t.iter() {
            let q = [p.lo * f.lo, p.lo * f.hi, p.hi * f.lo, p.hi * f.hi];
            p = Interval::new(
                q.iter().copied().fold(f64::INFINITY, f64::min),
                q.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            );
        }
        factors = factors.max(t.len());
        sum = Interval::new(sum.lo + p.lo, sum.hi + p.hi);
        abs += p.mag();
    }
    sum.widen(gamma(factors - 1 + terms.len() - 1) * abs)
        .round_out()
}

fn channel(v: [f32; 4], c: usize) -> Interval {
    Interval::point(v[c])
}

/// Bounds of `blinn_phong(t, m)`, per channel.
pub fn blinn_phong(t: TermsBounds, m: &Shading, specular: Interval) -> [Interval; 3] {
    let diffuse = t.n_dot_l.max(Interval::point(0.0));
    std::array::from_fn(|c| {
        sum_of_products(&[
            &[channel(m.ka, c), channel(m.ia, c)],
            &[channel(m.kd, c), channel(m.id, c), diffuse],
            &[channel(m.ks, c), channel(m.is, c), specular],
        ])
    })
}

/// Bounds of `diffuse_ramp_coord(n_dot_l)` = 0.5·n_dot_l + 0.5 (a product and a sum, which may
/// be fused).
pub fn diffuse_ramp_coord(n_dot_l: Interval) -> Interval {
    sum_of_products(&[&[Interval::point(0.5), n_dot_l], &[Interval::point(0.5)]])
}

/// The colour threshold of a filtered lookup in an 8-bit unorm texture: one unit in the last
/// place of the format, 1/255, as filtering in the format's own fixed point may truncate
/// (dEQP derives its lookup thresholds from the format's bit depth the same way).
pub const UNORM8_FILTER_THRESHOLD: f64 = 1.0 / 255.0;

/// Bounds of `sample_ramp(ramp, u)` on a sampler with `sub_texel_bits` of sub-texel precision:
/// the texel position of any u in the interval, moved by up to 2^-bits of a texel either way,
/// may take any value of the piecewise-linear filter over that range (its extremes are at the
/// ends and at texel centres inside), plus the colour threshold.
pub fn sample_ramp(ramp: &Ramp, u: Interval, sub_texel_bits: u32) -> [Interval; 3] {
    let slack = (-(sub_texel_bits as f64)).exp2();
    let w = ramp.width() as f64;
    let x_lo = u.lo * w - 0.5 - slack;
    let x_hi = u.hi * w - 0.5 + slack;
    let at = |x: f64| {
        let (left, t) = filter_position(((x + 0.5) / w) as f32, ramp.width());
        let (a, b) = (ramp.texel(left), ramp.texel(left + 1));
        let t = t as f64;
        [0, 1, 2].map(|c| a[c] as f64 * (1.0 - t) + b[c] as f64 * t)
    };
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut take = |v: [f64; 3]| {
        for c in 0..3 {
            lo[c] = lo[c].min(v[c]);
            hi[c] = hi[c].max(v[c]);
        }
    };
    take(at(x_lo));
    take(at(x_hi));
    let first = x_lo.ceil().max(0.0) as i64;
    let last = x_hi.floor().min(w - 1.0) as i64;
    for i in first..=last {
        let t = ramp.texel(i);
        take([t.x as f64, t.y as f64, t.z as f64]);
    }
    std::array::from_fn(|c| {
        Interval::new(lo[c], hi[c])
            .widen(UNORM8_FILTER_THRESHOLD)
            .round_out()
    })
}

/// Bounds of `artsy(t, m, ..)`, per channel, given the bounds of the two lookups.
pub fn artsy(m: &Shading, diffuse: [Interval; 3], specular: [Interval; 3]) -> [Interval; 3] {
    std::array::from_fn(|c| {
        sum_of_products(&[
            &[channel(m.ka, c), channel(m.ia, c)],
            &[channel(m.kd, c), channel(m.id, c), diffuse[c]],
            &[channel(m.ks, c), channel(m.is, c), specular[c]],
        ])
    })
}

/// A colour channel as the course's framebuffer keeps it: the colour target is RGBA8 unorm, and
/// the conversion to unorm saturates, so a channel above 1 is stored as 1 and one below 0 as 0.
/// A NaN stays NaN (the conversion would store 0, but a NaN is never a right colour).
///
/// A shader that clamps its colour (`clamp(c, 0.0, 1.0)`, `min(c, vec3(1.0))`) draws what one
/// that does not draws; the judges compare both sides as stored, so it is judged the same.
pub fn stored(x: f32) -> f32 {
    // `f32::clamp` passes a NaN through.
    x.clamp(0.0, 1.0)
}

/// The bound of a colour channel as stored: both ends taken through [`stored`]'s saturation.
/// Inside [0, 1] the bound is unchanged, so its precision there is the reference's own.
pub fn stored_bound(i: Interval) -> Interval {
    Interval {
        lo: i.lo.clamp(0.0, 1.0),
        hi: i.hi.clamp(0.0, 1.0),
    }
}

/// Whether the GPU's colour channel `x` is consistent with the bound `i` as the framebuffer
/// keeps both ([`stored`], [`stored_bound`]).
#[inline]
pub fn stored_holds(i: Interval, x: f32) -> bool {
    stored_bound(i).contains(stored(x))
}

/// A ramp prepared for many [`sample_ramp`] lookups with one sub-texel precision: the texels
/// as the f64 values `sample_ramp` reads, so a lookup converts and divides nothing, and the runs
/// of equal texels (the flat bands of a toon ramp), so a lookup that can only reach texels of one
/// run is one table read.
///
/// A lookup gives `sample_ramp`'s intervals exactly where it reaches two different texel
/// values; within a run, the run's value ± [`UNORM8_FILTER_THRESHOLD`] and 2⁻⁵⁰ of the value
/// more, which holds `sample_ramp`'s interval there (the same value, from the filter's weights
/// summed in f64). Tests check both.
#[derive(Clone, Debug, PartialEq)]
pub struct RampBounds {
    texels: Vec<[f64; 3]>,
    width: usize,
    slack: f64,
    /// `run_end[j]`: the last index k ≥ j with texels j..=k all equal.
    run_end: Vec<usize>,
    /// `flat[j]`: the lookup's intervals where every texel it reaches equals texel j.
    flat: Vec<[Interval; 3]>,
    /// `flat[j]` as balls ([`Ball::from_interval`]), for [`RampBounds::sample_balls`].
    flat_balls: Vec<[Ball; 3]>,
}

/// The widest ramp whose lookups take the run table: up to 2¹⁶ texels, a texel position within
/// two texels of the ramp moves by less than 0.02 texel through the f32 coordinate of
/// [`sample_ramp`] (three f32 roundings of 2⁻²⁴ of at most 2¹⁶ + 3), so the texels a filter at x
/// reads lie within floor(x) − 1 ..= floor(x) + 2.
const RUN_TABLE_MAX_WIDTH: usize = 1 << 16;

/// `x.floor()` for an f32, without the libm call baseline x86-64 makes of it.
#[inline]
fn floor_f32(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        // |x| < 2²³: the truncation is exact, and one below it where it rounded up.
        let t = x as i32 as f32;
        if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        x.floor()
    }
}

/// `x.floor()` and `x.ceil()` for an f64, without the libm calls.
#[inline]
fn floor_ceil_f64(x: f64) -> (f64, f64) {
    if x.abs() < 4_503_599_627_370_496.0 {
        // |x| < 2⁵²: the truncation is exact.
        let t = x as i64 as f64;
        let floor = if t > x { t - 1.0 } else { t };
        let ceil = if t < x { t + 1.0 } else { t };
        (floor, ceil)
    } else {
        (x.floor(), x.ceil())
    }
}

impl RampBounds {
    /// `ramp` for a sampler with `sub_texel_bits` of sub-texel precision.
    pub fn new(ramp: &Ramp, sub_texel_bits: u32) -> RampBounds {
        let texels: Vec<[f64; 3]> = (0..ramp.width() as i64)
            .map(|i| {
                let t = ramp.texel(i);
                [t.x as f64, t.y as f64, t.z as f64]
            })
            .collect();
        let width = texels.len();
        let mut run_end: Vec<usize> = (0..width).collect();
        if width <= RUN_TABLE_MAX_WIDTH {
            for j in (0..width.saturating_sub(1)).rev() {
                if texels[j] == texels[j + 1] {
                    run_end[j] = run_end[j + 1];
                }
            }
        }
        // `sample_ramp` sums a·(1 − t) + a·t in f64 for a filter between two equal texels a:
        // two products and a sum, each rounded by 2⁻⁵³ of at most a, so its ends lie within
        // 2⁻⁵⁰·a of a; the run's interval holds that too.
        const F64_FILTER_SUM: f64 = 1.0 / (1u64 << 50) as f64;
        let flat = texels
            .iter()
            .map(|t| {
                t.map(|v| {
                    Interval::new(v, v)
                        .widen(UNORM8_FILTER_THRESHOLD + v.abs() * F64_FILTER_SUM)
                        .round_out()
                })
            })
            .collect::<Vec<[Interval; 3]>>();
        let flat_balls = flat.iter().map(|i| i.map(Ball::from_interval)).collect();
        RampBounds {
            texels,
            width,
            slack: (-(sub_texel_bits as f64)).exp2(),
            run_end,
            flat,
            flat_balls,
        }
    }

    #[inline]
    fn texel(&self, i: i64) -> [f64; 3] {
        self.texels[i.clamp(0, self.width as i64 - 1) as usize]
    }

    /// The filter at texel position x, as [`sample_ramp`] evaluates it (through the f32
    /// coordinate and [`filter_position`]).
    #[inline]
    fn at(&self, x: f64) -> [f64; 3] {
        let w = self.width as f64;
        let u = ((x + 0.5) / w) as f32;
        let xf = u * self.width as f32 - 0.5;
        let left = floor_f32(xf);
        let t = (xf - left) as f64;
        let left = left as i64;
        let (a, b) = (self.texel(left), self.texel(left + 1));
        let s = 1.0 - t;
        [
            a[0] * s + b[0] * t,
            a[1] * s + b[1] * t,
            a[2] * s + b[2] * t,
        ]
    }

    /// The texel whose run holds every texel a lookup at `u` can reach, if one does.
    #[inline]
    fn run(&self, u: Interval) -> Option<usize> {
        let w = self.width as f64;
        let x_lo = u.lo * w - 0.5 - self.slack;
        let x_hi = u.hi * w - 0.5 + self.slack;
        // Within two texels of the ramp (and no wider than RUN_TABLE_MAX_WIDTH, else every run
        // is one texel long), the filters at both ends and the texel centres between read only
        // texels floor(x_lo) − 1 ..= floor(x_hi) + 2, clamped to the edge as `texel` clamps:
        // if those are one run, every value the filter takes there is that run's texel.
        if x_lo >= -2.0 && x_hi <= w + 1.0 {
            // x + 4 > 0 truncates to floor(x) + 4 (x_hi ≥ x_lo ≥ −2).
            let last_index = self.width - 1;
            let first = ((x_lo + 4.0) as usize).saturating_sub(5).min(last_index);
            let last = ((x_hi + 4.0) as usize - 2).min(last_index);
            if self.run_end[first] >= last {
                return Some(first);
            }
        }
        None
    }

    /// [`RampBounds::sample`] as balls ([`Ball::from_interval`] of each channel's interval).
    #[inline(always)]
    pub fn sample_balls(&self, u: Interval) -> [Ball; 3] {
        match self.run(u) {
            Some(j) => self.flat_balls[j],
            None => self.sample(u).map(Ball::from_interval),
        }
    }

    /// [`sample_ramp`] of this ramp at `u`.
    #[inline]
    pub fn sample(&self, u: Interval) -> [Interval; 3] {
        if let Some(j) = self.run(u) {
            return self.flat[j];
        }
        let w = self.width as f64;
        let x_lo = u.lo * w - 0.5 - self.slack;
        let x_hi = u.hi * w - 0.5 + self.slack;
        let a = self.at(x_lo);
        let b = self.at(x_hi);
        let mut lo = [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])];
        let mut hi = [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])];
        let first = floor_ceil_f64(x_lo).1.max(0.0) as i64;
        let last = floor_ceil_f64(x_hi).0.min(w - 1.0) as i64;
        for i in first..=last {
            let t = self.texel(i);
            for c in 0..3 {
                lo[c] = lo[c].min(t[c]);
                hi[c] = hi[c].max(t[c]);
            }
        }
        let out = |c: usize| {
            Interval::new(lo[c], hi[c])
                .widen(UNORM8_FILTER_THRESHOLD)
                .round_out()
        };
        [out(0), out(1), out(2)]
    }
}

/// The interval of every output of one shading sample (the outputs of `k_shading`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleBounds {
    /// `lighting_terms(..).n_dot_l`.
    pub n_dot_l: Interval,
    /// `lighting_terms(..).h_dot_n`.
    pub h_dot_n: Interval,
    /// `specular_intensity(h_dot_n, s)`, which is also `specular_ramp_coord(h_dot_n, s)`.
    pub specular: Interval,
    /// `diffuse_ramp_coord(n_dot_l)`.
    pub diffuse_coord: Interval,
    /// `blinn_phong(..)`, per channel.
    pub phong: [Interval; 3],
    /// `artsy(..)`, per channel.
    pub artsy: [Interval; 3],
}

/// ka·Ia + kd·Id·diffuse + ks·Is·specular per channel, as [`blinn_phong`] and [`artsy`] bound
/// it ([`sum_of_products`] of three terms of at most three factors: γ₄), in ball arithmetic.
/// The products of two f32 material factors are exact in f64.
#[inline(always)]
fn colour_sum(m: &Shading, diffuse: [Ball; 3], specular: [Ball; 3]) -> [Interval; 3] {
    let g = ball::gamma(4) + ball::F64_SLACK;
    let channel = |c: usize| {
        let ambient = m.ka[c] as f64 * m.ia[c] as f64;
        let kd = m.kd[c] as f64 * m.id[c] as f64;
        let ks = m.ks[c] as f64 * m.is[c] as f64;
        let (d, s) = (diffuse[c], specular[c]);
        let abs = ambient.abs() + kd.abs() * d.mag() + ks.abs() * s.mag();
        Ball {
            mid: ambient + kd * d.mid + ks * s.mid,
            rad: kd.abs() * d.rad + ks.abs() * s.rad + g * abs,
        }
        .round()
        .interval()
    };
    [channel(0), channel(1), channel(2)]
}

/// Every output bound of one shading sample with exact inputs, as [`lighting_terms`],
/// [`specular_intensity`], [`diffuse_ramp_coord`], [`blinn_phong`], [`sample_ramp`] and
/// [`artsy`] give them, with the smooth parts in midpoint-radius arithmetic ([`crate::ball`]):
/// the same WGSL rules, several times fewer operations. Preconditions as for
/// [`lighting_terms`].
pub fn shading_sample(
    position_eye: [f32; 3],
    normal_eye: [f32; 3],
    light_eye: [f32; 3],
    m: &Shading,
    diffuse_ramp: &RampBounds,
    specular_ramp: &RampBounds,
) -> SampleBounds {
    let p = ball::vec(position_eye);
    let n = ball::normalize(ball::vec(normal_eye));
    let l = ball::normalize(ball::sub(ball::vec(light_eye), p));
    let v = ball::normalize(ball::neg(p));
    let h = ball::normalize(ball::add(l, v));
    let n_dot_l = ball::dot(n, l);
    let h_dot_n = ball::dot(h, n);
    sample_from_terms(n_dot_l, h_dot_n, m, diffuse_ramp, specular_ramp)
}

/// The rest of [`shading_sample`] from the balls of the lighting terms (which
/// [`crate::ball4::lighting_terms`] gives four samples at a time).
#[inline(always)]
pub fn sample_from_terms(
    n_dot_l: Ball,
    h_dot_n: Ball,
    m: &Shading,
    diffuse_ramp: &RampBounds,
    specular_ramp: &RampBounds,
) -> SampleBounds {
    let specular = specular_intensity_narrow(h_dot_n.interval(), m.shininess);
    // diffuse_ramp_coord: 0.5·n_dot_l + 0.5, two terms of at most two factors (γ₂), as
    // [`diffuse_ramp_coord`]; the product by 0.5 is exact in f64.
    let diffuse_coord = Ball {
        mid: 0.5 * n_dot_l.mid + 0.5,
        rad: 0.5 * n_dot_l.rad + (ball::gamma(2) + ball::F64_SLACK) * (0.5 * n_dot_l.mag() + 0.5),
    }
    .round()
    .interval();
    let spec_ball = Ball::from_interval(specular);
    let phong = colour_sum(m, [n_dot_l.max0(); 3], [spec_ball; 3]);
    let d = diffuse_ramp.sample_balls(diffuse_coord);
    let s = specular_ramp.sample_balls(specular);
    SampleBounds {
        n_dot_l: n_dot_l.interval(),
        h_dot_n: h_dot_n.interval(),
        specular,
        diffuse_coord,
        phong,
        artsy: colour_sum(m, d, s),
    }
}

/// Bounds of everything the outline vertex stage computes for one vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutlineBounds {
    /// n_left · e.
    pub left_dot_e: Interval,
    /// n_right · e.
    pub right_dot_e: Interval,
    /// The silhouette decision, or `None` when either dot product may be 0 (ambiguous).
    pub silhouette: Option<bool>,
    /// The displaced object-space position on the silhouette: position + thickness·normal.
    pub displaced: [Interval; 3],
}

impl OutlineBounds {
    /// Bounds of the clip position for a displaced position the GPU reports (exact input).
    pub fn clip_of(frame: &Frame, displaced: [Interval; 3]) -> [Interval; 4] {
        let [x, y, z] = displaced;
        let eye = iv::mat4_mul_vec4(&frame.model_view, [x, y, z, Interval::point(1.0)]);
        iv::mat4_mul_vec4(&frame.proj, eye)
    }
}

/// Bounds of `outline_vertex(frame, ..)` for one edge-quad vertex.
pub fn outline_vertex(frame: &Frame, v: &EdgeVertex) -> OutlineBounds {
    let [px, py, pz] = iv::vec(v.position);
    let pe = iv::mat4_mul_vec4(&frame.model_view, [px, py, pz, Interval::point(1.0)]);
    let e = [pe[0].neg(), pe[1].neg(), pe[2].neg()];
    let eye_normal = |n: [f32; 3]| {
        let [x, y, z] = iv::vec(n);
        let r = iv::mat4_mul_vec4(&frame.normal_matrix, [x, y, z, Interval::point(0.0)]);
        [r[0], r[1], r[2]]
    };
    let left_dot_e = iv::dot(eye_normal(v.left_normal), e);
    let right_dot_e = iv::dot(eye_normal(v.right_normal), e);
    let silhouette = if left_dot_e.contains_zero() || right_dot_e.contains_zero() {
        None
    } else {
        Some((left_dot_e.lo > 0.0) != (right_dot_e.lo > 0.0))
    };
    let t = Interval::point(frame.thickness);
    let displaced = std::array::from_fn(|c| {
        sum_of_products(&[
            &[Interval::point(v.position[c])],
            &[t, Interval::point(v.normal[c])],
        ])
    });
    OutlineBounds {
        left_dot_e,
        right_dot_e,
        silhouette,
        displaced,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::blinn_phong;
    use crate::ramp;
    use crate::scene::Scene;
    use glam::Vec3;

    #[test]
    fn reference_values_lie_inside_their_bounds() {
        let m = Scene::course_default().shading();
        let (p, n, l) = ([0.1, -0.2, -2.8], [0.3, 0.5, 0.9], [3.0, 3.0, 0.0]);
        let t = blinn_phong::lighting_terms(Vec3::from(p), Vec3::from(n), Vec3::from(l));
        let b = lighting_terms(p, n, l);
        assert!(b.n_dot_l.contains(t.n_dot_l) && b.h_dot_n.contains(t.h_dot_n));
        assert!(b.n_dot_l.width() < 1e-5);
        let spec = specular_intensity(b.h_dot_n, m.shininess);
        assert!(spec.contains(blinn_phong::specular_intensity(t.h_dot_n, m.shininess)));
        let c = blinn_phong::blinn_phong(t, &m);
        let cb = blinn_phong(b, &m, spec);
        for i in 0..3 {
            assert!(cb[i].contains(c[i]), "{:?} {}", cb[i], c[i]);
        }
    }

    #[test]
    fn interval_inputs_widen_the_point_bounds_and_refuse_zero_vectors() {
        let (p, n, l) = ([0.1, -0.2, -2.8], [0.3, 0.5, 0.9], [3.0, 3.0, 0.0]);
        let point = lighting_terms(p, n, l);
        let box3 = |v: [f32; 3], w: f64| v.map(|c| Interval::point(c).widen(w));
        let wide = try_lighting_terms_iv(box3(p, 1e-3), box3(n, 1e-3), iv::vec(l)).unwrap();
        assert!(wide.n_dot_l.lo <= point.n_dot_l.lo && wide.n_dot_l.hi >= point.n_dot_l.hi);
        assert!(wide.n_dot_l.width() > 1e-4);
        assert_eq!(
            try_lighting_terms_iv(iv::vec(p), iv::vec(n), iv::vec(l)),
            Some(point)
        );
        let zero = [Interval::new(-1e-3, 1e-3); 3];
        assert_eq!(try_lighting_terms_iv(iv::vec(p), zero, iv::vec(l)), None);
    }

    /// The tangent bounds of `pow_narrow` hold `Interval::pow`'s interval on many random
    /// narrow and wide bases and exponents, and are wider by a hair at most.
    #[test]
    fn narrow_pow_holds_the_interval_pow() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut unit = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut narrow, mut widest) = (0, 0f64);
        for _ in 0..200_000 {
            let lo = match unit() {
                u if u < 0.3 => 1.0 - unit() * 1e-3,
                u if u < 0.6 => unit(),
                u if u < 0.9 => unit() * 1.05,
                _ => (unit() * 2.0 - 1.0) * 1e-3,
            };
            let width = match unit() {
                u if u < 0.4 => lo.abs() * unit() * 1e-6,
                u if u < 0.8 => lo.abs() * unit() * 2e-3,
                _ => unit(),
            };
            let h = Interval::new(lo, lo + width);
            let s = (1.0 + unit() * 999.0) as f32;
            let (new, old) = (specular_intensity_narrow(h, s), specular_intensity(h, s));
            assert!(
                new.lo <= old.lo && new.hi >= old.hi,
                "{new:?} {old:?} {h:?} {s}"
            );
            if new != old {
                narrow += 1;
                widest = widest.max(new.width() / old.width());
            }
        }
        assert!(narrow > 50_000, "{narrow}");
        assert!(widest <= 1.001, "{widest}");
    }

    #[test]
    fn ramp_bounds_hold_the_exact_lookup_and_widen_at_steps() {
        let r = Ramp::grey((0..16).map(|i| if i < 8 { 0 } else { 255 }));
        let flat = sample_ramp(&r, Interval::point(0.25), 8);
        assert!(flat[0].contains(ramp::sample_ramp(&r, 0.25).x));
        // Only the colour threshold, both ways.
        assert!(flat[0].width() < 2.0 * UNORM8_FILTER_THRESHOLD + 1e-6);
        // u = 0.5 lies halfway between texels 7 (0) and 8 (1): the exact lookup is 0.5, and the
        // weight may be off by 2^-8 either way, which a step of 1 turns into ±1/256.
        let step = sample_ramp(&r, Interval::point(0.5), 8);
        assert!(step[0].contains(0.5));
        assert!(step[0].width() > flat[0].width() + 2.0 / 256.0 - 1e-6);
    }
}
