//! The library's error type and the exit codes the command line maps it to.

use std::path::PathBuf;

/// Everything that can go wrong outside a verification check itself.
///
/// Each variant's message is one line that says what is wrong and where.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An option's value is out of its range.
    #[error("{0}")]
    Usage(String),
    /// A file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// A model file is not a valid OBJ mesh.
    #[error("{path}: malformed OBJ: {reason}")]
    Obj {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line number where it is known.
        reason: String,
    },
    /// A ramp file is not a readable image.
    #[error("{path}: unreadable ramp image: {reason}")]
    Ramp {
        /// The file.
        path: PathBuf,
        /// What the decoder said.
        reason: String,
    },
    /// A normal map or surface texture file is not a readable image.
    #[error("{path}: unreadable {role} image: {reason}")]
    Map {
        /// The file.
        path: PathBuf,
        /// `normal map` or `texture`.
        role: &'static str,
        /// What the decoder said.
        reason: String,
    },
    /// A model name is neither built in nor a path to a file.
    #[error("unknown model '{name}': not a built-in model ({known}) and no such file")]
    UnknownModel {
        /// The name given.
        name: String,
        /// The built-in names, comma separated.
        known: String,
    },
    /// A ramp name is neither a built-in ramp of its role nor a path to a file.
    #[error("unknown {role} ramp '{name}': not a built-in {role} ramp ({known}) and no such file")]
    UnknownRamp {
        /// The name given.
        name: String,
        /// `diffuse` or `specular`.
        role: &'static str,
        /// The role's built-in names, comma separated, and a note where the name is one of the
        /// other role's.
        known: String,
    },
    /// No GPU adapter, hardware or software, could be found.
    #[error("no GPU adapter found{detail}: install a software one, e.g. `apt-get install mesa-vulkan-drivers` (lavapipe, Vulkan) or `libegl-mesa0` (llvmpipe, GL)")]
    NoAdapter {
        /// Which backend was asked for, if one was.
        detail: String,
    },
    /// The adapter refused to create a device.
    #[error("GPU device request failed on {adapter}: {reason}")]
    Device {
        /// The adapter's name and backend.
        adapter: String,
        /// wgpu's reason.
        reason: String,
    },
    /// A shader failed to compile or validate, or lacks what the interface needs.
    #[error("{location}: {message}")]
    Shader {
        /// Where: `file:line:column` in the user's (or the built-in) file, or the module name.
        location: String,
        /// The compiler's message.
        message: String,
    },
    /// The GPU did not finish one step of work within the time limit: a shader whose loop runs
    /// too long. The sentence names the files and the check where that is known.
    #[error("{0}")]
    TooSlow(String),
    /// A GPU operation failed (validation, out of memory, device lost, readback).
    #[error("GPU error: {0}")]
    Gpu(String),
}

impl Error {
    /// The process exit code for this error: always 2 (usage, input or environment error).
    ///
    /// Exit code 1 is reserved for a verification that ran and found a mismatch.
    pub fn exit_code(&self) -> i32 {
        2
    }
}

/// The result type of the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;
