//! What GLSL ES 3.00 refuses that naga's GLSL front end (desktop GLSL 4.50) takes: implicit
//! conversions. GLSL 4.50 converts an `int` to a `float` where a float is needed
//! (`max(x, 0)`, `float y = 1;`, `x > 0`); GLSL ES 3.00 converts nothing, and WebGL2 refuses
//! the file. naga records each implicit conversion as an expression whose source span is the
//! converted operand alone: a float literal spelled as an integer (`0`), or a conversion of
//! an integer expression (`i`) with no constructor around it. Constructors (`vec3(1, 0, 0)`,
//! `float(i)`) convert their arguments in GLSL ES too, and are left alone; an operand inside
//! a constructor's argument (`vec4(x * 2)`) is not.

use naga::{Expression, Literal, ScalarKind};

/// GLSL's constructor names: their arguments may be of any scalar type.
fn is_constructor(name: &str) -> bool {
    matches!(name, "float" | "int" | "uint" | "bool")
        || ["vec", "ivec", "uvec", "bvec", "mat"].iter().any(|p| {
            name.strip_prefix(p).is_some_and(|rest| {
                !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit() || c == 'x')
            })
        })
}

/// The name of the call whose argument list encloses byte `at` of `text`, if any (the nearest
/// unclosed `(` before it, within the statement).
fn enclosing_call(text: &str, at: usize) -> Option<&str> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut k = at;
    while k > 0 {
        k -= 1;
        match b[k] {
            b')' | b']' => depth += 1,
            b'[' if depth == 0 => return None,
            b'(' if depth == 0 => {
                let end = text[..k].trim_end().len();
                let start = text[..end]
                    .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .map_or(0, |p| p + 1);
                return Some(&text[start..end]);
            }
            b'(' | b'[' => depth -= 1,
            b';' | b'{' | b'}' if depth == 0 => return None,
            _ => {}
        }
    }
    None
}

/// Whether `token` is an integer literal as written (`0`, `16`, `0x10`, `1u`).
fn integer_literal(token: &str) -> bool {
    let t = token.trim_end_matches(['u', 'U']);
    !t.is_empty()
        && (t.chars().all(|c| c.is_ascii_digit())
            || t.strip_prefix("0x")
                .or_else(|| t.strip_prefix("0X"))
                .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit())))
}

/// One implicit conversion: where its operand starts in the translated text, the operand as
/// written, and what is converted to what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Conversion {
    /// Byte offset in the text naga compiled.
    pub at: usize,
    /// The operand as written.
    pub operand: String,
    /// `true` for an integer literal, `false` for an integer expression.
    pub literal: bool,
}

impl Conversion {
    /// The sentence for the student.
    pub fn message(&self) -> String {
        if self.literal {
            format!(
                "`{0}` is an int where a float is needed, and GLSL ES 3.00 converts no type implicitly (WebGL2 refuses this): write `{0}.0`",
                self.operand.trim_end_matches(['u', 'U'])
            )
        } else {
            format!(
                "`{0}` is an integer where a float is needed, and GLSL ES 3.00 converts no type implicitly (WebGL2 refuses this): write `float({0})`",
                self.operand
            )
        }
    }
}

/// The implicit conversions in `module`, compiled from `text`, in the order of the text.
pub fn implicit_conversions(module: &naga::Module, text: &str) -> Vec<Conversion> {
    let mut out = Vec::new();
    let mut look = |e: &Expression, span: naga::Span| {
        let Some(range) = span.to_range() else {
            return;
        };
        let Some(written) = text.get(range.clone()) else {
            return;
        };
        let literal = match e {
            Expression::Literal(Literal::F32(_) | Literal::F64(_))
                if integer_literal(written.trim()) =>
            {
                true
            }
            Expression::As {
                kind: ScalarKind::Float,
                convert: Some(_),
                ..
            } if !written
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .next()
                .is_some_and(is_constructor) =>
            {
                false
            }
            _ => return,
        };
        // A whole argument of a constructor is converted by the constructor: legal.
        let before = text[..range.start].trim_end();
        let after = text[range.end..].trim_start();
        let whole_argument = (before.ends_with('(') || before.ends_with(','))
            && (after.starts_with(')') || after.starts_with(','));
        if whole_argument && enclosing_call(text, range.start).is_some_and(is_constructor) {
            return;
        }
        out.push(Conversion {
            at: range.start,
            operand: written.trim().to_string(),
            literal,
        });
    };
    for (h, e) in module.global_expressions.iter() {
        look(e, module.global_expressions.get_span(h));
    }
    let functions = module
        .functions
        .iter()
        .map(|(_, f)| f)
        .chain(module.entry_points.iter().map(|ep| &ep.function));
    for f in functions {
        for (h, e) in f.expressions.iter() {
            look(e, f.expressions.get_span(h));
        }
    }
    out.sort_by_key(|c| c.at);
    out.dedup_by_key(|c| c.at);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn conversions(body: &str) -> Vec<String> {
        let text = format!(
            "#version 450\nprecision mediump float;\nlayout(location = 0) out vec4 c;\nfloat g(float a) {{ return a; }}\nvoid main() {{\n{body}\n}}\n"
        );
        let module = naga::front::glsl::Frontend::default()
            .parse(
                &naga::front::glsl::Options::from(naga::ShaderStage::Fragment),
                &text,
            )
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&text)));
        implicit_conversions(&module, &text)
            .into_iter()
            .map(|c| c.operand)
            .collect()
    }

    #[test]
    fn an_int_where_a_float_is_needed_is_found() {
        assert_eq!(conversions("float x = 1; c = vec4(x);"), ["1"]);
        assert_eq!(
            conversions("vec3 n = vec3(1.0); c = vec4(max(dot(n, n), 0));"),
            ["0"]
        );
        assert_eq!(conversions("int i = 2; float w = i; c = vec4(w);"), ["i"]);
        assert_eq!(conversions("c = vec4(g(4));"), ["4"]);
        assert_eq!(conversions("float x = 0.5; c = vec4(x * 2);"), ["2"]);
    }

    #[test]
    fn constructors_and_float_literals_are_left_alone() {
        assert!(conversions(
            "vec3 a = vec3(1, 0, 0); float z = float(3) + 2.0f + 1e2 + 1.; int i = 2; c = vec4(a, float(i) + z);"
        )
        .is_empty());
        assert!(conversions("mat3 m = mat3(1); c = vec4(m[0], 1);").is_empty());
    }
}
