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
