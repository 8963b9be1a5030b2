//! Random well-defined inputs for the tests of [`crate::lights`] and [`crate::lights_bounds`].

use proptest::array::{uniform3, uniform4, uniform8};
use proptest::collection::vec;
use proptest::prelude::*;

use super::*;

/// Everything one fragment's colour depends on.
#[derive(Clone, Debug)]
pub(crate) struct Case {
    /// The light arrays, of the course's current size; only the first `count` are summed.
    pub(crate) lights: [Light; MAX_LIGHTS],
    pub(crate) count: usize,
    pub(crate) material: Material,
    pub(crate) eye_position: [f32; 3],
    pub(crate) specular_model: SpecularModel,
    pub(crate) fragment: Fragment,
    pub(crate) texture: Option<[f32; 4]>,
    pub(crate) diffuse_ramp: Ramp,
    pub(crate) specular_ramp: Ramp,
}

/// The smallest length of a vector the tests normalise: keeps the inputs away from the
/// zero vectors for which the shader (and WGSL) gives no value.
const MIN_LENGTH: f32 = 0.1;
/// The smallest |l + e| for the half vector (l and e are unit: light and eye are not
/// exactly opposite as seen from the point).
const MIN_HALF_LENGTH: f32 = 0.01;

impl Case {
    pub(crate) fn lighting(&self) -> Lighting<'_> {
        Lighting {
            lights: &self.lights,
            count: self.count,
            material: self.material,
            eye_position: self.eye_position,
            specular_model: self.specular_model,
        }
    }

    /// Whether `light` is well defined at this case's fragment: its vector, and l + e.
    pub(crate) fn defined_for(&self, light: &Light) -> bool {
        let p = Vec3::from(self.fragment.position);
        let towards = match light.kind {
            LightKind::Point => Vec3::from(light.position) - p,
            LightKind::Directional => Vec3::from(light.position),
        };
        let e = eye_vector(Vec3::from(self.eye_position), p);
        towards.length() >= MIN_LENGTH && (towards.normalize() + e).length() >= MIN_HALF_LENGTH
    }

    /// Whether every vector either specular model normalises is well away from zero.
    pub(crate) fn well_defined(&self) -> bool {
        let p = Vec3::from(self.fragment.position);
        Vec3::from(self.fragment.normal).length() >= MIN_LENGTH
            && (Vec3::from(self.eye_position) - p).length() >= MIN_LENGTH
            && self.lights.iter().all(|l| self.defined_for(l))
    }
}

fn rgb() -> impl Strategy<Value = [f32; 3]> {
    uniform3(0.0f32..=1.0)
}

fn ramp() -> impl Strategy<Value = Ramp> {
    vec(uniform4(any::<u8>()), 1..12).prop_map(Ramp::new)
}

/// A point or directional light, hidden one time in four.
pub(crate) fn light() -> impl Strategy<Value = Light> {
    (
        any::<bool>(),
        uniform3(-5.0f32..5.0),
        rgb(),
        rgb(),
        rgb(),
        0..4u8,
    )
        .prop_map(
            |(directional, position, ambient, diffuse, specular, hide)| {
                let light = Light {
                    kind: if directional {
                        LightKind::Directional
                    } else {
                        LightKind::Point
                    },
                    position,
                    ambient,
                    diffuse,
                    specular,
                };
                if hide == 0 {
                    light.hidden()
                } else {
                    light
                }
            },
        )
}

/// A random case with 1 to [`MAX_LIGHTS`] lights of mixed kinds, some hidden, their
/// intensities divided by the count so that the colour is mostly below saturation.
pub(crate) fn case() -> impl Strategy<Value = Case> {
    let material = (rgb(), rgb(), rgb(), 1.0f32..128.0).prop_map(|(a, d, s, shininess)| Material {
        ambient: a,
        diffuse: d,
        specular: s,
        shininess,
    });
    let fragment = (
        uniform3(-2.0f32..2.0),
        uniform3(-1.0f32..1.0),
        uniform4(0.0f32..=1.0),
    )
        .prop_map(|(position, normal, colour)| Fragment {
            position,
            normal,
            colour,
        });
    let model = prop_oneof![
        Just(SpecularModel::Reflection),
        Just(SpecularModel::HalfVector)
    ];
    (
        uniform8(light()),
        1..=MAX_LIGHTS,
        material,
        uniform3(-5.0f32..5.0),
        model,
        fragment,
        proptest::option::of(uniform4(0.0f32..=1.0)),
        ramp(),
        ramp(),
    )
        .prop_map(
            |(
                mut lights,
                count,
                material,
                eye_position,
                specular_model,
                fragment,
                texture,
                d,
                s,
            )| {
                let scale = 1.0 / count as f32;
                for l in &mut lights {
                    for v in [&mut l.ambient, &mut l.diffuse, &mut l.specular] {
                        *v = v.map(|c| c * scale);
                    }
                }
                Case {
                    lights,
                    count,
                    material,
                    eye_position,
                    specular_model,
                    fragment,
                    texture,
                    diffuse_ramp: d,
                    specular_ramp: s,
                }
            },
        )
        .prop_filter(
            "every vector normalised is well away from zero",
            Case::well_defined,
        )
}

/// γₙ = n·u / (1 − n·u) of f32: the relative bound on n rounded operations in any order.
pub(crate) fn gamma(n: usize) -> f64 {
    let nu = n as f64 * crate::interval::F32_UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}
