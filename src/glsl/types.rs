//! naga's types in GLSL's names (`vec4`, `mat3`, `sampler2D`), for messages: from naga's own
//! types, and from the Rust `Debug` text of them that some of naga's messages hold, so that no
//! message shows a student Rust's notation.

use naga::{ImageClass, ImageDimension, Scalar, ScalarKind, TypeInner};

/// GLSL's name of a naga type; `types` names what a pointer or array refers to.
pub fn glsl_name(inner: &TypeInner, types: &naga::UniqueArena<naga::Type>) -> String {
    if let Some(name) = plain_name(inner) {
        return name;
    }
    match *inner {
        TypeInner::Pointer { base, .. } => glsl_name(&types[base].inner, types),
        TypeInner::ValuePointer {
            size: Some(size),
            scalar,
            ..
        } => vector_name(size as u8, scalar),
        TypeInner::ValuePointer {
            size: None, scalar, ..
        } => scalar_name(scalar).to_string(),
        TypeInner::Array { base, size, .. } => {
            let base = glsl_name(&types[base].inner, types);
            match size {
                naga::ArraySize::Constant(n) => format!("{base}[{n}]"),
                _ => format!("{base}[]"),
            }
        }
        TypeInner::Struct { .. } => types
            .iter()
            .find(|(_, t)| t.inner == *inner)
            .and_then(|(_, t)| t.name.clone())
            .map_or_else(|| "a struct".into(), |name| format!("struct {name}")),
        _ => "a value of a type GLSL has no name for".into(),
    }
}

/// GLSL's name of a type that refers to no other: a scalar, vector, matrix, sampler.
pub fn plain_name(inner: &TypeInner) -> Option<String> {
    Some(match *inner {
        TypeInner::Scalar(s) | TypeInner::Atomic(s) => scalar_name(s).to_string(),
        TypeInner::Vector { size, scalar } => vector_name(size as u8, scalar),
        TypeInner::Matrix {
            columns,
            rows,
            scalar,
        } => matrix_name(columns as u8, rows as u8, scalar),
        TypeInner::Image {
            dim,
            arrayed,
            class,
        } => sampler_name(dim, arrayed, class),
        TypeInner::Sampler { comparison } => {
            if comparison {
                "samplerShadow".into()
            } else {
                "sampler".into()
            }
        }
        _ => return None,
    })
}

/// `float`, `int`, `uint`, `bool`, `double`.
fn scalar_name(s: Scalar) -> &'static str {
    match (s.kind, s.width) {
        (ScalarKind::Float | ScalarKind::AbstractFloat, 8) => "double",
        (ScalarKind::Float, 2) => "float16_t",
        (ScalarKind::Float | ScalarKind::AbstractFloat, _) => "float",
        (ScalarKind::Sint | ScalarKind::AbstractInt, _) => "int",
        (ScalarKind::Uint, _) => "uint",
        (ScalarKind::Bool, _) => "bool",
    }
}

/// The letter before `vec` or `mat`: none for float, `i`, `u`, `b`, `d`.
fn prefix(s: Scalar) -> &'static str {
    match scalar_name(s) {
        "int" => "i",
        "uint" => "u",
        "bool" => "b",
        "double" => "d",
        "float16_t" => "f16",
        _ => "",
    }
}

fn vector_name(size: u8, scalar: Scalar) -> String {
    format!("{}vec{size}", prefix(scalar))
}

fn matrix_name(columns: u8, rows: u8, scalar: Scalar) -> String {
    if columns == rows {
        format!("{}mat{columns}", prefix(scalar))
    } else {
        format!("{}mat{columns}x{rows}", prefix(scalar))
    }
}

/// `sampler2D`, `isampler2DArray`, `sampler2DShadow`: the course's combined sampler types,
/// which the translation turns into a texture and a sampler.
fn sampler_name(dim: ImageDimension, arrayed: bool, class: ImageClass) -> String {
    let dim = match dim {
        ImageDimension::D1 => "1D",
        ImageDimension::D2 => "2D",
        ImageDimension::D3 => "3D",
        ImageDimension::Cube => "Cube",
    };
    let array = if arrayed { "Array" } else { "" };
    match class {
        ImageClass::Sampled { kind, multi } => {
            let p = match kind {
                ScalarKind::Sint => "i",
                ScalarKind::Uint => "u",
                _ => "",
            };
            let ms = if multi { "MS" } else { "" };
            format!("{p}sampler{dim}{ms}{array}")
        }
        ImageClass::Depth { .. } => format!("sampler{dim}{array}Shadow"),
        _ => format!("image{dim}{array}"),
    }
}

/// A parsed piece of Rust `Debug` text: a name with fields (`Vector { size: Quad, .. }`), a
/// name with items (`Scalar(..)`), or a bare word or number.
#[derive(Debug)]
enum Debug<'a> {
    Fields(&'a str, Vec<(&'a str, Debug<'a>)>),
    Items(&'a str, Vec<Debug<'a>>),
    Word(&'a str),
}

impl<'a> Debug<'a> {
    fn field(&self, name: &str) -> Option<&Debug<'a>> {
        match self {
            Debug::Fields(_, fields) => fields.iter().find(|(n, _)| *n == name).map(|(_, v)| v),
            _ => None,
        }
    }

    fn word(&self) -> Option<&'a str> {
        match self {
            Debug::Word(w) => Some(w),
            _ => None,
        }
    }

    /// A `Scalar { kind, width }` (or `Scalar(Scalar { .. })`).
    fn scalar(&self) -> Option<Scalar> {
        match self {
            Debug::Items("Scalar", items) if items.len() == 1 => items[0].scalar(),
            Debug::Fields("Scalar", _) => {
                let kind = match self.field("kind")?.word()? {
                    "Float" => ScalarKind::Float,
                    "Sint" => ScalarKind::Sint,
                    "Uint" => ScalarKind::Uint,
                    "Bool" => ScalarKind::Bool,
                    "AbstractInt" => ScalarKind::AbstractInt,
                    "AbstractFloat" => ScalarKind::AbstractFloat,
                    _ => return None,
                };
                let width = self.field("width")?.word()?.parse().ok()?;
                Some(Scalar { kind, width })
            }
            _ => None,
        }
    }
}

/// `Bi`, `Tri`, `Quad` as 2, 3, 4.
fn size(word: &str) -> Option<u8> {
    match word {
        "Bi" => Some(2),
        "Tri" => Some(3),
        "Quad" => Some(4),
        _ => None,
    }
}

/// GLSL's name for a parsed `Debug` text of a naga type, where it is one.
fn debug_name(d: &Debug<'_>) -> Option<String> {
    match d {
        Debug::Items("Scalar", _) | Debug::Fields("Scalar", _) => {
            d.scalar().map(|s| scalar_name(s).to_string())
        }
        Debug::Fields("Vector", _) => Some(vector_name(
            size(d.field("size")?.word()?)?,
            d.field("scalar")?.scalar()?,
        )),
        Debug::Fields("Matrix", _) => Some(matrix_name(
            size(d.field("columns")?.word()?)?,
            size(d.field("rows")?.word()?)?,
            d.field("scalar")?.scalar()?,
        )),
        Debug::Fields("ValuePointer", _) => {
            let scalar = d.field("scalar")?.scalar()?;
            match d.field("size")? {
                Debug::Items("Some", items) if items.len() == 1 => {
                    Some(vector_name(size(items[0].word()?)?, scalar))
                }
                _ => Some(scalar_name(scalar).to_string()),
            }
        }
        Debug::Fields("Image", _) => {
            let dim = match d.field("dim")?.word()? {
                "D1" => ImageDimension::D1,
                "D2" => ImageDimension::D2,
                "D3" => ImageDimension::D3,
                "Cube" => ImageDimension::Cube,
                _ => return None,
            };
            let arrayed = d.field("arrayed")?.word()? == "true";
            let class = match d.field("class")? {
                Debug::Fields("Depth", _) => ImageClass::Depth { multi: false },
                Debug::Fields("Sampled", _) => ImageClass::Sampled {
                    kind: ScalarKind::Float,
                    multi: false,
                },
                _ => ImageClass::External,
            };
            Some(sampler_name(dim, arrayed, class))
        }
        Debug::Fields("Sampler", _) => Some("sampler".into()),
        // Anything else naga prints of a type (a pointer, an array, a struct) refers to others
        // by handle: say what it is, not how naga spells it.
        Debug::Fields("Pointer", _) => Some("a pointer".into()),
        Debug::Fields("Array", _) => Some("an array".into()),
        Debug::Fields("Struct", _) => Some("a struct".into()),
        _ => None,
    }
}

/// Parses one `Debug` value at the start of `s`; returns it and the rest.
fn parse(s: &str) -> Option<(Debug<'_>, &str)> {
    let s = s.trim_start();
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.' || c == '-'))
        .unwrap_or(s.len());
    if end == 0 {
        return None;
    }
    let (name, rest) = s.split_at(end);
    let after = rest.trim_start();
    if let Some(mut body) = after.strip_prefix('{') {
        let mut fields = Vec::new();
        loop {
            body = body.trim_start();
            if let Some(r) = body.strip_prefix('}') {
                return Some((Debug::Fields(name, fields), r));
            }
            if let Some(r) = body.strip_prefix("..") {
                body = r;
                continue;
            }
            let colon = body.find(':')?;
            let field = body[..colon].trim();
            if !field.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return None;
            }
            let (value, r) = parse(&body[colon + 1..])?;
            fields.push((field, value));
            body = r.trim_start();
            body = body.strip_prefix(',').unwrap_or(body);
        }
    }
    if let Some(mut body) = rest.strip_prefix('(') {
        let mut items = Vec::new();
        loop {
            body = body.trim_start();
            if let Some(r) = body.strip_prefix(')') {
                return Some((Debug::Items(name, items), r));
            }
            let (value, r) = parse(body)?;
            items.push(value);
            body = r.trim_start();
            body = body.strip_prefix(',').unwrap_or(body);
        }
    }
    Some((Debug::Word(name), rest))
}

/// The names of naga's types that start a `Debug` text of one.
const TYPE_WORDS: [&str; 9] = [
    "Scalar",
    "Vector",
    "Matrix",
    "ValuePointer",
    "Pointer",
    "Image",
    "Sampler",
    "Array",
    "Struct",
];

/// `message` with every Rust `Debug` text of a naga type (`Vector { size: Quad, scalar:
/// Scalar { kind: Float, width: 4 } }`) and every WGSL name of one (`vec3<f32>`, `f32`)
/// replaced by GLSL's name (`vec4`, `vec3`, `float`).
pub fn in_glsl_names(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut rest = message;
    while !rest.is_empty() {
        // The next word.
        let start = rest
            .find(|c: char| c.is_ascii_alphanumeric() || c == '_')
            .unwrap_or(rest.len());
        out.push_str(&rest[..start]);
        rest = &rest[start..];
        if rest.is_empty() {
            break;
        }
        let word_end = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let word = &rest[..word_end];
        if TYPE_WORDS.contains(&word) {
            if let Some((name, after)) = parse(rest).and_then(|(d, after)| {
                matches!(d, Debug::Fields(..) | Debug::Items(..))
                    .then(|| debug_name(&d))
                    .flatten()
                    .map(|n| (n, after))
            }) {
                out.push_str(&name);
                rest = after;
                continue;
            }
        }
        if let Some((name, after)) = wgsl_name(rest) {
            out.push_str(&name);
            rest = after;
            continue;
        }
        out.push_str(word);
        rest = &rest[word_end..];
    }
    out
}

/// A WGSL type name at the start of `s` (`f32`, `vec3<f32>`, `mat4x4<f32>`), in GLSL's name.
fn wgsl_name(s: &str) -> Option<(String, &str)> {
    let scalar = |w: &str| match w {
        "f32" => Some(Scalar::F32),
        "f64" => Some(Scalar::F64),
        "i32" => Some(Scalar::I32),
        "u32" => Some(Scalar::U32),
        "bool" => Some(Scalar::BOOL),
        _ => None,
    };
    let word_end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    let word = &s[..word_end];
    if let Some(sc) = scalar(word) {
        return Some((scalar_name(sc).to_string(), &s[word_end..]));
    }
    let inner = s[word_end..].strip_prefix('<')?;
    let close = inner.find('>')?;
    let sc = scalar(&inner[..close])?;
    let after = &inner[close + 1..];
    let digit = |c: u8| (b'2'..=b'4').contains(&c).then_some(c - b'0');
    let b = word.as_bytes();
    match b {
        [b'v', b'e', b'c', n] => Some((vector_name(digit(*n)?, sc), after)),
        [b'm', b'a', b't', c, b'x', r] => Some((matrix_name(digit(*c)?, digit(*r)?, sc), after)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debug_text_of_types_reads_as_glsl() {
        assert_eq!(
            in_glsl_names("Cannot apply operation to Matrix { columns: Tri, rows: Tri, scalar: Scalar { kind: Float, width: 4 } } and Matrix { columns: Quad, rows: Bi, scalar: Scalar { kind: Float, width: 4 } }"),
            "Cannot apply operation to mat3 and mat4x2"
        );
        assert_eq!(
            in_glsl_names("(of type Vector { size: Quad, scalar: Scalar { kind: Float, width: 4 } }) and (of type Scalar(Scalar { kind: Bool, width: 1 }))"),
            "(of type vec4) and (of type bool)"
        );
        assert_eq!(
            in_glsl_names("Image { dim: D2, arrayed: false, class: Sampled { kind: Float, multi: false } }, Vector { size: Bi, scalar: Scalar { kind: Sint, width: 4 } }"),
            "sampler2D, ivec2"
        );
        assert_eq!(
            in_glsl_names("IncompatibleOperands(\"LogicalAnd(f32, _)\") vec3<f32> * mat4x3<f32>"),
            "IncompatibleOperands(\"LogicalAnd(float, _)\") vec3 * mat4x3"
        );
        // Words that only start like a type stay.
        assert_eq!(
            in_glsl_names("Scalar values, Vectors"),
            "Scalar values, Vectors"
        );
    }
}
