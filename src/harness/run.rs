//! What a property run is given and gives back: how many cases, which seed and where failures
//! go ([`PropertyConfig`]), what shades the shading cases ([`ShadingRunner`]), the ramps a
//! shading batch may use, and the failure it returns ([`PropertyFailure`]). The properties
//! ([`super::properties`]) and the streamed shading property ([`super::streamed`]) share them.

use std::path::PathBuf;

use serde_json::json;

use crate::assets::ramps::{builtin_ramp, RampRole};
use crate::glsl::kernel::GlslKernel;
use crate::gpu::Gpu;
use crate::harness::failures;
use crate::harness::kernels::Kernels;
use crate::harness::shading::{random_ramp, wgsl_function, Observed};
use crate::reference::cases::{ShadingCase, ShadingResult};
use crate::reference::ramp::Ramp;

/// How many proptest cases (each a batch) to run, and where regressions are kept.
#[derive(Clone)]
pub struct PropertyConfig {
    /// proptest cases; each is one GPU batch.
    pub cases: u32,
    /// Largest batch; batches hold between half of it and all of it.
    pub batch: usize,
    /// A committed file that keeps failing seeds found so far, or `None` (mutant tests).
    pub regressions: Option<&'static str>,
    /// A name for the failure record.
    pub name: String,
    /// A seed that makes the run reproducible; `None` draws a fresh one.
    pub seed: Option<u64>,
    /// Where failure records and images go.
    pub failures: PathBuf,
    /// Called after each passing proptest case with the number done so far.
    pub progress: Option<Progress>,
}

/// A progress callback.
pub type Progress = std::sync::Arc<dyn Fn(u32) + Send + Sync>;

impl PropertyConfig {
    /// A configuration with a fresh seed, failure records under [`failures::failures_dir`],
    /// and no progress reports.
    pub fn new(
        name: impl Into<String>,
        cases: u32,
        batch: usize,
        regressions: Option<&'static str>,
    ) -> Self {
        PropertyConfig {
            cases,
            batch,
            regressions,
            name: name.into(),
            seed: None,
            failures: failures::failures_dir(),
            progress: None,
        }
    }

    pub(crate) fn tick(&self, done: u32) {
        if let Some(p) = &self.progress {
            p(done);
        }
    }
}

impl std::fmt::Debug for PropertyConfig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PropertyConfig")
            .field("cases", &self.cases)
            .field("batch", &self.batch)
            .field("name", &self.name)
            .field("seed", &self.seed)
            .finish_non_exhaustive()
    }
}

/// A property that failed: its minimal case was written to `record`.
#[derive(Clone, Debug)]
pub struct PropertyFailure {
    /// What was wrong, in words: the file, the quantity, the inputs.
    pub message: String,
    /// The JSON record of the minimal case.
    pub record: Option<PathBuf>,
    /// How many samples (pixels, vertices) were judged: for a shading check, those before
    /// the failing one and the failing one; for a check of views, those of the views that
    /// passed (the views tried while shrinking among them).
    pub checked: u64,
}

impl std::fmt::Display for PropertyFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.record {
            Some(r) => write!(f, "{} (minimal case: {})", self.message, r.display()),
            None => write!(f, "{}", self.message),
        }
    }
}

/// The ramp pairs a shading batch may use: the built-in toon and standard pairs, a colour ramp,
/// and random ramps (so any coordinate mistake changes the colour looked up).
pub(crate) fn ramp_pair(choice: u8, seed: u64) -> (Ramp, Ramp) {
    let b = |role, name| builtin_ramp(role, name).expect("built-in ramp");
    match choice % 4 {
        0 => (b(RampRole::Diffuse, "toon"), b(RampRole::Specular, "toon")),
        1 => (
            b(RampRole::Diffuse, "standard"),
            b(RampRole::Specular, "standard"),
        ),
        2 => (
            b(RampRole::Diffuse, "coolwarm"),
            b(RampRole::Specular, "toon"),
        ),
        _ => (
            random_ramp(seed, 1 + (seed % 300) as usize),
            random_ramp(seed ^ 0x5eed, 256),
        ),
    }
}

/// What shades the cases of [`super::properties::shading_property`].
#[derive(Clone, Copy, Debug)]
pub enum ShadingRunner<'a> {
    /// artrender's `k_shading` kernel: every output observed.
    Kernel(&'a Kernels),
    /// A student's `phong.frag` and `artsy.frag` drawn as a full-screen kernel: the colours.
    Glsl(&'a GlslKernel),
}

impl<'a> From<&'a Kernels> for ShadingRunner<'a> {
    fn from(k: &'a Kernels) -> Self {
        ShadingRunner::Kernel(k)
    }
}

impl<'a> From<&'a GlslKernel> for ShadingRunner<'a> {
    fn from(k: &'a GlslKernel) -> Self {
        ShadingRunner::Glsl(k)
    }
}

impl ShadingRunner<'_> {
    /// The device the shader runs on.
    pub(crate) fn gpu(&self) -> &Gpu {
        match self {
            ShadingRunner::Kernel(k) => k.gpu(),
            ShadingRunner::Glsl(k) => k.gpu(),
        }
    }

    /// The outputs the shader writes.
    pub(crate) fn observed(&self) -> Observed {
        match self {
            ShadingRunner::Kernel(_) => Observed::All,
            ShadingRunner::Glsl(_) => Observed::Colours,
        }
    }

    /// The results of `cases`, all at once (for a failure's record and the diagnosis).
    pub fn run_shading(
        &self,
        cases: &[ShadingCase],
        d: &Ramp,
        s: &Ramp,
    ) -> crate::error::Result<Vec<ShadingResult>> {
        match self {
            ShadingRunner::Kernel(k) => k.run_shading(cases, d, s),
            ShadingRunner::Glsl(k) => k.run_shading(cases, d, s),
        }
    }

    /// A student's kernels with what GLSL leaves undefined 0.5 rather than NaN
    /// ([`crate::glsl::translate::Undefined`]); `None` for artrender's own kernel, which
    /// computes nothing undefined.
    pub fn with_undefined_half(&self) -> Option<GlslKernel> {
        match self {
            ShadingRunner::Kernel(_) => None,
            ShadingRunner::Glsl(k) => {
                Some(k.with_undefined(crate::glsl::translate::Undefined::Half))
            }
        }
    }

    /// The file that computes an output: the WGSL function's, or the course's GLSL file.
    pub(crate) fn file(&self, field: &str) -> &'static str {
        match self {
            ShadingRunner::Kernel(_) => wgsl_function(field),
            ShadingRunner::Glsl(_) => glsl_file(field),
        }
    }
}

/// The course file that computes an output of the shading check (phong.* or artsy.*).
fn glsl_file(field: &str) -> &'static str {
    if field.starts_with("artsy") {
        "artsy.frag"
    } else {
        "phong.frag"
    }
}

/// A shading result as JSON with named fields.
pub(crate) fn result_json(r: &ShadingResult) -> serde_json::Value {
    json!({
        "n_dot_l": r.n_dot_l,
        "h_dot_n": r.h_dot_n,
        "specular": r.specular,
        "diffuse_coord": r.diffuse_coord,
        "specular_coord": r.specular_coord,
        "phong": [r.phong[0], r.phong[1], r.phong[2]],
        "artsy": [r.artsy[0], r.artsy[1], r.artsy[2]],
    })
}
