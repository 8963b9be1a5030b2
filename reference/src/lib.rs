//! Scalar CPU reference of artrender's maths.
//!
//! Every module mirrors one WGSL file in `shaders/` under the same name, function by function,
//! so a line of the reference can be read against the line of the shader it checks:
//!
//! | module | shader | concept |
//! |---|---|---|
//! | [`blinn_phong`] | `shaders/blinn_phong.wgsl` | per-pixel Blinn-Phong with the half vector |
//! | [`ramp`] | `shaders/ramp.wgsl` | toon ramp coordinates, filtered lookup, the artsy colour |
//! | [`lights`], [`lights_bounds`] | (the course's `phong.frag`, `toon.frag` since 2022) | world-space Phong and toon with several point and directional lights |
//! | [`silhouette`] | `shaders/silhouette.wgsl` | Card & Mitchell silhouette test and displacement |
//! | [`inflate`], [`inflate_bounds`] | (the course's `outline.vert` since Fall 2022) | the outline inflated in view space |
//! | [`normal_map`], [`normal_map_bounds`] | (the course's `normal.vert` since Fall 2022) | the TBN matrix and tangent space |
//! | [`camera`] | (uniforms) | look-at, perspective, normal matrix, orbit |
//! | [`mesh`], [`edge_mesh`] | (vertex buffers) | triangle meshes and their edge quads |
//! | [`counter`] | `shaders/counter.wgsl` | shading cases made from a key and an index |
//!
//! The crate has no GPU dependency: it is the side of the comparison that is trusted.

pub mod ball;
pub mod ball4;
pub mod blinn_phong;
pub mod bounds;
pub mod camera;
pub mod cases;
pub mod counter;
pub mod edge_mesh;
pub mod filter;
pub mod inflate;
pub mod inflate_bounds;
pub mod interval;
mod lanes;
pub mod lights;
pub mod lights_bounds;
pub mod mesh;
pub mod normal_map;
pub mod normal_map_bounds;
pub mod ramp;
pub mod raster;
pub mod scene;
pub mod silhouette;
pub mod slips;
pub mod trackball;
