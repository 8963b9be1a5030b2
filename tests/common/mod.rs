//! Shared test support: run a check on every adapter of a backend.
//!
//! `gpu_test!(name, check)` makes `name::vulkan` and `name::gl`, each running `check` once per
//! adapter of that backend. A backend listed in `ARTRENDER_TEST_BACKENDS` (default
//! `vulkan,gl`) that has no adapter fails the test: no adapter is a failure, never a skip. On a
//! machine that lacks one backend on purpose (the H100 host has no usable GL), set the variable.

#![allow(dead_code, unreachable_pub)]

pub mod class;
pub mod cli;
pub mod variants;

use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::{adapters, BackendChoice, Gpu};

/// Whether the backend must have at least one adapter here.
pub fn required(backend: BackendChoice) -> bool {
    let list = std::env::var("ARTRENDER_TEST_BACKENDS").unwrap_or_else(|_| "vulkan,gl".into());
    let name = match backend {
        BackendChoice::Vulkan => "vulkan",
        BackendChoice::Gl => "gl",
        BackendChoice::Auto => return true,
    };
    list.split(',').any(|b| b.trim() == name)
}

/// A device on every adapter of the backend.
pub fn gpus(backend: BackendChoice) -> Vec<Gpu> {
    let found = adapters(backend);
    if found.is_empty() {
        assert!(
            !required(backend),
            "no {backend:?} adapter found: install mesa-vulkan-drivers (lavapipe) and libegl-mesa0 (llvmpipe), \
             or leave the backend out of ARTRENDER_TEST_BACKENDS"
        );
        eprintln!("note: no {backend:?} adapter, and ARTRENDER_TEST_BACKENDS does not require one");
    }
    // An adapter whose device cannot be made (an NVIDIA host's EGL offers GL 3.3, which wgpu
    // refuses) fails a required backend and is passed over, with a note, otherwise.
    found
        .into_iter()
        .filter_map(|a| match Gpu::from_adapter(a) {
            Ok(gpu) => Some(gpu),
            Err(e) if !required(backend) => {
                eprintln!("note: {e}; ARTRENDER_TEST_BACKENDS does not require {backend:?}");
                None
            }
            Err(e) => panic!("{e}"),
        })
        .collect()
}

/// Runs `check` on every adapter of `backend`, naming the adapter when it fails.
pub fn for_each_gpu(backend: BackendChoice, check: impl Fn(&Gpu)) {
    for gpu in gpus(backend) {
        eprintln!("adapter: {}", gpu.describe());
        check(&gpu);
    }
}

/// The built-in sources with `from` replaced by `to` in `file`; the replacement must happen.
pub fn mutant(file: ShaderFile, from: &str, to: &str) -> ShaderSources {
    let src = file.builtin();
    assert!(
        src.contains(from),
        "{} no longer contains {from:?}: update the mutant",
        file.file_name()
    );
    ShaderSources::builtin().with(file, src.replace(from, to))
}

/// Defines `$name::vulkan` and `$name::gl`, each running `$check(&Gpu)` on that backend.
#[macro_export]
macro_rules! gpu_test {
    ($name:ident, $check:expr) => {
        mod $name {
            #[test]
            fn vulkan() {
                $crate::common::for_each_gpu(artrender::gpu::BackendChoice::Vulkan, $check);
            }
            #[test]
            fn gl() {
                $crate::common::for_each_gpu(artrender::gpu::BackendChoice::Gl, $check);
            }
        }
    };
}

/// Defines `$name::vulkan` and `$name::gl`, each running `$check(backend)` with that backend's
/// name for `--backend` where `ARTRENDER_TEST_BACKENDS` requires it: a command-line test's runs
/// on the two adapters are two tests, which the harness runs side by side.
#[macro_export]
macro_rules! cli_test {
    ($name:ident, $check:expr) => {
        mod $name {
            #[test]
            fn vulkan() {
                if $crate::common::required(artrender::gpu::BackendChoice::Vulkan) {
                    ($check)("vulkan");
                }
            }
            #[test]
            fn gl() {
                if $crate::common::required(artrender::gpu::BackendChoice::Gl) {
                    ($check)("gl");
                }
            }
        }
    };
}
