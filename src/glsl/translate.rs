//! The translation step: the course's GLSL dialect brought to what naga's GLSL front end takes.
//!
//! The course's files are `#version 330` with loose `uniform` declarations, `in`/`out`
//! variables without locations and combined `sampler2D` uniforms. naga takes `#version 450`
//! with uniforms in blocks that have a binding, varyings with locations, and separate textures
//! and samplers. The translation:
//!
//! - rewrites the `#version` line to `#version 450`;
//! - removes each loose uniform declaration and declares the uniform instead as a member of a
//!   block with the layout of artrender's `Frame` (group 0, binding 0) or `Shading` (group 0,
//!   binding 1) uniform structs, in their order, so the renderer's own uniform buffers feed the
//!   student's shader; members the file does not declare are named `artrender_unused_*`;
//! - declares each `sampler2D` as a `texture2D` of the ramp group (group 1) and one shared
//!   `sampler`, and `#define`s the student's name as `sampler2D(texture, sampler)`;
//! - gives vertex inputs without a location the course app's location for their name, and
//!   assigns varying locations by name (the vertex stage's outputs, in declaration order, with
//!   the eye-space position at 0 and the eye-space normal at 1), the fragment output location 0;
//! - renames the GLSL 1.x texture lookups (`texture2D`, ...) that GL drivers still compile at
//!   `#version 330` to their 1.30 names, padded with spaces so every column stays, with a
//!   warning; and declares a fragment input the vertex stage does not write as a private
//!   variable set to zero, with a warning (GL links it: unread, it is harmless; read, its value
//!   is undefined, and the checks judge what the shader makes of zero).
//!
//! Which name means what is the [`Dialect`]'s table ([`crate::glsl::dialect`]): the translation
//! itself knows only meanings, so every message speaks the student's own names.
//!
//! Everything added goes on lines after the `#version` line; every other line keeps its number,
//! so [`Translated::original_line`] maps any error back to the student's own line.
//!
//! Two further modes let the harness look inside the student's stages without any change to
//! their file: the student's `main` is renamed by a `#define` and called from a `main` the
//! translation appends, which then writes what the harness reads (see [`Mode`]).

mod flow;
pub(crate) mod instrument;
pub(crate) mod lex;

use crate::glsl::dialect::{Block, Dialect, Kind, Meaning, Slot, SLOTS};
pub use lex::TranslateError;
use lex::{blank_directives, parse_statement, statements, strip_comments, tokens, Decl, Statement};

/// The stage a file is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// A vertex shader (`.vert`).
    Vertex,
    /// A fragment shader (`.frag`).
    Fragment,
}

/// What the translated shader does beside the student's own code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Exactly what the course app runs.
    Render,
    /// Fragment: writes the student's colour and the interpolated `position_in_eye_space` and
    /// `normal_in_eye_space` it shaded, as bit patterns, to three `Rgba32Uint` targets.
    /// Vertex: also writes `gl_Position` into a storage buffer (group 1, binding 0) at the
    /// vertex's index, in the layout of artrender's `OutlineResult` (only `clip` is written).
    Capture,
    /// Fragment only: the student's inputs and uniforms become plain variables that the appended
    /// `main` sets from a buffer of shading cases (group 0, binding 0) at the pixel's index
    /// (`y · width + x`), so a full-screen draw runs the shading on arbitrary inputs. The colour
    /// goes out as bit patterns to one `Rgba32Uint` target. What GLSL leaves undefined gets
    /// the value `undefined` stands for (see [`Undefined`]).
    Kernel {
        /// The width of the target in pixels.
        width: u32,
        /// The value of what GLSL leaves undefined.
        undefined: Undefined,
    },
}

/// What a shading kernel gives the value of [`Undefined`], in a student's words.
pub const UNDEFINED_RESULTS: &str = "pow of a negative number or of 0 with an exponent ≤ 0, normalize of a zero vector, a division by zero, or a texture coordinate that is NaN";

/// The value a shading kernel gives what GLSL leaves undefined: `pow(x, y)` for x < 0, or for
/// x = 0 and y ≤ 0, `normalize` of a zero vector, a lookup at a NaN texture coordinate, and
/// (as NaN, or as a quotient of 0 where this is a number) a division by zero. GPUs differ
/// there (NaN on most, the sampler's edge once a NaN reaches a ramp's coordinate, any value by
/// the specification), so the shading check runs the student's file with each of these, and a
/// colour that depends on the choice is wrong on some GPU: it fails on every one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undefined {
    /// A quiet NaN, what most GPUs give.
    Nan,
    /// 0.5: a number, which a clamp keeps and a ramp reads.
    Half,
}

impl Undefined {
    /// Both, the NaN first.
    pub const ALL: [Undefined; 2] = [Undefined::Nan, Undefined::Half];

    /// The value as a GLSL expression.
    fn glsl(self) -> &'static str {
        match self {
            Undefined::Nan => "uintBitsToFloat(0x7fc00000u)",
            Undefined::Half => "0.5",
        }
    }

    /// The value in words.
    pub fn words(self) -> &'static str {
        match self {
            Undefined::Nan => "NaN",
            Undefined::Half => "a number (0.5, or a quotient of 0 for a division by zero)",
        }
    }
}

/// The prelude of a kernel: `pow` and `normalize` that give `undefined` where GLSL leaves the
/// result undefined, defined before the names are taken over, one line each.
pub(crate) fn undefined_prelude(undefined: Undefined) -> Vec<String> {
    let mut lines = vec![
        format!("float artrender_undefined() {{ return {}; }}", undefined.glsl()),
        "float artrender_pow(float x, float y) { return (x < 0.0 || (x == 0.0 && y <= 0.0)) ? artrender_undefined() : pow(x, y); }".to_string(),
        "vec2 artrender_pow(vec2 x, vec2 y) { return vec2(artrender_pow(x.x, y.x), artrender_pow(x.y, y.y)); }".to_string(),
        "vec3 artrender_pow(vec3 x, vec3 y) { return vec3(artrender_pow(x.x, y.x), artrender_pow(x.y, y.y), artrender_pow(x.z, y.z)); }".to_string(),
        "vec4 artrender_pow(vec4 x, vec4 y) { return vec4(artrender_pow(x.xy, y.xy), artrender_pow(x.zw, y.zw)); }".to_string(),
    ];
    for n in 2..=4 {
        lines.push(format!(
            "vec{n} artrender_normalize(vec{n} v) {{ return dot(v, v) == 0.0 ? vec{n}(artrender_undefined()) : normalize(v); }}"
        ));
    }
    // A division by zero: NaN, or where the undefined value is a number, a quotient of 0 (the
    // divisor infinite); integer divisions are left as they are.
    let zero_divisor = match undefined {
        Undefined::Nan => "uintBitsToFloat(0x7fc00000u)",
        Undefined::Half => "uintBitsToFloat(0x7f800000u)",
    };
    lines.push(format!(
        "float artrender_divisor(float y) {{ return y == 0.0 ? {zero_divisor} : y; }}"
    ));
    lines.push("vec2 artrender_divisor(vec2 y) { return vec2(artrender_divisor(y.x), artrender_divisor(y.y)); }".into());
    lines.push("vec3 artrender_divisor(vec3 y) { return vec3(artrender_divisor(y.x), artrender_divisor(y.y), artrender_divisor(y.z)); }".into());
    lines.push("vec4 artrender_divisor(vec4 y) { return vec4(artrender_divisor(y.xy), artrender_divisor(y.zw)); }".into());
    for t in [
        "int", "ivec2", "ivec3", "ivec4", "uint", "uvec2", "uvec3", "uvec4",
    ] {
        lines.push(format!("{t} artrender_divisor({t} y) {{ return y; }}"));
    }
    // A lookup at a NaN texture coordinate: whatever the sampler gives, its result is the
    // undefined value (the coordinate raises a flag that the lookup's result reads).
    lines.push("bool artrender_nan_coordinate = false;".into());
    lines.push("vec2 artrender_coordinate(vec2 uv) { if (isnan(uv.x) || isnan(uv.y)) { artrender_nan_coordinate = true; } return uv; }".into());
    lines.push("vec4 artrender_sampled(vec4 v) { bool nan = artrender_nan_coordinate; artrender_nan_coordinate = false; return nan ? vec4(artrender_undefined()) : v; }".into());
    lines.push("#define pow artrender_pow".into());
    lines.push("#define normalize artrender_normalize".into());
    lines
}

/// A construct GL drivers accept that the translation accepts too, but that is deprecated or
/// not portable: where it is (1-based) and what is wrong with it.
pub type Warning = TranslateError;

/// The GLSL 1.x texture lookups a GL 3.3 core driver still compiles below `#version 420`
/// (Mesa and NVIDIA do), and their GLSL 1.30 names. Each new name is no longer than the old,
/// so the rename pads with spaces and keeps every column.
pub const OLD_TEXTURE_FUNCTIONS: [(&str, &str); 13] = [
    ("texture1D", "texture"),
    ("texture1DProj", "textureProj"),
    ("texture1DLod", "textureLod"),
    ("texture1DProjLod", "textureProjLod"),
    ("texture2D", "texture"),
    ("texture2DProj", "textureProj"),
    ("texture2DLod", "textureLod"),
    ("texture2DProjLod", "textureProjLod"),
    ("texture3D", "texture"),
    ("texture3DProj", "textureProj"),
    ("texture3DLod", "textureLod"),
    ("textureCube", "texture"),
    ("textureCubeLod", "textureLod"),
];

/// What `gl_FragColor` is renamed to: a name of the same length, so every column stays.
const FRAG_COLOR: &str = "artrender_fc";

/// The first `#version` where the GLSL 1.x texture lookups are gone from the core profile.
pub const OLD_TEXTURE_FUNCTIONS_REMOVED: u32 = 420;

/// What a fragment stage is linked with: the vertex stage's outputs (name, location) and its
/// file's name, for messages. Unused in [`Mode::Kernel`], which feeds the inputs itself.
#[derive(Clone, Copy, Debug, Default)]
pub struct Link<'a> {
    /// The vertex stage's outputs.
    pub varyings: &'a [(String, u32)],
    /// The vertex stage's file name.
    pub vertex_file: &'a str,
}

/// The translated text and how its lines map to the student's.
#[derive(Clone, Debug)]
pub struct Translated {
    /// The GLSL naga compiles.
    pub text: String,
    /// The student's lines up to and including `#version`.
    head: u32,
    /// Lines the translation inserted after them.
    inserted: u32,
    /// The student's line count: lines past it were appended by the translation.
    lines: u32,
    /// A vertex stage's outputs and the locations they were given.
    pub outputs: Vec<(String, u32)>,
    /// What was accepted with a warning, at the student's lines.
    pub warnings: Vec<Warning>,
}

impl Translated {
    /// A translation whose first `head` lines are the student's, followed by `inserted` lines
    /// of its own, then the rest of the student's `lines` lines and, past them, appended text.
    pub(crate) fn new(
        text: String,
        (head, inserted, lines): (u32, u32, u32),
        outputs: Vec<(String, u32)>,
        warnings: Vec<Warning>,
    ) -> Translated {
        Translated {
            text,
            head,
            inserted,
            lines,
            outputs,
            warnings,
        }
    }

    /// The student's line for a line of the translated text, or `None` for a line the
    /// translation added.
    pub fn original_line(&self, line: u32) -> Option<u32> {
        let original = if line <= self.head {
            line
        } else if line <= self.head + self.inserted {
            return None;
        } else {
            line - self.inserted
        };
        (original <= self.lines).then_some(original)
    }
}

/// The declarations a replacement for `statement` writes, on one line.
fn declare(decls: &[&Decl], render: impl Fn(&Decl) -> String) -> String {
    decls
        .iter()
        .map(|d| render(d))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Whether `name` is used anywhere in `code` outside the byte range `skip` (its declaration):
/// GL's "statically used".
pub(crate) fn used_outside(code: &str, name: &str, skip: (usize, usize)) -> bool {
    tokens(code, 0, code.len()).iter().any(|t| {
        (t.at < skip.0 || t.at >= skip.1)
            && (t.text == name
                || t.text
                    .strip_prefix(name)
                    .is_some_and(|rest| rest.starts_with('.')))
    })
}

/// GLSL's type names a local declaration of a variable may start with.
const TYPES: [&str; 16] = [
    "float", "int", "uint", "bool", "vec2", "vec3", "vec4", "ivec2", "ivec3", "ivec4", "mat2",
    "mat3", "mat4", "bvec2", "bvec3", "bvec4",
];

/// The error for an assignment to `d` outside its declaration (`skip`), where there is one:
/// "`name` is WHAT (GL refuses this too)" at the assignment.
pub(crate) fn refuse_assignment(
    code: &str,
    d: &Decl,
    skip: (usize, usize),
    what: &str,
) -> Result<(), TranslateError> {
    match assigned_at(code, &d.name, skip) {
        None => Ok(()),
        Some(at) => {
            let (line, column) = lex::position(code, at);
            Err(TranslateError {
                line,
                column,
                message: format!("`{}` is {what} (GL refuses this too)", d.name),
            })
        }
    }
}

/// Where the code outside `skip` assigns to `name` (`name = `, `name.x = `, `name += `,
/// `name++`, `++name`), unless it declares a variable of that name of its own (a local that
/// hides it): the byte offset of the name.
fn assigned_at(code: &str, name: &str, skip: (usize, usize)) -> Option<usize> {
    let toks = tokens(code, 0, code.len());
    let text = |k: usize| toks.get(k).map_or("", |t| t.text);
    let outside = |k: usize| toks[k].at < skip.0 || toks[k].at >= skip.1;
    let is_name = |k: usize| {
        text(k) == name
            || text(k)
                .strip_prefix(name)
                .is_some_and(|rest| rest.starts_with('.'))
    };
    let hidden =
        (1..toks.len()).any(|k| outside(k) && text(k) == name && TYPES.contains(&text(k - 1)));
    if hidden {
        return None;
    }
    (0..toks.len()).find_map(|k| {
        if !outside(k) || !is_name(k) {
            return None;
        }
        let (a, b) = (text(k + 1), text(k + 2));
        let before = (k >= 2).then(|| (text(k - 2), text(k - 1)));
        let assigns = (a == "=" && b != "=")
            || (["+", "-", "*", "/"].contains(&a) && b == "=")
            || ((a == "+" && b == "+") || (a == "-" && b == "-"))
            || matches!(before, Some(("+", "+")) | Some(("-", "-")));
        assigns.then_some(toks[k].at)
    })
}

/// A uniform the student declared, and what it is.
struct Uniform<'a> {
    decl: &'a Decl,
    slot: &'static Slot,
    /// Whether any code reads it (a fragment kernel has no value for some uniforms).
    used: bool,
}

/// An input the student declared and what the kernel or capture needs to know of it.
struct Input<'a> {
    decl: &'a Decl,
    /// Its meaning, where the dialect has one for its name.
    meaning: Option<Meaning>,
    /// Whether any code reads it.
    used: bool,
    /// Whether the vertex stage writes it.
    written: bool,
}

/// The names of the `in`, `out` and `uniform` variables `source` declares, with their line and
/// column; nothing for a file that cannot be read this far (its translation says why).
pub fn declared_names(source: &str) -> Vec<(String, u32, u32)> {
    let Ok(source) = lex::check_bom(source) else {
        return Vec::new();
    };
    let code = strip_comments(source);
    let Ok((blanked, _)) = blank_directives(&code) else {
        return Vec::new();
    };
    statements(&blanked)
        .into_iter()
        .filter_map(|(s, e)| parse_statement(&blanked, s, e).ok())
        .flatten()
        .map(|d| (d.name, d.line, d.column))
        .collect()
}

/// Translates one file in `dialect`. `link` tells a fragment stage in [`Mode::Render`] or
/// [`Mode::Capture`] what the vertex stage writes.
pub fn translate(
    source: &str,
    stage: Stage,
    mode: Mode,
    dialect: &Dialect,
    link: Link<'_>,
) -> Result<Translated, TranslateError> {
    // A UTF-8 byte order mark is not part of the text GL compiles (see `lex::BOM`).
    let source = lex::check_bom(source)?;
    let code = strip_comments(source);
    let at = |line: u32, message: String| TranslateError {
        line,
        column: 1,
        message,
    };
    let (mut blanked, version) = blank_directives(&code)?;
    let head = version.line;
    let mut warnings = Vec::new();
    let mut renamed = source.to_string();
    let removed = |t: &lex::Token, code: &str, what: &str, instead: &str| {
        let (line, column) = lex::position(code, t.at);
        TranslateError {
            line,
            column,
            message: format!(
                "`{}` is {what} that GLSL {OLD_TEXTURE_FUNCTIONS_REMOVED} and later no longer have (at #version {}): use {instead}",
                t.text, version.number
            ),
        }
    };
    let deprecated = |t: &lex::Token, code: &str, new: &str, write: &str| {
        let (line, column) = lex::position(code, t.at);
        Warning {
            line,
            column,
            message: format!(
                "`{}` is deprecated since GLSL 1.30 and removed from the core profile at GLSL {OLD_TEXTURE_FUNCTIONS_REMOVED}: read as {new} ({write}: drivers need not compile `{}`)",
                t.text, t.text
            ),
        }
    };

    // GLSL 1.20's storage words, which GL drivers still take below #version 420 (Mesa does):
    // renamed in place, padded with spaces, before the declarations are read.
    let mut words = Vec::new();
    for t in tokens(&blanked, 0, blanked.len()) {
        let new = match (t.text, stage) {
            ("varying", Stage::Vertex) => "out",
            ("varying", Stage::Fragment) | ("attribute", Stage::Vertex) => "in",
            ("attribute", Stage::Fragment) => {
                let (line, column) = lex::position(&blanked, t.at);
                return Err(TranslateError {
                    line,
                    column,
                    message: "`attribute` declares a vertex input, and this is a fragment shader: write `in`".into(),
                });
            }
            _ => continue,
        };
        if version.number >= OLD_TEXTURE_FUNCTIONS_REMOVED {
            return Err(removed(
                &t,
                &blanked,
                "a GLSL 1.20 storage word",
                &format!("`{new}`"),
            ));
        }
        warnings.push(deprecated(
            &t,
            &blanked,
            &format!("`{new}`"),
            &format!("write `{new}`"),
        ));
        words.push((t.at, t.text.len(), new));
    }
    for (at, len, new) in words {
        let padded = format!("{new:<len$}");
        blanked.replace_range(at..at + len, &padded);
        renamed.replace_range(at..at + len, &padded);
    }

    let mut stmts = Vec::new();
    for (s, e) in statements(&blanked) {
        let decls = parse_statement(&blanked, s, e)?;
        // The C++ course's interface has no arrays (the WebGL2 course's front end reads them).
        if let Some(d) = decls.iter().find(|d| d.array.is_some()) {
            let (line, column) = d.array.as_ref().map_or((d.line, d.column), |a| (a.1, a.2));
            return Err(TranslateError {
                line,
                column,
                message: format!("`{}`: arrays are not supported here", d.name),
            });
        }
        stmts.push(Statement {
            start: s,
            end: e,
            decls,
        });
    }
    let has_main = stmts.iter().any(|s| {
        let t = tokens(&blanked, s.start, s.end);
        t.windows(3)
            .any(|w| w[0].text == "void" && w[1].text == "main" && w[2].text == "(")
    });
    if !has_main {
        return Err(at(1, "no `void main()`".into()));
    }

    // The GLSL 1.x texture lookups, renamed in place (the same length, padded with spaces), and
    // GLSL 1.20's fragment colour, `gl_FragColor`, as a name of the same length.
    let all = tokens(&blanked, 0, blanked.len());
    let mut frag_color = None;
    for (k, t) in all.iter().enumerate() {
        if t.text == "gl_FragColor" && stage == Stage::Fragment {
            if version.number >= OLD_TEXTURE_FUNCTIONS_REMOVED {
                return Err(removed(
                    t,
                    &blanked,
                    "GLSL 1.20's fragment colour",
                    "an `out vec4` variable",
                ));
            }
            if frag_color.is_none() {
                frag_color = Some(lex::position(&blanked, t.at));
                warnings.push(deprecated(
                    t,
                    &blanked,
                    "the fragment output",
                    "declare `out vec4 color;` and write `color`",
                ));
            }
            renamed.replace_range(t.at..t.at + t.text.len(), FRAG_COLOR);
            continue;
        }
        let Some((old, new)) = OLD_TEXTURE_FUNCTIONS.iter().find(|(o, _)| *o == t.text) else {
            continue;
        };
        if all.get(k + 1).map(|t| t.text) != Some("(") {
            continue;
        }
        if version.number >= OLD_TEXTURE_FUNCTIONS_REMOVED {
            return Err(removed(
                t,
                &blanked,
                "a GLSL 1.x lookup",
                &format!("`{new}`"),
            ));
        }
        warnings.push(deprecated(
            t,
            &blanked,
            &format!("`{new}`"),
            &format!("write `{new}`"),
        ));
        let padded = format!("{new:<width$}", width = old.len());
        renamed.replace_range(t.at..t.at + old.len(), &padded);
    }
    // The output `gl_FragColor` stands for, declared in the prelude.
    let frag_color_decl = frag_color.map(|(line, column)| Decl {
        storage: "out",
        interpolation: None,
        location: None,
        ty: "vec4".into(),
        name: FRAG_COLOR.into(),
        array: None,
        line,
        column,
    });
    let source = renamed.as_str();

    let wrap = mode != Mode::Render;
    let kernel = matches!(mode, Mode::Kernel { .. });
    if kernel && stage == Stage::Vertex {
        return Err(at(1, "the kernel mode is for fragment shaders".into()));
    }
    let mut prelude: Vec<String> = Vec::new();
    if wrap {
        prelude.push("#define main artrender_student_main".into());
    }
    if let Mode::Kernel { undefined, .. } = mode {
        prelude.extend(undefined_prelude(undefined));
    }
    let mut replacements: Vec<(usize, usize, String)> = Vec::new();
    let mut uniforms: Vec<Uniform> = Vec::new();
    let mut inputs: Vec<Input> = Vec::new();
    let mut outputs_decl: Vec<&Decl> = Vec::new();
    let mut outputs: Vec<(String, u32)> = Vec::new();
    let other_dialect = |name: &str| -> String {
        crate::glsl::dialect::DIALECTS
            .iter()
            .find(|d| *d != &dialect && d.slot(name).is_some())
            .map(|d| {
                format!(
                    "; `{name}` is a name of the {} dialect, and these files are read in the {} dialect (--dialect chooses)",
                    d.name, dialect.name
                )
            })
            .unwrap_or_default()
    };

    let inferred = match stage {
        Stage::Vertex => infer_varyings(&blanked, &stmts, dialect),
        Stage::Fragment => Vec::new(),
    };

    for st in &stmts {
        if st.decls.is_empty() {
            continue;
        }
        let used = |d: &Decl| used_outside(&blanked, &d.name, (st.start, st.end));
        let decls: Vec<&Decl> = st.decls.iter().collect();
        let replacement = match decls[0].storage {
            "uniform" => {
                let mut parts = Vec::new();
                for d in &decls {
                    refuse_assignment(
                        &blanked,
                        d,
                        (st.start, st.end),
                        "a uniform, which a shader cannot assign to: the course app sets it",
                    )?;
                    if uniforms.iter().any(|u| u.decl.name == d.name) {
                        return Err(d.error(format!("uniform `{}` is declared twice", d.name)));
                    }
                    let slot = dialect
                        .slot(&d.name)
                        .filter(|s| matches!(s.kind, Kind::Uniform { .. }));
                    let types = match slot.map(|s| s.kind) {
                        Some(Kind::Uniform { types, .. }) => types,
                        _ => &[][..],
                    };
                    // What the course app cannot set, GL leaves at zero: so does the
                    // translation, with a warning. A texture has no zero to stand in.
                    let unset = match slot {
                        None => Some(format!(
                            "uniform `{}` is not one the course app sets (it sets {}){}",
                            d.name,
                            dialect.names_where(|k| matches!(k, Kind::Uniform { .. })),
                            other_dialect(&d.name)
                        )),
                        Some(_) if !types.contains(&d.ty.as_str()) => Some(format!(
                            "uniform `{}` is declared `{}`; the course app sets it as `{}`",
                            d.name, d.ty, types[0]
                        )),
                        Some(_) => None,
                    };
                    match (slot, unset) {
                        // Another naming's name: the wrong dialect, not an extra uniform.
                        (None, Some(why)) if !other_dialect(&d.name).is_empty() => {
                            return Err(d.error(why));
                        }
                        (Some(slot), None) => {
                            uniforms.push(Uniform {
                                decl: d,
                                slot,
                                used: used(d),
                            });
                            // In a kernel, a plain variable the appended main sets.
                            if kernel && d.ty != "sampler2D" {
                                parts.push(format!("{} {};", d.ty, d.name));
                            }
                        }
                        (_, Some(why)) if d.ty.starts_with("sampler") => {
                            return Err(d.error(why));
                        }
                        (_, Some(why)) => {
                            warnings.push(
                                d.error(format!("{why}, so GL leaves it zero: read as zero")),
                            );
                            parts.push(zeroed(d));
                        }
                        (None, None) => unreachable!("a uniform with no slot is unset"),
                    }
                }
                parts.join(" ")
            }
            "in" => match (stage, kernel) {
                (Stage::Vertex, _) => {
                    let mut out = Vec::new();
                    for d in &decls {
                        let location = match d.location {
                            Some(l) => l,
                            None => match dialect.slot(&d.name).map(|s| s.kind) {
                                Some(Kind::Attribute { location }) => location,
                                _ => {
                                    return Err(d.error(format!(
                                        "vertex input `{}` has no location and is not one of the course app's attributes ({}){}",
                                        d.name,
                                        dialect.names_where(|k| matches!(k, Kind::Attribute { .. })),
                                        other_dialect(&d.name)
                                    )))
                                }
                            },
                        };
                        out.push(d.with_location(location));
                    }
                    out.join(" ")
                }
                (Stage::Fragment, _) => {
                    let mut out = Vec::new();
                    for d in &decls {
                        let written = link.varyings.iter().find(|(n, _)| *n == d.name);
                        // A renamed varying means what the vertex stage's location for it
                        // says (see `infer_varyings`).
                        let meaning = dialect.slot(&d.name).map(|s| s.meaning).or_else(|| {
                            written.and_then(|(_, l)| {
                                SLOTS
                                    .iter()
                                    .find(|s| s.kind == Kind::Varying { location: *l })
                                    .map(|s| s.meaning)
                            })
                        });
                        let used = used(d);
                        refuse_assignment(
                            &blanked,
                            d,
                            (st.start, st.end),
                            "an input, which a shader cannot assign to: copy it into a local variable",
                        )?;
                        inputs.push(Input {
                            decl: d,
                            meaning,
                            used,
                            written: written.is_some(),
                        });
                        out.push(match (kernel, written) {
                            (_, None) if used => {
                                // What the vertex stage writes instead, which this file
                                // does not read: most often the same varying, named twice.
                                let declared = |n: &str| {
                                    stmts.iter().flat_map(|s| &s.decls).any(|d| d.storage == "in" && d.name == n)
                                };
                                let instead: Vec<String> = link
                                    .varyings
                                    .iter()
                                    .filter(|(n, _)| !declared(n))
                                    .map(|(n, _)| format!("`{n}`"))
                                    .collect();
                                let instead = match instead.as_slice() {
                                    [] => String::new(),
                                    [one] => format!(
                                        " (it writes {one}, which this file does not declare: GL links a varying by its name, the same in both files)"
                                    ),
                                    [some @ .., last] => format!(
                                        " (it writes {} and {last}, which this file does not declare: GL links a varying by its name, the same in both files)",
                                        some.join(", ")
                                    ),
                                };
                                warnings.push(d.error(format!(
                                    "fragment input `{}` is read, but {} does not write it{instead}: its value is undefined in GL (Mesa links it, GL ES refuses it); read as zero",
                                    d.name, link.vertex_file
                                )));
                                zeroed(d)
                            }
                            (_, None) => {
                                warnings.push(d.error(format!(
                                    "fragment input `{}` is not written by {} and never read: fed zero (GL links it; remove the declaration)",
                                    d.name, link.vertex_file
                                )));
                                zeroed(d)
                            }
                            (true, Some(_)) => format!("{} {};", d.ty, d.name),
                            (false, Some((_, location))) => d.with_location(*location),
                        });
                    }
                    out.join(" ")
                }
            },
            _ => match stage {
                Stage::Vertex => {
                    let mut out = Vec::new();
                    for d in &decls {
                        let fixed = match dialect.slot(&d.name).map(|s| s.kind) {
                            Some(Kind::Varying { location }) => Some(location),
                            _ => None,
                        };
                        let by_meaning = inferred
                            .iter()
                            .find(|(n, _)| *n == d.name)
                            .and_then(|(_, m)| SLOTS.iter().find(|s| s.meaning == *m))
                            .and_then(|s| match s.kind {
                                Kind::Varying { location } => Some(location),
                                _ => None,
                            });
                        let location = match fixed.or(by_meaning) {
                            Some(l) => l,
                            None => (fixed_varyings() as u32..)
                                .find(|l| !outputs.iter().any(|(_, u)| u == l))
                                .unwrap_or(0),
                        };
                        outputs.push((d.name.clone(), location));
                        out.push(d.with_location(location));
                    }
                    out.join(" ")
                }
                Stage::Fragment => {
                    outputs_decl.extend(decls.iter().copied());
                    if wrap {
                        declare(&decls, |d| format!("{} {};", d.ty, d.name))
                    } else {
                        declare(&decls, |d| {
                            format!("layout(location = 0) out {} {};", d.ty, d.name)
                        })
                    }
                }
            },
        };
        // Keep every newline of the original statement, so later lines keep their numbers.
        let keep: String = blanked[st.start..st.end]
            .chars()
            .filter(|c| *c == '\n')
            .collect();
        replacements.push((st.start, st.end, format!("{replacement}{keep}")));
    }

    if let Some(d) = &frag_color_decl {
        if let Some(o) = outputs_decl.first() {
            return Err(o.error(format!(
                "this shader writes `gl_FragColor` and declares the output `{}`: GL refuses both in one shader",
                o.name
            )));
        }
        outputs_decl.push(d);
        prelude.push(if wrap {
            format!("vec4 {FRAG_COLOR};")
        } else {
            format!("layout(location = 0) out vec4 {FRAG_COLOR};")
        });
    }
    if stage == Stage::Fragment {
        match outputs_decl.as_slice() {
            [d] if d.ty == "vec4" => {}
            [d] => return Err(d.error(format!("the fragment output `{}` must be a vec4", d.name))),
            [] => return Err(at(1, "no fragment output (`out vec4 color;`)".into())),
            [_, d, ..] => {
                return Err(d.error("a second fragment output: the course app draws to one colour"))
            }
        }
    }

    // The uniform blocks, in the layout of Frame and Shading, and the ramp bindings.
    let block_of = |block: Block, binding: u32, name: &str| -> Option<String> {
        let in_block = |s: &Slot| matches!(s.kind, Kind::Uniform { block: b, .. } if b == block);
        if kernel || !uniforms.iter().any(|u| in_block(u.slot)) {
            return None;
        }
        let members: Vec<String> = SLOTS
            .iter()
            .enumerate()
            .filter(|(_, s)| in_block(s))
            .map(
                |(k, s)| match uniforms.iter().find(|u| u.slot.meaning == s.meaning) {
                    Some(u) => format!("{} {};", u.decl.ty, u.decl.name),
                    None => {
                        let Kind::Uniform { types, .. } = s.kind else {
                            unreachable!("only uniforms are in a block")
                        };
                        format!("{} artrender_unused_{k};", types[0])
                    }
                },
            )
            .collect();
        Some(format!(
            "layout(set = 0, binding = {binding}, std140) uniform {name} {{ {} }};",
            members.join(" ")
        ))
    };
    prelude.extend(block_of(Block::Frame, 0, "ArtrenderFrame"));
    prelude.extend(block_of(Block::Shading, 1, "ArtrenderShading"));
    let samplers: Vec<(&Decl, u32)> = uniforms
        .iter()
        .filter_map(|u| match u.slot.kind {
            Kind::Uniform {
                block: Block::Ramp(binding),
                ..
            } => Some((u.decl, binding)),
            _ => None,
        })
        .collect();
    if !samplers.is_empty() {
        prelude.push("layout(set = 1, binding = 2) uniform sampler artrender_ramp_sampler;".into());
    }
    for (d, binding) in &samplers {
        prelude.push(format!(
            "layout(set = 1, binding = {binding}) uniform texture2D artrender_ramp_{binding};"
        ));
        prelude.push(format!(
            "#define {} sampler2D(artrender_ramp_{binding}, artrender_ramp_sampler)",
            d.name
        ));
    }

    let appended = appended_main(
        stage,
        mode,
        dialect,
        link,
        &inputs,
        &uniforms,
        outputs_decl.first().copied(),
    )?;

    // A kernel's divisions and lookups, instrumented where they stand (see `instrument`):
    // insertions inside function bodies, which no declaration's replacement overlaps.
    if kernel {
        for (at, text) in instrument::insertions(&blanked) {
            replacements.push((at, at, text.to_string()));
        }
        // In the order of the text; where two insertions meet, a closing bracket first.
        replacements.sort_by_key(|(s, e, r)| (*s, *e, r != ")"));
    }

    // Apply: the #version line rewritten and the prelude after it, statements replaced in
    // place, the appended main at the end.
    let mut body = String::with_capacity(source.len() + 512);
    let mut last = 0;
    for (s, e, r) in &replacements {
        body.push_str(&source[last..*s]);
        body.push_str(r);
        last = *e;
    }
    body.push_str(&source[last..]);
    let lines = source.matches('\n').count() as u32 + u32::from(!source.ends_with('\n'));
    let mut text = String::with_capacity(body.len() + 1024);
    for (k, line) in body.split_inclusive('\n').enumerate() {
        if k as u32 + 1 == head {
            text.push_str("#version 450\n");
            for p in &prelude {
                text.push_str(p);
                text.push('\n');
            }
        } else {
            text.push_str(line);
        }
    }
    if !text.ends_with('\n') {
        text.push('\n');
    }
    text.push_str(&appended);
    Ok(Translated {
        text,
        head,
        inserted: prelude.len() as u32,
        lines,
        outputs,
        warnings,
    })
}

/// How many varyings have a fixed location (the first free location for the others).
fn fixed_varyings() -> usize {
    SLOTS
        .iter()
        .filter(|s| matches!(s.kind, Kind::Varying { .. }))
        .count()
}

/// The meaning of a vertex input: the course app's attribute at its location (its layout's,
/// or the one the course's name for it has).
fn attribute_meaning(d: &Decl, dialect: &Dialect) -> Option<Meaning> {
    let location = d.location.or_else(|| match dialect.slot(&d.name)?.kind {
        Kind::Attribute { location } => Some(location),
        _ => None,
    })?;
    SLOTS
        .iter()
        .find(|s| s.kind == Kind::Attribute { location })
        .map(|s| s.meaning)
}

/// The vertex stage's outputs whose name is not the course's but whose value says what they
/// are: computed from the position attribute and not the normal, the eye-space position; from
/// the normal and not the position, the eye-space normal ([`flow`]). One output per meaning,
/// and none where an output has the course's name for it.
fn infer_varyings(code: &str, stmts: &[Statement], dialect: &Dialect) -> Vec<(String, Meaning)> {
    let decls: Vec<&Decl> = stmts.iter().flat_map(|s| &s.decls).collect();
    let attribute = |m: Meaning| {
        decls
            .iter()
            .find(|d| d.storage == "in" && attribute_meaning(d, dialect) == Some(m))
            .map(|d| d.name.as_str())
    };
    let (Some(vertex), Some(normal)) = (attribute(Meaning::Vertex), attribute(Meaning::Normal))
    else {
        return Vec::new();
    };
    let ranges: Vec<(usize, usize)> = stmts.iter().map(|s| (s.start, s.end)).collect();
    let flow = flow::sources(code, &ranges);
    let mut out: Vec<(String, Meaning)> = Vec::new();
    for d in decls.iter().filter(|d| d.storage == "out") {
        if dialect.slot(&d.name).is_some() {
            continue;
        }
        let from = flow.get(&d.name);
        let reads = |name: &str| from.is_some_and(|f| f.contains(name));
        let meaning = match (reads(vertex), reads(normal)) {
            (true, false) => Meaning::EyePosition,
            (false, true) => Meaning::EyeNormal,
            _ => continue,
        };
        let named = decls.iter().any(|o| {
            o.storage == "out" && dialect.slot(&o.name).map(|s| s.meaning) == Some(meaning)
        });
        if !named && !out.iter().any(|(_, m)| *m == meaning) {
            out.push((d.name.clone(), meaning));
        }
    }
    out
}

/// A declaration as a private variable of value zero (an input no stage writes).
pub(crate) fn zeroed(d: &Decl) -> String {
    format!("{0} {1} = {0}(0);", d.ty, d.name)
}

/// The `main` appended in [`Mode::Capture`] and [`Mode::Kernel`], which calls the student's
/// (renamed `artrender_student_main` by the prelude) and writes what the harness reads.
fn appended_main(
    stage: Stage,
    mode: Mode,
    dialect: &Dialect,
    link: Link<'_>,
    inputs: &[Input],
    uniforms: &[Uniform],
    output: Option<&Decl>,
) -> Result<String, TranslateError> {
    let at = |line: u32, message: String| TranslateError {
        line,
        column: 1,
        message,
    };
    let colour = output.map_or("color", |d| d.name.as_str());
    let position = dialect.name_of(Meaning::EyePosition);
    let normal = dialect.name_of(Meaning::EyeNormal);
    Ok(match (stage, mode) {
        (_, Mode::Render) => String::new(),
        (Stage::Fragment, Mode::Capture) => {
            // What the vertex stage delivers as the eye-space position and normal: the inputs
            // that carry them, under the student's names (a renamed varying means what the
            // vertex stage computes into it), or where this file reads neither, the varying
            // itself, declared for the capture.
            let mut read = Vec::new();
            let mut declared = String::new();
            for (meaning, course_name, own) in [
                (Meaning::EyePosition, position, "artrender_position_in"),
                (Meaning::EyeNormal, normal, "artrender_normal_in"),
            ] {
                let location = SLOTS.iter().find_map(|s| match s.kind {
                    Kind::Varying { location } if s.meaning == meaning => Some(location),
                    _ => None,
                });
                let delivered = link.varyings.iter().any(|(_, l)| Some(*l) == location);
                let input = inputs
                    .iter()
                    .filter(|i| i.meaning == Some(meaning))
                    .find(|i| i.written || !delivered);
                match input {
                    Some(i) if i.decl.ty == "vec3" => read.push(i.decl.name.clone()),
                    Some(i) => {
                        return Err(i.decl.error(format!(
                            "`{}` must be a vec3, as the course declares `{course_name}`",
                            i.decl.name
                        )))
                    }
                    None if delivered => {
                        let location = location.unwrap_or(0);
                        declared.push_str(&format!(
                            "layout(location = {location}) in vec3 {own};\n"
                        ));
                        read.push(own.to_string());
                    }
                    None => {
                        let what = if meaning == Meaning::EyePosition {
                            "position"
                        } else {
                            "normal"
                        };
                        return Err(at(
                            1,
                            format!(
                                "the fragment check reads the eye-space {what}, and {} writes no varying that carries it (the course's `{course_name}`)",
                                link.vertex_file
                            ),
                        ));
                    }
                }
            }
            let (position, normal) = (&read[0], &read[1]);
            format!(
                "#undef main\n\
                 {declared}\
                 layout(location = 0) out uvec4 artrender_color;\n\
                 layout(location = 1) out uvec4 artrender_position;\n\
                 layout(location = 2) out uvec4 artrender_normal;\n\
                 void main() {{\n\
                 \x20   artrender_student_main();\n\
                 \x20   artrender_color = floatBitsToUint({colour});\n\
                 \x20   artrender_position = floatBitsToUint(vec4({position}, 1.0));\n\
                 \x20   artrender_normal = floatBitsToUint(vec4({normal}, 1.0));\n\
                 }}\n"
            )
        }
        (Stage::Vertex, Mode::Capture) => "#undef main\n\
             struct ArtrenderOutline { vec4 clip; vec3 displaced; uint silhouette; };\n\
             layout(set = 1, binding = 0, std430) buffer ArtrenderResults { ArtrenderOutline artrender_results[]; };\n\
             void main() {\n\
             \x20   artrender_student_main();\n\
             \x20   artrender_results[gl_VertexIndex].clip = gl_Position;\n\
             }\n"
            .to_string(),
        (Stage::Fragment, Mode::Kernel { width, .. }) => {
            let supplied = || {
                SLOTS
                    .iter()
                    .zip(dialect.names)
                    .filter(|(s, _)| s.kernel_field.is_some())
                    .map(|(_, n)| n)
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let mut sets = Vec::new();
            // Inputs no stage writes are declared zero already; the uniforms are all set.
            let plain = inputs
                .iter()
                .filter(|i| i.written || i.meaning.is_some())
                .map(|i| (i.decl, i.meaning, i.used))
                .chain(
                    uniforms
                        .iter()
                        .filter(|u| u.decl.ty != "sampler2D")
                        .map(|u| (u.decl, Some(u.slot.meaning), u.used)),
                );
            for (d, meaning, used) in plain {
                let field = meaning
                    .and_then(|m| SLOTS.iter().find(|s| s.meaning == m))
                    .and_then(|s| s.kernel_field);
                let Some(field) = field else {
                    if used {
                        return Err(d.error(format!(
                            "the shading-kernel check supplies {}; it has no value for `{}`",
                            supplied(),
                            d.name
                        )));
                    }
                    // Never read: any value will do.
                    sets.push(format!("    {0} = {1}(0);\n", d.name, d.ty));
                    continue;
                };
                let swizzle = match d.ty.as_str() {
                    "vec3" => ".xyz",
                    "vec4" | "float" => "",
                    other => {
                        return Err(d.error(format!(
                            "`{}` has type `{other}`, expected vec3 or vec4",
                            d.name
                        )))
                    }
                };
                sets.push(format!("    {} = c.{field}{swizzle};\n", d.name));
            }
            format!(
                "#undef main\n\
                 struct ArtrenderCase {{ vec4 position_eye; vec4 normal_eye; vec4 light; vec4 ia; vec4 id; vec4 is; vec4 ka; vec4 kd; vec4 ks; float shininess; }};\n\
                 layout(set = 0, binding = 0, std430) readonly buffer ArtrenderCases {{ ArtrenderCase artrender_cases[]; }};\n\
                 layout(location = 0) out uvec4 artrender_color;\n\
                 void main() {{\n\
                 \x20   ArtrenderCase c = artrender_cases[uint(gl_FragCoord.y) * {width}u + uint(gl_FragCoord.x)];\n\
                 {}\
                 \x20   artrender_student_main();\n\
                 \x20   artrender_color = floatBitsToUint({colour});\n\
                 }}\n",
                sets.concat(),
            )
        }
        (Stage::Vertex, Mode::Kernel { .. }) => unreachable!("refused above"),
    })
}

#[cfg(test)]
mod tests;
