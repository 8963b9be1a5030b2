//! The tests of [`crate::lights`]: the C++ course's Blinn-Phong moved to world space, the two
//! specular models, hidden lights, light order and far point lights.

use glam::Mat4;
use proptest::array::uniform3;
use proptest::prelude::*;

use super::testing::{case, gamma, Case};
use super::*;
use crate::interval::{ulp, F32_UNIT_ROUNDOFF as U};
use crate::scene::{self, Shading};

const WHITE: [f32; 4] = [1.0; 4];

/// A grid coordinate: k/64 for |k| ≤ 256, so sums and differences of two are exact in f32.
fn grid3() -> impl Strategy<Value = Vec3> {
    uniform3(-256i32..=256).prop_map(|k| Vec3::from(k.map(|k| k as f32 / 64.0)))
}

fn lighting_of(lights: &[Light], material: Material, eye: Vec3, m: SpecularModel) -> Lighting<'_> {
    Lighting {
        lights,
        count: lights.len(),
        material,
        eye_position: eye.into(),
        specular_model: m,
    }
}

#[test]
fn reflect_is_glsls() {
    let r = reflect(Vec3::new(1.0, -1.0, 0.5), Vec3::Y);
    assert_eq!(r, Vec3::new(1.0, 1.0, 0.5));
    // Twice is the identity for a unit normal, up to rounding.
    let n = Vec3::new(0.3, -0.5, 0.8).normalize();
    let i = Vec3::new(-0.2, 0.7, 0.1);
    assert!((reflect(reflect(i, n), n) - i).length() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// One point light, the half vector, a white vertex colour and no texture: the same
    /// maths as the C++ course's Blinn-Phong in eye space.
    ///
    /// The camera looks down world −z, so eye space is world space moved by −eye, and on
    /// the grid every coordinate and difference is exact: both sides see bit-identical n,
    /// l, v and h (a rotated camera would round them, and the exponent would multiply
    /// that). What remains is the order of the products: (d·kd)·Id here, (kd·Id)·d there,
    /// each within 2u of the exact product, so the terms differ by at most 4u of
    /// themselves; the two sums, in the same order, may then round apart by one ULP each.
    /// With all terms non-negative and u·x < ulp(x) that is at most 6 ULP of the colour.
    #[test]
    fn one_point_light_half_vector_is_blinn_phong_in_eye_space(
        p in grid3(), eye in grid3(), at in grid3(), normal in grid3(),
        ia in uniform3(0.0f32..=1.0), id in uniform3(0.0f32..=1.0),
        is in uniform3(0.0f32..=1.0), ka in uniform3(0.0f32..=1.0),
        kd in uniform3(0.0f32..=1.0), ks in uniform3(0.0f32..=1.0),
        shininess in 1.0f32..128.0,
    ) {
        prop_assume!(normal.length() > 0.1 && (at - p).length() > 0.1);
        prop_assume!((eye - p).length() > 0.1);
        prop_assume!(((at - p).normalize() + (eye - p).normalize()).length() > 0.01);
        let view = Mat4::look_at_rh(eye, eye - Vec3::Z, Vec3::Y);
        let (p_eye, light_eye) = (view.transform_point3(p), view.transform_point3(at));
        prop_assert_eq!(p_eye, p - eye);
        let n_eye = view.transform_vector3(normal);
        let t = blinn_phong::lighting_terms(p_eye, n_eye, light_eye);
        let light = scene::Light { position: at, ia: ia.into(), id: id.into(), is: is.into() };
        let material = scene::Material {
            ka: ka.into(), kd: kd.into(), ks: ks.into(), shininess,
        };
        let expected = blinn_phong::blinn_phong(t, &Shading::new(light_eye, &light, &material));

        let light = Light {
            kind: LightKind::Point, position: at.into(), ambient: ia, diffuse: id, specular: is,
        };
        let material = Material { ambient: ka, diffuse: kd, specular: ks, shininess };
        let lights = [light];
        let lighting = lighting_of(&lights, material, eye, SpecularModel::HalfVector);
        let fragment = Fragment { position: p.into(), normal: normal.into(), colour: WHITE };
        let got = phong(&lighting, &fragment, None);
        prop_assert_eq!(got.w, 1.0);
        for c in 0..3 {
            let (a, b) = (got[c] as f64, expected[c] as f64);
            prop_assert!((a - b).abs() <= 6.0 * ulp(a.max(b)), "{} {} {}", c, a, b);
        }
    }
}

/// Unit vectors in the plane y = 0 at angle a from +z towards +x.
fn in_plane(a: f32) -> Vec3 {
    Vec3::new(a.sin(), 0.0, a.cos())
}

#[test]
fn reflection_and_half_vector_agree_where_they_must() {
    use SpecularModel::{HalfVector, Reflection};
    let n = Vec3::Z;
    // The light straight behind, the eye in front: no specular in either model.
    let e = Vec3::new(0.3, 0.2, 1.0).normalize();
    for m in [Reflection, HalfVector] {
        let t = light_terms(m, n, -Vec3::Z, e);
        assert_eq!(diffuse_intensity(t.n_dot_l), 0.0);
        assert_eq!(specular_intensity(t.specular_base, 50.0), 0.0, "{m:?}");
    }
    // The eye on the mirror direction: both bases are 1 (e·e of a unit vector, and n·n
    // with h = n exactly), up to the rounding of one normalisation and one dot product
    // (well within 16u), which the exponent multiplies by s.
    let (l, e) = (in_plane(0.7), in_plane(-0.7));
    for m in [Reflection, HalfVector] {
        let s = 50.0;
        let spec = specular_intensity(light_terms(m, n, l, e).specular_base, s);
        assert!(
            (spec as f64 - 1.0).abs() <= s as f64 * 16.0 * U,
            "{m:?} {spec}"
        );
    }
    // The course's formula does not cut the specular off for a light behind the surface:
    // with the light just below the horizon and the eye grazing, both models give some.
    let (l, e) = (in_plane(1.75), in_plane(-1.1));
    for m in [Reflection, HalfVector] {
        let t = light_terms(m, n, l, e);
        assert!(t.n_dot_l < 0.0 && diffuse_intensity(t.n_dot_l) == 0.0);
        assert!(specular_intensity(t.specular_base, 4.0) > 0.0, "{m:?}");
    }
    // In the plane of n, l and e: with θ the angle of h from n, n·h = cos θ and
    // e·r = cos 2θ = 2(n·h)² − 1; each side is within about 16u of exact, the right one
    // 4-Lipschitz in n·h: 64u. The two differ everywhere but on the mirror direction.
    for i in 0..=40 {
        for j in 0..=40 {
            let (a, b) = (-1.3 + i as f32 * 0.065, -1.3 + j as f32 * 0.065);
            let (l, e) = (in_plane(a), in_plane(b));
            let r = light_terms(Reflection, n, l, e).specular_base as f64;
            let h = light_terms(HalfVector, n, l, e).specular_base as f64;
            assert!((r - (2.0 * h * h - 1.0)).abs() <= 64.0 * U, "{a} {b}");
            if (a + b).abs() > 0.2 {
                assert!(h - r > 1e-2, "{a} {b} {h} {r}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    /// Where no light reaches the front of the surface (n·l ≤ 0 for all), a material
    /// without ambient and specular reflectance is black in both models; and without
    /// specular reflectance the two models give the same illumination, bit for bit.
    #[test]
    fn the_specular_model_changes_only_the_specular_term(c in case()) {
        let mut c = c;
        c.material.specular = [0.0; 3];
        let lighting = |m| Lighting { specular_model: m, ..c.lighting() };
        let (r, h) = (
            illumination(&lighting(SpecularModel::Reflection), &c.fragment),
            illumination(&lighting(SpecularModel::HalfVector), &c.fragment),
        );
        prop_assert_eq!(r, h);
        let p = Vec3::from(c.fragment.position);
        let n = Vec3::from(c.fragment.normal).normalize();
        if c.lighting().active().iter().all(|l| n.dot(light_vector(l, p)) <= 0.0) {
            c.material.ambient = [0.0; 3];
            prop_assert_eq!(illumination(&c.lighting(), &c.fragment), Vec3::ZERO);
        }
    }

    /// A hidden light (all intensities zero) adds +0 to every sum, which leaves a sum of
    /// non-negative terms unchanged exactly: the colours are bit-identical wherever it
    /// stands in the arrays.
    #[test]
    fn a_hidden_light_changes_nothing(c in case(), at in 0..=MAX_LIGHTS, extra in super::testing::light()) {
        let hidden = extra.hidden();
        prop_assume!(c.defined_for(&hidden));
        let at = at.min(c.count);
        let mut lights = c.lighting().active().to_vec();
        lights.insert(at, hidden);
        let with = Lighting { lights: &lights, count: lights.len(), ..c.lighting() };
        let tex = c.texture;
        prop_assert_eq!(phong(&with, &c.fragment, tex), phong(&c.lighting(), &c.fragment, tex));
        let (d, s) = (&c.diffuse_ramp, &c.specular_ramp);
        prop_assert_eq!(
            toon(&with, &c.fragment, d, s, tex),
            toon(&c.lighting(), &c.fragment, d, s, tex)
        );
    }

    /// Reordering the lights reorders the 3·count non-negative terms of each sum, which
    /// are themselves unchanged: each order's sum is within γ(3·count − 1) of the exact
    /// sum of the terms, so the two differ by at most 2γ(3·count) of the larger.
    #[test]
    fn the_order_of_the_lights_does_not_matter(c in case(), keys in proptest::array::uniform8(any::<u32>())) {
        let mut order: Vec<usize> = (0..c.count).collect();
        order.sort_by_key(|&i| keys[i]);
        let lights: Vec<Light> = order.iter().map(|&i| c.lights[i]).collect();
        let shuffled = Lighting { lights: &lights, ..c.lighting() };
        let tolerance = 2.0 * gamma(3 * c.count);
        let (d, s) = (&c.diffuse_ramp, &c.specular_ramp);
        let pairs = [
            (illumination(&c.lighting(), &c.fragment), illumination(&shuffled, &c.fragment)),
            (
                toon_illumination(&c.lighting(), &c.fragment, d, s),
                toon_illumination(&shuffled, &c.fragment, d, s),
            ),
        ];
        for (a, b) in pairs {
            for ch in 0..3 {
                let (a, b) = (a[ch] as f64, b[ch] as f64);
                prop_assert!((a - b).abs() <= tolerance * a.max(b), "{} {}", a, b);
            }
        }
    }

    /// A directional light towards d is the limit of a point light at t·d as t grows.
    /// See [`far_point_tolerance`] for the tolerance at t = 2¹⁶.
    #[test]
    fn a_directional_light_is_a_very_far_point_light(c in case()) {
        let t = (1u32 << 16) as f32;
        let mut far = c.lights;
        for l in &mut far[..c.count] {
            if l.kind == LightKind::Directional {
                l.kind = LightKind::Point;
                l.position = l.position.map(|x| x * t);
            }
        }
        let far_lighting = Lighting { lights: &far, ..c.lighting() };
        let (a, b) = (
            phong(&c.lighting(), &c.fragment, c.texture),
            phong(&far_lighting, &c.fragment, c.texture),
        );
        let tolerance = far_point_tolerance(&c, t);
        prop_assert_eq!(a.w, b.w);
        for ch in 0..3 {
            let (a, b) = (a[ch] as f64, b[ch] as f64);
            prop_assert!((a - b).abs() <= tolerance[ch], "{} {} {}", a, b, tolerance[ch]);
        }
    }
}

/// How far the Phong colour with each active directional light replaced by a point light
/// at t·d (t a power of two, so t·d is exact) may lie from the colour with the directional
/// light, per channel.
///
/// - The light vector: exactly, |normalize(t·d − p) − normalize(d)| ≤ 2|p| / (t·|d|) (for
///   x, y ≠ 0, |x/|x| − y/|y|| ≤ 2|x − y| / |y|); the f32 subtraction moves the direction
///   by at most 2u more, and each side's f32 normalisation (a dot product, a square root,
///   a reciprocal, a product: about 5u) by 5u: δ = 2|p| / (t·|d|) + 16u.
/// - n·l moves by at most δ and two roundings of a dot product: δ + 8u.
/// - The specular base: reflect(−l, n) is an isometry in l, so e·r moves by δ and the
///   roundings of reflect and the dot on both sides (32u); n·normalize(l + e) by
///   2δ / |l + e| (the same lemma) and 32u.
/// - max(x, 0)^s for s ≥ 1 is s·x^(s−1)-Lipschitz, at most 1.001·s for x ≤ 1 + 32u and
///   s < 128; each side's pow rounds by a few ULP: 8u.
/// - The terms are multiplied by kd·Id and ks·Is, the sums and the products by the vertex
///   colour and texture (at most 1) round apart by at most 2γ(3·count + 2) of the colour.
fn far_point_tolerance(c: &Case, t: f32) -> [f64; 3] {
    let p = Vec3::from(c.fragment.position);
    let colour = phong(&c.lighting(), &c.fragment, c.texture);
    let e = eye_vector(Vec3::from(c.eye_position), p);
    let s = c.material.shininess as f64;
    let m = &c.material;
    std::array::from_fn(|ch| {
        let mut tolerance = 2.0 * gamma(3 * c.count + 2) * colour[ch] as f64 + 8.0 * U;
        for light in c.lighting().active() {
            if light.kind != LightKind::Directional {
                continue;
            }
            let d = Vec3::from(light.position);
            let delta = 2.0 * p.length() as f64 / (t as f64 * d.length() as f64) + 16.0 * U;
            let base = match c.specular_model {
                SpecularModel::Reflection => delta + 32.0 * U,
                SpecularModel::HalfVector => {
                    let half = (d.normalize() + e).length() as f64 - delta - 16.0 * U;
                    2.0 * delta / half + 32.0 * U
                }
            };
            tolerance += m.diffuse[ch] as f64 * light.diffuse[ch] as f64 * (delta + 8.0 * U)
                + m.specular[ch] as f64 * light.specular[ch] as f64 * (1.001 * s * base + 8.0 * U);
        }
        tolerance
    })
}
