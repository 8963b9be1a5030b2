//! One submission's row of the class report: the files it is judged on (the C++ course's six,
//! or those a WebGL2 term's students write) and the checks, each file's verdict, each check's
//! outcome and each rubric item's score. The rubric scores a row; the class report writes the
//! rows.

use serde::{Deserialize, Serialize};

use crate::glsl::terms::Term;

/// The six files, in the course's order.
pub const FILES: [&str; 6] = [
    "phong.vert",
    "phong.frag",
    "artsy.vert",
    "artsy.frag",
    "outline.vert",
    "outline.frag",
];

/// The verdicts a file can have: `not checked` is a file of a WebGL2 term that `verify` does
/// not check yet (its outline and normal mapping), whose rubric rows are left to the grader.
pub const VERDICTS: [&str; 6] = [
    "pass",
    "fail",
    "starter",
    "unjudged",
    "does not compile",
    "not checked",
];

/// The checks of `verify`.
pub const CHECKS: [&str; 4] = ["shading-kernel", "fragments", "edges", "frames"];

/// The outcome of one item for one submission.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ItemScore {
    /// The item's name.
    pub name: String,
    /// The points awarded: all of the item's or none.
    pub awarded: u32,
    /// The item's points.
    pub points: u32,
    /// Where not awarded: why, in the diagnosis's words.
    pub reason: Option<String>,
    /// Whether the item is about a file `verify` does not check: not awarded, for the grader
    /// to score by hand.
    #[serde(default)]
    pub left_to_grader: bool,
}

/// One file's verdict in a row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FileVerdict {
    /// `phong.frag`, ...
    pub file: String,
    /// pass, fail, starter, unjudged or does not compile.
    pub verdict: String,
    /// The diagnosis's sentence for the file (its compile error where it does not compile).
    pub sentence: String,
    /// The slips the diagnosis named.
    #[serde(default)]
    pub slips: Vec<String>,
    /// The diagnosis's term lines.
    #[serde(default)]
    pub terms: Vec<String>,
}

/// One check's outcome in a row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckOutcome {
    /// The check's name.
    pub name: String,
    /// Whether it passed.
    pub passed: bool,
    /// Its failure message.
    pub message: Option<String>,
}

/// One submission's row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// The student: the entry's name without `.zip` or `.tar.gz`.
    pub name: String,
    /// The entry's file name in the submissions folder.
    pub entry: String,
    /// The WebGL2 term its files were read as (`fall-2023`); `None` for the C++ course.
    #[serde(default)]
    pub term: Option<String>,
    /// Where the six files were found, relative to the entry (`.` for the entry itself).
    pub found: Option<String>,
    /// `graded`, `timed out`, `crashed`, `error` (artrender could not verify it) or
    /// `bad input` (no six files, or an archive refused).
    pub status: String,
    /// For every status but `graded`: what happened, in one line.
    pub problem: Option<String>,
    /// Whether every check passed.
    pub passed: bool,
    /// The verdict of each of the six files.
    pub files: Vec<FileVerdict>,
    /// The checks that ran.
    pub checks: Vec<CheckOutcome>,
    /// What the GLSL front end accepted with a warning.
    pub warnings: Vec<String>,
    /// Seconds the grading took.
    pub seconds: f64,
    /// The submission's own report, relative to the class report.
    pub report: Option<String>,
    /// The points awarded.
    pub score: u32,
    /// The most points its rubric awards.
    #[serde(default)]
    pub max: u32,
    /// The rubric's items, each awarded or not with the reason.
    pub items: Vec<ItemScore>,
    /// The content hash its grading was made for (see `cache.rs`).
    pub hash: String,
    /// The `--timeout` it was graded with, in seconds.
    pub timeout: u64,
    /// What the grader should know about the entry (another entry of the same student).
    #[serde(default)]
    pub notes: Vec<String>,
}

/// The files a row of `term` has a verdict for: those its students write; the C++ course's six
/// for `None`.
pub fn files_of(term: Option<&Term>) -> Vec<&'static str> {
    match term {
        Some(t) => t.writes.to_vec(),
        None => FILES.to_vec(),
    }
}

impl Row {
    /// The WebGL2 term of the row, if any.
    pub fn term(&self) -> Option<&'static Term> {
        self.term
            .as_deref()
            .and_then(|n| crate::glsl::terms::by_name(n).ok())
    }

    /// A row for a submission that could not be graded: every file unjudged, `problem` the
    /// reason.
    pub fn not_graded(name: &str, entry: &str, status: &str, problem: String) -> Row {
        Row::not_graded_as(name, entry, status, problem, None)
    }

    /// [`Row::not_graded`] of a submission of `term` (its files, not the C++ course's six).
    pub fn not_graded_as(
        name: &str,
        entry: &str,
        status: &str,
        problem: String,
        term: Option<&Term>,
    ) -> Row {
        Row {
            name: name.into(),
            entry: entry.into(),
            term: term.map(|t| t.name.to_string()),
            found: None,
            status: status.into(),
            problem: Some(problem.clone()),
            passed: false,
            files: files_of(term)
                .iter()
                .map(|f| FileVerdict {
                    file: f.to_string(),
                    verdict: "unjudged".into(),
                    sentence: problem.clone(),
                    slips: Vec::new(),
                    terms: Vec::new(),
                })
                .collect(),
            checks: Vec::new(),
            warnings: Vec::new(),
            seconds: 0.0,
            report: None,
            score: 0,
            max: 0,
            items: Vec::new(),
            hash: String::new(),
            timeout: 0,
            notes: Vec::new(),
        }
    }

    /// The verdict of `file`.
    pub fn verdict(&self, file: &str) -> &str {
        self.files
            .iter()
            .find(|f| f.file == file)
            .map_or("unjudged", |f| f.verdict.as_str())
    }

    /// One line per file that is not `pass`: `file: sentence`, what the student must mend
    /// first (a file that does not compile, then a wrong one) before what waits on it (the
    /// starter, a file not judged). A file that fails while the rubric awards every point
    /// says so, for the grader to review.
    pub fn diagnosis_lines(&self) -> Vec<String> {
        let full = self.items.iter().any(|i| !i.left_to_grader)
            && self
                .items
                .iter()
                .all(|i| i.left_to_grader || i.awarded == i.points);
        if let Some(p) = &self.problem {
            return self.notes.iter().cloned().chain([p.clone()]).collect();
        }
        let first = |verdict: &str| match verdict {
            "does not compile" => 0,
            "fail" => 1,
            "starter" => 2,
            "not checked" => 4,
            _ => 3,
        };
        let mut files: Vec<&FileVerdict> =
            self.files.iter().filter(|f| f.verdict != "pass").collect();
        files.sort_by_key(|f| first(&f.verdict));
        // The files not checked, in one line: the same sentence for each.
        let (unchecked, files): (Vec<&FileVerdict>, Vec<&FileVerdict>) =
            files.into_iter().partition(|f| f.verdict == "not checked");
        let unchecked = (!unchecked.is_empty()).then(|| {
            let names: Vec<String> = unchecked.iter().map(|f| f.file.clone()).collect();
            format!(
                "{}: not checked: {}",
                crate::summary::in_words(&names),
                crate::verify_webgl::not_checked_because(&names)
            )
        });
        let notes = self.notes.iter().cloned();
        notes
            .chain(files.into_iter().map(|f| {
                let line = if f.sentence.starts_with(&f.file) {
                    f.sentence.clone()
                } else {
                    format!("{}: {}", f.file, f.sentence)
                };
                if full && f.verdict == "fail" {
                    format!(
                        "{line} ({} fails, but no rubric row covers it: review)",
                        f.file
                    )
                } else {
                    line
                }
            }))
            .chain(unchecked)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str, verdict: &str) -> FileVerdict {
        FileVerdict {
            file: name.into(),
            verdict: verdict.into(),
            sentence: format!("{name}: the displacement is added in eye space"),
            slips: Vec::new(),
            terms: Vec::new(),
        }
    }

    /// A failing file beside full marks is flagged for review; with a point withheld it is not.
    #[test]
    fn a_failing_file_with_full_marks_asks_for_review() {
        let mut row = Row::not_graded("alice", "alice", "graded", String::new());
        row.problem = None;
        row.files = vec![file("outline.vert", "fail"), file("phong.frag", "pass")];
        row.items = vec![ItemScore {
            name: "Outlines are displayed on the mesh".into(),
            awarded: 5,
            points: 5,
            reason: None,
            left_to_grader: false,
        }];
        let lines = row.diagnosis_lines();
        assert_eq!(lines.len(), 1);
        assert!(
            lines[0].ends_with("(outline.vert fails, but no rubric row covers it: review)"),
            "{lines:?}"
        );
        row.items[0].awarded = 0;
        assert!(!row.diagnosis_lines()[0].contains("review"));
    }
}
