//! artrender: the course assignment "Art Render" on wgpu, and a harness that verifies the GPU
//! against the scalar reference in [`artrender_reference`].
//!
//! The data path reads forward: model ([`assets`]) → edge mesh ([`reference::edge_mesh`]) →
//! GPU buffers and pipelines ([`gpu`]) → frames ([`stages`]).

pub mod assets;
pub mod checks;
pub mod error;
pub mod files;
pub mod glsl;
pub mod gpu;
pub mod grade;
pub mod harness;
pub mod report;
pub mod stages;
pub mod summary;
pub mod verify;
pub mod verify_webgl;
pub mod viewer;

pub use artrender_reference as reference;
pub use error::Error;
