//! Toon ramps: the lookup coordinates, the sampler's linear filtering, and the artsy colour.
//! Mirrors `shaders/ramp.wgsl`.
//!
//! A ramp is one row of texels (artrender reads the top row of a ramp image and uploads it as a
//! W × 1 texture, so the vertical coordinate never matters). The GPU samples it with
//! clamp-to-edge addressing and linear filtering between texel centres, as the course did.

use glam::Vec3;

use crate::blinn_phong::{specular_intensity, LightingTerms};
use crate::scene::{rgb, Shading};

/// One row of RGBA8 texels, read as unorm values (texel / 255), no sRGB decoding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ramp {
    /// The texels, left to right. Never empty.
    pub texels: Vec<[u8; 4]>,
}

impl Ramp {
    /// A ramp from its texels.
    ///
    /// # Panics
    /// If `texels` is empty.
    pub fn new(texels: Vec<[u8; 4]>) -> Self {
        assert!(!texels.is_empty(), "a ramp needs at least one texel");
        Ramp { texels }
    }

    /// A grey ramp from one value per texel.
    pub fn grey(values: impl IntoIterator<Item = u8>) -> Self {
        Ramp::new(values.into_iter().map(|v| [v, v, v, 255]).collect())
    }

    /// The number of texels.
    #[inline]
    pub fn width(&self) -> usize {
        self.texels.len()
    }

    /// The bytes of texel `i` (clamped to the edges).
    #[inline]
    pub fn bytes(&self, i: i64) -> [u8; 4] {
        self.texels[i.clamp(0, self.texels.len() as i64 - 1) as usize]
    }

    /// Texel `i` clamped to the edge, as unorm RGB.
    pub fn texel(&self, i: i64) -> Vec3 {
        let i = i.clamp(0, self.texels.len() as i64 - 1) as usize;
        let [r, g, b, _] = self.texels[i];
        Vec3::new(r as f32, g as f32, b as f32) / 255.0
    }
}

/// The diffuse ramp coordinate: n·l = −1 reads the left edge, 1 the right edge.
pub fn diffuse_ramp_coord(n_dot_l: f32) -> f32 {
    0.5 * n_dot_l + 0.5
}

/// The specular ramp coordinate: the specular intensity itself, not rescaled (the handout:
/// h·n is clamped to positive values before the exponent anyway).
pub fn specular_ramp_coord(h_dot_n: f32, s: f32) -> f32 {
    specular_intensity(h_dot_n, s)
}

/// The filter position of coordinate `u` on a ramp of `width` texels: the left texel index and
/// the weight of the right one. Texel i's centre is at u = (i + 0.5) / width.
pub fn filter_position(u: f32, width: usize) -> (i64, f32) {
    let x = u * width as f32 - 0.5;
    let left = x.floor();
    (left as i64, x - left)
}

/// A linearly filtered, clamp-to-edge lookup at `u`, exactly (without the GPU's sub-texel
/// rounding of the weight, which the harness bounds separately).
pub fn sample_ramp(ramp: &Ramp, u: f32) -> Vec3 {
    let (left, w) = filter_position(u, ramp.width());
    ramp.texel(left) * (1.0 - w) + ramp.texel(left + 1) * w
}

/// The artsy colour: ka·Ia + kd·Id·ramp_d(u_d) + ks·Is·ramp_s(u_s).
pub fn artsy(t: LightingTerms, m: &Shading, diffuse_ramp: &Ramp, specular_ramp: &Ramp) -> Vec3 {
    let d = sample_ramp(diffuse_ramp, diffuse_ramp_coord(t.n_dot_l));
    let s = sample_ramp(specular_ramp, specular_ramp_coord(t.h_dot_n, m.shininess));
    rgb(m.ka) * rgb(m.ia) + rgb(m.kd) * rgb(m.id) * d + rgb(m.ks) * rgb(m.is) * s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texel_centres_return_texels_and_edges_clamp() {
        let r = Ramp::grey([0, 100, 200, 255]);
        for i in 0..4 {
            let u = (i as f32 + 0.5) / 4.0;
            assert_eq!(sample_ramp(&r, u), r.texel(i));
        }
        assert_eq!(sample_ramp(&r, -3.0), r.texel(0));
        assert_eq!(sample_ramp(&r, 0.0), r.texel(0));
        assert_eq!(sample_ramp(&r, 1.0), r.texel(3));
        assert_eq!(sample_ramp(&r, 7.0), r.texel(3));
    }

    #[test]
    fn halfway_between_centres_is_the_mean() {
        let r = Ramp::grey([0, 200]);
        assert!((sample_ramp(&r, 0.5).x - 100.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn one_texel_ramp_is_constant() {
        let r = Ramp::grey([77]);
        assert_eq!(sample_ramp(&r, 0.0), sample_ramp(&r, 0.93));
    }
}
