//! The course app's scene (light, material, outline, clear colour) and the uniform blocks the
//! shaders read.
//!
//! The `#[repr(C)]` structs here are the one Rust definition of the WGSL structs in
//! `shaders/common.wgsl`; keep the two in sync (a layout test checks sizes and offsets).

use glam::{Mat4, Vec3};

use crate::camera::{normal_matrix, Camera, Transforms};
use crate::lights::uniforms::{
    self as lights, Lighting, SpecularModel, LIGHTING_WORDS, MAX_LIGHTS,
};

/// A point light fixed in world space, with the course's three intensities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Position in world space.
    pub position: Vec3,
    /// Ambient intensity `Ia`.
    pub ia: Vec3,
    /// Diffuse intensity `Id`.
    pub id: Vec3,
    /// Specular intensity `Is`.
    pub is: Vec3,
}

/// Blinn-Phong material coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance `ka`.
    pub ka: Vec3,
    /// Diffuse reflectance `kd`.
    pub kd: Vec3,
    /// Specular reflectance `ks`.
    pub ks: Vec3,
    /// Shininess `s`, the specular exponent.
    pub shininess: f32,
}

/// Everything a frame needs besides the model and the ramps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    /// The light.
    pub light: Light,
    /// The material.
    pub material: Material,
    /// The camera.
    pub camera: Camera,
    /// The model matrix (identity unless the model is transformed).
    pub model: Mat4,
    /// Outline thickness in object-space units.
    pub thickness: f32,
    /// Background colour, linear RGBA.
    pub clear_color: [f32; 4],
    /// The WebGL2 course's lighting, several lights in world space, in place of `light` and
    /// `material` (the C++ course's one light, moved to eye space) where it is set.
    pub world_lighting: Option<WorldLighting>,
}

/// The lighting of the WebGL2 course's scene (GopherGfx, since 2022): the light arrays, how
/// many of them are lit, the material and the specular model; the eye is the camera's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldLighting {
    /// The light arrays.
    pub lights: [lights::Light; MAX_LIGHTS],
    /// `numLights`: how many, from the first, are summed.
    pub count: usize,
    /// The material.
    pub material: lights::Material,
    /// The specular model.
    pub specular_model: SpecularModel,
}

impl WorldLighting {
    /// The uniforms the lighting reads, with the eye at `eye_position`.
    pub fn lighting(&self, eye_position: Vec3) -> Lighting<'_> {
        Lighting {
            lights: &self.lights,
            count: self.count,
            material: self.material,
            eye_position: eye_position.to_array(),
            specular_model: self.specular_model,
        }
    }
}

impl Scene {
    /// The course app's defaults (seed-facts: "Defaults of the course app").
    pub fn course_default() -> Self {
        Scene {
            light: Light {
                position: Vec3::new(3.0, 3.0, 3.0),
                ia: Vec3::splat(0.3),
                id: Vec3::splat(0.7),
                is: Vec3::splat(1.0),
            },
            material: Material {
                ka: Vec3::new(1.0, 0.4, 0.4),
                kd: Vec3::new(1.0, 0.4, 0.4),
                ks: Vec3::splat(0.6),
                shininess: 50.0,
            },
            camera: Camera::course_default(),
            model: Mat4::IDENTITY,
            thickness: 0.01,
            clear_color: [0.7, 0.7, 0.7, 1.0],
            world_lighting: None,
        }
    }

    /// The matrices for a target of the given aspect ratio (width / height).
    pub fn transforms(&self, aspect: f32) -> Transforms {
        Transforms::new(self.model, &self.camera, aspect)
    }

    /// The `Shading` uniform block for this scene: the light moved into eye space.
    pub fn shading(&self) -> Shading {
        let view = self.camera.view();
        let light_eye = view.transform_point3(self.light.position);
        Shading::new(light_eye, &self.light, &self.material)
    }

    /// The `Frame` uniform block for a target of the given aspect ratio.
    pub fn frame(&self, aspect: f32) -> Frame {
        Frame::new(&self.transforms(aspect), self.thickness)
    }

    /// The WebGL2 course's lighting uniforms in the layout of `Lighting` of
    /// `shaders/lights.wgsl`, the eye at the camera; `None` where the scene has the C++
    /// course's lighting.
    pub fn lighting_words(&self) -> Option<[u32; LIGHTING_WORDS]> {
        self.world_lighting
            .as_ref()
            .map(|w| w.lighting(self.camera.eye).words())
    }

    /// The `WorldFrame` uniform block (the WebGL2 course's matrices) for a target of the given
    /// aspect ratio; the thickness is in view-space units there, as the inflated outline takes
    /// it.
    pub fn world_frame(&self, aspect: f32) -> WorldFrame {
        WorldFrame {
            model: self.model.to_cols_array_2d(),
            normal_matrix: normal_matrix(self.model).to_cols_array_2d(),
            view: self.camera.view().to_cols_array_2d(),
            projection: self.camera.proj(aspect).to_cols_array_2d(),
            thickness: self.thickness,
            _pad: [0.0; 3],
        }
    }
}

/// WGSL `WorldFrame`: the matrices of the WebGL2 course, each apart as its uniforms are
/// (`modelMatrix`, `normalMatrix`, `viewMatrix`, `projectionMatrix`), and the inflated
/// outline's thickness in view-space units. 272 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct WorldFrame {
    /// Object to world (`modelMatrix`).
    pub model: [[f32; 4]; 4],
    /// The model matrix's inverse transpose (`normalMatrix`).
    pub normal_matrix: [[f32; 4]; 4],
    /// World to view (`viewMatrix`).
    pub view: [[f32; 4]; 4],
    /// View to clip space, depth 0..1 (`projectionMatrix`).
    pub projection: [[f32; 4]; 4],
    /// How far each vertex moves across the screen, in view-space units (`thickness`).
    pub thickness: f32,
    /// Padding to WGSL's 16-byte struct alignment.
    pub _pad: [f32; 3],
}

/// WGSL `Frame`: the matrices and the outline thickness. 208 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Frame {
    /// View × model.
    pub model_view: [[f32; 4]; 4],
    /// Inverse transpose of `model_view`, applied to normals with w = 0.
    pub normal_matrix: [[f32; 4]; 4],
    /// Projection (depth 0..1).
    pub proj: [[f32; 4]; 4],
    /// Outline thickness in object space.
    pub thickness: f32,
    /// Padding to WGSL's 16-byte struct alignment.
    pub _pad: [f32; 3],
}

impl Frame {
    /// The uniform block for these matrices and outline thickness.
    pub fn new(t: &Transforms, thickness: f32) -> Self {
        Frame {
            model_view: t.model_view.to_cols_array_2d(),
            normal_matrix: t.normal_matrix.to_cols_array_2d(),
            proj: t.proj.to_cols_array_2d(),
            thickness,
            _pad: [0.0; 3],
        }
    }

    /// The matrices back as glam types.
    pub fn transforms(&self) -> Transforms {
        Transforms {
            model_view: Mat4::from_cols_array_2d(&self.model_view),
            normal_matrix: Mat4::from_cols_array_2d(&self.normal_matrix),
            proj: Mat4::from_cols_array_2d(&self.proj),
        }
    }
}

/// WGSL `Shading`: light (in eye space) and material. Colours are `vec4f` as in the course's
/// shaders; only `.rgb` is used. 128 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Shading {
    /// The light position in eye space (w unused).
    pub light_in_eye_space: [f32; 4],
    /// Ambient light intensity.
    pub ia: [f32; 4],
    /// Diffuse light intensity.
    pub id: [f32; 4],
    /// Specular light intensity.
    pub is: [f32; 4],
    /// Ambient reflectance.
    pub ka: [f32; 4],
    /// Diffuse reflectance.
    pub kd: [f32; 4],
    /// Specular reflectance.
    pub ks: [f32; 4],
    /// Shininess (specular exponent).
    pub shininess: f32,
    /// Padding to WGSL's 16-byte struct alignment.
    pub _pad: [f32; 3],
}

fn rgba(v: Vec3) -> [f32; 4] {
    [v.x, v.y, v.z, 1.0]
}

impl Shading {
    /// The block for a light already moved into eye space.
    pub fn new(light_in_eye_space: Vec3, light: &Light, material: &Material) -> Self {
        Shading {
            light_in_eye_space: rgba(light_in_eye_space),
            ia: rgba(light.ia),
            id: rgba(light.id),
            is: rgba(light.is),
            ka: rgba(material.ka),
            kd: rgba(material.kd),
            ks: rgba(material.ks),
            shininess: material.shininess,
            _pad: [0.0; 3],
        }
    }

    /// The light position in eye space.
    pub fn light(&self) -> Vec3 {
        Vec3::from_slice(&self.light_in_eye_space[..3])
    }
}

/// The `.rgb` of a `vec4f` field.
pub fn rgb(v: [f32; 4]) -> Vec3 {
    Vec3::new(v[0], v[1], v[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn uniform_layouts_match_wgsl() {
        // shaders/common.wgsl: three mat4x4f (64 bytes each), then f32, struct rounded to 16.
        assert_eq!(size_of::<Frame>(), 208);
        assert_eq!(offset_of!(Frame, normal_matrix), 64);
        assert_eq!(offset_of!(Frame, proj), 128);
        assert_eq!(offset_of!(Frame, thickness), 192);
        // four mat4x4f, then f32, struct rounded to 16.
        assert_eq!(size_of::<WorldFrame>(), 272);
        assert_eq!(offset_of!(WorldFrame, view), 128);
        assert_eq!(offset_of!(WorldFrame, thickness), 256);
        // seven vec4f (16 bytes each), then f32, struct rounded to 16.
        assert_eq!(size_of::<Shading>(), 128);
        assert_eq!(offset_of!(Shading, ks), 96);
        assert_eq!(offset_of!(Shading, shininess), 112);
    }

    #[test]
    fn course_default_light_is_fixed_in_world_space() {
        let scene = Scene::course_default();
        // The eye at (0, 0, 3) looks down -z with y up: the world light (3, 3, 3) is at (3, 3, 0).
        let l = scene.shading().light();
        assert!((l - Vec3::new(3.0, 3.0, 0.0)).length() < 1e-5, "{l}");
    }
}
