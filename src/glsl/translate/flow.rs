//! What a vertex stage's outputs are computed from, read from its text: enough to tell which
//! renamed varying carries the eye-space position and which the eye-space normal.
//!
//! GLSL links varyings by name, so `out vec3 P;` in `phong.vert` and `in vec3 P;` in
//! `phong.frag` are as legal as the course's `position_in_eye_space`. The harness must still
//! know what each one means to feed it (the shading kernel) or read it (the fragment capture).
//! Every assignment `name = expression` (and `+=`, a declaration with a value, a function's
//! `return`) makes `name` depend on every name in the expression; a function depends on every
//! name in its body, so a call brings them in. An output computed from the position attribute
//! and not the normal attribute is the eye-space position; from the normal and not the
//! position, the eye-space normal; anything else is left unnamed (the checks then say which
//! input they cannot feed). Conservative by construction: control flow only adds names.

use std::collections::{BTreeMap, BTreeSet};

use super::lex::{tokens, Token};

/// The first part of a token (`p.xyz` is `p`), where the token is a name.
fn name_of<'a>(t: &Token<'a>) -> Option<&'a str> {
    let head = t.text.split('.').next().unwrap_or("");
    let first = head.chars().next()?;
    (first.is_ascii_alphabetic() || first == '_').then_some(head)
}

/// For each name the code (comments and directives blanked) assigns, the names its value is
/// computed from, directly or through other names: the transitive closure of the assignments.
pub(crate) fn sources(
    code: &str,
    statements: &[(usize, usize)],
) -> BTreeMap<String, BTreeSet<String>> {
    let mut direct: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for &(start, end) in statements {
        let toks = tokens(code, start, end);
        let Some(open) = toks.iter().position(|t| t.text == "{") else {
            continue;
        };
        // A function definition: `TYPE NAME ( ... ) { body }`.
        let Some(function) = toks[..open]
            .iter()
            .rposition(|t| t.text == "(")
            .and_then(|p| p.checked_sub(1))
            .and_then(|p| name_of(&toks[p]))
        else {
            continue;
        };
        let body = &toks[open..];
        let all: BTreeSet<String> = body.iter().filter_map(name_of).map(String::from).collect();
        direct.entry(function.to_string()).or_default().extend(all);
        for statement in body.split(|t| t.text == ";" || t.text == "{" || t.text == "}") {
            let Some(target) = assigned(statement) else {
                continue;
            };
            let from = statement
                .iter()
                .filter_map(name_of)
                .filter(|n| *n != target)
                .map(String::from);
            direct.entry(target.to_string()).or_default().extend(from);
        }
    }
    // The closure: repeat until nothing grows (each round adds at least one name, so it ends).
    let mut closed = direct.clone();
    loop {
        let mut grew = false;
        let names: Vec<String> = closed.keys().cloned().collect();
        for name in names {
            let reach: BTreeSet<String> = closed[&name]
                .iter()
                .filter_map(|n| closed.get(n))
                .flatten()
                .cloned()
                .collect();
            let set = closed.get_mut(&name).expect("a key of the map");
            let before = set.len();
            set.extend(reach);
            grew |= set.len() > before;
        }
        if !grew {
            return closed;
        }
    }
}

/// The name a statement assigns to: the last name before its first lone `=` (or `+=`, ...).
fn assigned<'a>(statement: &[Token<'a>]) -> Option<&'a str> {
    let text = |k: usize| statement.get(k).map_or("", |t| t.text);
    let eq = (0..statement.len()).find(|&k| {
        text(k) == "="
            && text(k + 1) != "="
            && (k == 0 || !["=", "!", "<", ">"].contains(&text(k - 1)))
    })?;
    statement[..eq].iter().rev().find_map(name_of)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glsl::translate::lex::statements;

    fn deps(code: &str, name: &str) -> BTreeSet<String> {
        sources(code, &statements(code))
            .remove(name)
            .unwrap_or_default()
    }

    #[test]
    fn an_output_depends_on_what_it_is_computed_from_through_locals() {
        let code = "in vec3 vertex; in vec3 normal; out vec3 P; out vec3 N;\n\
                    void main() { vec4 p = mv * vec4(vertex, 1.0); P = p.xyz;\n\
                    N = normalize((nm * vec4(normal, 0.0)).xyz); }";
        let p = deps(code, "P");
        assert!(
            p.contains("vertex") && p.contains("mv") && !p.contains("normal"),
            "{p:?}"
        );
        let n = deps(code, "N");
        assert!(n.contains("normal") && !n.contains("vertex"), "{n:?}");
    }

    #[test]
    fn a_helper_function_brings_in_what_its_body_reads() {
        let code = "vec3 eye() { return (mv * vec4(vertex, 1.0)).xyz; }\n\
                    void main() { if (true) { P = eye(); } else { P += vec3(0.0); } }";
        assert!(deps(code, "P").contains("vertex"));
    }

    #[test]
    fn comparisons_are_not_assignments() {
        let code = "void main() { bool b = x == y; if (a <= c) { q = r; } }";
        assert!(deps(code, "b").contains("x"));
        assert!(!deps(code, "a").contains("c"));
        assert!(deps(code, "q").contains("r"));
    }
}
