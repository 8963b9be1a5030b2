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
//!   `position_in_eye_space` at 0 and `normal_in_eye_space` at 1), the fragment output location 0.
//!
//! Everything added goes on lines after the `#version` line; every other line keeps its number,
//! so [`Translated::original_line`] maps any error back to the student's own line.
//!
//! Two further modes let the harness look inside the student's stages without any change to
//! their file: the student's `main` is renamed by a `#define` and called from a `main` the
//! translation appends, which then writes what the harness reads (see [`Mode`]).

use std::fmt;

mod lex;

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
    /// goes out as bit patterns to one `Rgba32Uint` target.
    Kernel {
        /// The width of the target in pixels.
        width: u32,
    },
}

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
}

impl Translated {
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

/// Where a uniform lives: its block (or the ramp group) and the types the course app's data
/// can be read as.
struct UniformSlot {
    name: &'static str,
    block: Block,
    /// The course's type first; vec3 reads the first three components of a vec4 slot (std140
    /// gives both a 16-byte alignment, so the offsets are the same).
    types: &'static [&'static str],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Block {
    Frame,
    Shading,
    Ramp,
}

/// The course app's uniforms, in the member order of `Frame` and `Shading`
/// (shaders/common.wgsl).
const UNIFORMS: [UniformSlot; 14] = [
    slot("model_view_matrix", Block::Frame, &["mat4"]),
    slot("normal_matrix", Block::Frame, &["mat4"]),
    slot("proj_matrix", Block::Frame, &["mat4"]),
    slot("thickness", Block::Frame, &["float"]),
    slot("light_in_eye_space", Block::Shading, &["vec3", "vec4"]),
    slot("Ia", Block::Shading, &["vec4", "vec3"]),
    slot("Id", Block::Shading, &["vec4", "vec3"]),
    slot("Is", Block::Shading, &["vec4", "vec3"]),
    slot("ka", Block::Shading, &["vec4", "vec3"]),
    slot("kd", Block::Shading, &["vec4", "vec3"]),
    slot("ks", Block::Shading, &["vec4", "vec3"]),
    slot("s", Block::Shading, &["float"]),
    slot("diffuse_ramp", Block::Ramp, &["sampler2D"]),
    slot("specular_ramp", Block::Ramp, &["sampler2D"]),
];

const fn slot(name: &'static str, block: Block, types: &'static [&'static str]) -> UniformSlot {
    UniformSlot { name, block, types }
}

/// The fields of a shading case (`ShadingCase` in shaders/common.wgsl) that feed each uniform
/// or input of a fragment shader in [`Mode::Kernel`].
const KERNEL_FIELDS: [(&str, &str); 10] = [
    ("position_in_eye_space", "position_eye"),
    ("normal_in_eye_space", "normal_eye"),
    ("light_in_eye_space", "light"),
    ("Ia", "ia"),
    ("Id", "id"),
    ("Is", "is"),
    ("ka", "ka"),
    ("kd", "kd"),
    ("ks", "ks"),
    ("s", "shininess"),
];

/// The course app's vertex attribute locations, by name.
const ATTRIBUTES: [(&str, u32); 4] = [
    ("vertex", 0),
    ("normal", 1),
    ("left_normal", 2),
    ("right_normal", 3),
];

/// Varyings with a fixed location: the ones the fragment-capture pass reads.
const FIXED_VARYINGS: [(&str, u32); 2] = [("position_in_eye_space", 0), ("normal_in_eye_space", 1)];

/// The declarations a replacement for `statement` writes, on one line.
fn declare(decls: &[Decl], render: impl Fn(&Decl) -> String) -> String {
    decls.iter().map(render).collect::<Vec<_>>().join(" ")
}

/// Translates one file of the course's dialect. `varyings` are the vertex stage's outputs
/// (name, location), needed for a fragment stage in [`Mode::Render`] or [`Mode::Capture`].
pub fn translate(
    source: &str,
    stage: Stage,
    mode: Mode,
    varyings: &[(String, u32)],
) -> Result<Translated, TranslateError> {
    let code = strip_comments(source);
    let at = |line: u32, message: String| TranslateError {
        line,
        column: 1,
        message,
    };
    let (blanked, head) = blank_directives(&code)?;

    let mut stmts = Vec::new();
    for (s, e) in statements(&blanked) {
        stmts.push(Statement {
            start: s,
            end: e,
            decls: parse_statement(&blanked, s, e)?,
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

    let wrap = mode != Mode::Render;
    let mut prelude: Vec<String> = Vec::new();
    if wrap {
        prelude.push("#define main artrender_student_main".into());
    }
    let mut replacements: Vec<(usize, usize, String)> = Vec::new();
    let mut uniforms: Vec<&Decl> = Vec::new();
    let mut inputs: Vec<&Decl> = Vec::new();
    let mut outputs_decl: Vec<&Decl> = Vec::new();
    let mut outputs: Vec<(String, u32)> = Vec::new();
    let kernel = matches!(mode, Mode::Kernel { .. });
    if kernel && stage == Stage::Vertex {
        return Err(at(1, "the kernel mode is for fragment shaders".into()));
    }

    for st in &stmts {
        let Some(first) = st.decls.first() else {
            continue;
        };
        let replacement = match first.storage {
            "uniform" => {
                for d in &st.decls {
                    let slot = UNIFORMS.iter().find(|u| u.name == d.name).ok_or_else(|| {
                        d.error(format!(
                            "uniform `{}` is not one the course app sets (it sets {})",
                            d.name,
                            UNIFORMS.map(|u| u.name).join(", ")
                        ))
                    })?;
                    if !slot.types.contains(&d.ty.as_str()) {
                        return Err(d.error(format!(
                            "uniform `{}` is declared `{}`; the course app sets it as `{}`",
                            d.name, d.ty, slot.types[0]
                        )));
                    }
                    if uniforms.iter().any(|u| u.name == d.name) {
                        return Err(d.error(format!("uniform `{}` is declared twice", d.name)));
                    }
                    uniforms.push(d);
                }
                if kernel {
                    // Plain variables, set from the case buffer by the appended main.
                    let plain: Vec<&Decl> =
                        st.decls.iter().filter(|d| d.ty != "sampler2D").collect();
                    plain
                        .iter()
                        .map(|d| format!("{} {};", d.ty, d.name))
                        .collect::<Vec<_>>()
                        .join(" ")
                } else {
                    String::new()
                }
            }
            "in" => {
                for d in &st.decls {
                    inputs.push(d);
                }
                match (stage, kernel) {
                    (_, true) => declare(&st.decls, |d| format!("{} {};", d.ty, d.name)),
                    (Stage::Vertex, false) => {
                        let mut out = Vec::new();
                        for d in &st.decls {
                            let location = match d.location {
                                Some(l) => l,
                                None => ATTRIBUTES
                                    .iter()
                                    .find(|(n, _)| *n == d.name)
                                    .map(|(_, l)| *l)
                                    .ok_or_else(|| d.error(format!(
                                            "vertex input `{}` has no location and is not one of the course app's attributes ({})",
                                            d.name,
                                            ATTRIBUTES.map(|a| a.0).join(", ")
                                        )))?,
                            };
                            out.push(d.with_location(location));
                        }
                        out.join(" ")
                    }
                    (Stage::Fragment, false) => {
                        let mut out = Vec::new();
                        for d in &st.decls {
                            let location = varyings
                                .iter()
                                .find(|(n, _)| *n == d.name)
                                .map(|(_, l)| *l)
                                .ok_or_else(|| {
                                    d.error(format!(
                                        "fragment input `{}` is not an output of the vertex shader",
                                        d.name
                                    ))
                                })?;
                            out.push(d.with_location(location));
                        }
                        out.join(" ")
                    }
                }
            }
            _ => match stage {
                Stage::Vertex => {
                    let mut out = Vec::new();
                    for d in &st.decls {
                        let fixed = FIXED_VARYINGS.iter().find(|(n, _)| *n == d.name);
                        let location = match fixed {
                            Some((_, l)) => *l,
                            None => (FIXED_VARYINGS.len() as u32..)
                                .find(|l| !outputs.iter().any(|(_, u)| u == l))
                                .unwrap_or(0),
                        };
                        outputs.push((d.name.clone(), location));
                        out.push(d.with_location(location));
                    }
                    out.join(" ")
                }
                Stage::Fragment => {
                    for d in &st.decls {
                        outputs_decl.push(d);
                    }
                    if wrap {
                        declare(&st.decls, |d| format!("{} {};", d.ty, d.name))
                    } else {
                        declare(&st.decls, |d| {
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
        if kernel || !uniforms.iter().any(|u| slot_of(&u.name).block == block) {
            return None;
        }
        let members: Vec<String> = UNIFORMS
            .iter()
            .filter(|s| s.block == block)
            .map(|s| match uniforms.iter().find(|u| u.name == s.name) {
                Some(u) => format!("{} {};", u.ty, u.name),
                None => format!("{} artrender_unused_{};", s.types[0], s.name),
            })
            .collect();
        Some(format!(
            "layout(set = 0, binding = {binding}, std140) uniform {name} {{ {} }};",
            members.join(" ")
        ))
    };
    prelude.extend(block_of(Block::Frame, 0, "ArtrenderFrame"));
    prelude.extend(block_of(Block::Shading, 1, "ArtrenderShading"));
    let samplers: Vec<&&Decl> = uniforms.iter().filter(|u| u.ty == "sampler2D").collect();
    if !samplers.is_empty() {
        prelude.push("layout(set = 1, binding = 2) uniform sampler artrender_ramp_sampler;".into());
    }
    for u in &samplers {
        let binding = if u.name == "diffuse_ramp" { 0 } else { 1 };
        prelude.push(format!(
            "layout(set = 1, binding = {binding}) uniform texture2D artrender_{}_texture;",
            u.name
        ));
        prelude.push(format!(
            "#define {0} sampler2D(artrender_{0}_texture, artrender_ramp_sampler)",
            u.name
        ));
    }

    let appended = appended_main(
        stage,
        mode,
        &inputs,
        &uniforms,
        outputs_decl.first().copied(),
    )?;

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
    })
}

/// The `main` appended in [`Mode::Capture`] and [`Mode::Kernel`], which calls the student's
/// (renamed `artrender_student_main` by the prelude) and writes what the harness reads.
fn appended_main(
    stage: Stage,
    mode: Mode,
    inputs: &[&Decl],
    uniforms: &[&Decl],
    output: Option<&Decl>,
) -> Result<String, TranslateError> {
    let at = |line: u32, message: String| TranslateError {
        line,
        column: 1,
        message,
    };
    let colour = output.map_or("color", |d| d.name.as_str());
    Ok(match (stage, mode) {
        (_, Mode::Render) => String::new(),
        (Stage::Fragment, Mode::Capture) => {
            for (name, _) in FIXED_VARYINGS {
                match inputs.iter().find(|d| d.name == name) {
                    Some(d) if d.ty == "vec3" => {}
                    Some(d) => {
                        return Err(d.error(format!("`{name}` must be a vec3, as the course declares it")))
                    }
                    None => {
                        return Err(at(
                            1,
                            format!(
                                "the fragment check reads the input `{name}`, which this file does not declare"
                            ),
                        ))
                    }
                }
            }
            format!(
                "#undef main\n\
                 layout(location = 0) out uvec4 artrender_color;\n\
                 layout(location = 1) out uvec4 artrender_position;\n\
                 layout(location = 2) out uvec4 artrender_normal;\n\
                 void main() {{\n\
                 \x20   artrender_student_main();\n\
                 \x20   artrender_color = floatBitsToUint({});\n\
                 \x20   artrender_position = floatBitsToUint(vec4(position_in_eye_space, 1.0));\n\
                 \x20   artrender_normal = floatBitsToUint(vec4(normal_in_eye_space, 1.0));\n\
                 }}\n",
                colour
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
        (Stage::Fragment, Mode::Kernel { width }) => {
            let mut sets = Vec::new();
            for d in inputs.iter().chain(uniforms.iter().filter(|u| u.ty != "sampler2D")) {
                let field = KERNEL_FIELDS
                    .iter()
                    .find(|(n, _)| *n == d.name)
                    .map(|(_, f)| *f)
                    .ok_or_else(|| d.error(format!(
                            "the shading-kernel check supplies {}; it has no value for `{}`",
                            KERNEL_FIELDS.map(|k| k.0).join(", "),
                            d.name
                        )))?;
                let swizzle = match d.ty.as_str() {
                    "vec3" => ".xyz",
                    "vec4" | "float" => "",
                    other => {
                        return Err(d.error(format!("`{}` has type `{other}`, expected vec3 or vec4", d.name)))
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
                 \x20   artrender_color = floatBitsToUint({});\n\
                 }}\n",
                sets.concat(),
                colour
            )
        }
        (Stage::Vertex, Mode::Kernel { .. }) => unreachable!("refused above"),
    })
}

fn slot_of(name: &str) -> &'static UniformSlot {
    UNIFORMS
        .iter()
        .find(|u| u.name == name)
        .expect("only known uniforms are kept")
}

#[cfg(test)]
mod tests;
