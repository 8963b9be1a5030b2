//! What a WebGL2 term's `verify --glsl` is given, shared by the run and its checks.

use std::path::PathBuf;

use crate::glsl::terms::Term;

/// Shading cases per unit of `--cases`: the default 100 runs 2,000,000 cases, shared among the
/// files checked.
pub const CASES_PER_UNIT: usize = 20_000;

/// What to verify.
#[derive(Clone, Debug)]
pub struct WebglOptions {
    /// The folder of the term's files.
    pub dir: PathBuf,
    /// The term.
    pub term: &'static Term,
    /// `--cases`.
    pub cases: u32,
    /// The seed.
    pub seed: u64,
    /// Whether to print progress on stderr.
    pub progress: bool,
    /// The report folder: the pictures of a frame that differs go in its `failures` folder.
    pub report: PathBuf,
}
