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

use crate::cases::ShadingCase;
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

/// An integer vector, as the WGSL side's `vec3i`.
pub type Int3 = [i32; 3];

/// The cross product of two integer vectors (exact where the callers use it: factors below
/// 2¹⁵ and 2⁸).
#[inline(always)]
pub fn cross_i(a: Int3, b: Int3) -> Int3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The dot product of two integer vectors.
#[inline(always)]
pub fn dot_i(a: Int3, b: Int3) -> i32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The largest magnitude of the components.
#[inline(always)]
pub fn max_abs(a: Int3) -> i32 {
    a[0].abs().max(a[1].abs()).max(a[2].abs())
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
pub fn away_from_eye(d: Int3, v: Int3) -> Int3 {
    let c = cross_i(d, v);
    if dot_i(d, v) < 0 && 16 * max_abs(c) < max_abs(d) * max_abs(v) {
        [-d[0], -d[1], -d[2]]
    } else {
        d
    }
}

/// `a`, or `fallback` where `a` is the zero vector.
#[inline(always)]
pub fn non_zero(a: Int3, fallback: Int3) -> Int3 {
    if a == [0, 0, 0] {
        fallback
    } else {
        a
    }
}

/// The integer vector as f32s times 2ᵉ (exact: every component below 2²⁴ in magnitude).
#[inline(always)]
pub fn scaled(a: Int3, e: i32) -> [f32; 3] {
    let s = pow2(e);
    [a[0] as f32 * s, a[1] as f32 * s, a[2] as f32 * s]
}

/// Two colours (w = 1) from three words: six channels in [0, 1) on a grid of 2⁻¹⁶, the high
/// and low halves of each word in turn (exact).
#[inline(always)]
pub fn colour_pair(a: u32, b: u32, c: u32) -> [[f32; 4]; 2] {
    let s = pow2(-16);
    let hi = |w: u32| (w >> 16) as f32 * s;
    let lo = |w: u32| (w & 0xffff) as f32 * s;
    [[hi(a), lo(a), hi(b), 1.0], [lo(b), hi(c), lo(c), 1.0]]
}

/// Words a case is made of.
pub const WORDS: usize = 16;

/// Case `index` of the stream `key`. Always inlined, so that the judge's AVX2 copy of the
/// block maker compiles it for AVX2 too: with a plain `#[inline]` the compiler kept it out of
/// line, compiled for baseline x86-64.
#[inline(always)]
pub fn shading_case_at(key: Key, index: u32) -> ShadingCase {
    let base = case_base(key, index);
    // A loop, not `std::array::from_fn`, whose instances stay out of line (compiled for
    // baseline x86-64).
    let mut words = [0u32; WORDS];
    for (j, w) in words.iter_mut().enumerate() {
        *w = draw(key, base, j as u32);
    }
    case_from_words(words)
}

/// Cases `first ..` of the stream `key` into `out`, the same as [`shading_case_at`] of each.
///
/// The words of eight cases at a time are made lane by lane, so that the compiler hashes the
/// eight in vector registers (45 -> 37 ns a case compiled for AVX2); each case is then made
/// from its own words.
#[inline(always)]
pub fn shading_cases_at(key: Key, first: u32, out: &mut [ShadingCase]) {
    const LANES: usize = 8;
    let mut chunks = out.chunks_exact_mut(LANES);
    let mut index = first;
    for chunk in &mut chunks {
        let mut base = [0u32; LANES];
        for (l, b) in base.iter_mut().enumerate() {
            *b = case_base(key, index.wrapping_add(l as u32));
        }
        let mut words = [[0u32; WORDS]; LANES];
        // Word by word across the lanes: the inner loop is the vector one.
        for j in 0..WORDS {
            for (w, &b) in words.iter_mut().zip(&base) {
                w[j] = draw(key, b, j as u32);
            }
        }
        for (c, w) in chunk.iter_mut().zip(words) {
            *c = case_from_words(w);
        }
        index = index.wrapping_add(LANES as u32);
    }
    for (i, c) in chunks.into_remainder().iter_mut().enumerate() {
        *c = shading_case_at(key, index.wrapping_add(i as u32));
    }
}

/// The case made of these words (word j is [`draw`]`(key, base, j)`).
#[inline(always)]
fn case_from_words(words: [u32; WORDS]) -> ShadingCase {
    let w = |j: u32| words[j as usize];
    let kind = w(0) >> 30;
    // The point, in units of 2⁻¹⁰: x, y in [-1536, 1536), z in (-20480, -1536].
    let w1 = w(1);
    let p = [
        below(w1, 3072) as i32 - 1536,
        below(w1 << 16, 3072) as i32 - 1536,
        -(1536 + below(w(2), 18944) as i32),
    ];
    let v = [-p[0], -p[1], -p[2]];
    let w3 = w(3);
    let w4 = w(4);
    let w5 = w(5);
    let random_offset = non_zero(
        [signed_byte(w3, 0), signed_byte(w3, 1), signed_byte(w3, 2)],
        [0, 0, 1],
    );
    let (offset, normal) = match kind {
        // Grazing: n = (d × r) + b·d with r up to 128 long, so n·d̂ is about b/|r|.
        2 => {
            let r = [signed_byte(w4, 0), signed_byte(w4, 1), signed_byte(w4, 2)];
            let b = below(w5, 3) as i32 - 1;
            let d = random_offset;
            let c = cross_i(d, r);
            (
                d,
                non_zero([c[0] + b * d[0], c[1] + b * d[1], c[2] + b * d[2]], d),
            )
        }
        // Near the highlight: the light near the mirror image of the eye about n, so that
        // h is near n (n turned toward the eye, else h would be near -n). The eye direction
        // is cut to 11 bits, the mirror image to 7, then moved by up to 3 in each component.
        3 => {
            let n = non_zero(
                [signed_byte(w4, 0), signed_byte(w4, 1), signed_byte(w4, 2)],
                [0, 0, 1],
            );
            let vc = [v[0] >> 4, v[1] >> 4, v[2] >> 4];
            let n = if dot_i(n, vc) < 0 {
                [-n[0], -n[1], -n[2]]
            } else {
                n
            };
            let nv = dot_i(n, vc);
            let nn = dot_i(n, n);
            let r = [
                2 * nv * n[0] - nn * vc[0],
                2 * nv * n[1] - nn * vc[1],
                2 * nv * n[2] - nn * vc[2],
            ];
            let bits = 32 - (max_abs(r) as u32).leading_zeros() as i32;
            let shift = (bits - 7).max(0);
            let jitter = |k: u32| below(w5 << (8 * k), 7) as i32 - 3;
            let d = [
                (r[0] >> shift) + jitter(0),
                (r[1] >> shift) + jitter(1),
                (r[2] >> shift) + jitter(2),
            ];
            (non_zero(d, [0, 0, 1]), n)
        }
        // Random: 11-bit components in [-1024, 1024).
        _ => (
            random_offset,
            non_zero(
                [
                    (w4 & 0x7ff) as i32 - 1024,
                    ((w4 >> 11) & 0x7ff) as i32 - 1024,
                    ((w4 >> 21) & 0x7ff) as i32 - 1024,
                ],
                [0, 0, 1],
            ),
        ),
    };
    let offset = away_from_eye(offset, v);
    // The light 2^(k-10) offsets away, k in [-2, 8]: 0.03 to 55 units.
    let k = below(w3 << 8, 11) as i32 - 2;
    let position = scaled(p, -10);
    let o = scaled(offset, k - 10);
    let light = [position[0] + o[0], position[1] + o[1], position[2] + o[2]];
    // The normal's largest component in [2^(t-1), 2^t), t in [-1, 2].
    let bits = 32 - (max_abs(normal) as u32).leading_zeros() as i32;
    let t = below(w5 << 24, 4) as i32 - 1;
    let normal = scaled(normal, t - bits);
    let [ka, kd] = colour_pair(w(6), w(7), w(8));
    let [ks, ia] = colour_pair(w(9), w(10), w(11));
    let [id, is] = colour_pair(w(12), w(13), w(14));
    let w15 = w(15);
    let shininess =
        f32::from_bits(((127 + below(w15, 10)) << 23) | ((w15 & 0xffff) << 7)).min(1000.0);
    ShadingCase {
        position_eye: [position[0], position[1], position[2], 1.0],
        normal_eye: [normal[0], normal[1], normal[2], 0.0],
        shading: Shading {
            light_in_eye_space: [light[0], light[1], light[2], 1.0],
            ka,
            kd,
            ks,
            ia,
            id,
            is,
            shininess,
            _pad: [0.0; 3],
        },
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
