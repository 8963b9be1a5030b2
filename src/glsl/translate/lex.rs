//! Reading the course's GLSL just far enough to translate it: comments blanked, top-level
//! statements split, and the `in`, `out` and `uniform` declarations parsed.

use std::fmt;

/// A translation failure, at the student's line and column (1-based).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TranslateError {
    /// The line in the student's file.
    pub line: u32,
    /// The column.
    pub column: u32,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for TranslateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.line, self.column, self.message)
    }
}

/// One `in`, `out` or `uniform` declaration of a single variable.
#[derive(Clone, Debug)]
pub(crate) struct Decl {
    pub(crate) storage: &'static str,
    pub(crate) interpolation: Option<String>,
    pub(crate) location: Option<u32>,
    pub(crate) ty: String,
    pub(crate) name: String,
    /// An array's size as written (`MAX_LIGHTS`, `16`), with where its `[` is.
    pub(crate) array: Option<(String, u32, u32)>,
    pub(crate) line: u32,
    pub(crate) column: u32,
}

impl Decl {
    /// An error at this declaration's name.
    pub(crate) fn error(&self, message: impl Into<String>) -> TranslateError {
        TranslateError {
            line: self.line,
            column: self.column,
            message: message.into(),
        }
    }

    /// The declaration again, on one line, with `location`: `layout(location = L) [flat ]in
    /// vec3 name;`.
    pub(crate) fn with_location(&self, location: u32) -> String {
        let interpolation = self
            .interpolation
            .as_ref()
            .map(|q| format!("{q} "))
            .unwrap_or_default();
        let array = self
            .array
            .as_ref()
            .map(|a| format!("[{}]", a.0))
            .unwrap_or_default();
        format!(
            "layout(location = {location}) {interpolation}{} {} {}{array};",
            self.storage, self.ty, self.name
        )
    }
}

/// A top-level statement: its byte range and what it declares.
pub(crate) struct Statement {
    pub(crate) start: usize,
    pub(crate) end: usize,
    pub(crate) decls: Vec<Decl>,
}

/// Comments replaced by spaces (newlines kept), so byte offsets and lines stay the same.
pub(crate) fn strip_comments(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                out.push(b' ');
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            out.extend_from_slice(b"  ");
            i += 2;
            while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                out.push(if b[i] == b'\n' { b'\n' } else { b' ' });
                i += 1;
            }
            if i < b.len() {
                out.extend_from_slice(b"  ");
                i += 2;
            }
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    // Only ASCII bytes were replaced, each by one ASCII byte, and only outside multi-byte
    // characters' continuation bytes (comment text is replaced whole), so this stays UTF-8.
    String::from_utf8(out).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

/// (line, column), 1-based, of a byte offset.
pub(crate) fn position(text: &str, offset: usize) -> (u32, u32) {
    let before = &text[..offset];
    let line = before.matches('\n').count() as u32 + 1;
    let column = before.rfind('\n').map_or(offset, |n| offset - n - 1) as u32 + 1;
    (line, column)
}

/// A token: an identifier or number, or one punctuation character.
#[derive(Clone, Debug)]
pub(crate) struct Token<'a> {
    pub(crate) text: &'a str,
    pub(crate) at: usize,
}

pub(crate) fn tokens(code: &str, start: usize, end: usize) -> Vec<Token<'_>> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut i = start;
    while i < end {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == b'_' || c == b'.' {
            let s = i;
            while i < end && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] == b'.') {
                i += 1;
            }
            out.push(Token {
                text: &code[s..i],
                at: s,
            });
        } else {
            let len = code[i..].chars().next().map_or(1, char::len_utf8);
            out.push(Token {
                text: &code[i..i + len],
                at: i,
            });
            i += len;
        }
    }
    out
}

/// Splits the code (comments and preprocessor lines blanked) into top-level statements: up to
/// a `;` outside braces, or a function definition's closing brace.
pub(crate) fn statements(code: &str) -> Vec<(usize, usize)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let mut depth = 0usize;
    let mut function = false;
    let mut parens = false;
    for (i, &c) in b.iter().enumerate() {
        if start.is_none() {
            if c.is_ascii_whitespace() {
                continue;
            }
            start = Some(i);
            function = false;
            parens = false;
        }
        match c {
            b'(' if depth == 0 => parens = true,
            b'{' => {
                if depth == 0 && parens {
                    function = true;
                }
                depth += 1;
            }
            b'}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 && function {
                    out.push((start.take().unwrap_or(i), i + 1));
                }
            }
            b';' if depth == 0 => out.push((start.take().unwrap_or(i), i + 1)),
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, b.len()));
    }
    out
}

pub(crate) const INTERPOLATION: [&str; 4] = ["flat", "smooth", "noperspective", "centroid"];
pub(crate) const PRECISION: [&str; 4] = ["highp", "mediump", "lowp", "invariant"];

/// Parses one statement's declarations of `in`, `out` or `uniform` variables (none for any
/// other statement).
pub(crate) fn parse_statement(
    code: &str,
    start: usize,
    end: usize,
) -> Result<Vec<Decl>, TranslateError> {
    let toks = tokens(code, start, end);
    let err = |at: usize, message: String| {
        let (line, column) = position(code, at);
        TranslateError {
            line,
            column,
            message,
        }
    };
    let mut i = 0;
    let mut location = None;
    let mut interpolation = None;
    let mut storage = None;
    while i < toks.len() {
        let t = toks[i].text;
        if t == "layout" && toks.get(i + 1).is_some_and(|t| t.text == "(") {
            let close = toks[i..]
                .iter()
                .position(|t| t.text == ")")
                .map(|p| p + i)
                .ok_or_else(|| err(toks[i].at, "unclosed layout(".into()))?;
            let inner = &toks[i + 2..close];
            for (k, t) in inner.iter().enumerate() {
                if t.text == "location" && inner.get(k + 1).is_some_and(|t| t.text == "=") {
                    location = inner.get(k + 2).and_then(|t| t.text.parse::<u32>().ok());
                }
            }
            i = close + 1;
        } else if INTERPOLATION.contains(&t) {
            interpolation = Some(t.to_string());
            i += 1;
        } else if PRECISION.contains(&t) {
            i += 1;
        } else if t == "varying" || t == "attribute" {
            let instead = if t == "varying" {
                "`out` in the vertex shader, `in` in the fragment shader"
            } else {
                "`in`"
            };
            return Err(err(
                toks[i].at,
                format!("`{t}` is GLSL 1.20's, and the core profile has no such word at #version 330: write {instead}"),
            ));
        } else {
            storage = match t {
                "uniform" => Some("uniform"),
                "in" => Some("in"),
                "out" => Some("out"),
                _ => None,
            };
            i += 1;
            break;
        }
    }
    let Some(storage) = storage else {
        return Ok(Vec::new());
    };
    while toks.get(i).is_some_and(|t| PRECISION.contains(&t.text)) {
        i += 1;
    }
    let Some(ty) = toks.get(i) else {
        return Err(err(toks[0].at, format!("`{storage}` without a type")));
    };
    if toks.get(i + 1).is_some_and(|t| t.text == "{") {
        return Err(err(
            ty.at,
            format!(
                "`{storage}` blocks are not part of the course's dialect: declare each variable on its own (the translation gathers uniforms into blocks)"
            ),
        ));
    }
    i += 1;
    let mut decls = Vec::new();
    loop {
        let Some(name) = toks.get(i) else {
            return Err(err(
                ty.at,
                format!("`{storage} {}` without a name", ty.text),
            ));
        };
        if !name
            .text
            .starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        {
            return Err(err(
                name.at,
                format!("expected a name after `{}`, found `{}`", ty.text, name.text),
            ));
        }
        let (line, column) = position(code, name.at);
        // An array: its size, as written, up to the closing bracket.
        let mut array = None;
        if toks.get(i + 1).is_some_and(|t| t.text == "[") {
            let open = &toks[i + 1];
            let close = toks[i + 1..]
                .iter()
                .position(|t| t.text == "]")
                .map(|p| p + i + 1)
                .ok_or_else(|| err(open.at, format!("`{}[` without a `]`", name.text)))?;
            let size: Vec<&str> = toks[i + 2..close].iter().map(|t| t.text).collect();
            if size.is_empty() {
                return Err(err(
                    open.at,
                    format!("`{}[]`: a {storage} array needs a size", name.text),
                ));
            }
            let (l, c) = position(code, open.at);
            array = Some((size.join(" "), l, c));
            i = close;
        }
        decls.push(Decl {
            storage,
            interpolation: interpolation.clone(),
            location,
            ty: ty.text.to_string(),
            name: name.text.to_string(),
            array,
            line,
            column,
        });
        match toks.get(i + 1).map(|t| t.text) {
            Some(",") => i += 2,
            Some(";") | None => break,
            Some("[") => {
                return Err(err(
                    toks[i + 1].at,
                    format!("`{}`: arrays of arrays are not GLSL ES 3.00", name.text),
                ))
            }
            Some("=") => {
                return Err(err(
                    toks[i + 1].at,
                    format!(
                        "`{}`: a {storage} variable cannot have an initialiser",
                        name.text
                    ),
                ))
            }
            Some(other) => {
                // Most often a missing `;`: the next statement runs on. Point just after the
                // name, on the declaration's own line.
                return Err(err(
                    name.at + name.text.len(),
                    format!(
                        "expected `;` after the declaration of `{}`, found `{other}`",
                        name.text
                    ),
                ));
            }
        }
    }
    Ok(decls)
}

/// The `#version` directive: its line and number.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Version {
    pub(crate) line: u32,
    pub(crate) number: u32,
}

/// The code (comments already blanked) with every preprocessor line blanked too, for the
/// statement scan, and the `#version` directive, which must come first, once, and be 330 to 460
/// of the core profile (the course app's context is a GL 3.3 core one).
pub(crate) fn blank_directives(code: &str) -> Result<(String, Version), TranslateError> {
    let at = |line: u32, message: String| TranslateError {
        line,
        column: 1,
        message,
    };
    let mut blanked = String::with_capacity(code.len());
    let mut version = None;
    let mut seen_code = false;
    for (k, line) in code.split_inclusive('\n').enumerate() {
        let n = k as u32 + 1;
        let trimmed = line.trim_start();
        if let Some(directive) = trimmed.strip_prefix('#') {
            let words: Vec<&str> = directive.split_whitespace().collect();
            if words.first() == Some(&"version") {
                if seen_code || version.is_some() {
                    return Err(at(n, "#version must come first, once".into()));
                }
                let written = words[1..].join(" ");
                let number: u32 = words.get(1).and_then(|v| v.parse().ok()).unwrap_or(0);
                if !(330..=460).contains(&number) || words.len() > 3 {
                    return Err(at(
                        n,
                        format!(
                            "#version {written}: the course's dialect is #version 330 (330 to 460 are taken)"
                        ),
                    ));
                }
                match words.get(2) {
                    None | Some(&"core") => {}
                    Some(&"compatibility") => {
                        return Err(at(
                            n,
                            format!("#version {written}: the course app's GL context is a core profile, which compiles no compatibility-profile shader: write #version {number} or #version {number} core"),
                        ))
                    }
                    Some(other) => {
                        return Err(at(
                            n,
                            format!("#version {written}: `{other}` is not a profile (core, or none)"),
                        ))
                    }
                }
                version = Some(Version { line: n, number });
            }
            blanked.extend(line.chars().map(|c| if c == '\n' { '\n' } else { ' ' }));
        } else {
            if !trimmed.is_empty() {
                seen_code = true;
            }
            blanked.push_str(line);
        }
    }
    let Some(version) = version else {
        return Err(at(
            1,
            "no #version line: GL reads a file without one as GLSL 1.10, where global `in` and `out` variables do not exist (the course's files start with #version 330)".into(),
        ));
    };
    Ok((blanked, version))
}

/// The UTF-8 byte order mark some editors write at the start of a file.
pub(crate) const BOM: char = '\u{feff}';

/// The text, refused where it starts with a byte order mark: GL compilers take the text as
/// bytes, and Mesa's preprocessor stops at the mark (a syntax error before `#version`).
pub(crate) fn check_bom(text: &str) -> Result<&str, TranslateError> {
    if text.starts_with(BOM) {
        return Err(TranslateError {
            line: 1,
            column: 1,
            message: "the file starts with a byte order mark (U+FEFF), which GL compilers refuse (Mesa's preprocessor stops at it): save it as UTF-8 without a BOM".into(),
        });
    }
    Ok(text)
}
