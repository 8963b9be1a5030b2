//! What a shading kernel instruments besides `pow` and `normalize` (which the prelude takes
//! over by name): every division's divisor and every ramp lookup's coordinate, so that a
//! division by zero and a NaN texture coordinate get the value the kernel gives what GLSL
//! leaves undefined ([`super::Undefined`]), the same on every adapter.
//!
//! Operators cannot be renamed by a `#define`, so the divisor is wrapped where it stands:
//! `a / b.x` becomes `a / artrender_divisor(b.x)`, `x /= y + z` becomes
//! `x /= artrender_divisor(y + z)`, and `texture(ramp, uv)` becomes
//! `artrender_sampled(texture(ramp, artrender_coordinate(uv)))`: the coordinate flags a NaN,
//! and the lookup's result is then the undefined value, whatever the sampler made of it. The divisor of `/` is the unary expression after
//! it (unary operators, then a name, number or parenthesised expression, then calls, indexing
//! and swizzles), which binds tighter than anything to its right.

use super::lex::{tokens, Token};

/// The lookups whose second argument is a texture coordinate.
const LOOKUPS: [&str; 4] = ["texture", "texture2D", "textureLod", "texture2DLod"];

/// Insertions into the code (comments and directives blanked, the student's offsets): byte
/// offset and text, in no particular order.
pub(crate) fn insertions(code: &str) -> Vec<(usize, &'static str)> {
    let toks = tokens(code, 0, code.len());
    let end_of = |k: usize| toks[k].at + toks[k].text.len();
    let mut out = Vec::new();
    let mut wrap = |first: usize, last: usize, open: &'static str| {
        out.push((toks[first].at, open));
        out.push((end_of(last), ")"));
    };
    // Only inside function bodies, and not in a `const` declaration: a constant expression
    // cannot call a function.
    let (mut depth, mut constant) = (0usize, false);
    for k in 0..toks.len() {
        match toks[k].text {
            "{" => depth += 1,
            "}" => depth = depth.saturating_sub(1),
            _ => {}
        }
        if ["{", "}", ";"].contains(&toks[k].text) {
            constant = false;
            continue;
        }
        if toks[k].text == "const" {
            constant = true;
        }
        if depth == 0 || constant {
            continue;
        }
        match toks[k].text {
            "/" if toks.get(k + 1).is_some_and(|t| t.text == "=") => {
                // `x /= ...;`: the whole right-hand side.
                let start = k + 2;
                let Some(stop) = statement_end(&toks, start) else {
                    continue;
                };
                if stop > start {
                    wrap(start, stop - 1, "artrender_divisor(");
                }
            }
            "/" => {
                if let Some(stop) = unary_end(&toks, k + 1) {
                    wrap(k + 1, stop - 1, "artrender_divisor(");
                }
            }
            name if LOOKUPS.contains(&name) && toks.get(k + 1).is_some_and(|t| t.text == "(") => {
                let Some(close) = matching(&toks, k + 1) else {
                    continue;
                };
                // The lookup's result, and its second argument: from the first comma at
                // depth 1 to the next one.
                wrap(k, close, "artrender_sampled(");
                let commas = top_level_commas(&toks, k + 1, close);
                if let Some(&first) = commas.first() {
                    let stop = commas.get(1).copied().unwrap_or(close);
                    if stop > first + 1 {
                        wrap(first + 1, stop - 1, "artrender_coordinate(");
                    }
                }
            }
            _ => {}
        }
    }
    out
}

/// The index of the bracket that closes the one at `open`.
fn matching(toks: &[Token], open: usize) -> Option<usize> {
    let mut depth = 0usize;
    for (k, t) in toks.iter().enumerate().skip(open) {
        match t.text {
            "(" | "[" => depth += 1,
            ")" | "]" => {
                depth = depth.checked_sub(1)?;
                if depth == 0 {
                    return Some(k);
                }
            }
            _ => {}
        }
    }
    None
}

/// The commas directly inside the brackets at `open` and `close`.
fn top_level_commas(toks: &[Token], open: usize, close: usize) -> Vec<usize> {
    let mut depth = 0usize;
    let mut out = Vec::new();
    for (k, t) in toks.iter().enumerate().take(close).skip(open + 1) {
        match t.text {
            "(" | "[" => depth += 1,
            ")" | "]" => depth = depth.saturating_sub(1),
            "," if depth == 0 => out.push(k),
            _ => {}
        }
    }
    out
}

/// The index after the expression that starts at `start` and ends the statement: the next `;`
/// (or unmatched closing bracket) at its own depth.
fn statement_end(toks: &[Token], start: usize) -> Option<usize> {
    let mut depth = 0usize;
    for (k, t) in toks.iter().enumerate().skip(start) {
        match t.text {
            "(" | "[" => depth += 1,
            ")" | "]" if depth == 0 => return Some(k),
            ")" | "]" => depth -= 1,
            ";" | "," if depth == 0 => return Some(k),
            _ => {}
        }
    }
    None
}

/// The index after the unary expression that starts at `start`, if one does.
fn unary_end(toks: &[Token], start: usize) -> Option<usize> {
    let text = |k: usize| toks.get(k).map_or("", |t| t.text);
    let mut k = start;
    while ["-", "+", "!", "~"].contains(&text(k)) {
        k += 1;
    }
    let first = text(k).chars().next()?;
    if text(k) == "(" {
        k = matching(toks, k)? + 1;
    } else if first.is_ascii_alphanumeric() || first == '_' || first == '.' {
        // A number with a signed exponent is three tokens: `1e`, `-`, `3`.
        let exponent = first.is_ascii_digit()
            && (text(k).ends_with('e') || text(k).ends_with('E'))
            && ["-", "+"].contains(&text(k + 1));
        k += if exponent { 3 } else { 1 };
    } else {
        return None;
    }
    loop {
        match text(k) {
            "(" | "[" => k = matching(toks, k)? + 1,
            t if t.starts_with('.') => k += 1,
            _ => return Some(k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The code inside a function body, instrumented (the wrapper taken off again).
    fn apply(code: &str) -> String {
        if code.contains("main") {
            return apply_whole(code);
        }
        let whole = apply_whole(&format!("void f() {{ {code} }}"));
        whole["void f() { ".len()..whole.len() - 2].to_string()
    }

    /// As the translation applies them: in the order of the text, closing brackets first
    /// where two meet, otherwise in the order they were found.
    fn apply_whole(code: &str) -> String {
        let mut ins = insertions(code);
        ins.sort_by_key(|(at, text)| (*at, *text != ")"));
        let mut out = String::new();
        let mut last = 0;
        for (at, text) in ins {
            out.push_str(&code[last..at]);
            out.push_str(text);
            last = at;
        }
        out.push_str(&code[last..]);
        out
    }

    #[test]
    fn constant_expressions_are_left_alone() {
        let code =
            "const float k = 1.0 / 3.0;\nvoid main() { const float j = 1.0 / 2.0; a = b / c; }";
        assert_eq!(
            apply(code),
            "const float k = 1.0 / 3.0;\nvoid main() { const float j = 1.0 / 2.0; a = b / artrender_divisor(c); }"
        );
    }

    #[test]
    fn every_divisor_is_wrapped_and_nothing_else() {
        assert_eq!(apply("a = b / c;"), "a = b / artrender_divisor(c);");
        assert_eq!(
            apply("a = b * c / -d.xyz[1] + e;"),
            "a = b * c / artrender_divisor(-d.xyz[1]) + e;"
        );
        assert_eq!(
            apply("a = f(x) / (y - z) / g(w).x;"),
            "a = f(x) / artrender_divisor((y - z)) / artrender_divisor(g(w).x);"
        );
        assert_eq!(apply("x /= y + z;"), "x /= artrender_divisor(y + z);");
        assert_eq!(
            apply("a = 1e-3 / 2.0;"),
            "a = 1e-3 / artrender_divisor(2.0);"
        );
        assert_eq!(apply("a = b + c;"), "a = b + c;");
    }

    #[test]
    fn a_lookups_coordinate_is_wrapped() {
        assert_eq!(
            apply("c = texture(ramp, vec2(u / 2.0, 0.5)).rgb;"),
            "c = artrender_sampled(texture(ramp, artrender_coordinate(vec2(u / artrender_divisor(2.0), 0.5)))).rgb;"
        );
        assert_eq!(
            apply("c = textureLod(ramp, uv, 0.0);"),
            "c = artrender_sampled(textureLod(ramp, artrender_coordinate(uv), 0.0));"
        );
        assert_eq!(
            apply("c = a / texture(ramp, uv).r;"),
            "c = a / artrender_divisor(artrender_sampled(texture(ramp, artrender_coordinate(uv))).r);"
        );
    }
}
