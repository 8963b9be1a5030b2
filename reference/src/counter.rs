//! Shading cases made from a key and an index alone, bit for bit the same in Rust and in WGSL
//! (`shaders/counter.wgsl`, function by function), so the GPU can make each case itself and
//! the CPU make the same case to judge it: only results travel.
//!
//! **Why the two sides agree bit for bit.** Everything is integer arithmetic on `u32`/`i32`
//! (exact and wrapping in both languages, `>>` on `i32` sign-propagating in both) until the
//! last step, and every floating-point operation after it is *exact*: an integer below 2²⁴
//! converted to f32, a product with a power of two, a sum whose operands share a grid fine
//! enough that the result needs at most 24 bits, and `min`. An exact operation has one
//! correct result, so no rounding mode, fused multiply-add or reassociation a GPU compiler
//! may apply changes it, and no denormal is ever made (the smallest non-zero magnitude is
//! 2⁻²⁴). A test runs both sides on millions of indices on every adapter.
//!
//! **What the cases are.** Half have a random normal, a quarter a normal nearly
//! perpendicular to the light (`|n·l|` about 0.01 or less, grazing) and a quarter a normal
//! near the half vector (the light placed near the mirror image of the eye about the normal,
//! so h·n is near 1). Points lie in the course camera's view (x, y in [-1.5, 1.5), z in
//! (-20, -1.5]) on a grid of 2⁻¹⁰; lights are 0.03 to 55 units from the point; normals are
//! 0.25 to 7 units long (interpolated normals are not unit); colours and intensities lie in
//! [0, 1) on a grid of 2⁻¹⁶; shininess is 1 to 1000, about log-uniform. Inputs the WGSL
//! specification leaves undefined are kept out: the normal and the light offset are never
//! zero, and l + v is kept at least 1/48 away from zero (see [`away_from_eye`]).

use crate::cases::{ShadingCase, ShadingColumns};
use crate::lanes::{columns, each, each3};
use crate::scene::Shading;

/// The key of a stream of cases: two words derived from a seed and a stream number.
pub type Key = [u32; 2];

/// A 32-bit integer hash with good avalanche (Wellons' "lowbias32" constants): every output
/// bit depends on every input bit. A bijection of `u32`.
#[inline(always)]
pub fn mix32(x: u32) -> u32 {
    let mut x = x;
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// The key of stream `stream` of `seed`: stream k of a run is its k-th batch.
pub fn key_of(seed: u64, stream: u64) -> Key {
    let lo = mix32(seed as u32 ^ 0x9e37_79b9);
    let hi = mix32((seed >> 32) as u32 ^ mix32(lo ^ stream as u32));
    [mix32(lo ^ mix32((stream >> 32) as u32 ^ 0x85eb_ca6b)), hi]
}

/// Word `j` of case `index` under `key`: `base` is [`case_base`] of the case.
#[inline(always)]
pub fn draw(key: Key, base: u32, j: u32) -> u32 {
    mix32(base ^ key[1].wrapping_add(j.wrapping_mul(0x9e37_79b9)))
}

/// The per-case word every draw of case `index` starts from (distinct for distinct indices:
/// `mix32` is a bijection).
#[inline(always)]
pub fn case_base(key: Key, index: u32) -> u32 {
    mix32(index.wrapping_add(key[0]))
}

/// `n` equal parts of the top 16 bits of `w`: an integer in `[0, n)`, `n` ≤ 65536.
#[inline(always)]
pub fn below(w: u32, n: u32) -> u32 {
    ((w >> 16) * n) >> 16
}

/// Byte `k` of `w` as a signed integer in [-128, 127].
#[inline(always)]
pub fn signed_byte(w: u32, k: u32) -> i32 {
    ((w >> (8 * k)) & 0xff) as i32 - 128
}

/// The f32 2ᵉ, made from its bits (exact; `e` in [-126, 127]).
#[inline(always)]
pub fn pow2(e: i32) -> f32 {
    f32::from_bits(((127 + e) as u32) << 23)
}

// Every function below works on `N` cases side by side, lane `l` of each array being case
// `l`'s: one lane is the WGSL side's function of the same name, and eight lanes are what
// [`shading_cases_at`] runs in vector registers. Each step is a loop over the lanes with no
// branch (a choice is a select), which the compiler turns into vector instructions.

/// `N` integer vectors: component `c` of lane `l` at `[c][l]` (a lane is the WGSL side's
/// `vec3i`).
pub type Int3<const N: usize> = [[i32; N]; 3];

/// The same vector in every lane.
#[inline(always)]
fn splat<const N: usize>(a: [i32; 3]) -> Int3<N> {
    each3(|c, _| a[c])
}

/// The three low bytes of `w` as signed integers in [-128, 127] ([`signed_byte`] 0, 1, 2).
#[inline(always)]
pub fn signed_bytes<const N: usize>(w: &[u32; N]) -> Int3<N> {
    each3(|c, l| signed_byte(w[l], c as u32))
}

/// The cross product of two integer vectors (exact where the callers use it: factors below
/// 2¹⁵ and 2⁸).
#[inline(always)]
pub fn cross_i<const N: usize>(a: &Int3<N>, b: &Int3<N>) -> Int3<N> {
    let part = |i: usize, j: usize, l: usize| a[i][l] * b[j][l] - a[j][l] * b[i][l];
    [
        each(|l| part(1, 2, l)),
        each(|l| part(2, 0, l)),
        each(|l| part(0, 1, l)),
    ]
}

/// The dot product of two integer vectors.
#[inline(always)]
pub fn dot_i<const N: usize>(a: &Int3<N>, b: &Int3<N>) -> [i32; N] {
    each(|l| a[0][l] * b[0][l] + a[1][l] * b[1][l] + a[2][l] * b[2][l])
}

/// The largest magnitude of the components.
#[inline(always)]
pub fn max_abs<const N: usize>(a: &Int3<N>) -> [i32; N] {
    each(|l| a[0][l].abs().max(a[1][l].abs()).max(a[2][l].abs()))
}

/// The bits `x` ≥ 0 takes: 0 for 0, k for x in [2^(k-1), 2^k).
#[inline(always)]
pub fn bit_length<const N: usize>(x: &[i32; N]) -> [i32; N] {
    each(|l| 32 - (x[l] as u32).leading_zeros() as i32)
}

/// `-a`.
#[inline(always)]
fn negated<const N: usize>(a: &Int3<N>) -> Int3<N> {
    each3(|c, l| -a[c][l])
}

/// `a` in the lanes where `c` holds, `b` in the others.
#[inline(always)]
fn pick<const N: usize>(c: &[bool; N], a: &Int3<N>, b: &Int3<N>) -> Int3<N> {
    each3(|i, l| if c[l] { a[i][l] } else { b[i][l] })
}

/// The light offset `d` (in whatever units), turned around where the light would sit almost
/// straight behind the point as seen from the eye, which would make l + v nearly zero and
/// h = normalize(l + v) undefined. `v` is the direction to the eye.
///
/// The test is exact: `16 · max|(d × v)ᵢ| ≥ max|dᵢ| · max|vᵢ|` gives sin θ ≥
/// `max|(d × v)ᵢ| / (3 max|dᵢ| max|vᵢ|)` ≥ 1/48 for the angle θ between d and v, and
/// |l̂ + v̂| ≥ sin θ. An offset pointing toward the eye's side (d·v ≥ 0) keeps |l̂ + v̂| ≥ √2.
/// Every product stays below 2³¹ for |dᵢ| ≤ 131 and |vᵢ| ≤ 20480.
#[inline(always)]
pub fn away_from_eye<const N: usize>(d: &Int3<N>, v: &Int3<N>) -> Int3<N> {
    let (dv, across) = (dot_i(d, v), max_abs(&cross_i(d, v)));
    let (md, mv) = (max_abs(d), max_abs(v));
    let behind = each(|l| (dv[l] < 0) & (16 * across[l] < md[l] * mv[l]));
    pick(&behind, &negated(d), d)
}

/// `a`, or `fallback` where `a` is the zero vector.
#[inline(always)]
pub fn non_zero<const N: usize>(a: &Int3<N>, fallback: &Int3<N>) -> Int3<N> {
    pick(&each(|l| a[0][l] | a[1][l] | a[2][l] == 0), fallback, a)
}

/// The integer vector as f32s times 2ᵉ (exact: every component below 2²⁴ in magnitude).
#[inline(always)]
pub fn scaled<const N: usize>(a: &Int3<N>, e: &[i32; N]) -> [[f32; N]; 3] {
    each3(|c, l| a[c][l] as f32 * pow2(e[l]))
}

/// The colour channel in the high (`high`) or low half of `w`: [0, 1) on a grid of 2⁻¹⁶
/// (exact). ka, kd and the other four colours take the six halves of three words in turn
/// (the WGSL side's `colour_pair`).
#[inline(always)]
fn channel<const N: usize>(w: &[u32; N], high: bool) -> [f32; N] {
    each(|l| (if high { w[l] >> 16 } else { w[l] & 0xffff }) as f32 * pow2(-16))
}

/// Words a case is made of.
pub const WORDS: usize = 16;

/// Cases [`shading_columns_at`] makes side by side.
pub const LANES: usize = 8;

/// Case `index` of the stream `key`. Always inlined, so that the judge's AVX2 copy of the
/// block maker compiles it for AVX2 too: with a plain `#[inline]` the compiler kept it out of
/// line, compiled for baseline x86-64.
#[inline(always)]
pub fn shading_case_at(key: Key, index: u32) -> ShadingCase {
    let base = case_base(key, index);
    let words: [[u32; 1]; WORDS] = each_word(|j| [draw(key, base, j)]);
    columns_of_words(&words).case(0)
}

/// Cases `first .. first + LANES` of the stream `key` side by side, lane `l` being
/// [`shading_case_at`]`(key, first + l)`: each step of making them runs for the eight lanes
/// at once in vector registers (compiled for AVX2).
#[inline(always)]
pub fn shading_columns_at(key: Key, first: u32) -> ShadingColumns<LANES> {
    let base: [u32; LANES] = each(|l| case_base(key, first.wrapping_add(l as u32)));
    let words: [[u32; LANES]; WORDS] = each_word(|j| each(|l| draw(key, base[l], j)));
    columns_of_words(&words)
}

/// Cases `first ..` of the stream `key` into `out`, the same as [`shading_case_at`] of each:
/// [`shading_columns_at`] laid out as cases (compiled for AVX2, into a block in the cache on
/// the 2-core machine: 16 ns a case, where a case made from its words with branches took 36).
#[inline(always)]
pub fn shading_cases_at(key: Key, first: u32, out: &mut [ShadingCase]) {
    let mut chunks = out.chunks_exact_mut(LANES);
    let mut index = first;
    for chunk in &mut chunks {
        lay_out(&shading_columns_at(key, index), chunk);
        index = index.wrapping_add(LANES as u32);
    }
    for (i, c) in chunks.into_remainder().iter_mut().enumerate() {
        *c = shading_case_at(key, index.wrapping_add(i as u32));
    }
}

/// `f(j)` for each word `j` of a case.
#[inline(always)]
fn each_word<const N: usize>(f: impl Fn(u32) -> [u32; N]) -> [[u32; N]; WORDS] {
    let mut out = [[0; N]; WORDS];
    for (j, o) in out.iter_mut().enumerate() {
        *o = f(j as u32);
    }
    out
}

/// Eight lanes as cases into `out`, as [`ShadingColumns::case`] of each lane: four lanes at a
/// time, each vector of the four made by one 4 × 4 transposition ([`columns`])
/// of its components' lanes.
#[inline(always)]
fn lay_out(c: &ShadingColumns<LANES>, out: &mut [ShadingCase]) {
    for (half, cases) in out.chunks_exact_mut(4).enumerate() {
        let at = 4 * half;
        let vector = |v: &[[f32; LANES]; 3], w: f32| -> [[f32; 4]; 4] {
            let part = |row: &[f32; LANES]| [row[at], row[at + 1], row[at + 2], row[at + 3]];
            columns([part(&v[0]), part(&v[1]), part(&v[2]), [w; 4]])
        };
        let p = vector(&c.position_eye, 1.0);
        let n = vector(&c.normal_eye, 0.0);
        let light = vector(&c.light_in_eye_space, 1.0);
        let [ka, kd, ks] = [&c.ka, &c.kd, &c.ks].map(|v| vector(v, 1.0));
        let [ia, id, is] = [&c.ia, &c.id, &c.is].map(|v| vector(v, 1.0));
        for (i, case) in cases.iter_mut().enumerate() {
            *case = ShadingCase {
                position_eye: p[i],
                normal_eye: n[i],
                shading: Shading {
                    light_in_eye_space: light[i],
                    ka: ka[i],
                    kd: kd[i],
                    ks: ks[i],
                    ia: ia[i],
                    id: id[i],
                    is: is[i],
                    shininess: c.shininess[at + i],
                    _pad: [0.0; 3],
                },
            };
        }
    }
}

/// The cases whose words are `w`: word `j` of lane `l` at `w[j][l]`, being
/// [`draw`]`(key, base, j)` of its case.
///
/// Every kind of case is worked out in every lane and each lane's own kind picked, so that
/// the lanes run side by side with no branch.
#[inline(always)]
fn columns_of_words<const N: usize>(w: &[[u32; N]; WORDS]) -> ShadingColumns<N> {
    let kind: [u32; N] = each(|l| w[0][l] >> 30);
    // The point, in units of 2⁻¹⁰: x, y in [-1536, 1536), z in (-20480, -1536].
    let p: Int3<N> = [
        each(|l| below(w[1][l], 3072) as i32 - 1536),
        each(|l| below(w[1][l] << 16, 3072) as i32 - 1536),
        each(|l| -(1536 + below(w[2][l], 18944) as i32)),
    ];
    let v = negated(&p);
    let z = splat([0, 0, 1]);
    let random_offset = non_zero(&signed_bytes(&w[3]), &z);

    // Grazing (kind 2): n = (d × r) + b·d with r up to 128 long, so n·d̂ is about b/|r|.
    let grazing_normal = {
        let b: [i32; N] = each(|l| below(w[5][l], 3) as i32 - 1);
        let (d, c) = (
            &random_offset,
            cross_i(&random_offset, &signed_bytes(&w[4])),
        );
        non_zero(&each3(|i, l| c[i][l] + b[l] * d[i][l]), d)
    };

    // Near the highlight (kind 3): the light near the mirror image of the eye about n, so
    // that h is near n (n turned toward the eye, else h would be near -n). The eye direction
    // is cut to 11 bits, the mirror image to 7, then moved by up to 3 in each component.
    let (highlight_offset, highlight_normal) = {
        let n = non_zero(&signed_bytes(&w[4]), &z);
        let vc = each3(|c, l| v[c][l] >> 4);
        let away = dot_i(&n, &vc);
        let n = pick(&each(|l| away[l] < 0), &negated(&n), &n);
        let (nv, nn) = (dot_i(&n, &vc), dot_i(&n, &n));
        let r: Int3<N> = each3(|c, l| 2 * nv[l] * n[c][l] - nn[l] * vc[c][l]);
        let bits = bit_length(&max_abs(&r));
        let d = each3(|c, l| {
            let jitter = below(w[5][l] << (8 * c), 7) as i32 - 3;
            (r[c][l] >> (bits[l] - 7).max(0)) + jitter
        });
        (non_zero(&d, &z), n)
    };

    // Random (kinds 0 and 1): 11-bit components in [-1024, 1024).
    let random_normal = non_zero(
        &each3(|c, l| ((w[4][l] >> [0, 11, 21][c]) & 0x7ff) as i32 - 1024),
        &z,
    );
    let highlight = each(|l| kind[l] == 3);
    let offset = pick(&highlight, &highlight_offset, &random_offset);
    let normal = pick(
        &highlight,
        &highlight_normal,
        &pick(&each(|l| kind[l] == 2), &grazing_normal, &random_normal),
    );
    let offset = away_from_eye(&offset, &v);
    // The light 2^(k-10) offsets away, k in [-2, 8]: 0.03 to 55 units.
    let position = scaled(&p, &[-10; N]);
    let o = scaled(&offset, &each(|l| below(w[3][l] << 8, 11) as i32 - 12));
    let light = each3(|c, l| position[c][l] + o[c][l]);
    // The normal's largest component in [2^(t-1), 2^t), t in [-1, 2].
    let bits = bit_length(&max_abs(&normal));
    let t: [i32; N] = each(|l| below(w[5][l] << 24, 4) as i32 - 1);
    let normal = scaled(&normal, &each(|l| t[l] - bits[l]));
    // The colours: ka, kd, ks, ia, id and is take the halves of words 6 to 14 in turn.
    let half = |k: usize| channel(&w[6 + k / 2], k.is_multiple_of(2));
    let colour = |k: usize| [half(3 * k), half(3 * k + 1), half(3 * k + 2)];
    ShadingColumns {
        position_eye: position,
        normal_eye: normal,
        light_in_eye_space: light,
        ka: colour(0),
        kd: colour(1),
        ks: colour(2),
        ia: colour(3),
        id: colour(4),
        is: colour(5),
        shininess: each(|l| {
            let s = w[15][l];
            f32::from_bits(((127 + below(s, 10)) << 23) | ((s & 0xffff) << 7)).min(1000.0)
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn v3(a: [f32; 4]) -> Vec3 {
        Vec3::new(a[0], a[1], a[2])
    }

    #[test]
    fn cases_are_defined_and_in_range() {
        let key = key_of(7, 0);
        let (mut grazing, mut highlight) = (0, 0);
        for i in 0..200_000u32 {
            let c = shading_case_at(key, i);
            let p = v3(c.position_eye);
            let n = v3(c.normal_eye);
            let light = v3(c.shading.light_in_eye_space);
            let l = (light - p).normalize();
            let v = (-p).normalize();
            assert!(n.length() >= 0.25 && n.length() < 7.0, "normal {n}");
            let d = (light - p).length();
            assert!(d >= 2f32.powi(-12) && d < 60.0, "light {d} away");
            assert!((l + v).length() >= 1.0 / 48.0, "l + v at case {i}");
            assert!((1.0..=1000.0).contains(&c.shading.shininess));
            let m = &c.shading;
            for x in [m.ka, m.kd, m.ks, m.ia, m.id, m.is] {
                assert!(x[..3].iter().all(|x| (0.0..1.0).contains(x)));
            }
            let nl = n.normalize().dot(l);
            grazing += (nl.abs() <= 0.02) as u32;
            highlight += (n.normalize().dot((l + v).normalize()) >= 0.998) as u32;
        }
        // A quarter of each kind, and few of either among the random normals.
        assert!((45_000..65_000).contains(&grazing), "{grazing} grazing");
        assert!(
            (40_000..60_000).contains(&highlight),
            "{highlight} near the highlight"
        );
    }

    #[test]
    fn blocks_of_cases_are_the_single_cases() {
        let key = key_of(5, 9);
        let mut out = vec![bytemuck::Zeroable::zeroed(); 1003];
        let first = u32::MAX - 500;
        shading_cases_at(key, first, &mut out);
        for (i, c) in out.iter().enumerate() {
            assert_eq!(
                *c,
                shading_case_at(key, first.wrapping_add(i as u32)),
                "case {i}"
            );
        }
    }

    #[test]
    fn keys_and_indices_give_different_cases() {
        let a = shading_case_at(key_of(1, 0), 5);
        assert_ne!(a, shading_case_at(key_of(1, 1), 5));
        assert_ne!(a, shading_case_at(key_of(2, 0), 5));
        assert_ne!(a, shading_case_at(key_of(1, 0), 6));
        assert_eq!(a, shading_case_at(key_of(1, 0), 5));
    }
}
