//! The class report: one row per submission in `grades.json` (for machines, and the record the
//! next run reuses unchanged submissions from), `grades.csv` (for spreadsheets) and a
//! self-contained `index.html` (for people), sorted by name with a summary line on top.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::row::{files_of, ItemScore, Row, CHECKS};
use super::rubric::Rubric;
use crate::error::{Error, Result};
use crate::files::{ensure_dir, write_atomic};
use crate::glsl::terms::Term;

/// The whole class.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Class {
    /// False while the grading runs; rows graded so far are kept for the next run.
    pub complete: bool,
    /// The artrender version that graded it.
    pub artrender: String,
    /// The submissions folder, as given.
    pub submissions: String,
    /// The seed every submission was verified with.
    pub seed: u64,
    /// `--cases`.
    pub cases: u32,
    /// `--dialect`, if given.
    pub dialect: Option<String>,
    /// The WebGL2 term of the class (its rubric and columns); `None` for the C++ course.
    #[serde(default)]
    pub term: Option<String>,
    /// The rubric.
    pub rubric: Rubric,
    /// Whether `--rubric` gave it (then every row is scored by it; otherwise a row of another
    /// term than the class's is scored by its own term's).
    #[serde(default)]
    pub rubric_given: bool,
    /// The most points a submission can get.
    pub max_score: u32,
    /// Submissions graded in this run.
    pub graded: usize,
    /// Submissions whose rows were reused from the previous run (their files unchanged).
    pub unchanged: usize,
    /// The summary line.
    pub summary: String,
    /// The rows, sorted by name.
    pub rows: Vec<Row>,
}

impl Class {
    /// The class's WebGL2 term; `None` for the C++ course.
    pub fn term(&self) -> Option<&'static Term> {
        self.term
            .as_deref()
            .and_then(|n| crate::glsl::terms::by_name(n).ok())
    }
}

/// The checks of `verify` for `term`'s files: the C++ course's four, or one a shading file
/// (and the Gouraud vertex shader's per-vertex check) and `frames`.
pub fn checks_of(term: Option<&Term>) -> Vec<String> {
    match term {
        None => CHECKS.iter().map(|c| c.to_string()).collect(),
        Some(t) => t
            .writes
            .iter()
            .filter(|f| {
                crate::harness::es_shading::Shading::of_file(f).is_some() || **f == "mygouraud.vert"
            })
            .map(|f| f.to_string())
            .chain(["frames".to_string()])
            .collect(),
    }
}

/// The summary line: how many submissions pass each check and file of the class's `term`, the
/// commonest slips and the mean score.
pub fn summary_line(rows: &[Row], rubric: &Rubric, term: Option<&Term>) -> String {
    let n = rows.len();
    let all = rows.iter().filter(|r| r.passed).count();
    let mut parts = vec![format!(
        "{n} submission{}, {all} passing every check",
        if n == 1 { "" } else { "s" }
    )];
    let not_graded: BTreeMap<&str, usize> =
        rows.iter()
            .filter(|r| r.status != "graded")
            .fold(BTreeMap::new(), |mut m, r| {
                *m.entry(r.status.as_str()).or_default() += 1;
                m
            });
    if !not_graded.is_empty() {
        parts.push(
            not_graded
                .iter()
                .map(|(s, k)| format!("{k} {s}"))
                .collect::<Vec<_>>()
                .join(", "),
        );
    }
    let files: Vec<String> = files_of(term)
        .iter()
        .filter(|f| term.is_none_or(|t| crate::verify_webgl::checked_files(t).contains(f)))
        .map(|f| {
            let k = rows.iter().filter(|r| r.verdict(f) == "pass").count();
            format!("{f} {k}")
        })
        .collect();
    parts.push(format!("passing: {}", files.join(", ")));
    let checks: Vec<String> = checks_of(term)
        .iter()
        .map(|c| {
            let k = rows
                .iter()
                .filter(|r| r.checks.iter().any(|k| &k.name == c && k.passed))
                .count();
            format!("{c} {k}")
        })
        .collect();
    parts.push(format!("checks passed: {}", checks.join(", ")));
    let mut slips: BTreeMap<&str, usize> = BTreeMap::new();
    for r in rows {
        for f in &r.files {
            for s in &f.slips {
                *slips.entry(s.as_str()).or_default() += 1;
            }
        }
    }
    let mut common: Vec<(&str, usize)> = slips.into_iter().collect();
    common.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    if !common.is_empty() {
        let top: Vec<String> = common
            .iter()
            .take(5)
            .map(|(s, k)| format!("{s} ({k})"))
            .collect();
        parts.push(format!("most common slips: {}", top.join(", ")));
    }
    if n > 0 {
        let mean = rows.iter().map(|r| r.score as f64).sum::<f64>() / n as f64;
        let by_hand = rubric.left_to_grader(term);
        if by_hand > 0 {
            parts.push(format!(
                "mean score {mean:.1} of {} judged points ({by_hand} of the rubric's {} are left to the grader: files artrender does not check yet)",
                rubric.total() - by_hand,
                rubric.total()
            ));
        } else {
            parts.push(format!("mean score {mean:.1} of {}", rubric.total()));
        }
    }
    parts.join("; ")
}

/// Writes `grades.json`, `grades.csv` and `index.html` into `dir`, each atomically.
pub fn write_class(dir: &Path, class: &Class) -> Result<()> {
    ensure_dir(dir)?;
    let json = serde_json::to_string_pretty(class).map_err(|e| Error::Usage(e.to_string()))?;
    write_atomic(&dir.join("grades.json"), json.as_bytes())?;
    write_atomic(&dir.join("grades.csv"), csv(class).as_bytes())?;
    write_atomic(&dir.join("grades-legend.csv"), csv_legend(class).as_bytes())?;
    write_atomic(&dir.join("index.html"), html(class).as_bytes())
}

/// Reads the `grades.json` a previous run left in `dir`, if any that this version can read.
pub fn read_previous(dir: &Path) -> Option<Class> {
    let text = std::fs::read_to_string(dir.join("grades.json")).ok()?;
    serde_json::from_str(&text).ok()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The byte order mark that tells a spreadsheet the file is UTF-8 (the diagnosis has `·` and
/// `^`; without it, Excel reads the file as the system's code page).
const UTF8_BOM: &str = "\u{feff}";

/// The short header of rubric item `k` (its wording is in `grades-legend.csv`).
fn item_column(k: usize) -> String {
    format!("item {}", k + 1)
}

/// `grades-legend.csv`: what each short column of `grades.csv` holds, in the rubric's words.
fn csv_legend(class: &Class) -> String {
    let mut out = format!("{UTF8_BOM}column,points,meaning\n");
    for (k, item) in class.rubric.items.iter().enumerate() {
        let row = [item_column(k), item.points.to_string(), item.name.clone()];
        let why = [
            format!("{} why", item_column(k)),
            String::new(),
            format!("why \"{}\" was not awarded (empty where it was)", item.name),
        ];
        for r in [row, why] {
            out.push_str(&r.iter().map(|f| csv_field(f)).collect::<Vec<_>>().join(","));
            out.push('\n');
        }
    }
    out
}

fn csv(class: &Class) -> String {
    let mut header: Vec<String> =
        vec!["name".into(), "status".into(), "score".into(), "max".into()];
    let files = files_of(class.term());
    header.extend(files.iter().map(|f| f.to_string()));
    for k in 0..class.rubric.items.len() {
        header.push(item_column(k));
        header.push(format!("{} why", item_column(k)));
    }
    header.extend(
        ["diagnosis", "warnings", "seconds", "found in", "report"]
            .iter()
            .map(|s| s.to_string()),
    );
    let mut out = UTF8_BOM.to_string();
    out.push_str(
        &header
            .iter()
            .map(|h| csv_field(h))
            .collect::<Vec<_>>()
            .join(","),
    );
    out.push('\n');
    for r in &class.rows {
        let mut fields = vec![
            r.name.clone(),
            r.status.clone(),
            r.score.to_string(),
            r.max.to_string(),
        ];
        fields.extend(files.iter().map(|f| r.verdict(f).to_string()));
        // A row scored by another term's rubric has no values in the class's item columns
        // (its items are in the report and its diagnosis says why).
        let own_rubric = r.items.len() != class.rubric.items.len()
            || r.items
                .iter()
                .zip(&class.rubric.items)
                .any(|(i, c)| i.name != c.name);
        let blank = ItemScore {
            name: String::new(),
            awarded: 0,
            points: 0,
            reason: None,
            left_to_grader: true,
        };
        let items: Vec<&ItemScore> = if own_rubric {
            vec![&blank; class.rubric.items.len()]
        } else {
            r.items.iter().collect()
        };
        for i in items {
            // An item left to the grader has no points yet: the grader's to fill in.
            fields.push(if i.left_to_grader {
                String::new()
            } else {
                i.awarded.to_string()
            });
            fields.push(i.reason.clone().unwrap_or_default());
        }
        fields.push(r.diagnosis_lines().join(" | "));
        fields.push(r.warnings.len().to_string());
        fields.push(format!("{:.1}", r.seconds));
        fields.push(r.found.clone().unwrap_or_default());
        fields.push(r.report.clone().unwrap_or_default());
        out.push_str(
            &fields
                .iter()
                .map(|f| csv_field(f))
                .collect::<Vec<_>>()
                .join(","),
        );
        out.push('\n');
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A relative link, each path segment percent-encoded where it holds more than safe characters.
fn href(path: &str) -> String {
    path.split('/')
        .map(|seg| {
            seg.bytes()
                .map(|b| {
                    if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
                        (b as char).to_string()
                    } else {
                        format!("%{b:02X}")
                    }
                })
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join("/")
}

fn html(class: &Class) -> String {
    let files = files_of(class.term());
    let mut rows = String::new();
    for (k, r) in class.rows.iter().enumerate() {
        let verdicts: String = files
            .iter()
            .map(|f| {
                let v = r.verdict(f);
                format!(
                    "<td class=\"v {}\" data-file=\"{f}\">{}</td>",
                    v.replace(' ', "-"),
                    escape(v)
                )
            })
            .collect();
        let items: String = r
            .items
            .iter()
            .map(|i| {
                let why = i
                    .reason
                    .as_ref()
                    .map(|w| format!(": {}", escape(w)))
                    .unwrap_or_default();
                let (class, got) = if i.left_to_grader {
                    ("grader", "by hand".to_string())
                } else if i.awarded == i.points {
                    ("got", i.awarded.to_string())
                } else {
                    ("missed", i.awarded.to_string())
                };
                format!(
                    "<li class=\"{class}\">{} ({got}/{}){why}</li>",
                    escape(&i.name),
                    i.points
                )
            })
            .collect();
        let diagnosis: String = r
            .diagnosis_lines()
            .iter()
            .map(|d| format!("<li>{}</li>", escape(d)))
            .collect();
        let warnings: String = r
            .warnings
            .iter()
            .map(|w| format!("<li>{}</li>", escape(w)))
            .collect();
        let link = r
            .report
            .as_ref()
            .map(|p| format!("<a href=\"{}\">report</a>", escape(&href(p))))
            .unwrap_or_default();
        let found = r
            .found
            .as_ref()
            .map(|f| format!("<div class=\"found\">files in {}</div>", escape(f)))
            .unwrap_or_default();
        rows.push_str(&format!(
            "<tr class=\"row\" id=\"row-{k}\" data-name=\"{name}\" data-status=\"{status}\" data-score=\"{score}\">\
             <td class=\"name\">{name}{found}</td><td class=\"status\">{status}</td>\
             <td class=\"score\">{score}/{max}</td>{verdicts}<td class=\"seconds\">{seconds:.1} s</td><td>{link}</td></tr>\n\
             <tr class=\"detail\"><td colspan=\"{span}\"><ul class=\"diagnosis\">{diagnosis}</ul>\
             <details><summary>rubric</summary><ul class=\"items\">{items}</ul></details>{warn}</td></tr>\n",
            name = escape(&r.name),
            status = escape(&r.status),
            score = r.score,
            max = r.max,
            seconds = r.seconds,
            span = files.len() + 5,
            warn = if warnings.is_empty() {
                String::new()
            } else {
                format!(
                    "<details><summary>{} warning{}</summary><ul class=\"warnings\">{warnings}</ul></details>",
                    r.warnings.len(),
                    if r.warnings.len() == 1 { "" } else { "s" }
                )
            },
        ));
    }
    let head: String = files.iter().map(|f| format!("<th>{f}</th>")).collect();
    let rubric: String = class
        .rubric
        .items
        .iter()
        .map(|i| {
            format!(
                "<li>{} ({} points): {}</li>",
                escape(&i.name),
                i.points,
                escape(&i.requires.join(", "))
            )
        })
        .collect();
    let dialect = class
        .dialect
        .as_ref()
        .map(|d| format!(", dialect {}", escape(d)))
        .unwrap_or_default()
        + &class
            .term()
            .map(|t| format!(", {}", escape(t.title)))
            .unwrap_or_default();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>artrender: class report</title>
<style>
body {{ font-family: sans-serif; margin: 1.5em; }}
table {{ border-collapse: collapse; }}
td, th {{ border-bottom: 1px solid #ddd; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }}
tr.detail td {{ border-bottom: 2px solid #999; font-size: 0.9em; }}
td.v.pass {{ background: #d7f5d7; }} td.v.fail {{ background: #f8d0d0; }}
td.v.starter {{ background: #f3e6c0; }} td.v.does-not-compile {{ background: #f0b0b0; }}
td.v.unjudged {{ background: #eee; color: #666; }} td.v.not-checked {{ color: #666; }}
li.grader {{ color: #555; font-style: italic; }}
li.missed {{ color: #900; }} .found {{ font-size: 0.8em; color: #666; }}
.incomplete {{ color: #b00; font-weight: bold; }}
</style></head><body>
<h1>Class report{incomplete}</h1>
<p id="summary">{summary}</p>
<p>Seed {seed}, --cases {cases}{dialect}; artrender {version}; scored by {rubric_name} ({max} points).
{graded} graded in this run, {unchanged} unchanged since the last.</p>
<table id="grades"><thead><tr><th>name</th><th>status</th><th>score</th>{head}<th>time</th><th></th></tr></thead>
<tbody>
{rows}</tbody></table>
<h2>Rubric</h2><ul id="rubric">{rubric}</ul>
<script>
document.body.dataset.rows = document.querySelectorAll('tr.row').length;
</script>
</body></html>
"#,
        incomplete = if class.complete {
            ""
        } else {
            " <span class=\"incomplete\">INCOMPLETE</span>"
        },
        summary = escape(&class.summary),
        seed = class.seed,
        cases = class.cases,
        version = escape(&class.artrender),
        rubric_name = escape(&class.rubric.name),
        max = class.max_score,
        graded = class.graded,
        unchanged = class.unchanged,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_what_needs_it() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a, b"), "\"a, b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }

    #[test]
    fn links_are_percent_encoded_per_segment() {
        assert_eq!(
            href("reports/Ana María.zip/index.html"),
            "reports/Ana%20Mar%C3%ADa.zip/index.html"
        );
    }
}
