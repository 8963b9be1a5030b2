//! The lighting of the course as taught since 2022 (GopherGfx, GLSL ES 3.00 `phong.frag` and
//! `toon.frag`): per-pixel Phong in world space with several point and directional lights, and
//! the toon shading built on it.
//!
//! For each of the first `count` lights, with n the interpolated normal normalised again, l the
//! direction towards the light and e the direction towards the eye:
//!
//! illumination = Σᵢ ka·Iaᵢ + max(n·lᵢ, 0)·kd·Idᵢ + specᵢ·ks·Isᵢ
//!
//! where specᵢ = max(b, 0)^s of the specular base b, which is e·r with r = reflect(−l, n) (the
//! course's own shader) or n·h with h = normalize(l + e) (which the course's READMEs accept as
//! well): [`SpecularModel`]. The colour is the vertex colour with its rgb multiplied by the
//! illumination, then, when a texture is on, multiplied component-wise by the texture's colour.
//! The toon colour takes the ramps' colours in place of the two scalar intensities.
//!
//! [`crate::lights_bounds`] bounds each function here under the same name.

use glam::{Vec3, Vec4};

use crate::blinn_phong;
use crate::ramp::{diffuse_ramp_coord, sample_ramp, specular_ramp_coord, Ramp};

/// The course's light array size in Spring and Fall 2022 (`const int MAX_LIGHTS = 16`).
pub const MAX_LIGHTS_2022: usize = 16;
/// The course's light array size from Spring 2023 on, in GopherGfx's `phong.frag` after
/// November 2022 (`const int MAX_LIGHTS = 8`).
pub const MAX_LIGHTS: usize = 8;

/// How a light's position is read (GopherGfx's `LightType`: `POINT = 0`, `DIRECTIONAL = 1`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightKind {
    /// A light at a point: l = normalize(position − p).
    Point,
    /// A light infinitely far away: its position is the direction towards it, l =
    /// normalize(position).
    Directional,
}

/// One entry of the course's light arrays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Point or directional.
    pub kind: LightKind,
    /// World-space position of a point light; for a directional light the direction towards
    /// the light (not necessarily unit).
    pub position: [f32; 3],
    /// Ambient intensity Ia (RGB).
    pub ambient: [f32; 3],
    /// Diffuse intensity Id (RGB).
    pub diffuse: [f32; 3],
    /// Specular intensity Is (RGB).
    pub specular: [f32; 3],
}

impl Light {
    /// GopherGfx's `AmbientLight`: a point light at the origin with only an ambient intensity.
    pub fn ambient(intensity: [f32; 3]) -> Light {
        Light {
            kind: LightKind::Point,
            position: [0.0; 3],
            ambient: intensity,
            diffuse: [0.0; 3],
            specular: [0.0; 3],
        }
    }

    /// GopherGfx's `PointLight`: diffuse and specular intensities equal, no ambient.
    pub fn point(position: [f32; 3], intensity: [f32; 3]) -> Light {
        Light {
            kind: LightKind::Point,
            position,
            ambient: [0.0; 3],
            diffuse: intensity,
            specular: intensity,
        }
    }

    /// GopherGfx's `DirectionalLight`: `direction` points towards the light.
    pub fn directional(direction: [f32; 3], intensity: [f32; 3]) -> Light {
        Light {
            kind: LightKind::Directional,
            ..Light::point(direction, intensity)
        }
    }

    /// The light as `LightManager.updateLights` uploads it when it is not visible: kept in
    /// its place in the arrays, all three intensities zero.
    pub fn hidden(self) -> Light {
        Light {
            ambient: [0.0; 3],
            diffuse: [0.0; 3],
            specular: [0.0; 3],
            ..self
        }
    }
}

/// The material uniforms `kAmbient`, `kDiffuse`, `kSpecular`, `shininess`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance ka (RGB).
    pub ambient: [f32; 3],
    /// Diffuse reflectance kd (RGB).
    pub diffuse: [f32; 3],
    /// Specular reflectance ks (RGB).
    pub specular: [f32; 3],
    /// The specular exponent s.
    pub shininess: f32,
}

/// Which vector the specular base is taken from; both are correct answers of the course.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SpecularModel {
    /// Phong's: e·r with r = reflect(−l, n), the course's own shader.
    Reflection,
    /// Blinn's: n·h with h = normalize(l + e).
    HalfVector,
}

/// The uniforms the lighting reads besides the ramps and the texture.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting<'a> {
    /// The light arrays (their length is the array size, `MAX_LIGHTS` in the shader).
    pub lights: &'a [Light],
    /// `numLights`: how many of `lights`, from the first, are summed. At most `lights.len()`.
    pub count: usize,
    /// The material.
    pub material: Material,
    /// The camera's world-space position (`eyePosition`).
    pub eye_position: [f32; 3],
    /// The specular model the shader uses.
    pub specular_model: SpecularModel,
}

impl Lighting<'_> {
    /// The lights that are summed: the first `count`.
    ///
    /// # Panics
    /// If `count` exceeds the arrays' length.
    pub fn active(&self) -> &[Light] {
        &self.lights[..self.count]
    }
}

/// The interpolated inputs of one fragment, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment {
    /// `vertPosition`.
    pub position: [f32; 3],
    /// `vertNormal`, not necessarily unit.
    pub normal: [f32; 3],
    /// `vertColor` (RGBA).
    pub colour: [f32; 4],
}

/// The direction from `position` towards the light: normalize(light − p) for a point light,
/// normalize(light) for a directional one.
///
/// Precondition, as in the shader: the vector normalised is non-zero.
pub fn light_vector(light: &Light, position: Vec3) -> Vec3 {
    let at = Vec3::from(light.position);
    match light.kind {
        LightKind::Point => (at - position).normalize(),
        LightKind::Directional => at.normalize(),
    }
}

/// The direction from `position` towards the eye, normalize(eye − p). The point must not be
/// at the eye.
pub fn eye_vector(eye_position: Vec3, position: Vec3) -> Vec3 {
    (eye_position - position).normalize()
}

/// GLSL's `reflect(i, n)` = i − 2·dot(n, i)·n, evaluated in that order (`n` unit for a true
/// reflection).
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * n.dot(i) * n
}

/// The specular base of one light for unit n, l and e: e·reflect(−l, n) or n·normalize(l + e).
///
/// Precondition for [`SpecularModel::HalfVector`]: l + e non-zero.
pub fn specular_base(model: SpecularModel, n: Vec3, l: Vec3, e: Vec3) -> f32 {
    match model {
        SpecularModel::Reflection => e.dot(reflect(-l, n)),
        SpecularModel::HalfVector => n.dot((l + e).normalize()),
    }
}

/// The two numbers one light's terms are built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerms {
    /// n · l, in [−1, 1].
    pub n_dot_l: f32,
    /// The specular base ([`specular_base`]), in [−1, 1].
    pub specular_base: f32,
}

/// The terms of one light for unit n, l and e.
pub fn light_terms(model: SpecularModel, n: Vec3, l: Vec3, e: Vec3) -> LightTerms {
    LightTerms {
        n_dot_l: n.dot(l),
        specular_base: specular_base(model, n, l, e),
    }
}

/// The diffuse intensity max(n·l, 0).
pub fn diffuse_intensity(n_dot_l: f32) -> f32 {
    n_dot_l.max(0.0)
}

/// The specular intensity max(base, 0)^s, with pow(0, s) taken as its limit 0 as
/// [`blinn_phong::specular_intensity`] takes it.
pub fn specular_intensity(specular_base: f32, shininess: f32) -> f32 {
    blinn_phong::specular_intensity(specular_base, shininess)
}

/// Σ over the active lights of ka·Ia + diffuse·kd·Id + specular·ks·Is, accumulated light by
/// light and term by term as the course's shader does, with `intensities` giving each light's
/// diffuse and specular factors (per channel) from its terms.
fn sum_over_lights(
    lighting: &Lighting,
    fragment: &Fragment,
    intensities: impl Fn(LightTerms) -> (Vec3, Vec3),
) -> Vec3 {
    let m = &lighting.material;
    let (ka, kd, ks) = (
        Vec3::from(m.ambient),
        Vec3::from(m.diffuse),
        Vec3::from(m.specular),
    );
    let p = Vec3::from(fragment.position);
    let n = Vec3::from(fragment.normal).normalize();
    let e = eye_vector(Vec3::from(lighting.eye_position), p);
    let mut sum = Vec3::ZERO;
    for light in lighting.active() {
        let l = light_vector(light, p);
        let (diffuse, specular) = intensities(light_terms(lighting.specular_model, n, l, e));
        sum += ka * Vec3::from(light.ambient);
        sum += diffuse * kd * Vec3::from(light.diffuse);
        sum += specular * ks * Vec3::from(light.specular);
    }
    sum
}

/// The Phong illumination (linear RGB, not clamped) of the active lights at `fragment`.
///
/// Preconditions: the normal, each light vector, the eye vector (and for the half vector each
/// l + e) non-zero.
pub fn illumination(lighting: &Lighting, fragment: &Fragment) -> Vec3 {
    let s = lighting.material.shininess;
    sum_over_lights(lighting, fragment, |t| {
        (
            Vec3::splat(diffuse_intensity(t.n_dot_l)),
            Vec3::splat(specular_intensity(t.specular_base, s)),
        )
    })
}

/// The toon illumination: [`illumination`] with the diffuse ramp's colour at
/// 0.5·(n·l) + 0.5 in place of the diffuse intensity and the specular ramp's colour at the
/// specular intensity (clamped, exponentiated, not rescaled) in place of the specular one.
pub fn toon_illumination(
    lighting: &Lighting,
    fragment: &Fragment,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
) -> Vec3 {
    let s = lighting.material.shininess;
    sum_over_lights(lighting, fragment, |t| {
        (
            sample_ramp(diffuse_ramp, diffuse_ramp_coord(t.n_dot_l)),
            sample_ramp(specular_ramp, specular_ramp_coord(t.specular_base, s)),
        )
    })
}

/// The fragment's colour from its illumination: the vertex colour with rgb multiplied by the
/// illumination, then multiplied component-wise by the texture's colour where a texture is on
/// (`texture`: the colour `texture(textureImage, uv)` returns there).
pub fn fragment_colour(
    illumination: Vec3,
    vertex_colour: [f32; 4],
    texture: Option<[f32; 4]>,
) -> Vec4 {
    let c = Vec4::from(vertex_colour);
    let c = (c.truncate() * illumination).extend(c.w);
    match texture {
        Some(t) => c * Vec4::from(t),
        None => c,
    }
}

/// The Phong colour (RGBA, not clamped) of `fragment`.
pub fn phong(lighting: &Lighting, fragment: &Fragment, texture: Option<[f32; 4]>) -> Vec4 {
    fragment_colour(illumination(lighting, fragment), fragment.colour, texture)
}

/// The toon colour (RGBA, not clamped) of `fragment`.
pub fn toon(
    lighting: &Lighting,
    fragment: &Fragment,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
    texture: Option<[f32; 4]>,
) -> Vec4 {
    let illumination = toon_illumination(lighting, fragment, diffuse_ramp, specular_ramp);
    fragment_colour(illumination, fragment.colour, texture)
}

#[cfg(test)]
pub(crate) mod testing;

#[cfg(test)]
mod tests {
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

    fn lighting_of(
        lights: &[Light],
        material: Material,
        eye: Vec3,
        m: SpecularModel,
    ) -> Lighting<'_> {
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
                    + m.specular[ch] as f64
                        * light.specular[ch] as f64
                        * (1.001 * s * base + 8.0 * U);
            }
            tolerance
        })
    }
}
