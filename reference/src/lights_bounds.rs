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
use crate::lights::{Fragment, Light, LightKind, Lighting, SpecularModel};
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
    fragment: &Fragment,
    intensities: impl Fn(LightTermsBounds) -> ([Interval; 3], [Interval; 3]),
) -> [Interval; 3] {
    let m = &lighting.material;
    let p = iv::vec(fragment.position);
    let n = iv::normalize(iv::vec(fragment.normal));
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

/// Bounds of `illumination(lighting, fragment)`, per channel. Preconditions as for the scalar
/// function.
pub fn illumination(lighting: &Lighting, fragment: &Fragment) -> [Interval; 3] {
    let s = lighting.material.shininess;
    sum_over_lights(lighting, fragment, |t| {
        (
            [diffuse_intensity(t.n_dot_l); 3],
            [specular_intensity(t.specular_base, s); 3],
        )
    })
}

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
    let s = lighting.material.shininess;
    sum_over_lights(lighting, fragment, |t| {
        let u_diffuse = bounds::diffuse_ramp_coord(t.n_dot_l);
        let u_specular = specular_intensity(t.specular_base, s);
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
