//! One submission verified in a child process of its own (this same binary's `verify --glsl
//! --json`), in its own process group, killed whole when it runs past the timeout; its output is
//! captured, and what it printed (or the signal that ended it) becomes the row's verdicts.

use std::io::Read;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use super::row::{files_of, CheckOutcome, FileVerdict, Row, CHECKS};

/// What one child is asked to do.
#[derive(Clone, Debug)]
pub struct ChildJob {
    /// The folder holding the six files.
    pub shaders: PathBuf,
    /// The submission's report folder.
    pub report: PathBuf,
    /// The seed.
    pub seed: u64,
    /// `--cases`.
    pub cases: u32,
    /// `--dialect`.
    pub dialect: Option<String>,
    /// `--course`: the WebGL2 term the files were found to be (or given).
    pub course: Option<String>,
    /// `--backend`.
    pub backend: String,
    /// The wall-clock limit.
    pub timeout: Duration,
    /// `LP_NUM_THREADS` for lavapipe in the child, where set.
    pub lavapipe_threads: Option<usize>,
}

/// What became of a child.
#[derive(Debug)]
pub enum ChildEnd {
    /// It exited with this code; its output.
    Exited(i32, String, String),
    /// It was killed by this signal.
    Signal(i32, String),
    /// It ran past the timeout and was killed.
    TimedOut,
    /// It could not be started.
    NotStarted(String),
}

/// Runs the child and waits for it, at most `job.timeout`.
pub fn run(job: &ChildJob) -> ChildEnd {
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => return ChildEnd::NotStarted(format!("cannot find artrender's own binary: {e}")),
    };
    let mut cmd = Command::new(exe);
    cmd.arg("verify")
        .arg("--glsl")
        .arg(&job.shaders)
        .arg("--json")
        .args(["--seed", &job.seed.to_string()])
        .args(["--cases", &job.cases.to_string()])
        .arg("--report")
        .arg(&job.report)
        .args(["--backend", &job.backend]);
    match (&job.course, &job.dialect) {
        (Some(c), _) => {
            cmd.args(["--course", c]);
        }
        (None, Some(d)) => {
            cmd.args(["--dialect", d]);
        }
        (None, None) => {}
    }
    if let Some(n) = job.lavapipe_threads {
        if std::env::var_os("LP_NUM_THREADS").is_none() {
            cmd.env("LP_NUM_THREADS", n.to_string());
        }
    }
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0);
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => return ChildEnd::NotStarted(format!("cannot start artrender verify: {e}")),
    };
    let drain = |pipe: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut text = Vec::new();
            if let Some(mut p) = pipe {
                let _ = p.read_to_end(&mut text);
            }
            String::from_utf8_lossy(&text).into_owned()
        })
    };
    let out = drain(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let err = drain(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if start.elapsed() >= job.timeout => break None,
            Ok(None) => std::thread::sleep(Duration::from_millis(25)),
            Err(e) => {
                return ChildEnd::NotStarted(format!("cannot wait for artrender verify: {e}"))
            }
        }
    };
    let Some(status) = status else {
        // The whole group: the child and anything it started (the child leads the group).
        let group = rustix::process::Pid::from_child(&child);
        if rustix::process::kill_process_group(group, rustix::process::Signal::KILL).is_err() {
            let _ = child.kill();
        }
        let _ = child.wait();
        let _ = (out.join(), err.join());
        return ChildEnd::TimedOut;
    };
    let stdout = out.join().unwrap_or_default();
    let stderr = err.join().unwrap_or_default();
    match (status.code(), status.signal()) {
        (Some(code), _) => ChildEnd::Exited(code, stdout, stderr),
        (None, Some(sig)) => ChildEnd::Signal(sig, stderr),
        (None, None) => ChildEnd::Exited(-1, stdout, stderr),
    }
}

/// A signal's name and what it means.
pub fn signal_name(sig: i32) -> String {
    let (name, words) = match sig {
        libc::SIGSEGV => ("SIGSEGV", "segmentation fault"),
        libc::SIGABRT => ("SIGABRT", "aborted"),
        libc::SIGBUS => ("SIGBUS", "bus error"),
        libc::SIGILL => ("SIGILL", "illegal instruction"),
        libc::SIGFPE => ("SIGFPE", "arithmetic exception"),
        libc::SIGKILL => ("SIGKILL", "killed"),
        libc::SIGTERM => ("SIGTERM", "terminated"),
        _ => return format!("signal {sig}"),
    };
    format!("{words}, {name}")
}

/// The error lines a child printed (`artrender: ...`), the folder of the files left out.
fn error_lines(stderr: &str, shaders: &Path) -> Vec<String> {
    let prefix = format!("{}/", shaders.display());
    stderr
        .lines()
        .filter_map(|l| l.strip_prefix("artrender: "))
        .map(|l| l.replace(&prefix, ""))
        .collect()
}

/// Fills `row` from how the child ended.
pub fn fill_row(row: &mut Row, end: ChildEnd, job: &ChildJob) {
    let secs = job.timeout.as_secs();
    match end {
        ChildEnd::TimedOut => not_graded(row, "timed out", format!("timed out after {secs} s")),
        ChildEnd::Signal(sig, stderr) => {
            let last = last_lines(&stderr);
            not_graded(
                row,
                "crashed",
                format!(
                    "the GPU driver crashed ({}){}",
                    signal_name(sig),
                    if last.is_empty() {
                        String::new()
                    } else {
                        format!(": {last}")
                    }
                ),
            )
        }
        ChildEnd::NotStarted(why) => not_graded(row, "error", why),
        ChildEnd::Exited(code, stdout, stderr) => {
            let summary: Option<Value> = serde_json::from_str(stdout.trim())
                .ok()
                .filter(|v: &Value| v.get("checks").is_some());
            match summary {
                Some(s) => from_summary(row, &s, &job.shaders),
                None if code == 2 => from_errors(row, &error_lines(&stderr, &job.shaders), &stderr),
                None => not_graded(
                    row,
                    "error",
                    format!(
                        "artrender verify stopped with exit code {code}: {}",
                        last_lines(&stderr)
                    ),
                ),
            }
        }
    }
}

/// The last two non-empty lines of `text`, joined.
fn last_lines(text: &str) -> String {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    lines[lines.len().saturating_sub(2)..].join(" / ")
}

fn not_graded(row: &mut Row, status: &str, problem: String) {
    let mut fresh = Row::not_graded(&row.name, &row.entry, status, problem);
    fresh.found = row.found.take();
    fresh.report = row.report.take();
    fresh.hash = std::mem::take(&mut row.hash);
    *row = fresh;
}

/// A child that printed no summary but exited 2: where its error lines name the row's files,
/// those do not compile and the rest could not be judged; otherwise its first error is the row.
fn from_errors(row: &mut Row, errors: &[String], stderr: &str) {
    let files = files_of(row.term());
    let broken: Vec<(&str, &String)> = errors
        .iter()
        .filter_map(|e| {
            files
                .iter()
                .find(|f| e.starts_with(&format!("{f}:")))
                .map(|f| (*f, e))
        })
        .collect();
    if broken.is_empty() {
        let first = errors
            .first()
            .cloned()
            .unwrap_or_else(|| last_lines(stderr));
        return not_graded(row, "error", first);
    }
    let names: Vec<&str> = broken.iter().map(|(f, _)| *f).collect();
    row.status = "graded".into();
    row.problem = None;
    row.passed = false;
    row.checks = Vec::new();
    row.files = files
        .iter()
        .map(|f| match broken.iter().find(|(b, _)| b == f) {
            Some((_, e)) => FileVerdict {
                file: f.to_string(),
                verdict: "does not compile".into(),
                sentence: e.to_string(),
                slips: Vec::new(),
                terms: Vec::new(),
            },
            None => FileVerdict {
                file: f.to_string(),
                verdict: "unjudged".into(),
                sentence: format!(
                    "{f} was not judged: no check could run while {} {} not compile",
                    names.join(", "),
                    if names.len() == 1 { "does" } else { "do" }
                ),
                slips: Vec::new(),
                terms: Vec::new(),
            },
        })
        .collect();
}

/// The row from a child's JSON summary.
fn from_summary(row: &mut Row, s: &Value, shaders: &Path) {
    let strip = |t: &str| t.replace(&format!("{}/", shaders.display()), "");
    let strings = |v: &Value| -> Vec<String> {
        v.as_array()
            .map(|a| a.iter().filter_map(|x| x.as_str()).map(&strip).collect())
            .unwrap_or_default()
    };
    row.status = "graded".into();
    row.problem = None;
    let checks: Vec<CheckOutcome> = s["checks"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|c| CheckOutcome {
                    name: c["name"].as_str().unwrap_or("").to_string(),
                    passed: c["failures"].as_u64() == Some(0),
                    message: c["message"].as_str().map(&strip),
                })
                .collect()
        })
        .unwrap_or_default();
    let stopped: Vec<(String, String)> = s["stopped"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| {
                    (
                        x["file"].as_str().unwrap_or("").to_string(),
                        strip(x["error"].as_str().unwrap_or("")),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let diagnosis = s["diagnosis"].as_array().cloned().unwrap_or_default();
    let passed = s["passed"].as_bool() == Some(true) && stopped.is_empty();
    let frames_passed = checks.iter().any(|c| c.name == "frames" && c.passed);
    let term = row.term();
    // A WebGL2 term's run passes every check it has, though the term's outline and normal
    // mapping are not checked (the summary's `passed` is then false).
    let checked = term.map(crate::verify_webgl::checked_files);
    row.passed = match &checked {
        None => passed && checks.len() == CHECKS.len(),
        Some(_) => {
            stopped.is_empty()
                && !checks.is_empty()
                && checks.iter().all(|c| c.passed)
                && s["not_run"].as_array().is_some_and(|a| a.is_empty())
        }
    };
    let row_passed = row.passed;
    row.files = files_of(term)
        .iter()
        .map(|f| {
            let file = f.to_string();
            if checked.as_ref().is_some_and(|c| !c.contains(f)) {
                return FileVerdict {
                    file,
                    verdict: "not checked".into(),
                    sentence: format!(
                        "{f}: not checked: {}",
                        crate::verify_webgl::not_checked_because(&[f.to_string()])
                    ),
                    slips: Vec::new(),
                    terms: Vec::new(),
                };
            }
            if let Some((_, e)) = stopped.iter().find(|(sf, _)| sf == f) {
                // A file that is not there was not written: unjudged, and no rubric item
                // counts it as modified (one that does not compile was written).
                let missing = e.contains(": cannot be read: ");
                return FileVerdict {
                    file,
                    verdict: if missing {
                        "unjudged"
                    } else {
                        "does not compile"
                    }
                    .into(),
                    sentence: if missing && e.contains("No such file") {
                        format!("{f}: not in the submission's folder, so not judged")
                    } else {
                        e.clone()
                    },
                    slips: Vec::new(),
                    terms: Vec::new(),
                };
            }
            if let Some(d) = diagnosis.iter().find(|d| d["file"] == *f) {
                return FileVerdict {
                    file,
                    verdict: d["verdict"].as_str().unwrap_or("unjudged").to_string(),
                    sentence: strip(d["sentence"].as_str().unwrap_or("")),
                    slips: strings(&d["slips"]),
                    terms: strings(&d["terms"]),
                };
            }
            // No diagnosis of the file: a passing run diagnoses nothing; a run whose
            // diagnosis could not draw outline.frag judges it by the whole frames.
            let (verdict, sentence) = if row_passed || (*f == "outline.frag" && frames_passed) {
                ("pass", format!("{f}: right on every check"))
            } else if *f == "outline.frag" {
                (
                    "unjudged",
                    format!("{f} is not judged until the whole frames pass"),
                )
            } else {
                ("unjudged", format!("{f} was not judged"))
            };
            FileVerdict {
                file,
                verdict: verdict.into(),
                sentence,
                slips: Vec::new(),
                terms: Vec::new(),
            }
        })
        .collect();
    row.checks = checks;
    row.warnings = strings(&s["warnings"]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn job() -> ChildJob {
        ChildJob {
            shaders: PathBuf::from("/class/alice/shaders"),
            report: PathBuf::from("/grades/reports/alice"),
            seed: 1,
            cases: 10,
            dialect: None,
            course: None,
            backend: "auto".into(),
            timeout: Duration::from_secs(120),
            lavapipe_threads: None,
        }
    }

    fn row() -> Row {
        let mut r = Row::not_graded("alice", "alice", "graded", String::new());
        r.hash = "h".into();
        r.found = Some("shaders".into());
        r
    }

    #[test]
    fn a_signal_is_a_driver_crash_named_by_its_signal() {
        let mut r = row();
        fill_row(
            &mut r,
            ChildEnd::Signal(libc::SIGSEGV, String::new()),
            &job(),
        );
        assert_eq!(r.status, "crashed");
        assert_eq!(
            r.problem.as_deref(),
            Some("the GPU driver crashed (segmentation fault, SIGSEGV)")
        );
        assert_eq!(
            (r.hash.as_str(), r.found.as_deref()),
            ("h", Some("shaders"))
        );
        let mut r = row();
        fill_row(
            &mut r,
            ChildEnd::Signal(libc::SIGABRT, "free(): invalid pointer\n".into()),
            &job(),
        );
        assert_eq!(
            r.problem.as_deref(),
            Some("the GPU driver crashed (aborted, SIGABRT): free(): invalid pointer")
        );
        let mut r = row();
        fill_row(&mut r, ChildEnd::TimedOut, &job());
        assert_eq!(
            (r.status.as_str(), r.problem.as_deref()),
            ("timed out", Some("timed out after 120 s"))
        );
    }

    #[test]
    fn errors_without_a_summary_give_each_file_its_line() {
        let stderr =
            "artrender: /class/alice/shaders/phong.frag:18:14: Unknown function 'normalise'\n\
                      artrender: /class/alice/shaders/outline.vert:3:1: expected `;`\n";
        let mut r = row();
        fill_row(
            &mut r,
            ChildEnd::Exited(2, String::new(), stderr.into()),
            &job(),
        );
        assert_eq!(r.status, "graded");
        assert_eq!(r.verdict("phong.frag"), "does not compile");
        assert_eq!(r.verdict("outline.vert"), "does not compile");
        assert_eq!(r.verdict("artsy.frag"), "unjudged");
        assert_eq!(
            r.files[1].sentence,
            "phong.frag:18:14: Unknown function 'normalise'"
        );
        let mut r = row();
        let other = "artrender: no GPU adapter found for Vulkan: install a software one\n";
        fill_row(
            &mut r,
            ChildEnd::Exited(2, String::new(), other.into()),
            &job(),
        );
        assert_eq!(r.status, "error");
        assert_eq!(
            r.problem.as_deref(),
            Some("no GPU adapter found for Vulkan: install a software one")
        );
    }
}
