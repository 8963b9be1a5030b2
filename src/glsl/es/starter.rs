//! Whether a WebGL2 term's file is still the course's starter, decided from its text as for
//! the C++ course ([`crate::glsl::starter`]): the rubric's "modified in some way" is about what
//! the student wrote, not about what the file draws.
//!
//! The course's starters of the files students write do almost nothing: a fragment shader
//! writes the vertex colour (Spring 2022) or one constant colour (later terms); a vertex shader
//! writes one constant position (Spring 2024 on) or passes the position attribute through the
//! matrices. A file is the starter when, comments and `#` lines aside,
//! it defines no function but `main`, and `main` reads only its own locals, constants,
//! constructors, its outputs and those names.

use crate::glsl::es::translate::blank_directives;
use crate::glsl::starter::reads_only;
use crate::glsl::terms::{Role, Term};
use crate::glsl::translate::lex::strip_comments;

/// The names a starter's `main` may read in a fragment shader: the vertex colour.
const FRAGMENT_READS: [Role; 1] = [Role::VertexColour];

/// The names a starter's `main` may read in a vertex shader: the position through the
/// matrices.
const VERTEX_READS: [Role; 5] = [
    Role::PositionAttribute,
    Role::ModelMatrix,
    Role::ViewMatrix,
    Role::ProjectionMatrix,
    Role::ModelViewMatrix,
];

/// Whether `text`, the term's `file`, is the course's starter; `None` for a file the students
/// of `term` do not write, or one that cannot be read this far (its translation says why).
pub fn is_starter(term: &Term, file: &str, text: &str) -> Option<bool> {
    if !term.writes.contains(&file) {
        return None;
    }
    let (roles, builtin): (&[Role], &str) = if file.ends_with(".frag") {
        (&FRAGMENT_READS, "gl_FragColor")
    } else {
        (&VERTEX_READS, "gl_Position")
    };
    let allowed: Vec<String> = roles
        .iter()
        .filter_map(|r| term.name_in(file, *r))
        .map(String::from)
        .chain([builtin.to_string()])
        .collect();
    let code = strip_comments(text.strip_prefix('\u{feff}').unwrap_or(text));
    let blanked = blank_directives(&code);
    let plain = reads_only(&blanked, &allowed)?;
    if file.ends_with(".vert") && !plain {
        return Some(outputs_follow_only(&blanked, &allowed));
    }
    Some(plain)
}

/// The names a statement's left side may start with that are not what it assigns.
const DECLARERS: [&str; 16] = [
    "const", "highp", "mediump", "lowp", "float", "int", "bool", "vec2", "vec3", "vec4", "ivec2",
    "ivec3", "ivec4", "mat3", "mat4", "mat2",
];

/// Whether every output of a vertex shader's `main` (`gl_Position` and the file's `out`
/// variables) is computed from `allowed` names and constants alone, through its locals, in a
/// `main` with no branch or loop and no other function. The inflated outline's starter (Fall
/// 2022 on) computes a world normal that nothing it writes uses; a file that moves the vertex
/// along it is modified.
fn outputs_follow_only(blanked: &str, allowed: &[String]) -> bool {
    use crate::glsl::translate::lex::{parse_statement, statements, tokens};
    let mut outputs = vec!["gl_Position".to_string()];
    let mut body = None;
    let mut functions = 0;
    for (start, end) in statements(blanked) {
        let toks = tokens(blanked, start, end);
        if toks.iter().any(|t| t.text == "{") {
            functions += 1;
            if toks
                .windows(2)
                .any(|w| w[0].text == "main" && w[1].text == "(")
            {
                body = Some(toks);
            }
            continue;
        }
        for d in parse_statement(blanked, start, end).unwrap_or_default() {
            if d.storage == "out" {
                outputs.push(d.name);
            }
        }
    }
    let Some(body) = body else { return false };
    let Some(open) = body.iter().position(|t| t.text == "{") else {
        return false;
    };
    let inner = &body[open + 1..body.len().saturating_sub(1)];
    if functions > 1
        || inner
            .iter()
            .any(|t| matches!(t.text, "if" | "for" | "while" | "do" | "{" | "?"))
    {
        return false;
    }
    let base = |t: &str| t.split('.').next().unwrap_or("").to_string();
    let is_name = |t: &str| {
        t.chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
    };
    // What each name assigned in main was computed from.
    let mut from: Vec<(String, Vec<String>)> = Vec::new();
    for statement in inner.split(|t| t.text == ";") {
        let texts: Vec<&str> = statement.iter().map(|t| t.text).collect();
        let Some(k) = (0..texts.len()).find(|&k| {
            texts[k] == "="
                && texts.get(k + 1) != Some(&"=")
                && (k == 0 || !matches!(texts[k - 1], "=" | "<" | ">" | "!"))
        }) else {
            continue;
        };
        let compound = k > 0 && matches!(texts[k - 1], "+" | "-" | "*" | "/");
        let left = &texts[..k];
        let Some(target) = left
            .iter()
            .find(|t| is_name(t) && !DECLARERS.contains(t))
            .map(|t| base(t))
        else {
            continue;
        };
        let reads: Vec<String> = (k + 1..texts.len())
            .filter(|&j| is_name(texts[j]) && texts.get(j + 1) != Some(&"("))
            .map(|j| base(texts[j]))
            .collect();
        // A part assigned, or the name read on its own right side: the old value stays in.
        let partial = compound
            || left.iter().any(|t| t.contains('.') || *t == "[")
            || reads.contains(&target);
        match from.iter_mut().find(|(n, _)| *n == target) {
            Some((_, r)) if partial => r.extend(reads),
            Some((_, r)) => *r = reads,
            None => from.push((target, reads)),
        }
    }
    // Follow each output back to the names no statement of main assigns.
    let mut todo = outputs.clone();
    let mut seen: Vec<String> = Vec::new();
    while let Some(name) = todo.pop() {
        if seen.contains(&name) {
            continue;
        }
        seen.push(name.clone());
        match from.iter().find(|(n, _)| *n == name) {
            Some((_, reads)) => todo.extend(reads.iter().cloned()),
            None if outputs.contains(&name) || allowed.contains(&name) => {}
            None => return false,
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glsl::es::solution;
    use crate::glsl::terms::{by_name, Era, TERMS};

    /// Spring 2022's starter `phong.frag`, in its shape: the declarations, and a `main` that
    /// writes the vertex colour.
    const SPRING_2022_PHONG: &str = "#version 300 es\n// Modify this shader.\nprecision mediump float;\n\n#define POINT_LIGHT 0\nconst int MAX_LIGHTS = 16;\nuniform vec3 kAmbient;\nuniform int numLights;\nuniform vec3 lightPositions[MAX_LIGHTS];\nin vec3 vertPosition;\nin vec3 vertNormal;\nin vec4 vertColor;\nout vec4 fragColor;\n\nvoid main()\n{\n    fragColor = vertColor;\n}\n";

    #[test]
    fn the_starters_shapes_are_starters_and_changed_ones_are_not() {
        let s22 = by_name("spring-2022").unwrap();
        assert_eq!(is_starter(s22, "phong.frag", SPRING_2022_PHONG), Some(true));
        let constant = SPRING_2022_PHONG.replace("= vertColor", "= vec4(0, 0, 0, 1)");
        assert_eq!(is_starter(s22, "toon.frag", &constant), Some(true));
        let crlf = SPRING_2022_PHONG.replace('\n', "\r\n");
        assert_eq!(is_starter(s22, "phong.frag", &crlf), Some(true));
        let lit = SPRING_2022_PHONG.replace("= vertColor", "= vertColor * vec4(kAmbient, 1)");
        assert_eq!(is_starter(s22, "phong.frag", &lit), Some(false));
        // The vertex shader given whole is no question.
        assert_eq!(is_starter(s22, "phong.vert", SPRING_2022_PHONG), None);
        let f24 = by_name("fall-2024").unwrap();
        let empty_vert = "#version 300 es\nprecision mediump float;\nin vec3 positionModel;\nout vec3 interpPositionWorld;\nvoid main() {\n    gl_Position = vec4(0, 0, 0, 1);\n}\n";
        assert_eq!(is_starter(f24, "myphong.vert", empty_vert), Some(true));
        // Fall 2022's outline starter computes a world normal it does not use.
        let f22 = by_name("fall-2022").unwrap();
        let outline = "#version 300 es\nprecision mediump float;\nuniform mat4 modelMatrix;\nuniform mat4 viewMatrix;\nuniform mat4 projectionMatrix;\nuniform mat4 normalMatrix;\nuniform float thickness;\nin vec3 position;\nin vec3 normal;\nvoid main() {\n    vec3 w = (modelMatrix * vec4(position, 1)).xyz;\n    vec3 n = normalize((normalMatrix * vec4(normal, 0)).xyz);\n    gl_Position = projectionMatrix * viewMatrix * vec4(w, 1);\n}\n";
        assert_eq!(is_starter(f22, "outline.vert", outline), Some(true));
        let moved = outline.replace("vec4(w, 1)", "vec4(w + thickness * n, 1)");
        assert_eq!(is_starter(f22, "outline.vert", &moved), Some(false));
        let constant = outline.replace(
            "gl_Position = projectionMatrix * viewMatrix * vec4(w, 1);",
            "n = normalize(n);\n    gl_Position = projectionMatrix * viewMatrix * vec4(w + 0.02 * n, 1);",
        );
        assert_eq!(is_starter(f22, "outline.vert", &constant), Some(false));
    }

    #[test]
    fn every_solution_is_modified() {
        for term in TERMS.iter().filter(|t| t.era == Era::WebGl2) {
            for file in term.writes {
                if let Some(text) = solution(term, file) {
                    assert_eq!(
                        is_starter(term, file, &text),
                        Some(false),
                        "{} {file}",
                        term.name
                    );
                }
            }
        }
    }
}
