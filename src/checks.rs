//! The checks `verify` runs, in order, and how `--cases N` scales each: below the run
//! ([`crate::verify`]) and its summary ([`crate::summary`]), which both name them.

/// How `--cases N` scales each check: (check, proptest cases per N, batch size).
/// `frames` draws N / 10 (at least 1) random views per model, each rendered at every stage.
pub const CASE_SCALES: [(&str, u32, usize); 4] = [
    ("shading-kernel", 1, SHADING_BATCH),
    ("fragments", 1, 0),
    ("edges", 10, 0),
    ("frames", 1, 0),
];

/// Samples a batch of the shading check holds on artrender's kernel, which makes its cases
/// itself (100 batches, 10 million samples, at the default scale).
pub const SHADING_BATCH: usize = 100_000;

/// Samples a batch of the shading check holds on a student's fragment shaders, whose cases
/// are made on the CPU and uploaded (100 batches, 2 million samples, at the default scale).
pub const GLSL_SHADING_BATCH: usize = 20_000;
