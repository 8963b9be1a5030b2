//! The summary of a `verify` run as data: what ran, what failed, and the diagnosis. `verify`
//! produces it; the report, the terminal table and `--json` each render it.

use std::path::PathBuf;

use serde_json::Value;

use crate::gpu::program::ShaderSet;
use crate::harness::diagnose::FileDiagnosis;

/// Which files of the shader interface a run used from the user, and which stayed built in.
#[derive(Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ShaderFiles {
    /// The user's files, as their paths were given.
    pub yours: Vec<String>,
    /// The interface's files that stayed built in, by name.
    pub built_in: Vec<String>,
    /// Files of the user's folder that were not read (they are not part of the interface).
    pub ignored: Vec<String>,
}

impl ShaderFiles {
    /// The files of `set`.
    pub fn of(set: &ShaderSet) -> ShaderFiles {
        use crate::glsl::GlslFile;
        use crate::gpu::shaders::ShaderFile;
        match set {
            ShaderSet::Wgsl(sources) => {
                let user = sources.user_files();
                ShaderFiles {
                    yours: user.iter().map(|(_, p)| p.display().to_string()).collect(),
                    built_in: ShaderFile::ALL
                        .into_iter()
                        .filter(|f| !user.iter().any(|(u, _)| u == f))
                        .map(|f| f.file_name().to_string())
                        .collect(),
                    ignored: sources
                        .ignored()
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect(),
                }
            }
            ShaderSet::Glsl(_) => ShaderFiles {
                yours: GlslFile::ALL.map(|f| f.file_name().to_string()).to_vec(),
                ..ShaderFiles::default()
            },
        }
    }

    /// One line for people: whose files were used.
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if !self.yours.is_empty() {
            parts.push(format!("yours: {}", self.yours.join(", ")));
        }
        if !self.built_in.is_empty() {
            let all = crate::gpu::shaders::ShaderFile::ALL.len();
            parts.push(if self.built_in.len() == all {
                format!("all {all} built in")
            } else {
                format!("built in: {}", self.built_in.join(", "))
            });
        }
        if !self.ignored.is_empty() {
            parts.push(format!("not read: {}", self.ignored.join(", ")));
        }
        parts.join("; ")
    }
}

/// One check's outcome.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CheckSummary {
    /// The check's name.
    pub name: String,
    /// What was checked ("samples", "pixels", "edge-quad vertices").
    pub unit: String,
    /// How many of them.
    pub checked: u64,
    /// Failing properties (0 or 1: a property stops at its first failure and shrinks it).
    pub failures: u64,
    /// Ambiguous results, accepted either way.
    pub ambiguous: u64,
    /// The failure message, if any.
    pub message: Option<String>,
    /// The failure record, if any.
    pub record: Option<PathBuf>,
    /// The failure record's contents: the file and quantity, the inputs by name, what the
    /// shader produced, the reference, the interval allowed and the distance in ULP.
    pub failure: Option<Value>,
    /// Seconds taken.
    pub seconds: f64,
}

/// The whole run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Summary {
    /// False until every check has run.
    pub complete: bool,
    /// Whether the run verified the shaders: it is complete, every check ran and passed, and
    /// every file compiled. A run in which a check did not run is never passed.
    pub passed: bool,
    /// What the run did not verify, one sentence each (a file that does not compile and the
    /// checks it stopped; a check that did not run): empty when everything was verified.
    pub unverified: Vec<String>,
    /// The adapter.
    pub adapter: Value,
    /// The seed.
    pub seed: u64,
    /// `--cases`.
    pub cases: u32,
    /// Where the shaders came from.
    pub shaders: String,
    /// Which files of the shader interface were the user's and which stayed built in.
    pub shader_files: ShaderFiles,
    /// The models.
    pub models: Vec<String>,
    /// The checks, in order.
    pub checks: Vec<CheckSummary>,
    /// The checks that have not run (yet, or at all when the run stopped).
    pub not_run: Vec<String>,
    /// What the shaders' front end accepted with a warning, one `file:line:column: warning: ...`
    /// line each.
    pub warnings: Vec<String>,
    /// Files that did not compile, and the checks each stopped (the others ran).
    pub stopped: Vec<StoppedFile>,
    /// After a failure, what the diagnosis found for each file (see [`crate::harness::diagnose`]).
    pub diagnosis: Vec<FileDiagnosis>,
}

/// A file that did not compile.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct StoppedFile {
    /// The file's name.
    pub file: String,
    /// Its error: `file:line:column: message`.
    pub error: String,
    /// The checks that did not run because of it.
    pub checks: Vec<String>,
}

/// What a run found, as a whole.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The run has not finished (or was interrupted).
    Incomplete,
    /// Every check ran and passed, and every file compiled.
    Passed,
    /// A check failed.
    Failed,
    /// No check that ran failed, but something was not verified (see [`Summary::unverified`]).
    NotVerified,
}

impl Outcome {
    /// The outcome in one word or two, as the terminal, the report and `--json` say it.
    pub fn word(self) -> &'static str {
        match self {
            Outcome::Incomplete => "incomplete",
            Outcome::Passed => "passed",
            Outcome::Failed => "failed",
            Outcome::NotVerified => "not verified",
        }
    }
}

/// A count with its unit, singular for one: `1 sample`, `3 samples`, `1 edge-quad vertex`.
pub fn counted(n: u64, unit: &str) -> String {
    if n != 1 {
        return format!("{n} {unit}");
    }
    let one = unit
        .strip_suffix("vertices")
        .map(|s| format!("{s}vertex"))
        .or_else(|| unit.strip_suffix('s').map(str::to_string))
        .unwrap_or_else(|| unit.to_string());
    format!("1 {one}")
}

/// `a`, `a and b`, `a, b and c`.
pub fn in_words(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

impl Summary {
    /// What the run found so far.
    pub fn outcome(&self) -> Outcome {
        if !self.complete {
            Outcome::Incomplete
        } else if self.any_check_failed() {
            Outcome::Failed
        } else if self.passed {
            Outcome::Passed
        } else {
            Outcome::NotVerified
        }
    }

    /// Whether a check that ran failed.
    pub fn any_check_failed(&self) -> bool {
        self.checks.iter().any(|c| c.failures > 0)
    }

    /// Sets [`Summary::passed`] and [`Summary::unverified`] from what ran, what did not and
    /// what did not compile; called before every write of the summary.
    pub fn settle(&mut self) {
        let mut unverified: Vec<String> = self
            .stopped
            .iter()
            .map(|s| {
                let what = if s.error.contains(": cannot be read: ") {
                    "cannot be read"
                } else {
                    "does not compile"
                };
                format!("{} {what}, so {} did not run", s.file, in_words(&s.checks))
            })
            .collect();
        if self.complete {
            let others: Vec<String> = self
                .not_run
                .iter()
                .filter(|n| !self.stopped.iter().any(|s| s.checks.contains(n)))
                .cloned()
                .collect();
            if !others.is_empty() {
                unverified.push(format!("{} did not run", in_words(&others)));
            }
        }
        self.passed = self.complete && !self.any_check_failed() && unverified.is_empty();
        self.unverified = unverified;
    }

    /// The summary of a run that has not started its checks: incomplete, adapter unknown.
    pub fn empty(seed: u64, cases: u32) -> Summary {
        Summary {
            complete: false,
            passed: false,
            unverified: Vec::new(),
            adapter: Value::Null,
            seed,
            cases,
            shaders: String::new(),
            shader_files: ShaderFiles::default(),
            models: Vec::new(),
            checks: Vec::new(),
            not_run: crate::checks::CASE_SCALES
                .iter()
                .map(|(n, _, _)| n.to_string())
                .collect(),
            warnings: Vec::new(),
            stopped: Vec::new(),
            diagnosis: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::counted;

    #[test]
    fn one_is_singular() {
        assert_eq!(counted(1, "samples"), "1 sample");
        assert_eq!(counted(3, "samples"), "3 samples");
        assert_eq!(counted(1, "edge-quad vertices"), "1 edge-quad vertex");
        assert_eq!(counted(0, "edge-quad vertices"), "0 edge-quad vertices");
        assert_eq!(counted(1, "frame pixels"), "1 frame pixel");
    }
}
