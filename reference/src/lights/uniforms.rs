//! The uniforms the course's lighting since 2022 reads: the light arrays, the material, the
//! specular model, and their layout in `shaders/lights.wgsl`. Below the lighting itself
//! ([`super`]), so that a scene ([`crate::scene`]) can hold them without the maths.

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

/// The size of [`Lighting::words`]: `Lighting` of `shaders/lights.wgsl`, in 32-bit words.
pub const LIGHTING_WORDS: usize = 144;

impl Lighting<'_> {
    /// The uniforms in the layout of `Lighting` of `shaders/lights.wgsl`: [`MAX_LIGHTS`]
    /// lights of 16 words (position and kind, then the three intensities, each `vec3f` padded
    /// to 16 bytes), then the material with `count`, the shininess and the specular model in
    /// the padding, then the eye. Lights past `lights.len()` are zero.
    ///
    /// # Panics
    /// If there are more than [`MAX_LIGHTS`] lights.
    pub fn words(&self) -> [u32; LIGHTING_WORDS] {
        assert!(
            self.lights.len() <= MAX_LIGHTS,
            "at most {MAX_LIGHTS} lights"
        );
        let mut w = [0u32; LIGHTING_WORDS];
        let mut put3 = |at: usize, v: [f32; 3]| {
            for k in 0..3 {
                w[at + k] = v[k].to_bits();
            }
        };
        for (i, l) in self.lights.iter().enumerate() {
            put3(16 * i, l.position);
            put3(16 * i + 4, l.ambient);
            put3(16 * i + 8, l.diffuse);
            put3(16 * i + 12, l.specular);
        }
        let m = &self.material;
        put3(128, m.ambient);
        put3(132, m.diffuse);
        put3(136, m.specular);
        put3(140, self.eye_position);
        for (i, l) in self.lights.iter().enumerate() {
            w[16 * i + 3] = u32::from(l.kind == LightKind::Directional);
        }
        w[131] = self.count as u32;
        w[135] = m.shininess.to_bits();
        w[139] = u32::from(self.specular_model == SpecularModel::HalfVector);
        w
    }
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
