//! The interval each GPU result of [`crate::lights`] may lie in, function by function under the
//! same names, in [`crate::interval`] arithmetic with the WGSL accuracy rules as
//! [`crate::bounds`] applies them.
//!
//! Every widening comes from a rule of the WGSL specification (through [`crate::interval`] and
//! [`bounds::sum_of_products`]), the sampler's sub-texel precision or the texel format (through
//! [`bounds::sample_ramp`]), and says which. The bounds hold the colour before the framebuffer
//! saturates it; compare stored colours through [`bounds::stored_bound`].

use crate::bounds::{self, sum_of_products};
use crate::interval::{self as iv, Interval};
use crate::lights::{Fragment, Light, LightKind, Lighting, SpecularModel, Vertex};
use crate::ramp::Ramp;

/// Bounds of `light_vector(light, position)` for a position in the interval box: the
/// normalisation's rules (`normalize` inherited from x / length(x)), after a correctly rounded
/// subtraction for a point light.
pub fn light_vector(light: &Light, position: [Interval; 3]) -> [Interval; 3] {
    let at = iv::vec(light.position);
    match light.kind {
        LightKind::Point => iv::normalize(iv::sub(at, position)),
        LightKind::Directional => iv::normalize(at),
    }
}

/// Bounds of `eye_vector(eye_position, position)`.
pub fn eye_vector(eye_position: [f32; 3], position: [Interval; 3]) -> [Interval; 3] {
    iv::normalize(iv::sub(iv::vec(eye_position), position))
}

/// Bounds of `reflect(i, n)`.
///
/// WGSL gives `reflect` no accuracy of its own: it is inherited from its definition,
/// e1 − 2·dot(e2, e1)·e2, so the bound is built from those operations: the dot product (any
/// order, fused or not: [`iv::dot`]), the doubling (exact in f32, bounded here as a rounded
/// product), and per component the product by n and the subtraction, which may be fused:
/// [`sum_of_products`] of i and −(2·dot)·n, which holds for either evaluation.
pub fn reflect(i: [Interval; 3], n: [Interval; 3]) -> [Interval; 3] {
    let twice = iv::dot(n, i).mul(Interval::point(2.0));
    std::array::from_fn(|c| sum_of_products(&[&[i[c]], &[twice.neg(), n[c]]]))
}

/// Bounds of `specular_base(model, n, l, e)`: the dot products' and the normalisation's rules,
/// and [`reflect`]'s.
pub fn specular_base(
    model: SpecularModel,
    n: [Interval; 3],
    l: [Interval; 3],
    e: [Interval; 3],
) -> Interval {
    match model {
        SpecularModel::Reflection => iv::dot(e, reflect(l.map(Interval::neg), n)),
        SpecularModel::HalfVector => iv::dot(n, iv::normalize(iv::add(l, e))),
    }
}

/// The terms of one light as intervals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTermsBounds {
    /// n · l.
    pub n_dot_l: Interval,
    /// The specular base.
    pub specular_base: Interval,
}

/// Bounds of `light_terms(model, n, l, e)`.
pub fn light_terms(
    model: SpecularModel,
    n: [Interval; 3],
    l: [Interval; 3],
    e: [Interval; 3],
) -> LightTermsBounds {
    LightTermsBounds {
        n_dot_l: iv::dot(n, l),
        specular_base: specular_base(model, n, l, e),
    }
}

/// Bounds of `diffuse_intensity(n_dot_l)`: `max` is exact.
pub fn diffuse_intensity(n_dot_l: Interval) -> Interval {
    n_dot_l.max(Interval::point(0.0))
}

/// Bounds of `specular_intensity(base, s)`: [`bounds::specular_intensity`] (pow inherited from
/// exp2(s·log2(x)), its limit 0 where the clamped base may be 0).
pub fn specular_intensity(specular_base: Interval, shininess: f32) -> Interval {
    bounds::specular_intensity(specular_base, shininess)
}

/// Bounds of the sum over the active lights, per channel, with `intensities` bounding each
/// light's diffuse and specular factors (per channel) from its terms.
///
/// The shader accumulates 3·count products of at most three factors each; a GPU may
/// reassociate and fuse them, so the bound is [`sum_of_products`] of all of them at once,
/// γ(2 + 3·count − 1) of the sum of their magnitudes, which holds for every order. The ambient
/// product is given a third factor of exactly 1, which changes neither its value nor the
/// bound's γ (the factor count is the terms' largest).
fn sum_over_lights(
    lighting: &Lighting,
    (p, normal): ([Interval; 3], [Interval; 3]),
    intensities: impl Fn(LightTermsBounds) -> ([Interval; 3], [Interval; 3]),
) -> [Interval; 3] {
    sum_over_lights_at(lighting, (p, iv::normalize(normal)), intensities)
}

/// [`sum_over_lights`] with the normal `n` used as it is (the caller normalises it or not).
fn sum_over_lights_at(
    lighting: &Lighting,
    (p, n): ([Interval; 3], [Interval; 3]),
    intensities: impl Fn(LightTermsBounds) -> ([Interval; 3], [Interval; 3]),
) -> [Interval; 3] {
    let m = &lighting.material;
    let e = eye_vector(lighting.eye_position, p);
    let one = Interval::point(1.0);
    let mut terms: [Vec<[Interval; 3]>; 3] = Default::default();
    for light in lighting.active() {
        let l = light_vector(light, p);
        let (diffuse, specular) = intensities(light_terms(lighting.specular_model, n, l, e));
        for (c, channel) in terms.iter_mut().enumerate() {
            let (ka, kd, ks) = (m.ambient[c], m.diffuse[c], m.specular[c]);
            channel.push([Interval::point(ka), Interval::point(light.ambient[c]), one]);
            channel.push([
                diffuse[c],
                Interval::point(kd),
                Interval::point(light.diffuse[c]),
            ]);
            channel.push([
                specular[c],
                Interval::point(ks),
                Interval::point(light.specular[c]),
            ]);
        }
    }
    terms.map(|channel| {
        if channel.is_empty() {
            return Interval::point(0.0);
        }
        let factors: Vec<&[Interval]> = channel.iter().map(|t| &t[..]).collect();
        sum_of_products(&factors)
    })
}

/// A fragment's position and normal as the point intervals the shader reads.
fn at(fragment: &Fragment) -> ([Interval; 3], [Interval; 3]) {
    (iv::vec(fragment.position), iv::vec(fragment.normal))
}

/// Bounds of `world_fragment(vertex)`'s position and normal: each component a dot product of
/// four ([`iv::mat4_mul_vec4`], any order, fused or not), of the model matrix with (p, 1) and
/// of the normal matrix with (n, 0); a shader that takes `mat3(normalMatrix) * n` computes three
/// of the four products, within the same bound (the fourth is exactly 0).
pub fn world_fragment(vertex: &Vertex) -> ([Interval; 3], [Interval; 3]) {
    let v = |a: [f32; 3], w: f32| {
        let [x, y, z] = iv::vec(a);
        [x, y, z, Interval::point(w)]
    };
    let p = iv::mat4_mul_vec4(&vertex.model, v(vertex.position, 1.0));
    let n = iv::mat4_mul_vec4(&vertex.normal_matrix, v(vertex.normal, 0.0));
    ([p[0], p[1], p[2]], [n[0], n[1], n[2]])
}

/// Bounds of `gouraud_vertex_colour(lighting, vertex)`, per channel (RGBA): [`illumination`]'s
/// at the world vertex's bounds, times the vertex colour.
pub fn gouraud_vertex_colour(lighting: &Lighting, vertex: &Vertex) -> [Interval; 4] {
    let s = lighting.material.shininess;
    let illumination = sum_over_lights(lighting, world_fragment(vertex), |t| {
        (
            [diffuse_intensity(t.n_dot_l); 3],
            [specular_intensity(t.specular_base, s); 3],
        )
    });
    fragment_colour(illumination, vertex.colour, None)
}

/// Bounds of `illumination(lighting, fragment)`, per channel. Preconditions as for the scalar
/// function.
pub fn illumination(lighting: &Lighting, fragment: &Fragment) -> [Interval; 3] {
    illumination_between(lighting, at(fragment))
}

/// Bounds of `illumination` at a position and normal that are themselves intervals (varyings
/// interpolated over a pixel's uncertainty), per channel.
pub fn illumination_between(
    lighting: &Lighting,
    varyings: ([Interval; 3], [Interval; 3]),
) -> [Interval; 3] {
    let s = lighting.material.shininess;
    sum_over_lights(lighting, varyings, |t| {
        (
            [diffuse_intensity(t.n_dot_l); 3],
            [specular_intensity(t.specular_base, s); 3],
        )
    })
}

/// Bounds of the illumination of a normal-mapped fragment (`normal.frag`, Fall 2022 on) at the
/// fragment's position, per channel, with its normal in `n` (not the fragment's): the normal
/// map's texel mapped to [−1, 1] (or (0, 0, 1) with no map), which a shader may normalise or
/// use as it is (8-bit texels decode to nearly, not exactly, unit vectors): the hull of the
/// two. Its scalar is [`crate::lights::illumination`] of the normalised normal, which lies in
/// the hull.
pub fn normal_mapped_illumination(
    lighting: &Lighting,
    fragment: &Fragment,
    n: [Interval; 3],
) -> [Interval; 3] {
    let s = lighting.material.shininess;
    let p = at(fragment).0;
    let terms = |t: LightTermsBounds| {
        (
            [diffuse_intensity(t.n_dot_l); 3],
            [specular_intensity(t.specular_base, s); 3],
        )
    };
    let as_given = sum_over_lights_at(lighting, (p, n), terms);
    let normalised = sum_over_lights(lighting, (p, n), terms);
    std::array::from_fn(|c| as_given[c].hull(normalised[c]))
}

/// How the toon shader's ramp coordinates follow from a light's terms: the diffuse one from
/// n·l, the specular one from the specular base and the shininess. The course's are
/// [`COURSE_COORDINATES`]; a slip's differ (a diagnosis holds a file to another's bounds).
#[derive(Clone, Copy)]
pub struct ToonCoordinates {
    /// The diffuse ramp's coordinate from n·l.
    pub diffuse: fn(Interval) -> Interval,
    /// The specular ramp's coordinate from the specular base and the shininess.
    pub specular: fn(Interval, f32) -> Interval,
}

/// The course's ramp coordinates: u = 0.5 (n·l) + 0.5, and the clamped, exponentiated
/// specular intensity.
pub const COURSE_COORDINATES: ToonCoordinates = ToonCoordinates {
    diffuse: bounds::diffuse_ramp_coord,
    specular: specular_intensity,
};

/// Bounds of `toon_illumination(lighting, fragment, ..)`, per channel, on a sampler with
/// `sub_texel_bits` of sub-texel precision: the ramp coordinates as
/// [`bounds::diffuse_ramp_coord`] bounds the diffuse one (the specular coordinate is the
/// specular intensity), the lookups as [`bounds::sample_ramp`] bounds them.
pub fn toon_illumination(
    lighting: &Lighting,
    fragment: &Fragment,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
    sub_texel_bits: u32,
) -> [Interval; 3] {
    toon_illumination_with(
        lighting,
        fragment,
        (diffuse_ramp, specular_ramp),
        sub_texel_bits,
        COURSE_COORDINATES,
    )
}

/// [`toon_illumination`] with the ramp coordinates `coordinates` computes.
pub fn toon_illumination_with(
    lighting: &Lighting,
    fragment: &Fragment,
    (diffuse_ramp, specular_ramp): (&Ramp, &Ramp),
    sub_texel_bits: u32,
    coordinates: ToonCoordinates,
) -> [Interval; 3] {
    toon_illumination_between(
        lighting,
        at(fragment),
        (diffuse_ramp, specular_ramp),
        sub_texel_bits,
        coordinates,
    )
}

/// [`toon_illumination_with`] at a position and normal that are themselves intervals
/// (varyings interpolated over a pixel's uncertainty).
pub fn toon_illumination_between(
    lighting: &Lighting,
    varyings: ([Interval; 3], [Interval; 3]),
    (diffuse_ramp, specular_ramp): (&Ramp, &Ramp),
    sub_texel_bits: u32,
    coordinates: ToonCoordinates,
) -> [Interval; 3] {
    let s = lighting.material.shininess;
    sum_over_lights(lighting, varyings, |t| {
        let u_diffuse = (coordinates.diffuse)(t.n_dot_l);
        let u_specular = (coordinates.specular)(t.specular_base, s);
        (
            bounds::sample_ramp(diffuse_ramp, u_diffuse, sub_texel_bits),
            bounds::sample_ramp(specular_ramp, u_specular, sub_texel_bits),
        )
    })
}

/// Bounds of `fragment_colour(illumination, vertex_colour, texture)`, with `texture` the
/// bounds of the texture's colour where a texture is on.
///
/// Each rgb channel is a product of two or three factors (vertex colour, illumination,
/// texture), which a GPU may take in any order: [`sum_of_products`] of one term, γ(factors − 1).
/// Alpha is the vertex colour's, times the texture's where one is on.
pub fn fragment_colour(
    illumination: [Interval; 3],
    vertex_colour: [f32; 4],
    texture: Option<[Interval; 4]>,
) -> [Interval; 4] {
    let v = iv::vec(vertex_colour);
    std::array::from_fn(|c| match (c, texture) {
        (3, None) => v[3],
        (3, Some(t)) => v[3].mul(t[3]),
        (_, None) => sum_of_products(&[&[v[c], illumination[c]]]),
        (_, Some(t)) => sum_of_products(&[&[v[c], illumination[c], t[c]]]),
    })
}

/// Bounds of `phong(lighting, fragment, texture)`, per channel (RGBA).
pub fn phong(
    lighting: &Lighting,
    fragment: &Fragment,
    texture: Option<[Interval; 4]>,
) -> [Interval; 4] {
    fragment_colour(illumination(lighting, fragment), fragment.colour, texture)
}

/// Bounds of `toon(lighting, fragment, ..)`, per channel (RGBA), on a sampler with
/// `sub_texel_bits` of sub-texel precision.
pub fn toon(
    lighting: &Lighting,
    fragment: &Fragment,
    diffuse_ramp: &Ramp,
    specular_ramp: &Ramp,
    sub_texel_bits: u32,
    texture: Option<[Interval; 4]>,
) -> [Interval; 4] {
    let illumination = toon_illumination(
        lighting,
        fragment,
        diffuse_ramp,
        specular_ramp,
        sub_texel_bits,
    );
    fragment_colour(illumination, fragment.colour, texture)
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use proptest::prelude::*;
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;

    use super::*;
    use crate::bounds::stored_holds;
    use crate::lights::testing::{case, Case};
    use crate::lights::{self, MAX_LIGHTS, MAX_LIGHTS_2022};

    /// The sub-texel precisions the tests take: Vulkan's minimum and most drivers'.
    const SUB_TEXEL_BITS: [u32; 2] = [4, 8];

    fn holds<const N: usize>(b: [Interval; N], v: [f32; N]) -> bool {
        (0..N).all(|i| b[i].contains(v[i]))
    }

    fn texture_bounds(c: &Case) -> Option<[Interval; 4]> {
        c.texture.map(iv::vec)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(5000))]

        /// The scalar reference is one evaluation the WGSL rules allow, so every value it
        /// computes, from the vectors to the colours, lies inside its bound.
        #[test]
        fn the_scalar_reference_lies_within_its_bounds(c in case()) {
            let lighting = c.lighting();
            let f = &c.fragment;
            let (p, pb) = (Vec3::from(f.position), iv::vec(f.position));
            let n = Vec3::from(f.normal).normalize();
            let nb = iv::normalize(iv::vec(f.normal));
            let e = lights::eye_vector(Vec3::from(c.eye_position), p);
            let eb = eye_vector(c.eye_position, pb);
            prop_assert!(holds(nb, n.into()) && holds(eb, e.into()));
            let s = c.material.shininess;
            for light in lighting.active() {
                let (l, lb) = (lights::light_vector(light, p), light_vector(light, pb));
                prop_assert!(holds(lb, l.into()), "{:?} {:?}", lb, l);
                let r = lights::reflect(-l, n);
                prop_assert!(holds(reflect(lb.map(Interval::neg), nb), r.into()));
                for model in [SpecularModel::Reflection, SpecularModel::HalfVector] {
                    let t = lights::light_terms(model, n, l, e);
                    let tb = light_terms(model, nb, lb, eb);
                    prop_assert!(tb.n_dot_l.contains(t.n_dot_l));
                    prop_assert!(tb.specular_base.contains(t.specular_base), "{:?} {:?}", tb, t);
                    let spec = lights::specular_intensity(t.specular_base, s);
                    prop_assert!(specular_intensity(tb.specular_base, s).contains(spec));
                }
            }
            let colour = lights::phong(&lighting, f, c.texture);
            let bound = phong(&lighting, f, texture_bounds(&c));
            prop_assert!(holds(bound, colour.into()), "{:?} {:?}", bound, colour);
            let (d, sr) = (&c.diffuse_ramp, &c.specular_ramp);
            let colour = lights::toon(&lighting, f, d, sr, c.texture);
            for bits in SUB_TEXEL_BITS {
                let bound = toon(&lighting, f, d, sr, bits, texture_bounds(&c));
                prop_assert!(holds(bound, colour.into()), "{:?} {:?}", bound, colour);
            }
            // The 2022 arrays, all 16 lights summed (the case's lights twice over).
            let twice: Vec<Light> = c.lights.iter().chain(&c.lights).copied().collect();
            let all = Lighting { lights: &twice, count: MAX_LIGHTS_2022, ..lighting };
            let colour = lights::phong(&all, f, c.texture);
            let bound = phong(&all, f, texture_bounds(&c));
            prop_assert!(holds(bound, colour.into()), "{:?} {:?}", bound, colour);
        }
    }

    /// `n` cases drawn from [`case`] with proptest's fixed seed: the same cases on every run.
    fn fixed_cases(n: usize) -> Vec<Case> {
        let mut runner = TestRunner::deterministic();
        let strategy = case();
        (0..n)
            .map(|_| strategy.new_tree(&mut runner).unwrap().current())
            .collect()
    }

    /// A known slip, made by changing the inputs of the correct reference so that it
    /// computes exactly what the slipped shader computes; `None` where the slip changes
    /// nothing in the case.
    type Slip = fn(&Case) -> Option<Case>;

    /// l = normalize(lightPos − p) for every light: a directional light's direction taken as
    /// a point light's position.
    fn directional_as_point(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        let mut changed = false;
        for l in &mut s.lights[..c.count] {
            changed |= l.kind == LightKind::Directional;
            l.kind = LightKind::Point;
        }
        changed.then_some(s)
    }

    /// kAmbient·Ia added once (of the first light), not per light.
    fn ambient_once(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        for l in &mut s.lights[1..c.count] {
            l.ambient = [0.0; 3];
        }
        (c.count > 1).then_some(s)
    }

    /// fragColor = vec4(illumination, 1.0), the vertex colour dropped.
    fn vertex_colour_dropped(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        s.fragment.colour = [1.0; 4];
        Some(s)
    }

    /// The whole array summed, not the first numLights.
    fn count_ignored(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        s.count = MAX_LIGHTS;
        (c.count < MAX_LIGHTS).then_some(s)
    }

    /// e = normalize(p − eyePosition): the eye at the point's mirror image gives exactly the
    /// reversed direction.
    fn eye_vector_reversed(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        let p = c.fragment.position;
        s.eye_position = std::array::from_fn(|i| 2.0 * p[i] - c.eye_position[i]);
        Some(s)
    }

    /// The texture not applied though `useTexture` is on.
    fn texture_ignored(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        s.texture = None;
        c.texture.is_some().then_some(s)
    }

    /// Not a slip (the course accepts both), but the bound must tell the two models apart:
    /// a judge of a student's file tries each.
    fn other_specular_model(c: &Case) -> Option<Case> {
        let mut s = c.clone();
        s.specular_model = match c.specular_model {
            SpecularModel::Reflection => SpecularModel::HalfVector,
            SpecularModel::HalfVector => SpecularModel::Reflection,
        };
        Some(s)
    }

    const SLIPS: [(&str, Slip); 7] = [
        ("directional as point", directional_as_point),
        ("ambient once", ambient_once),
        ("vertex colour dropped", vertex_colour_dropped),
        ("count ignored", count_ignored),
        ("eye vector reversed", eye_vector_reversed),
        ("texture ignored", texture_ignored),
        ("other specular model", other_specular_model),
    ];

    /// Whether both colours of `shaded` (the scalar reference on possibly slipped inputs), as
    /// the framebuffer stores them, lie inside the correct bounds of `c`.
    fn stored_within(c: &Case, shaded: &Case) -> bool {
        let (d, s) = (&c.diffuse_ramp, &c.specular_ramp);
        let phong_bound = phong(&c.lighting(), &c.fragment, texture_bounds(c));
        let toon_bound = toon(&c.lighting(), &c.fragment, d, s, 8, texture_bounds(c));
        let l = shaded.lighting();
        let phong_colour = lights::phong(&l, &shaded.fragment, shaded.texture);
        let toon_colour = lights::toon(&l, &shaded.fragment, d, s, shaded.texture);
        (0..4).all(|i| {
            stored_holds(phong_bound[i], phong_colour[i])
                && stored_holds(toon_bound[i], toon_colour[i])
        })
    }

    #[test]
    fn each_slip_falls_outside_the_bounds() {
        let cases = fixed_cases(4000);
        assert!(cases.iter().all(|c| stored_within(c, c)));
        for (name, slip) in SLIPS {
            let (mut made, mut caught) = (0, 0);
            for c in &cases {
                if let Some(s) = slip(c) {
                    made += 1;
                    caught += usize::from(!stored_within(c, &s));
                }
            }
            // On these fixed cases every slip is caught in 40 % or more of the cases it
            // changes; a quarter leaves room for a change of the generator.
            assert!(made > 0 && caught * 4 >= made, "{name}: {caught} of {made}");
        }
    }

    /// The value at quantile `q` of `v`.
    fn quantile(v: &mut [f64], q: f64) -> f64 {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q) as usize]
    }

    /// The bounds are tight where it matters: the Phong colour's median width is a few ULP
    /// (under 2⁻²⁰), its 99th percentile under 2⁻¹⁴ (the exponent multiplies log2's error),
    /// both far below the framebuffer's step of 1/255; the toon colour's median width is
    /// under one ramp lookup's colour threshold.
    #[test]
    fn the_bounds_are_narrow() {
        let (mut phong_widths, mut toon_widths) = (Vec::new(), Vec::new());
        for c in fixed_cases(4000) {
            let (d, s) = (&c.diffuse_ramp, &c.specular_ramp);
            let p = phong(&c.lighting(), &c.fragment, texture_bounds(&c));
            let t = toon(&c.lighting(), &c.fragment, d, s, 8, texture_bounds(&c));
            phong_widths.extend(p[..3].iter().map(|i| i.width()));
            toon_widths.extend(t[..3].iter().map(|i| i.width()));
        }
        let median = quantile(&mut phong_widths, 0.5);
        assert!(median <= (-20f64).exp2(), "{median}");
        let p99 = quantile(&mut phong_widths, 0.99);
        assert!(p99 <= (-14f64).exp2(), "{p99}");
        let toon_median = quantile(&mut toon_widths, 0.5);
        assert!(
            toon_median <= bounds::UNORM8_FILTER_THRESHOLD,
            "{toon_median}"
        );
    }
}
