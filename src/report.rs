//! The report of a verify run: `summary.json` for machines and a self-contained `index.html`
//! for people (images embedded, readable from disk). Both are written to a temporary name and
//! renamed into place, and both say `complete: false` / "INCOMPLETE" until the run has finished.

use std::path::Path;

use crate::error::{Error, Result};
use crate::files::{ensure_dir, write_atomic};
use crate::summary::{CheckSummary, Summary};

/// Writes `DIR/summary.json` and `DIR/index.html` for the run so far.
pub fn write_report(dir: &Path, summary: &Summary) -> Result<()> {
    ensure_dir(dir)?;
    let json = serde_json::to_string_pretty(summary).map_err(|e| Error::Gpu(e.to_string()))?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    write_atomic(&dir.join("index.html"), html(dir, summary).as_bytes())
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Standard base64 (RFC 4648) for `data:` URIs.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18, 12, 6, 0].into_iter().enumerate() {
            if i <= chunk.len() {
                out.push(ALPHABET[((n >> shift) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn image_tag(path: &Path, alt: &str, class: &str) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    Some(format!(
        "<img class=\"{class}\" alt=\"{}\" src=\"data:image/png;base64,{}\">",
        escape(alt),
        base64(&bytes)
    ))
}

/// A shading failure's case in words: each input of the shrunk case beside the case as found,
/// and what the GPU gave at each; `None` for a record without both cases.
fn case_table(record: &serde_json::Value) -> Option<String> {
    let shrunk = record.get("case")?.as_object()?;
    let found = record.get("case_as_found")?.as_object()?;
    let words = |v: Option<&serde_json::Value>| match v {
        Some(serde_json::Value::Array(a)) => {
            let parts: Vec<String> = a
                .iter()
                .map(|x| crate::harness::shading::number(x.as_f64().unwrap_or(f64::NAN)))
                .collect();
            format!("({})", parts.join(", "))
        }
        Some(serde_json::Value::Number(x)) => {
            crate::harness::shading::number(x.as_f64().unwrap_or(f64::NAN))
        }
        Some(other) => other.to_string(),
        None => String::new(),
    };
    let length = |case: &serde_json::Map<String, serde_json::Value>| {
        let n = case.get("normal_in_eye_space")?.as_array()?;
        let sq: f64 = n.iter().filter_map(|x| x.as_f64()).map(|x| x * x).sum();
        Some(crate::harness::shading::number(sq.sqrt()))
    };
    let mut rows = String::new();
    for (key, value) in shrunk {
        let name = key.replace('_', " ");
        rows.push_str(&format!(
            "<tr><th>{}</th><td>{}</td><td>{}</td></tr>",
            escape(&name),
            escape(&words(Some(value))),
            escape(&words(found.get(key)))
        ));
    }
    if let (Some(a), Some(b)) = (length(shrunk), length(found)) {
        rows.push_str(&format!(
            "<tr><th>length of the normal</th><td>{a}</td><td>{b}</td></tr>"
        ));
    }
    rows.push_str(&format!(
        "<tr><th>the GPU gave ({})</th><td>{}</td><td>{}</td></tr>",
        escape(
            record
                .get("quantity")
                .and_then(|q| q.as_str())
                .unwrap_or("the output")
        ),
        escape(&words(record.get("gpu"))),
        escape(&words(record.get("gpu_as_found")))
    ));
    Some(format!(
        "<h4>The failing case</h4><table class=\"case\"><tr><th></th><th>shrunk toward the course's scene</th><th>as found</th></tr>{rows}</table>"
    ))
}

fn failure_section(dir: &Path, check: &CheckSummary) -> String {
    let mut s = format!(
        "<section class=\"failure\" id=\"{0}\"><h3>{0} failed</h3>",
        escape(&check.name)
    );
    if let Some(m) = &check.message {
        s.push_str(&format!("<p class=\"message\">{}</p>", escape(m)));
    }
    if let Some(record) = &check.record {
        let text = std::fs::read_to_string(record).unwrap_or_default();
        if let Some(table) = serde_json::from_str(&text)
            .ok()
            .and_then(|r| case_table(&r))
        {
            s.push_str(&table);
        }
        s.push_str(&format!(
            "<details><summary>The whole failure record ({})</summary><pre>{}</pre></details>",
            escape(&record.file_name().unwrap_or_default().to_string_lossy()),
            escape(&text)
        ));
        let stem = record
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let pic = |kind: &str| dir.join("failures").join(format!("{stem}-{kind}.png"));
        if let (Some(gpu), Some(reference)) = (
            image_tag(&pic("gpu"), "GPU result", "gpu"),
            image_tag(&pic("reference"), "reference", "reference"),
        ) {
            let mask = image_tag(&pic("mask"), "error mask", "mask").unwrap_or_default();
            let heat = image_tag(&pic("heat"), "difference heat map", "heat").unwrap_or_default();
            s.push_str(&format!(
                "<div class=\"images\"><figure class=\"flip\"><div class=\"stack\">{gpu}{reference}</div>\
                 <figcaption><button onclick=\"flip(this)\">show reference</button> GPU result / reference</figcaption></figure>\
                 <figure>{mask}<figcaption>error mask: green pass, red fail, yellow ambiguous</figcaption></figure>\
                 <figure>{heat}<figcaption>difference ×16</figcaption></figure></div>"
            ));
        }
    }
    s.push_str("</section>");
    s
}

/// The first screen: one panel per file of the user's, its verdict and diagnosis in one
/// sentence, what each term does, and the course's scene drawn with it beside the reference.
fn files_section(dir: &Path, summary: &Summary) -> String {
    let mut panels = String::new();
    if summary.diagnosis.is_empty() {
        if !(summary.complete && summary.passed) {
            return String::new();
        }
        for file in &summary.shader_files.yours {
            panels.push_str(&format!(
                "<div class=\"file pass\"><h3>{} <span class=\"verdict\">pass</span></h3></div>",
                escape(file)
            ));
        }
    }
    for d in &summary.diagnosis {
        let terms: String = d
            .terms
            .iter()
            .map(|t| format!("<li>{}</li>", escape(t)))
            .collect();
        let slips = if d.slips.is_empty() {
            String::new()
        } else {
            let names: Vec<String> = d
                .slips
                .iter()
                .map(|s| format!("<code>{}</code>", escape(s)))
                .collect();
            format!("<p class=\"slips\">Known slip: {}</p>", names.join(" and "))
        };
        let pictures = d
            .pictures
            .as_ref()
            .map(|stem| {
                let pic = |kind: &str| dir.join("failures").join(format!("{stem}-{kind}.png"));
                let figure = |kind: &str, caption: &str| {
                    image_tag(&pic(kind), caption, kind)
                        .map(|img| {
                            format!("<figure>{img}<figcaption>{caption}</figcaption></figure>")
                        })
                        .unwrap_or_default()
                };
                format!(
                    "<div class=\"course\">{}{}{}</div>",
                    figure("gpu", "yours, at the course's scene"),
                    figure("reference", "expected"),
                    figure("heat", "difference ×16")
                )
            })
            .unwrap_or_default();
        panels.push_str(&format!(
            "<div class=\"file {class}\"><h3>{file} <span class=\"verdict\">{verdict}</span></h3>\
             <p class=\"diagnosis\">{sentence}</p>{slips}<ul class=\"terms\">{terms}</ul>{pictures}</div>",
            verdict = escape(d.verdict),
            class = d.verdict.replace(' ', "-"),
            file = escape(&d.file),
            sentence = escape(&d.sentence),
        ));
    }
    format!("<section id=\"files\"><h2>Your files</h2>{panels}</section>")
}

fn html(dir: &Path, summary: &Summary) -> String {
    use crate::summary::Outcome;
    let outcome = summary.outcome();
    let (status, class) = match outcome {
        Outcome::Incomplete => ("INCOMPLETE: this run has not finished (or was interrupted); the results below are partial".to_string(), "incomplete"),
        Outcome::Passed => ("PASSED: every check ran and passed".to_string(), "passed"),
        Outcome::Failed => ("FAILED: at least one check failed".to_string(), "failed"),
        Outcome::NotVerified => (
            format!(
                "NOT VERIFIED: {}; the checks that ran passed",
                summary.unverified.join("; ")
            ),
            "unverified",
        ),
    };
    let status = escape(&status);
    let rows: String = summary
        .checks
        .iter()
        .map(|c| {
            let verdict = if c.failures == 0 { "pass".to_string() } else { format!("<a href=\"#{0}\">FAIL</a>", escape(&c.name)) };
            format!(
                "<tr class=\"{}\"><td>{}</td><td>{} {}</td><td>{}</td><td>{}</td><td>{:.1} s</td><td>{verdict}</td></tr>",
                if c.failures == 0 { "pass" } else { "fail" },
                escape(&c.name),
                c.checked,
                escape(&c.unit),
                c.ambiguous,
                c.failures,
                c.seconds
            )
        })
        .collect();
    let not_run = if summary.not_run.is_empty() {
        String::new()
    } else {
        format!(
            "<p id=\"not-run\">Not run: {}</p>",
            escape(&summary.not_run.join(", "))
        )
    };
    let stopped: String = summary
        .stopped
        .iter()
        .map(|s| {
            format!(
                "<p class=\"stopped\">{} does not compile, so {} did not run: <code>{}</code></p>",
                escape(&s.file),
                escape(&s.checks.join(", ")),
                escape(&s.error)
            )
        })
        .collect();
    let warnings = if summary.warnings.is_empty() {
        String::new()
    } else {
        let items: String = summary
            .warnings
            .iter()
            .map(|w| format!("<li><code>{}</code></li>", escape(w)))
            .collect();
        format!("<section id=\"warnings\"><h2>Warnings</h2><ul>{items}</ul></section>")
    };
    let failures: String = summary
        .checks
        .iter()
        .filter(|c| c.failures > 0)
        .map(|c| failure_section(dir, c))
        .collect();
    let a = &summary.adapter;
    let field = |k: &str| a[k].as_str().unwrap_or("").to_string();
    let adapter = if a.is_null() {
        "not yet known".to_string()
    } else {
        escape(&format!(
            "{} ({}, {} {})",
            field("name"),
            field("backend"),
            field("driver"),
            field("driver_info")
        ))
    };
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>artrender verify: {status_short}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; }}
.banner {{ padding: .8em; font-weight: bold; }}
.passed {{ background: #c8f0c8; }} .failed {{ background: #f4c0c0; }} .incomplete, .unverified {{ background: #f8e0a0; }}
table {{ border-collapse: collapse; }} td, th {{ border: 1px solid #999; padding: .3em .6em; }}
tr.fail td {{ background: #fbe0e0; }}
pre {{ background: #f4f4f4; padding: .6em; overflow-x: auto; }}
.images {{ display: flex; gap: 1em; flex-wrap: wrap; }}
.images img {{ image-rendering: pixelated; width: 384px; border: 1px solid #666; }}
.stack img.reference {{ display: none; }} .stack.showing-reference img.gpu {{ display: none; }}
.stack.showing-reference img.reference {{ display: inline; }}
.file {{ border: 1px solid #999; padding: .4em 1em; margin: .6em 0; }}
.file.fail, .file.does-not-compile {{ border-left: .5em solid #c33; }} .file.starter {{ border-left: .5em solid #c90; }} .file.pass {{ border-left: .5em solid #3a3; }}
.verdict {{ text-transform: uppercase; font-size: 80%; }}
.course {{ display: flex; gap: 1em; flex-wrap: wrap; }} .course figure {{ margin: 0; }} .course img {{ width: 400px; border: 1px solid #666; }}
</style>
<script>
// Counted on load, so a browser test can tell the embedded images decode.
window.addEventListener('load', () => {{
  const images = [...document.images];
  document.body.dataset.images = images.length;
  document.body.dataset.imagesLoaded = images.filter(i => i.complete && i.naturalWidth > 0).length;
}});
function flip(button) {{
  const stack = button.closest('figure').querySelector('.stack');
  const ref = stack.classList.toggle('showing-reference');
  button.textContent = ref ? 'show GPU result' : 'show reference';
}}
</script></head>
<body>
<h1>artrender verify</h1>
<p class="banner {class}" id="status" data-complete="{complete}">{status}</p>
<p>Adapter: {adapter}<br>Seed: {seed} · cases: {cases} · shaders: {shaders} · models: {models}</p>
<p id="shader-files">Shader files: {shader_files}</p>
{stopped}
{files}
{warnings}
<h2>Checks</h2>
<table id="checks"><tr><th>check</th><th>checked</th><th>ambiguous</th><th>failures</th><th>time</th><th>verdict</th></tr>{rows}</table>
{not_run}
{failures}
</body></html>
"#,
        status_short = match outcome {
            Outcome::Passed => "passed".to_string(),
            other => other.word().to_uppercase(),
        },
        complete = summary.complete,
        seed = summary.seed,
        cases = summary.cases,
        shaders = escape(&summary.shaders),
        shader_files = escape(&summary.shader_files.describe()),
        files = files_section(dir, summary),
        models = escape(&summary.models.join(", ")),
    )
}

#[cfg(test)]
mod tests {
    use super::base64;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
    }
}
