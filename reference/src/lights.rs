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

use glam::{Mat4, Vec3, Vec4};

use crate::blinn_phong;
use crate::ramp::{diffuse_ramp_coord, sample_ramp, specular_ramp_coord, Ramp};

pub mod uniforms;

pub use uniforms::{
    Light, LightKind, Lighting, Material, SpecularModel, LIGHTING_WORDS, MAX_LIGHTS,
    MAX_LIGHTS_2022,
};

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

/// A vertex as the Gouraud vertex shader reads it: its attributes in object space and the
/// model's matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// The position attribute, object space.
    pub position: [f32; 3],
    /// The normal attribute, object space, not necessarily unit.
    pub normal: [f32; 3],
    /// The colour attribute (RGBA).
    pub colour: [f32; 4],
    /// The model matrix, column-major.
    pub model: [[f32; 4]; 4],
    /// The normal matrix (the model matrix's inverse transpose), column-major.
    pub normal_matrix: [[f32; 4]; 4],
}

/// The vertex in world space, as the fragment a Phong shader would light there:
/// (model · (p, 1)).xyz, (normalMatrix · (n, 0)).xyz, and the colour.
pub fn world_fragment(vertex: &Vertex) -> Fragment {
    let p = Mat4::from_cols_array_2d(&vertex.model) * Vec3::from(vertex.position).extend(1.0);
    let n = Mat4::from_cols_array_2d(&vertex.normal_matrix) * Vec3::from(vertex.normal).extend(0.0);
    Fragment {
        position: p.truncate().into(),
        normal: n.truncate().into(),
        colour: vertex.colour,
    }
}

/// The colour a Gouraud vertex carries (RGBA, not clamped): the illumination at the world
/// vertex times its colour. The texture is the fragment shader's.
pub fn gouraud_vertex_colour(lighting: &Lighting, vertex: &Vertex) -> Vec4 {
    fragment_colour(
        illumination(lighting, &world_fragment(vertex)),
        vertex.colour,
        None,
    )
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
mod tests;
