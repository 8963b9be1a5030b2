//! What the course's build does to a shader before WebGL2 compiles it: the shaders are
//! imported as strings through `vite-plugin-glsl` (0.1.2 in Spring 2022, 0.3.0 from Fall
//! 2022), which cuts comments, trims the text and collapses blank lines. What the browser
//! compiles is this text, not the file as written: a `#version 300 es` after a `//` comment
//! works in the course app, though WebGL2 given the file itself refuses it.

use crate::glsl::terms::ShaderBuild;

/// The text the course's build hands to WebGL2 for a file of `text`.
pub fn course_build(text: &str, build: ShaderBuild) -> String {
    let text = match build {
        ShaderBuild::AsWritten => return text.to_string(),
        ShaderBuild::VitePluginGlsl012 => text.to_string(),
        // 0.3.0 removes the first block comment only: from the first `/*` to the first `*/`
        // after it (an unclosed one is left).
        ShaderBuild::VitePluginGlsl030 => match text.find("/*") {
            Some(start) => match text[start + 2..].find("*/") {
                Some(end) => format!("{}{}", &text[..start], &text[start + 2 + end + 2..]),
                None => text.to_string(),
            },
            None => text.to_string(),
        },
    };
    // Every line cut at its first `//`, leading whitespace kept.
    let cut: Vec<&str> = text
        .split('\n')
        .map(|line| line.find("//").map_or(line, |at| &line[..at]))
        .collect();
    let joined = cut.join("\n");
    // Trimmed (JavaScript's trim: whitespace and line terminators), then three or more line
    // breaks in a row made two.
    let trimmed = joined.trim_matches(|c: char| c.is_whitespace() || c == '\u{feff}');
    collapse_line_breaks(trimmed)
}

/// Runs of three or more line breaks (`\r\n`, `\r` or `\n`) made two `\n`.
fn collapse_line_breaks(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while !rest.is_empty() {
        let breaks = line_breaks_at(rest);
        if breaks.len() >= 3 {
            out.push_str("\n\n");
            rest = &rest[breaks.iter().sum::<usize>()..];
        } else if let Some(c) = rest.chars().next() {
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

/// The byte lengths of the line breaks that start `text`, one after another.
fn line_breaks_at(text: &str) -> Vec<usize> {
    let mut lengths = Vec::new();
    let mut at = 0;
    loop {
        let rest = &text[at..];
        let len = if rest.starts_with("\r\n") {
            2
        } else if rest.starts_with('\r') || rest.starts_with('\n') {
            1
        } else {
            break;
        };
        lengths.push(len);
        at += len;
    }
    lengths
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_before_the_version_are_cut_and_the_text_trimmed() {
        let file = "// CSCI 4611\n\n#version 300 es\nprecision mediump float; // default\n";
        let built = course_build(file, ShaderBuild::VitePluginGlsl030);
        assert_eq!(built, "#version 300 es\nprecision mediump float;");
    }

    #[test]
    fn the_first_block_comment_goes_from_fall_2022_on_only() {
        let file = "/* header */\n#version 300 es\n/* kept */\n";
        assert_eq!(
            course_build(file, ShaderBuild::VitePluginGlsl030),
            "#version 300 es\n/* kept */"
        );
        assert_eq!(
            course_build(file, ShaderBuild::VitePluginGlsl012),
            "/* header */\n#version 300 es\n/* kept */"
        );
        assert_eq!(course_build(file, ShaderBuild::AsWritten), file);
    }

    #[test]
    fn runs_of_blank_lines_become_one_blank_line() {
        let file = "#version 300 es\r\n\r\n\r\n\r\nvoid main() {}\n";
        assert_eq!(
            course_build(file, ShaderBuild::VitePluginGlsl030),
            "#version 300 es\n\nvoid main() {}"
        );
    }
}
