//! The WebGL2 course's shaders (GLSL ES 3.00, from Spring 2022): what the course's build
//! hands the browser ([`build`]), what GLSL ES refuses that naga's desktop front end takes
//! ([`strict`]), and the translation of a term's fragment shaders to shading kernels
//! ([`translate`]) that run on the cases of [`crate::harness::lights`].

pub mod build;
pub mod solution;
pub mod starter;
pub mod strict;
pub mod translate;

use crate::error::{Error, Result};
use crate::glsl::compile::parse_translated;
use crate::glsl::terms::Term;
use crate::glsl::translate::lex::position;
use crate::glsl::translate::{Stage, Undefined};
use crate::glsl::GlslWarning;
pub use solution::{solution, solution_with};
pub use starter::is_starter;
use translate::Flavour;
pub use translate::VertexOutput;

/// A term's fragment shader compiled as shading kernels, one for each value of what GLSL
/// leaves undefined.
#[derive(Clone, Debug)]
pub struct EsKernels {
    /// The file's name (`toon.frag`).
    pub file: String,
    /// The kernels, validated, entry point `main`.
    pub modules: Vec<(Undefined, naga::Module)>,
    /// What was accepted with a warning.
    pub warnings: Vec<GlslWarning>,
    /// How many `uvec4`s one case takes in the kernels' buffer.
    pub case_vec4s: u32,
    /// How many results (pixels) one case writes: 1, or [`translate::TANGENT_PARTS`] for
    /// normal mapping's vertex shader.
    pub parts: u32,
}

/// Compiles `source`, the term's vertex shader `file` read from `origin`, as per-vertex
/// kernels of a target `width` pixels wide that write `output` ([`Flavour::VertexKernel`]),
/// one for each value of what GLSL leaves undefined. GLSL ES's own rules are checked where the
/// file is compiled to be drawn ([`compile_program`]), before this.
pub fn compile_vertex_kernels(
    term: &Term,
    (file, origin, source): (&str, &str, &str),
    width: u32,
    output: VertexOutput,
) -> Result<EsKernels> {
    Ok(EsKernels {
        file: file.to_string(),
        modules: kernel_modules(term, (file, origin, source), |undefined| {
            Flavour::VertexKernel {
                width,
                undefined,
                output,
            }
        })?,
        warnings: Vec::new(),
        case_vec4s: translate::VERTEX_CASE_VEC4S,
        parts: match output {
            VertexOutput::Tangent => translate::TANGENT_PARTS,
            _ => 1,
        },
    })
}

/// An error of the translation at the student's `origin:line:column`.
fn refused(origin: &str) -> impl Fn(crate::glsl::translate::TranslateError) -> Error + '_ {
    move |e| Error::Shader {
        location: format!("{origin}:{}:{}", e.line, e.column),
        message: e.message,
    }
}

/// The kernel `flavour` gives for each value of what GLSL leaves undefined, translated from the
/// term's `file` (`source`, read from `origin`) and validated.
fn kernel_modules(
    term: &Term,
    (file, origin, source): (&str, &str, &str),
    flavour: impl Fn(Undefined) -> Flavour,
) -> Result<Vec<(Undefined, naga::Module)>> {
    let mut modules = Vec::new();
    for undefined in Undefined::ALL {
        let t = translate::translate(source, term, file, flavour(undefined))
            .map_err(refused(origin))?;
        modules.push((
            undefined,
            parse_translated(origin, &t, Stage::Fragment, None)?,
        ));
    }
    Ok(modules)
}

/// Compiles `source`, the term's fragment shader `file` read from `origin` (the path shown
/// in messages), as shading kernels of a target `width` pixels wide. Refused, as WebGL2
/// refuses it, where GLSL ES 3.00 does not take it; every error at the student's
/// `origin:line:column`.
pub fn compile_kernels(
    term: &Term,
    file: &str,
    origin: &str,
    source: &str,
    width: u32,
) -> Result<EsKernels> {
    // The student's expressions as written, for the checks of GLSL ES's own rules.
    let checked =
        translate::translate(source, term, file, Flavour::Check).map_err(refused(origin))?;
    let module = parse_translated(origin, &checked, Stage::Fragment, None)?;
    for c in strict::implicit_conversions(&module, &checked.text) {
        let (line, column) = position(&checked.text, c.at);
        if let Some(line) = checked.original_line(line) {
            return Err(Error::Shader {
                location: format!("{origin}:{line}:{column}"),
                message: c.message(),
            });
        }
    }
    let warnings = checked
        .warnings
        .iter()
        .map(|w| GlslWarning {
            location: format!("{origin}:{}:{}", w.line, w.column),
            message: w.message.clone(),
        })
        .collect();
    Ok(EsKernels {
        file: file.to_string(),
        modules: kernel_modules(term, (file, origin, source), |undefined| Flavour::Kernel {
            width,
            undefined,
        })?,
        warnings,
        case_vec4s: translate::case_vec4s(term, file),
        parts: 1,
    })
}

/// A term's vertex and fragment shader compiled to be drawn ([`Flavour::Render`]), validated,
/// entry points `main`.
#[derive(Clone, Debug)]
pub struct EsProgram {
    /// The vertex stage.
    pub vertex: naga::Module,
    /// The fragment stage.
    pub fragment: naga::Module,
    /// The two files' names, for labels.
    pub files: (String, String),
}

/// Compiles the term's files `vertex` and `fragment` (each its name, the path shown in
/// messages, and its text) to be drawn. The fragment stage is held to GLSL ES's own rules as
/// [`compile_kernels`] holds it.
pub fn compile_program(
    term: &Term,
    vertex: (&str, &str, &str),
    fragment: (&str, &str, &str),
) -> Result<EsProgram> {
    Ok(EsProgram {
        vertex: compile_stage(term, vertex, Stage::Vertex)?,
        fragment: compile_stage(term, fragment, Stage::Fragment)?,
        files: (vertex.0.to_string(), fragment.0.to_string()),
    })
}

/// The term's `file` (the path shown in messages, and its text) compiled to be drawn as
/// `stage`, validated and held to GLSL ES's own rules.
pub fn compile_stage(
    term: &Term,
    (file, origin, source): (&str, &str, &str),
    stage: Stage,
) -> Result<naga::Module> {
    let t = translate::translate(source, term, file, Flavour::Render).map_err(refused(origin))?;
    let module = parse_translated(origin, &t, stage, None)?;
    for c in strict::implicit_conversions(&module, &t.text) {
        let (line, column) = position(&t.text, c.at);
        if let Some(line) = t.original_line(line) {
            return Err(Error::Shader {
                location: format!("{origin}:{line}:{column}"),
                message: c.message(),
            });
        }
    }
    Ok(module)
}
