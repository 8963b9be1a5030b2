//! The values the reference rasterizer's parts hand each other: the target ([`Viewport`]), a
//! triangle's coverage of a sample, the outline's and a pixel's classes, and the varyings of a
//! fragment. Below the rasterizer ([`super`]) and its triangle setup, which both use them.

use crate::interval::Interval;

/// The target: its size and the GPU's sub-pixel precision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Sub-pixel precision of the rasterizer in bits (`subPixelPrecisionBits`; Vulkan requires
    /// at least 4, Mesa's llvmpipe and NVIDIA have 8). At most 16.
    pub sub_pixel_bits: u32,
}

/// How a triangle covers one pixel's sample, dEQP's coverage classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// Not covered, whatever the snapping.
    None,
    /// Within the sub-pixel uncertainty of an edge (or the triangle may not be drawn at all).
    Partial,
    /// Covered, whatever the snapping.
    Full,
}

/// Whether the outline pass shows at a pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Outline {
    /// No outline fragment can pass the depth test here.
    No,
    /// One may or may not.
    Maybe,
    /// One certainly covers the pixel and passes.
    Yes,
}

/// What a pixel shows, in classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelClass {
    /// Exactly one thing can show: a surface triangle (or one of several overlapping ones
    /// whose order the depth test may decide either way), or the outline.
    Covered,
    /// Only the background.
    NotCovered,
    /// More than one kind of thing can show: background and surface, outline and surface.
    Ambiguous,
}

/// The eye-space varyings of a fragment as intervals (world-space in the WebGL2 course's
/// scene, [`super::Rasterizer::new_world`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Varyings {
    /// The interpolated eye-space position.
    pub position_eye: [Interval; 3],
    /// The interpolated eye-space normal (not unit: interpolation shortens it).
    pub normal_eye: [Interval; 3],
}

/// The varyings at a pixel centre from the middle of every interval: the reference picture's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NominalVaryings {
    /// Eye-space position.
    pub position_eye: [f32; 3],
    /// Eye-space normal.
    pub normal_eye: [f32; 3],
}
