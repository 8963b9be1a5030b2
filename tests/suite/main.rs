//! The integration tests, one test binary: each file of this folder is a module, and a test is
//! named by its file and function (`verify::a_misnamed_shader_file_is_an_error`). One binary
//! links wgpu, naga and egui once instead of once a file, and its tests run side by side, so
//! the cores stay busy while another test waits on its child process.
//!
//! `cargo test --release --test suite verify::` runs one file's tests. A new file of tests
//! becomes a module here (`mod NAME;`), not a binary of its own.

#[path = "../common/mod.rs"]
mod common;
#[path = "../glsl_fixtures/mod.rs"]
mod glsl_fixtures;
#[path = "../webgl_fixtures/mod.rs"]
mod webgl_fixtures;

mod bad_input;
mod cli;
mod counter;
mod diagnosis;
mod edge_filter;
mod faults;
mod frames;
mod fuzz;
mod glsl;
mod glsl_folders;
mod glsl_gl;
mod grade;
mod grade_webgl;
mod harness;
mod inflated_frames;
mod inputs;
mod layers;
mod lights;
mod mutants;
mod normal_mapped;
mod ramp;
mod report_browser;
mod stages;
mod term_frames;
mod trust;
mod user_input;
mod verify;
mod viewer;
mod webgl;
mod webgl_compilers;
mod webgl_normal;
mod webgl_outline;
