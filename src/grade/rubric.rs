//! The rubric a class is scored by: items of so many points, each awarded when all of its
//! conditions hold on a submission's verdicts. The built-in ones are each term's, from its table
//! ([`Term::rubric`]): the C++ course's is three items of 10 points for each of phong.frag,
//! artsy.frag and outline.vert. `--rubric FILE` reads another from TOML:
//!
//! ```toml
//! [[item]]
//! name = "Phong shader properly implemented"
//! points = 5
//! file = "phong.frag"
//! requires = ["phong.frag is pass"]
//! ```
//!
//! Conditions, one string each:
//!
//! - `FILE is VERDICT`, `FILE is not VERDICT`: the file's verdict (pass, fail, starter, unjudged,
//!   does not compile, not checked). `is not` holds only for a judged file: an unjudged one
//!   proves nothing.
//! - `FILE has slip NAME`, `FILE has no slip NAME`: a slip the diagnosis named, of the C++
//!   catalogue or of the WebGL2 terms' (`has no slip` holds only for a judged file).
//! - `CHECK passes`: the check (shading-kernel, fragments, edges, frames, or a WebGL2 term's
//!   shading check, named by its file) ran and passed.
//! - `outline.vert displaces silhouette vertices`: silhouette vertices are moved (an outline
//!   shows); `outline.vert displaces only silhouette vertices`: every silhouette vertex and no
//!   other is moved (the silhouette decision is right).
//!
//! An item with a condition on a file `verify` does not check (`not checked`) is left to the
//! grader: no points, and the reason says so.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::row::{ItemScore, Row, CHECKS, VERDICTS};
use crate::error::{Error, Result};
use crate::glsl::terms::{all_files, Term};

/// One item of a rubric.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Item {
    /// What the grader reads ("Phong shader properly implemented").
    pub name: String,
    /// The points it is worth.
    pub points: u32,
    /// The file it is about (its column in the class report).
    pub file: String,
    /// The conditions, all of which must hold (see the module documentation).
    pub requires: Vec<String>,
}

/// A rubric: its name and items.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rubric {
    /// "the course's rubric", or the file it was read from.
    pub name: String,
    /// The items, in order.
    #[serde(rename = "item")]
    pub items: Vec<Item>,
}

/// A parsed condition.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Condition {
    Is {
        file: String,
        verdict: String,
        negated: bool,
    },
    Slip {
        file: String,
        slip: String,
        negated: bool,
    },
    Check(String),
    Displaces {
        only: bool,
    },
}

/// `name` as a file of some term's folder, or why not.
fn known_file(name: &str) -> std::result::Result<&'static str, String> {
    let files = all_files();
    files.iter().find(|f| **f == name).copied().ok_or_else(|| {
        format!(
            "'{name}' is not a file of the course's terms ({})",
            files.join(", ")
        )
    })
}

/// The checks of `verify`: the C++ course's, and the WebGL2 terms' (one a file it runs on
/// shading cases or per vertex, and `frames`).
fn checks() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = CHECKS.to_vec();
    for f in all_files() {
        let checked =
            crate::harness::es_shading::Shading::of_file(f).is_some() || f == "mygouraud.vert";
        if checked && !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

fn parse_condition(text: &str) -> std::result::Result<Condition, String> {
    let t = text.trim();
    let file_of =
        |s: &str| -> std::result::Result<String, String> { known_file(s).map(str::to_string) };
    if t == "outline.vert displaces silhouette vertices" {
        return Ok(Condition::Displaces { only: false });
    }
    if t == "outline.vert displaces only silhouette vertices" {
        return Ok(Condition::Displaces { only: true });
    }
    if let Some(check) = t.strip_suffix(" passes") {
        return match checks().into_iter().find(|c| *c == check) {
            Some(c) => Ok(Condition::Check(c.to_string())),
            None => Err(format!(
                "'{check}' is not a check of verify ({})",
                checks().join(", ")
            )),
        };
    }
    if let Some((file, rest)) = t.split_once(' ') {
        // `is not checked` is the verdict "not checked"; `is not not checked` its negation.
        let (negated, verdict) = match rest.strip_prefix("is ") {
            Some(v) if VERDICTS.contains(&v) => (false, Some(v)),
            Some(v) => match v.strip_prefix("not ") {
                Some(v) => (true, Some(v)),
                None => (false, Some(v)),
            },
            None => (false, None),
        };
        if let Some(verdict) = verdict {
            let file = file_of(file)?;
            if !VERDICTS.contains(&verdict) {
                return Err(format!(
                    "'{verdict}' is not a verdict ({})",
                    VERDICTS.join(", ")
                ));
            }
            return Ok(Condition::Is {
                file,
                verdict: verdict.to_string(),
                negated,
            });
        }
        let (negated, slip) = match rest.strip_prefix("has no slip ") {
            Some(s) => (true, Some(s)),
            None => (false, rest.strip_prefix("has slip ")),
        };
        if let Some(slip) = slip {
            let file = file_of(file)?;
            if !crate::reference::slips::CATALOGUE
                .iter()
                .any(|r| r.name == slip)
                && !crate::harness::es_diagnose::slip_names().contains(&slip)
                && !crate::harness::es_outline::slip_names().contains(&slip)
                && !crate::harness::es_normal::slip_names().contains(&slip)
                && !crate::harness::es_tangent::slip_names().contains(&slip)
            {
                return Err(format!("'{slip}' is not a slip of the catalogue"));
            }
            return Ok(Condition::Slip {
                file,
                slip: slip.to_string(),
                negated,
            });
        }
    }
    Err(format!(
        "'{t}' is not a condition: write 'FILE is VERDICT', 'FILE is not VERDICT', 'FILE has slip NAME', \
         'FILE has no slip NAME', 'CHECK passes', 'outline.vert displaces silhouette vertices' or \
         'outline.vert displaces only silhouette vertices'"
    ))
}

impl Rubric {
    /// The C++ course's rubric: per file, "modified in some way" (3), "properly implemented"
    /// (5) and a third item (2), mapped onto the verdicts of `verify`'s diagnosis (see the
    /// table of `docs/grading.md`).
    pub fn course() -> Rubric {
        Rubric::of_term(crate::glsl::terms::of_dialect(
            &crate::glsl::dialect::COURSE,
        ))
    }

    /// The rubric of `term`, from its table ([`Term::rubric`]).
    pub fn of_term(term: &Term) -> Rubric {
        Rubric {
            name: term.rubric.name.into(),
            items: term
                .rubric
                .rows
                .iter()
                .map(|r| Item {
                    name: r.name.into(),
                    points: r.points,
                    file: r.file.into(),
                    requires: r.requires.iter().map(|c| c.to_string()).collect(),
                })
                .collect(),
        }
    }

    /// Reads a rubric from a TOML file; a malformed one is one line `FILE:LINE: message`.
    pub fn from_file(path: &Path) -> Result<Rubric> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Parses a rubric from TOML text, naming `origin` in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Rubric> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct RawItem {
            name: String,
            points: u32,
            file: String,
            requires: Vec<toml::Spanned<String>>,
        }
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Raw {
            item: Vec<toml::Spanned<RawItem>>,
        }
        let line_of = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
        let raw: Raw = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(1, |s| line_of(s.start));
            let message = e.message().trim().replace('\n', " ");
            Error::Usage(format!("{origin}:{line}: {message}"))
        })?;
        let mut items = Vec::new();
        for spanned in raw.item {
            let at = line_of(spanned.span().start);
            let item = spanned.into_inner();
            if let Err(e) = known_file(&item.file) {
                return Err(Error::Usage(format!(
                    "{origin}:{at}: item '{}': file {e}",
                    item.name
                )));
            }
            if item.requires.is_empty() {
                return Err(Error::Usage(format!(
                    "{origin}:{at}: item '{}' requires nothing: give at least one condition",
                    item.name
                )));
            }
            let mut requires = Vec::new();
            for r in item.requires {
                let line = line_of(r.span().start);
                let text = r.into_inner();
                parse_condition(&text)
                    .map_err(|e| Error::Usage(format!("{origin}:{line}: {e}")))?;
                requires.push(text);
            }
            items.push(Item {
                name: item.name,
                points: item.points,
                file: item.file,
                requires,
            });
        }
        if items.is_empty() {
            return Err(Error::Usage(format!(
                "{origin}:1: the rubric has no [[item]]"
            )));
        }
        Ok(Rubric {
            name: origin.to_string(),
            items,
        })
    }

    /// The most points a submission can get.
    pub fn total(&self) -> u32 {
        self.items.iter().map(|i| i.points).sum()
    }

    /// The points of the items on files that `verify` does not check in `term`: left to the
    /// grader.
    pub fn left_to_grader(&self, term: Option<&Term>) -> u32 {
        let Some(term) = term else { return 0 };
        let checked = crate::verify_webgl::checked_files(term);
        self.items
            .iter()
            .filter(|i| {
                i.requires.iter().any(|c| match parse_condition(c) {
                    Ok(Condition::Is { file, .. }) | Ok(Condition::Slip { file, .. }) => {
                        term.writes.contains(&file.as_str()) && !checked.contains(&file.as_str())
                    }
                    _ => false,
                })
            })
            .map(|i| i.points)
            .sum()
    }

    /// Scores `row`: each item with the points awarded and, where none, the reason.
    pub fn score(&self, row: &Row) -> Vec<ItemScore> {
        self.items
            .iter()
            .map(|item| {
                let conditions: Vec<std::result::Result<Condition, String>> =
                    item.requires.iter().map(|c| parse_condition(c)).collect();
                // A condition on a file verify does not check: the grader's to score.
                let unchecked = conditions.iter().find_map(|c| {
                    let file = match c {
                        Ok(Condition::Is { file, .. }) | Ok(Condition::Slip { file, .. }) => file,
                        _ => return None,
                    };
                    row.files
                        .iter()
                        .find(|f| &f.file == file && f.verdict == "not checked")
                });
                if let (Some(f), None) = (unchecked, &row.problem) {
                    return ItemScore {
                        name: item.name.clone(),
                        awarded: 0,
                        points: item.points,
                        reason: Some(format!(
                            "left to the grader: artrender does not check {} yet",
                            f.file
                        )),
                        left_to_grader: true,
                    };
                }
                let reason = conditions.iter().find_map(|c| match c {
                    Ok(c) => why_not(c, row),
                    Err(e) => Some(e.clone()),
                });
                ItemScore {
                    name: item.name.clone(),
                    awarded: if reason.is_none() { item.points } else { 0 },
                    points: item.points,
                    reason,
                    left_to_grader: false,
                }
            })
            .collect()
    }
}

/// The numbers of the outline diagnosis's silhouette line: (silhouette vertices moved, of
/// silhouette vertices, others moved). `None` where the line is not there.
pub(crate) fn silhouette_counts(terms: &[String]) -> Option<(u64, u64, u64)> {
    let line = terms
        .iter()
        .find(|t| t.starts_with("the silhouette decision is"))?;
    let numbers: Vec<u64> = line
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .filter_map(|s| s.parse().ok())
        .collect();
    if line.starts_with("the silhouette decision is right") {
        // "N silhouette vertices moved, M others stayed"
        numbers.first().map(|&n| (n, n, 0))
    } else {
        // "A of B silhouette vertices moved, and C of D vertices off the silhouette moved too"
        match numbers[..] {
            [a, b, c, _] => Some((a, b, c)),
            _ => None,
        }
    }
}

/// `None` when `c` holds for `row`, else the reason it does not, in the diagnosis's words.
fn why_not(c: &Condition, row: &Row) -> Option<String> {
    if let Some(problem) = &row.problem {
        return Some(problem.clone());
    }
    let file_of = |name: &str| row.files.iter().find(|f| f.file == name);
    let sentence = |name: &str| {
        file_of(name).map_or_else(|| format!("{name}: no verdict"), |f| f.sentence.clone())
    };
    match c {
        Condition::Is {
            file,
            verdict,
            negated,
        } => {
            let v = file_of(file).map_or("unjudged", |f| f.verdict.as_str());
            let holds = if *negated {
                v != verdict && v != "unjudged"
            } else {
                v == verdict
            };
            (!holds).then(|| sentence(file))
        }
        Condition::Slip {
            file,
            slip,
            negated,
        } => {
            let f = file_of(file);
            let has = f.is_some_and(|f| f.slips.iter().any(|s| s == slip));
            let judged = f.is_some_and(|f| f.verdict != "unjudged");
            let holds = if *negated { judged && !has } else { has };
            (!holds).then(|| sentence(file))
        }
        Condition::Check(name) => match row.checks.iter().find(|k| &k.name == name) {
            Some(k) if k.passed => None,
            Some(k) => Some(format!(
                "{name}: {}",
                k.message.as_deref().unwrap_or("failed")
            )),
            None => Some(format!("{name} did not run")),
        },
        Condition::Displaces { only } => {
            let f = file_of("outline.vert")?;
            if f.verdict == "pass" {
                return None;
            }
            let counts = if f.verdict == "fail" {
                silhouette_counts(&f.terms)
            } else {
                None
            };
            let holds = counts.is_some_and(|(moved, of, others)| {
                if *only {
                    moved == of && others == 0 && of > 0
                } else {
                    moved > 0
                }
            });
            let decision = f
                .terms
                .iter()
                .find(|t| t.starts_with("the silhouette decision is"));
            (!holds).then(|| match decision {
                Some(d) => format!("{}; {d}", f.sentence),
                None => f.sentence.clone(),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_course_rubric_is_thirty_points_of_valid_conditions() {
        let r = Rubric::course();
        assert_eq!(r.total(), 30);
        assert_eq!(r.items.len(), 9);
        for item in &r.items {
            for c in &item.requires {
                parse_condition(c).unwrap();
            }
        }
    }

    /// Every term's rubric: conditions that parse, on files its students write (or the C++
    /// course's six), and the totals `docs/grading.md` gives.
    #[test]
    fn every_terms_rubric_is_valid_and_its_total_documented() {
        use crate::glsl::terms::{Era, TERMS};
        let totals = [30, 30, 30, 14, 14, 34, 36, 36];
        assert_eq!(TERMS.len(), totals.len());
        for (term, total) in TERMS.iter().zip(totals) {
            let r = Rubric::of_term(term);
            assert_eq!(r.total(), total, "{}", term.name);
            for item in &r.items {
                assert!(term.files.contains(&item.file.as_str()), "{}", item.name);
                for c in &item.requires {
                    match parse_condition(c).unwrap() {
                        Condition::Is { file, .. } | Condition::Slip { file, .. } => {
                            let own = match term.era {
                                Era::Cpp => term.files.contains(&file.as_str()),
                                Era::WebGl2 => term.writes.contains(&file.as_str()),
                            };
                            assert!(own, "{}: {c}", term.name);
                        }
                        _ => {}
                    }
                }
            }
        }
    }

    #[test]
    fn conditions_parse_and_refuse() {
        assert_eq!(
            parse_condition("phong.frag is not does not compile"),
            Ok(Condition::Is {
                file: "phong.frag".into(),
                verdict: "does not compile".into(),
                negated: true
            })
        );
        assert_eq!(
            parse_condition("edges passes"),
            Ok(Condition::Check("edges".into()))
        );
        assert!(parse_condition("phong.frag has slip half-vector-from-one").is_ok());
        assert!(parse_condition("phong.frag has slip bogus").is_err());
        assert!(parse_condition("toon.frag has slip the loop over MAX_LIGHTS").is_ok());
        assert!(parse_condition("myphong.frag passes").is_ok());
        assert!(parse_condition("outline.vert is not checked").is_ok());
        assert!(parse_condition("phong.fragment is pass").is_err());
        assert!(parse_condition("phong.frag is great").is_err());
        assert!(parse_condition("everything works").is_err());
    }

    #[test]
    fn bad_toml_is_one_line_with_the_line_number() {
        let e = Rubric::from_toml("[[item]]\nname = \"x\"\npoints = \"three\"\n", "r.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("r.toml:3: "), "{e}");
        assert!(!e.contains('\n'), "{e}");
        let e = Rubric::from_toml(
            "[[item]]\nname = \"x\"\npoints = 3\nfile = \"phong.frag\"\nrequires = [\n  \"phong.frag is pass\",\n  \"phong.frag is fine\",\n]\n",
            "r.toml",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("r.toml:7: 'fine' is not a verdict"), "{e}");
    }

    #[test]
    fn silhouette_lines_give_their_counts() {
        let right = vec![
            "the silhouette decision is right: 780 silhouette vertices moved, 10724 others stayed"
                .to_string(),
        ];
        assert_eq!(silhouette_counts(&right), Some((780, 780, 0)));
        let wrong = vec!["the silhouette decision is wrong: 780 of 780 silhouette vertices moved, and 10724 of 10724 vertices off the silhouette moved too".to_string()];
        assert_eq!(silhouette_counts(&wrong), Some((780, 780, 10724)));
    }
}
