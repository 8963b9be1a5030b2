//! The records the test kernels read and write. Keep in sync with `shaders/common.wgsl`
//! (`ShadingCase`, `ShadingResult`, `CounterBatch`, `OutlineResult`); a layout test checks both sides.

use crate::scene::Shading;

/// One shading sample: an interpolated fragment input with its light and material. 160 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadingCase {
    /// Eye-space position (w unused).
    pub position_eye: [f32; 4],
    /// Interpolated eye-space normal, not necessarily unit (w unused).
    pub normal_eye: [f32; 4],
    /// Light and material.
    pub shading: Shading,
}

/// `N` shading cases side by side, each number an array of lanes: component `c` of lane `l`'s
/// vector at `[c][l]` (the w components, constant, are left out). The counter generator makes
/// cases this way and the inner test reads them this way, so that neither lays them out for
/// the other; [`ShadingColumns::case`] is one lane as a [`ShadingCase`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadingColumns<const N: usize> {
    /// Eye-space positions.
    pub position_eye: [[f32; N]; 3],
    /// Interpolated eye-space normals.
    pub normal_eye: [[f32; N]; 3],
    /// Light positions in eye space.
    pub light_in_eye_space: [[f32; N]; 3],
    /// Ambient reflectances.
    pub ka: [[f32; N]; 3],
    /// Diffuse reflectances.
    pub kd: [[f32; N]; 3],
    /// Specular reflectances.
    pub ks: [[f32; N]; 3],
    /// Ambient light intensities.
    pub ia: [[f32; N]; 3],
    /// Diffuse light intensities.
    pub id: [[f32; N]; 3],
    /// Specular light intensities.
    pub is: [[f32; N]; 3],
    /// Shininesses.
    pub shininess: [f32; N],
}

impl<const N: usize> ShadingColumns<N> {
    /// The cases' numbers as columns (four lanes on x86-64 through SSE's 4 × 4 transposition,
    /// `lanes::columns`).
    #[inline(always)]
    pub fn of_cases(cases: [&ShadingCase; N]) -> Self {
        let xyz = |f: fn(&ShadingCase) -> [f32; 4]| {
            let [x, y, z, _] = crate::lanes::columns(cases.map(f));
            [x, y, z]
        };
        let mut shininess = [0.0; N];
        for (s, c) in shininess.iter_mut().zip(cases) {
            *s = c.shading.shininess;
        }
        ShadingColumns {
            position_eye: xyz(|c| c.position_eye),
            normal_eye: xyz(|c| c.normal_eye),
            light_in_eye_space: xyz(|c| c.shading.light_in_eye_space),
            ka: xyz(|c| c.shading.ka),
            kd: xyz(|c| c.shading.kd),
            ks: xyz(|c| c.shading.ks),
            ia: xyz(|c| c.shading.ia),
            id: xyz(|c| c.shading.id),
            is: xyz(|c| c.shading.is),
            shininess,
        }
    }

    /// Lane `l` as a case: positions and colours with w = 1, the normal with w = 0.
    #[inline(always)]
    pub fn case(&self, l: usize) -> ShadingCase {
        let v4 = |v: &[[f32; N]; 3], w: f32| [v[0][l], v[1][l], v[2][l], w];
        ShadingCase {
            position_eye: v4(&self.position_eye, 1.0),
            normal_eye: v4(&self.normal_eye, 0.0),
            shading: Shading {
                light_in_eye_space: v4(&self.light_in_eye_space, 1.0),
                ka: v4(&self.ka, 1.0),
                kd: v4(&self.kd, 1.0),
                ks: v4(&self.ks, 1.0),
                ia: v4(&self.ia, 1.0),
                id: v4(&self.id, 1.0),
                is: v4(&self.is, 1.0),
                shininess: self.shininess[l],
                _pad: [0.0; 3],
            },
        }
    }

    /// The `M` lanes from lane `first` on.
    #[inline(always)]
    pub fn lanes<const M: usize>(&self, first: usize) -> ShadingColumns<M> {
        let part = |v: &[f32; N]| -> [f32; M] {
            let mut out = [0.0; M];
            out.copy_from_slice(&v[first..first + M]);
            out
        };
        let xyz = |v: &[[f32; N]; 3]| [part(&v[0]), part(&v[1]), part(&v[2])];
        ShadingColumns {
            position_eye: xyz(&self.position_eye),
            normal_eye: xyz(&self.normal_eye),
            light_in_eye_space: xyz(&self.light_in_eye_space),
            ka: xyz(&self.ka),
            kd: xyz(&self.kd),
            ks: xyz(&self.ks),
            ia: xyz(&self.ia),
            id: xyz(&self.id),
            is: xyz(&self.is),
            shininess: part(&self.shininess),
        }
    }
}

/// Every intermediate the shading functions produce for one sample. 64 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadingResult {
    /// `lighting_terms(..).n_dot_l`.
    pub n_dot_l: f32,
    /// `lighting_terms(..).h_dot_n`.
    pub h_dot_n: f32,
    /// `specular_intensity(h_dot_n, s)`.
    pub specular: f32,
    /// `diffuse_ramp_coord(n_dot_l)`.
    pub diffuse_coord: f32,
    /// `specular_ramp_coord(h_dot_n, s)`.
    pub specular_coord: f32,
    /// Padding: WGSL aligns the following `vec4f` to 16 bytes.
    pub _pad: [f32; 3],
    /// `blinn_phong(..)`, w = 1.
    pub phong: [f32; 4],
    /// `artsy(..)`, w = 1.
    pub artsy: [f32; 4],
}

/// A batch of cases the GPU makes itself (`crate::counter`): cases `first .. first + count`
/// of the stream `key`. 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct CounterBatch {
    /// The stream's key ([`crate::counter::key_of`]).
    pub key: [u32; 2],
    /// The first case's index.
    pub first: u32,
    /// How many cases.
    pub count: u32,
}

/// What the outline vertex stage decided for one edge-quad vertex. 32 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct OutlineResult {
    /// Clip-space position.
    pub clip: [f32; 4],
    /// Object-space position after displacement.
    pub displaced: [f32; 3],
    /// 1 on the silhouette, 0 elsewhere.
    pub silhouette: u32,
}

/// The byte pattern output buffers are filled with before a kernel runs: all bits set, a NaN
/// in every float and `u32::MAX` in every integer, so an unwritten result can never pass.
pub const SENTINEL_WORD: u32 = u32::MAX;

#[cfg(test)]
mod tests {
    use super::*;
    use std::mem::{offset_of, size_of};

    #[test]
    fn layouts_match_wgsl() {
        assert_eq!(size_of::<ShadingCase>(), 160);
        assert_eq!(offset_of!(ShadingCase, shading), 32);
        assert_eq!(size_of::<ShadingResult>(), 64);
        assert_eq!(offset_of!(ShadingResult, phong), 32);
        assert_eq!(offset_of!(ShadingResult, artsy), 48);
        assert_eq!(size_of::<OutlineResult>(), 32);
        assert_eq!(size_of::<CounterBatch>(), 16);
        assert_eq!(offset_of!(CounterBatch, first), 8);
        assert_eq!(offset_of!(OutlineResult, displaced), 16);
        assert_eq!(offset_of!(OutlineResult, silhouette), 28);
    }
}
