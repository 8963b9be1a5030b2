//! A WebGL2 term's fragment shader (GLSL ES 3.00) brought to what naga's GLSL front end takes,
//! as a shading kernel: the student's uniforms and inputs become plain variables that an
//! appended `main` sets from a buffer of cases at the pixel's index, and the colour goes out as
//! bit patterns. Which name means what is the [`Term`]'s table, so the same code reads every
//! term's names.
//!
//! The translation:
//! - checks the `#version 300 es` line as WebGL2 does after the course's build
//!   ([`super::build`]) and rewrites it to `#version 450`, defining `GL_ES` as GLSL ES does;
//! - refuses what GLSL ES 3.00 has not (`texture2D`, `gl_FragColor`, `attribute`, `varying`)
//!   and a fragment shader with no default float precision;
//! - replaces each uniform, input and output declaration in place by a plain variable of the
//!   same type and array size (the ramps by textures of group 1 and one sampler, as the C++
//!   course's kernel has them);
//! - in [`Flavour::Kernel`], instruments divisions and lookups ([`crate::glsl::translate`]'s
//!   kernel does the same) and makes a lookup of the surface texture return the case's texture
//!   colour; in [`Flavour::Check`], leaves every expression as written, so that the strict
//!   checks of [`super::strict`] see the student's own columns.
//!
//! Every line the translation adds goes after the `#version` line, and every other line keeps
//! its number ([`Translated::original_line`]).

use crate::glsl::terms::{Role, Storage, Term};
use crate::glsl::translate::instrument;
use crate::glsl::translate::lex::{
    check_bom, parse_statement, position, statements, strip_comments, tokens, Decl, TranslateError,
};
use crate::glsl::translate::{
    refuse_assignment, undefined_prelude, used_outside, zeroed, Translated, Undefined, Warning,
    OLD_TEXTURE_FUNCTIONS,
};

use super::build::course_build;

/// How many `uvec4`s one case takes in the kernel's buffer (`LightsCase` of
/// `shaders/lights_kernel.wgsl`, 164 words).
pub const CASE_VEC4S: u32 = 41;

/// How many lights a case holds (the reference's `MAX_LIGHTS`): entries of the student's
/// arrays past them stay zero, as the app leaves the entries it does not upload.
pub const CASE_LIGHTS: u32 = 8;

/// Which translation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flavour {
    /// The shading kernel, with `undefined` the value of what GLSL leaves undefined.
    Kernel {
        /// The width of the target in pixels.
        width: u32,
        /// The value of what GLSL leaves undefined.
        undefined: Undefined,
    },
    /// A vertex shader's per-vertex kernel, with `undefined` the value of what GLSL leaves
    /// undefined: the shader's `main` run in a full-screen pass, one vertex a pixel, its
    /// attributes and uniforms set from a buffer of [`VERTEX_CASE_VEC4S`] a vertex, and what
    /// `output` names written out as bit patterns.
    VertexKernel {
        /// The width of the target in pixels.
        width: u32,
        /// The value of what GLSL leaves undefined.
        undefined: Undefined,
        /// What the kernel writes.
        output: VertexOutput,
    },
    /// The student's expressions as written, for the strict checks: no instrumentation, the
    /// surface texture a texture binding like the ramps.
    Check,
    /// What the course app runs, for a picture: inputs and outputs at the locations of their
    /// roles ([`location`]), the uniforms set from the scene's buffer ([`SCENE_VEC4S`]), the
    /// textures bound as the ramps are; a vertex stage's clip depth taken from GL's −w..w to
    /// WebGPU's 0..w.
    Render,
}

/// What a per-vertex kernel writes of the vertex shader's results.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VertexOutput {
    /// The colour it passes on: the varying of [`Role::VertexColour`] (a Gouraud shader's lit
    /// colour).
    Colour,
    /// `gl_Position`, the clip position (the outline's).
    Position,
    /// Normal mapping's tangent-space vectors and the clip position, [`TANGENT_PARTS`] results
    /// a vertex: the position, the eye, the first [`CASE_LIGHTS`] lights, then `gl_Position`.
    Tangent,
}

/// How many results normal mapping's vertex shader writes a vertex ([`VertexOutput::Tangent`]).
pub const TANGENT_PARTS: u32 = 3 + CASE_LIGHTS;

/// How many `uvec4`s one case takes in the kernel of the term's `file`: [`CASE_VEC4S`], and
/// one more in normal mapping's fragment shader, the texel its lookup of the normal map gives.
pub fn case_vec4s(term: &Term, file: &str) -> u32 {
    if file == "normal.frag" && term.name_in(file, Role::NormalMap).is_some() {
        CASE_VEC4S + 1
    } else {
        CASE_VEC4S
    }
}

/// How many `uvec4`s the scene's buffer of [`Flavour::Render`] holds: a case's 41, then the
/// model, view, projection and normal matrices, four columns each.
pub const SCENE_VEC4S: u32 = CASE_VEC4S + 16;

/// How many `uvec4`s one vertex takes in [`Flavour::VertexKernel`]'s buffer: the scene's
/// [`SCENE_VEC4S`] (a case, then the model, view, projection and normal matrices), then the
/// position, normal, left and right normal attributes (the last two an edge mesh's).
pub const VERTEX_CASE_VEC4S: u32 = SCENE_VEC4S + 4;

/// The location of a vertex input or a varying by its role; `None` for another role.
pub fn location(role: Role) -> Option<u32> {
    Some(match role {
        Role::PositionAttribute | Role::WorldPosition => 0,
        Role::NormalAttribute | Role::WorldNormal => 1,
        Role::ColourAttribute | Role::VertexColour => 2,
        Role::TexCoordAttribute | Role::TexCoord => 3,
        Role::LeftNormal => 4,
        Role::RightNormal => 5,
        Role::TangentAttribute => 6,
        _ => return None,
    })
}

/// The `vec4` of case words that holds each per-case value, and its swizzle.
fn case_field(role: Role) -> Option<(u32, &'static str)> {
    Some(match role {
        Role::AmbientReflectance => (32, "xyz"),
        Role::LightCount => (32, "w"),
        Role::DiffuseReflectance => (33, "xyz"),
        Role::Shininess => (33, "w"),
        Role::SpecularReflectance => (34, "xyz"),
        Role::EyePosition => (35, "xyz"),
        Role::UseTexture => (36, "x"),
        Role::Thickness => (36, "y"),
        Role::UseNormalMap => (36, "z"),
        // Normal mapping's fragment shader lights in tangent space: its position, eye and
        // lights are the case's.
        Role::TangentPosition => (37, "xyz"),
        Role::TangentEyePosition => (35, "xyz"),
        Role::WorldPosition => (37, "xyz"),
        Role::WorldNormal => (38, "xyz"),
        Role::VertexColour => (39, "xyzw"),
        Role::ModelMatrix => (CASE_VEC4S, "mat4"),
        Role::ViewMatrix => (CASE_VEC4S + 4, "mat4"),
        Role::ProjectionMatrix => (CASE_VEC4S + 8, "mat4"),
        Role::NormalMatrix => (CASE_VEC4S + 12, "mat4"),
        // Spring 2022's edge mesh: its model-view matrix and the normal matrix of it in the
        // model's and the normal matrix's places.
        Role::ModelViewMatrix => (CASE_VEC4S, "mat4"),
        Role::ModelViewNormalMatrix => (CASE_VEC4S + 12, "mat4"),
        Role::PositionAttribute => (SCENE_VEC4S, "xyz"),
        Role::NormalAttribute => (SCENE_VEC4S + 1, "xyz"),
        Role::LeftNormal | Role::TangentAttribute => (SCENE_VEC4S + 2, "xyz"),
        Role::RightNormal => (SCENE_VEC4S + 3, "xyz"),
        Role::ColourAttribute => (39, "xyzw"),
        _ => return None,
    })
}

/// The per-light arrays: the `vec4` of light 0 and the swizzle (light k is 4k further on).
fn light_field(role: Role) -> Option<(u32, &'static str)> {
    Some(match role {
        Role::LightPositions | Role::TangentLightPositions => (0, "xyz"),
        Role::LightTypes => (0, "w"),
        Role::LightAmbient => (1, "xyz"),
        Role::LightDiffuse => (2, "xyz"),
        Role::LightSpecular => (3, "xyz"),
        _ => return None,
    })
}

/// The ramps' texture bindings in group 1 (the sampler is binding 2), and the surface
/// texture's in [`Flavour::Check`].
fn texture_binding(role: Role) -> Option<u32> {
    match role {
        Role::DiffuseRamp => Some(0),
        Role::SpecularRamp => Some(1),
        Role::SurfaceTexture => Some(3),
        Role::NormalMap => Some(4),
        _ => None,
    }
}

/// The `#version` line as WebGL2 reads it: the first line of the text the course's build
/// delivers must be `#version 300 es`. Returns its line in the student's file, with a warning
/// where the file as written has text before it that only the build removes.
fn version_line(
    source: &str,
    code: &str,
    term: &Term,
    warnings: &mut Vec<Warning>,
) -> Result<u32, TranslateError> {
    let at = |line: u32, message: String| TranslateError {
        line,
        column: 1,
        message,
    };
    let directive = code.lines().enumerate().find_map(|(k, line)| {
        let words: Vec<&str> = line
            .trim_start()
            .strip_prefix('#')?
            .split_whitespace()
            .collect();
        (words.first() == Some(&"version")).then(|| (k as u32 + 1, words[1..].join(" ")))
    });
    let Some((line, written)) = directive else {
        return Err(at(
            1,
            "no #version line: WebGL2 reads a file without one as GLSL ES 1.00, where `in` and `out` variables do not exist (the course's files start with #version 300 es)".into(),
        ));
    };
    if written != "300 es" {
        let why = match written.as_str() {
            "330" | "330 core" => " (#version 330 is the C++ course's)",
            "300" => " (without `es` it is no version GLSL ES has)",
            _ => "",
        };
        return Err(at(
            line,
            format!("#version {written}: WebGL2 compiles #version 300 es{why}"),
        ));
    }
    if !course_build(source, term.build).starts_with("#version") {
        return Err(at(
            line,
            "#version 300 es must be the first thing WebGL2 reads, and the course's build leaves text before it (it removes `//` comments and blank lines only)".into(),
        ));
    }
    if !source
        .trim_start_matches('\u{feff}')
        .starts_with("#version")
    {
        warnings.push(at(
            line,
            "text before #version 300 es: the course's build removes it, but WebGL2 given this file as written refuses it".into(),
        ));
    }
    Ok(line)
}

/// `code` with every preprocessor line blanked, for the statement scan.
pub(crate) fn blank_directives(code: &str) -> String {
    code.split_inclusive('\n')
        .map(|line| {
            if line.trim_start().starts_with('#') {
                line.chars()
                    .map(|c| if c == '\n' { '\n' } else { ' ' })
                    .collect()
            } else {
                line.to_string()
            }
        })
        .collect()
}

/// What GLSL ES 3.00 does not have, at its first use: GLSL ES 1.00's lookups, fragment colour
/// and storage words.
fn refuse_es1(blanked: &str) -> Result<(), TranslateError> {
    let toks = tokens(blanked, 0, blanked.len());
    for (k, t) in toks.iter().enumerate() {
        let instead = match t.text {
            "gl_FragColor" => {
                Some("declare `out vec4 fragColor;` and write `fragColor`".to_string())
            }
            "attribute" => Some("write `in`".to_string()),
            "varying" => {
                Some("write `out` in the vertex shader and `in` in the fragment shader".to_string())
            }
            name => OLD_TEXTURE_FUNCTIONS
                .iter()
                .find(|(old, _)| *old == name)
                .filter(|_| toks.get(k + 1).is_some_and(|t| t.text == "("))
                .map(|(_, new)| format!("write `{new}`")),
        };
        if let Some(instead) = instead {
            let (line, column) = position(blanked, t.at);
            return Err(TranslateError {
                line,
                column,
                message: format!(
                    "`{}` is GLSL ES 1.00's, and GLSL ES 3.00 (#version 300 es) has no such name: {instead}",
                    t.text
                ),
            });
        }
    }
    Ok(())
}

/// Whether the file sets a default precision for `float` (`precision mediump float;`), which
/// a GLSL ES fragment shader must.
fn has_float_precision(blanked: &str) -> bool {
    let toks = tokens(blanked, 0, blanked.len());
    toks.windows(4).any(|w| {
        w[0].text == "precision"
            && ["lowp", "mediump", "highp"].contains(&w[1].text)
            && w[2].text == "float"
            && w[3].text == ";"
    })
}

/// The declared type of an interface entry with its array size stripped, and whether it is
/// an array.
fn entry_type(ty: &str) -> (&str, bool) {
    match ty.split_once('[') {
        Some((base, _)) => (base, true),
        None => (ty, false),
    }
}

/// Translates `source`, the term's fragment shader `file`.
pub fn translate(
    source: &str,
    term: &Term,
    file: &str,
    flavour: Flavour,
) -> Result<Translated, TranslateError> {
    let source = check_bom(source)?;
    let code = strip_comments(source);
    let mut warnings = Vec::new();
    let head = version_line(source, &code, term, &mut warnings)?;
    let blanked = blank_directives(&code);
    refuse_es1(&blanked)?;
    let fragment = !file.ends_with(".vert");
    if fragment && !has_float_precision(&blanked) {
        return Err(TranslateError {
            line: head,
            column: 1,
            message: "no default precision for float: a GLSL ES fragment shader needs `precision mediump float;` (or highp) before it declares a float, as the course's files have".into(),
        });
    }
    let per_vertex = matches!(flavour, Flavour::VertexKernel { .. });
    let kernel = per_vertex || matches!(flavour, Flavour::Kernel { .. });
    let render = flavour == Flavour::Render;
    if !fragment && !render && !per_vertex {
        return Err(TranslateError {
            line: 1,
            column: 1,
            message: "a vertex shader is translated only to be drawn or run per vertex".into(),
        });
    }
    if fragment && per_vertex {
        return Err(TranslateError {
            line: 1,
            column: 1,
            message: "a fragment shader has no per-vertex kernel".into(),
        });
    }
    let vertex = file.strip_suffix(".frag").map_or_else(
        || "the vertex shader".to_string(),
        |stem| format!("{stem}.vert"),
    );

    let mut stmts = Vec::new();
    for (s, e) in statements(&blanked) {
        stmts.push((s, e, parse_statement(&blanked, s, e)?));
    }
    let has_main = stmts.iter().any(|(s, e, _)| {
        tokens(&blanked, *s, *e)
            .windows(3)
            .any(|w| w[0].text == "void" && w[1].text == "main" && w[2].text == "(")
    });
    if !has_main {
        return Err(TranslateError {
            line: 1,
            column: 1,
            message: "no `void main()`".into(),
        });
    }

    // The names the app feeds this file, as the term's solution of it declares them (all the
    // term's names for a file artrender has no solution of).
    let own = super::solution::solution(term, file)
        .map(|s| crate::glsl::translate::declared_names(&s))
        .unwrap_or_default();
    let names = |storage: Storage| -> String {
        let mut seen: Vec<&str> = Vec::new();
        for e in term.interface.iter().flat_map(|g| g.iter()) {
            let declared = own.is_empty() || own.iter().any(|(n, _, _)| n == e.name);
            if e.storage == storage && declared && !seen.contains(&e.name) {
                seen.push(e.name);
            }
        }
        seen.iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut replacements: Vec<(usize, usize, String)> = Vec::new();
    // What the appended main sets: (the student's declaration, its role).
    let mut fed: Vec<(&Decl, Role)> = Vec::new();
    let mut textures: Vec<(&Decl, Role)> = Vec::new();
    let mut output: Option<&Decl> = None;
    // Normal mapping's tangent-space varyings, by role.
    let mut tangent_outputs: Vec<(Role, &Decl)> = Vec::new();
    let mut extra_outputs = 0;
    for (start, end, decls) in &stmts {
        if decls.is_empty() {
            continue;
        }
        let span = (*start, *end);
        let mut parts = Vec::new();
        for d in decls {
            let used = used_outside(&blanked, &d.name, span);
            let array = d
                .array
                .as_ref()
                .map(|a| format!("[{}]", a.0))
                .unwrap_or_default();
            let plain = format!("{} {}{array};", d.ty, d.name);
            match d.storage {
                "uniform" => {
                    refuse_assignment(
                        &blanked,
                        d,
                        span,
                        "a uniform, which a shader cannot assign to: the course app sets it",
                    )?;
                    let Some(entry) = term
                        .entry_in(file, &d.name)
                        .filter(|e| e.storage == Storage::Uniform)
                    else {
                        if d.ty.starts_with("sampler") {
                            return Err(d.error(format!(
                                "uniform `{}` is not one the course app sets (it sets {})",
                                d.name,
                                names(Storage::Uniform)
                            )));
                        }
                        warnings.push(d.error(format!(
                            "uniform `{}` is not one the course app sets (it sets {}), so WebGL2 leaves it zero: read as zero",
                            d.name,
                            names(Storage::Uniform)
                        )));
                        parts.push(if array.is_empty() { zeroed(d) } else { plain });
                        continue;
                    };
                    let (ty, is_array) = entry_type(entry.ty);
                    if ty != d.ty || is_array != d.array.is_some() {
                        return Err(d.error(format!(
                            "uniform `{}` is declared `{}{array}`; the course app sets it as `{}`",
                            d.name, d.ty, entry.ty
                        )));
                    }
                    if texture_binding(entry.role).is_some() {
                        // A kernel's surface texture and normal map are the case's colours
                        // (see below).
                        if !matches!(entry.role, Role::SurfaceTexture | Role::NormalMap) || !kernel
                        {
                            textures.push((d, entry.role));
                        }
                        continue;
                    }
                    parts.push(plain);
                    fed.push((d, entry.role));
                }
                "in" if !fragment => {
                    let entry = term
                        .entry_in(file, &d.name)
                        .filter(|e| e.storage == Storage::Attribute);
                    let Some(at) = entry.and_then(|e| location(e.role)) else {
                        return Err(d.error(format!(
                            "vertex input `{}` is not one of the course app's attributes ({})",
                            d.name,
                            names(Storage::Attribute)
                        )));
                    };
                    match entry {
                        Some(e) if per_vertex => {
                            parts.push(plain);
                            fed.push((d, e.role));
                        }
                        _ => parts.push(d.with_location(at)),
                    }
                }
                "out" if per_vertex => {
                    let role = term
                        .entry_in(file, &d.name)
                        .filter(|e| e.storage == Storage::Varying)
                        .map(|e| e.role);
                    if let Some(
                        r @ (Role::TangentPosition
                        | Role::TangentEyePosition
                        | Role::TangentLightPositions),
                    ) = role
                    {
                        tangent_outputs.push((r, d));
                    }
                    if role == Some(Role::VertexColour)
                        && matches!(
                            flavour,
                            Flavour::VertexKernel {
                                output: VertexOutput::Colour,
                                ..
                            }
                        )
                    {
                        output = Some(d);
                    }
                    parts.push(plain);
                }
                "out" if !fragment => {
                    let at = term
                        .entry_in(file, &d.name)
                        .filter(|e| e.storage == Storage::Varying)
                        .and_then(|e| location(e.role))
                        .unwrap_or_else(|| {
                            // An array takes a location an entry (its size a number, or the
                            // term's MAX_LIGHTS).
                            let own = 4 + extra_outputs;
                            extra_outputs += d
                                .array
                                .as_ref()
                                .map_or(1, |a| a.0.parse().unwrap_or(term.max_lights.max(1)));
                            own
                        });
                    parts.push(d.with_location(at));
                }
                "in" => {
                    refuse_assignment(
                        &blanked,
                        d,
                        span,
                        "an input, which a shader cannot assign to: copy it into a local variable",
                    )?;
                    let entry = term
                        .entry_in(file, &d.name)
                        .filter(|e| e.storage == Storage::Varying);
                    match entry {
                        Some(e) if entry_type(e.ty).0 != d.ty => {
                            return Err(d.error(format!(
                                "`{}` is declared `{}`; the vertex shader writes it as `{}`",
                                d.name, d.ty, e.ty
                            )))
                        }
                        Some(e) if render => match location(e.role) {
                            Some(at) => parts.push(d.with_location(at)),
                            None => parts.push(zeroed(d)),
                        },
                        Some(e) => {
                            parts.push(plain);
                            fed.push((d, e.role));
                        }
                        None if used => {
                            return Err(d.error(format!(
                                "fragment input `{}` is read, but {vertex} does not write it (the course's names are {}): WebGL2 refuses to link the two, as GLSL ES links a varying by its name",
                                d.name,
                                names(Storage::Varying)
                            )))
                        }
                        None => parts.push(zeroed(d)),
                    }
                }
                _ => {
                    if let Some(first) = output {
                        return Err(d.error(format!(
                            "a second fragment output beside `{}`: the course app draws to one colour",
                            first.name
                        )));
                    }
                    if d.ty != "vec4" {
                        return Err(
                            d.error(format!("the fragment output `{}` must be a vec4", d.name))
                        );
                    }
                    output = Some(d);
                    parts.push(if render {
                        format!("layout(location = 0) out {} {};", d.ty, d.name)
                    } else {
                        plain
                    });
                }
            }
        }
        let keep: String = blanked[*start..*end]
            .chars()
            .filter(|c| *c == '\n')
            .collect();
        replacements.push((*start, *end, format!("{}{keep}", parts.join(" "))));
    }
    if fragment && output.is_none() {
        return Err(TranslateError {
            line: 1,
            column: 1,
            message: "no fragment output (`out vec4 fragColor;`)".into(),
        });
    }
    let writes_colour = matches!(
        flavour,
        Flavour::VertexKernel {
            output: VertexOutput::Colour,
            ..
        }
    );
    if writes_colour && output.is_none() {
        let name = term
            .name_in(file, Role::VertexColour)
            .unwrap_or("the colour");
        return Err(TranslateError {
            line: 1,
            column: 1,
            message: format!(
                "no `out vec4 {name};`: the Gouraud vertex shader passes the lit colour on in it"
            ),
        });
    }

    let mut prelude: Vec<String> = vec!["#define GL_ES 1".into()];
    if render {
        prelude.push("#define main artrender_student_main".into());
    }
    if let Flavour::Kernel { undefined, .. } | Flavour::VertexKernel { undefined, .. } = flavour {
        prelude.push("#define main artrender_student_main".into());
        prelude.extend(undefined_prelude(undefined));
        prelude.push("vec4 artrender_texture_colour;".into());
        prelude.push("vec4 artrender_surface(vec2 uv) { return artrender_texture_colour; }".into());
        prelude.push("vec4 artrender_normal_texel;".into());
        prelude
            .push("vec4 artrender_normal_map(vec2 uv) { return artrender_normal_texel; }".into());
    }
    if !textures.is_empty() {
        prelude.push("layout(set = 1, binding = 2) uniform sampler artrender_ramp_sampler;".into());
    }
    for (d, role) in &textures {
        let binding = texture_binding(*role).unwrap_or(0);
        prelude.push(format!(
            "layout(set = 1, binding = {binding}) uniform texture2D artrender_texture_{binding};"
        ));
        prelude.push(format!(
            "#define {} sampler2D(artrender_texture_{binding}, artrender_ramp_sampler)",
            d.name
        ));
    }

    if kernel {
        // The surface texture's and the normal map's lookups: `texture(NAME,` becomes
        // `artrender_surface(` or `artrender_normal_map(`, which the instrumentation then
        // wraps as any lookup.
        for (role, by) in [
            (Role::SurfaceTexture, "artrender_surface("),
            (Role::NormalMap, "artrender_normal_map("),
        ] {
            let Some(name) = term.name_in(file, role) else {
                continue;
            };
            let toks = tokens(&blanked, 0, blanked.len());
            for k in 0..toks.len().saturating_sub(3) {
                let w = &toks[k..k + 4];
                if w[0].text == "texture"
                    && w[1].text == "("
                    && w[2].text == name
                    && w[3].text == ","
                {
                    replacements.push((w[0].at, w[3].at + 1, by.into()));
                }
            }
        }
        // A vertex shader's position output is a plain variable of the kernel.
        if per_vertex {
            prelude.push("vec4 artrender_position;".into());
            // A name with a swizzle (`gl_Position.xy`) is one token: its name is before the dot.
            for t in tokens(&blanked, 0, blanked.len()) {
                if t.text.split('.').next() == Some("gl_Position") {
                    let end = t.at + "gl_Position".len();
                    replacements.push((t.at, end, "artrender_position".into()));
                }
            }
        }
        for (at, text) in instrument::insertions(&blanked) {
            replacements.push((at, at, text.to_string()));
        }
        // In the order of the text; where two meet, an insertion before a replacement that
        // starts there, and a closing bracket first.
        replacements.sort_by_key(|(s, e, r)| (*s, *e, r != ")"));
    }

    let written = output.map(|d| d.name.as_str());
    let appended = match flavour {
        Flavour::Kernel { width, .. } => {
            appended_main(&fed, written, Some((width, case_vec4s(term, file), 1)))
        }
        Flavour::VertexKernel {
            width,
            output: VertexOutput::Position,
            ..
        } => appended_main(
            &fed,
            Some("artrender_position"),
            Some((width, VERTEX_CASE_VEC4S, 1)),
        ),
        Flavour::VertexKernel {
            width,
            output: VertexOutput::Tangent,
            ..
        } => {
            let name = |role: Role| {
                tangent_outputs
                    .iter()
                    .find(|(r, _)| *r == role)
                    .map(|(_, d)| d.name.clone())
            };
            let (Some(position), Some(eye), Some(lights)) = (
                name(Role::TangentPosition),
                name(Role::TangentEyePosition),
                name(Role::TangentLightPositions),
            ) else {
                return Err(TranslateError {
                    line: 1,
                    column: 1,
                    message: format!(
                        "no `out vec3 {};`, `out vec3 {};` or `out vec3 {}[MAX_LIGHTS];`: normal mapping's vertex shader passes the tangent-space position, eye and lights on in them",
                        term.name_in(file, Role::TangentPosition).unwrap_or("tangentVertPosition"),
                        term.name_in(file, Role::TangentEyePosition).unwrap_or("tangentEyePosition"),
                        term.name_in(file, Role::TangentLightPositions).unwrap_or("tangentLightPositions"),
                    ),
                });
            };
            // Part k of a vertex: the position, the eye, light k − 2, then the clip position.
            let pick = format!(
                "(artrender_part == 0u ? vec4({position}, 0.0) : artrender_part == 1u ? vec4({eye}, 0.0) : artrender_part < {last}u ? vec4({lights}[artrender_part - 2u], 0.0) : artrender_position)",
                last = TANGENT_PARTS - 1
            );
            appended_main(
                &fed,
                Some(&pick),
                Some((width, VERTEX_CASE_VEC4S, TANGENT_PARTS)),
            )
        }
        Flavour::VertexKernel { width, .. } => {
            appended_main(&fed, written, Some((width, VERTEX_CASE_VEC4S, 1)))
        }
        Flavour::Render => appended_main(&fed, written, None),
        Flavour::Check => String::new(),
    };

    let mut body = String::with_capacity(source.len() + 512);
    let mut last = 0;
    for (s, e, r) in &replacements {
        body.push_str(&source[last..*s]);
        body.push_str(r);
        last = *e;
    }
    body.push_str(&source[last..]);
    let lines = source.matches('\n').count() as u32 + u32::from(!source.ends_with('\n'));
    let mut text = String::with_capacity(body.len() + 2048);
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
    Ok(Translated::new(
        text,
        (head, prelude.len() as u32, lines),
        Vec::new(),
        warnings,
    ))
}

/// The appended `main`. In a kernel (`kernel` the target's width, the `uvec4`s of a case and
/// the pixels a case takes): reads the pixel's case, sets every variable the student's file
/// declares from it, runs the student's `main` and writes the bits of `output` (which may read
/// `artrender_part`, the pixel's place among its case's). To render (`None`): sets the uniforms from the
/// scene's buffer, runs the student's `main`, and in a vertex stage (no `output`) moves the clip
/// depth to WebGPU's range.
fn appended_main(
    fed: &[(&Decl, Role)],
    output: Option<&str>,
    kernel: Option<(u32, u32, u32)>,
) -> String {
    let mut sets = String::new();
    for (d, role) in fed {
        let value = |at: String, swizzle: &str| -> String {
            match (d.ty.as_str(), swizzle) {
                ("int", _) => format!("int(artrender_cases[{at}].{swizzle})"),
                (_, "mat4") => format!(
                    "mat4(uintBitsToFloat(artrender_cases[{at}]), uintBitsToFloat(artrender_cases[{at} + 1u]), uintBitsToFloat(artrender_cases[{at} + 2u]), uintBitsToFloat(artrender_cases[{at} + 3u]))"
                ),
                _ => format!("uintBitsToFloat(artrender_cases[{at}].{swizzle})"),
            }
        };
        if let (Some((first, swizzle)), Some(size)) = (light_field(*role), &d.array) {
            sets.push_str(&format!(
                "    for (int artrender_k = 0; artrender_k < {CASE_LIGHTS} && artrender_k < ({}); artrender_k++) {{ {}[artrender_k] = {}; }}\n",
                size.0,
                d.name,
                value(format!("artrender_at + {first}u + 4u * uint(artrender_k)"), swizzle)
            ));
        } else if let Some((at, swizzle)) = case_field(*role) {
            sets.push_str(&format!(
                "    {} = {};\n",
                d.name,
                value(format!("artrender_at + {at}u"), swizzle)
            ));
        } else if matches!(role, Role::TexCoord | Role::TexCoordAttribute) {
            // The coordinate only reaches the surface texture, whose colour is the case's.
            sets.push_str(&format!("    {} = vec2(0.5);\n", d.name));
        }
    }
    let buffer = "#undef main\n\
         layout(set = 0, binding = 0, std430) readonly buffer ArtrenderCases { uvec4 artrender_cases[]; };\n";
    match (kernel, output) {
        (Some((width, stride, parts)), Some(output)) => {
            let normal = if stride == CASE_VEC4S + 1 {
                format!("    artrender_normal_texel = uintBitsToFloat(artrender_cases[artrender_at + {CASE_VEC4S}u]);\n")
            } else {
                String::new()
            };
            format!(
            "{buffer}\
             layout(location = 0) out uvec4 artrender_color;\n\
             void main() {{\n\
             \x20   uint artrender_pixel = uint(gl_FragCoord.y) * {width}u + uint(gl_FragCoord.x);\n\
             \x20   uint artrender_part = artrender_pixel % {parts}u;\n\
             \x20   uint artrender_at = (artrender_pixel / {parts}u) * {stride}u;\n\
             \x20   artrender_texture_colour = uintBitsToFloat(artrender_cases[artrender_at + 40u]);\n\
             {normal}\
             {sets}\
             \x20   artrender_student_main();\n\
             \x20   artrender_color = floatBitsToUint({output});\n\
             }}\n"
            )
        }
        (_, output) => format!(
            "{buffer}\
             void main() {{\n\
             \x20   uint artrender_at = 0u;\n\
             {sets}\
             \x20   artrender_student_main();\n\
             {}\
             }}\n",
            if output.is_none() {
                "    gl_Position.z = 0.5 * (gl_Position.z + gl_Position.w);\n"
            } else {
                ""
            }
        ),
    }
}
