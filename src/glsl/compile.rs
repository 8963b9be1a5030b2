//! Compiling the translated GLSL with naga's GLSL front end, errors mapped back to the
//! student's own file and line.

use crate::error::{Error, Result};
use crate::glsl::dialect::{Dialect, Kind};
use crate::glsl::kernel;
use crate::glsl::translate::{translate, Link, Mode, Stage, Translated};
use crate::glsl::{program_files, GlslFile, GlslSources, GlslWarning};
use crate::gpu::program::{Precompiled, Program, StageModule, Stopped};
use crate::gpu::shaders::error_chain;

/// A compiled stage: the naga module (entry point `main`) and, for a vertex stage, its outputs
/// with their locations.
#[derive(Clone, Debug)]
pub struct CompiledStage {
    /// The validated module.
    pub module: naga::Module,
    /// A vertex stage's outputs (name, location); empty for a fragment stage.
    pub outputs: Vec<(String, u32)>,
}

/// `file:line:column` in the student's file for a location in the translated text.
fn locate(origin: &str, t: &Translated, loc: Option<naga::SourceLocation>) -> String {
    match loc.map(|l| (t.original_line(l.line_number), l)) {
        Some((Some(line), l)) => format!("{origin}:{line}:{}", l.line_position),
        // A line the translation added: name the file, and say so.
        Some((None, l)) => format!("{origin} (translated line {})", l.line_number),
        None => origin.to_string(),
    }
}

/// naga's message in words about the student's code: no Rust names of tokens or errors.
fn describe(kind: &naga::front::glsl::ErrorKind, dialect: &Dialect) -> String {
    use naga::front::glsl::{ErrorKind as K, ExpectedToken};
    match kind {
        K::UnknownVariable(name) => match dialect.slot(name).map(|s| s.kind) {
            Some(Kind::Uniform { types, .. }) => format!(
                "`{name}` is not declared (the course app sets a uniform of that name: declare `uniform {} {name};`)",
                types[0]
            ),
            Some(Kind::Attribute { location }) => format!(
                "`{name}` is not declared (the course app's attribute {location}: declare `layout(location = {location}) in vec3 {name};`)"
            ),
            Some(Kind::Varying { .. }) => format!(
                "`{name}` is not declared (the course's varying: declare `in vec3 {name};` or `out vec3 {name};`)"
            ),
            None => format!("`{name}` is not declared"),
        },
        K::UnknownType(name) => format!("`{name}` is not a type"),
        K::UnknownField(name) => format!("`.{name}`: no such field or component"),
        K::VariableAlreadyDeclared(name) => format!("`{name}` is declared twice"),
        K::InvalidToken(found, expected) => {
            let expected: Vec<String> = expected
                .iter()
                .map(|e| match e {
                    ExpectedToken::Token(t) => token(t),
                    other => other.to_string(),
                })
                .collect();
            format!("expected {}, found {}", expected.join(" or "), token(found))
        }
        K::PreprocessorError(e) => format!("preprocessor: {}", words(&format!("{e:?}"))),
        K::EndOfFile => "the file ends in the middle of a statement".into(),
        K::SemanticError(message) => {
            let name = message
                .strip_prefix("Unknown function '")
                .and_then(|m| m.strip_suffix('\''));
            match name {
                Some(name) if BUILTINS.contains(&name) => {
                    format!("no overload of `{name}` takes these arguments")
                }
                _ => message.to_string(),
            }
        }
        other => other.to_string(),
    }
}

/// A validation error in words about the student's code: no handles of naga's IR.
fn validation_words(e: &naga::valid::ValidationError) -> String {
    use naga::valid::{FunctionError as F, ValidationError as V};
    if let V::Function { source, .. } = e {
        match source {
            F::InvalidStoreTypes { .. } => {
                return "the value assigned is not of the type of what it is assigned to (GL refuses this too)".into()
            }
            F::InvalidStorePointer(_) => {
                return "this cannot be assigned to: uniforms and inputs are read-only (GL refuses this too)".into()
            }
            _ => {}
        }
    }
    // Otherwise naga's own chain, with the IR's handles (`[12]`) and function wrapper taken out.
    let chain = error_chain(e);
    let mut out = String::with_capacity(chain.len());
    let mut rest = chain.as_str();
    while let Some(open) = rest.find(" [") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        match after.find(']') {
            Some(close) if after[..close].chars().all(|c| c.is_ascii_digit()) => {
                rest = &after[close + 1..];
            }
            _ => {
                out.push_str(" [");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    match out.split_once(" is invalid: ") {
        Some((head, tail)) if head.starts_with("Function") => tail.to_string(),
        _ => out,
    }
}

/// GLSL's built-in functions that students call: naga says "Unknown function" for a call of one
/// with arguments no overload takes.
const BUILTINS: [&str; 36] = [
    "texture",
    "textureLod",
    "textureProj",
    "textureSize",
    "texelFetch",
    "normalize",
    "dot",
    "cross",
    "length",
    "distance",
    "reflect",
    "refract",
    "max",
    "min",
    "clamp",
    "mix",
    "step",
    "smoothstep",
    "pow",
    "exp",
    "exp2",
    "log",
    "log2",
    "sqrt",
    "inversesqrt",
    "abs",
    "sign",
    "floor",
    "ceil",
    "fract",
    "mod",
    "sin",
    "cos",
    "tan",
    "faceforward",
    "transpose",
];

/// A token as the student wrote it, or in words.
fn token(t: &naga::front::glsl::TokenValue) -> String {
    use naga::front::glsl::TokenValue as T;
    let text = match t {
        T::Identifier(name) => return format!("`{name}`"),
        T::FloatConstant(_) | T::IntConstant(_) | T::BoolConstant(_) => return "a number".into(),
        T::TypeName(_) => return "a type name".into(),
        T::Semicolon => ";",
        T::Comma => ",",
        T::Colon => ":",
        T::Dot => ".",
        T::LeftBrace => "{",
        T::RightBrace => "}",
        T::LeftParen => "(",
        T::RightParen => ")",
        T::LeftBracket => "[",
        T::RightBracket => "]",
        T::Assign => "=",
        T::Plus => "+",
        T::Dash => "-",
        T::Star => "*",
        T::Slash => "/",
        T::Question => "?",
        other => return words(&format!("{other:?}")),
    };
    format!("`{text}`")
}

/// A Rust-style `CamelCase` name (a unit variant's `Debug`) in lower-case words.
fn words(name: &str) -> String {
    let name = name.split('(').next().unwrap_or(name);
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_uppercase() && !out.is_empty() {
            out.push(' ');
        }
        out.push(c.to_ascii_lowercase());
    }
    out
}

/// Translates and compiles one file for `mode`; `link` tells a fragment stage what the vertex
/// stage writes. Every error names the student's `file:line:column`.
pub fn compile_stage(
    sources: &GlslSources,
    file: GlslFile,
    mode: Mode,
    link: Link<'_>,
) -> Result<CompiledStage> {
    let origin = sources.origin(file);
    // A kernel's fragment stage is linked with the vertex stage the course app pairs it with.
    let paired;
    let link = match (mode, file.vertex_pair()) {
        (Mode::Kernel { .. }, Some(vert)) => {
            paired = compile_stage(sources, vert, Mode::Render, Link::default())?.outputs;
            Link {
                varyings: &paired,
                vertex_file: vert.file_name(),
            }
        }
        _ => link,
    };
    let t = translate(
        sources.source(file),
        file.stage(),
        mode,
        sources.dialect(),
        link,
    )
    .map_err(|e| Error::Shader {
        location: format!("{origin}:{}:{}", e.line, e.column),
        message: e.message,
    })?;
    let stage = match file.stage() {
        Stage::Vertex => naga::ShaderStage::Vertex,
        Stage::Fragment => naga::ShaderStage::Fragment,
    };
    let module = naga::front::glsl::Frontend::default()
        .parse(&naga::front::glsl::Options::from(stage), &t.text)
        .map_err(|errors| {
            let first = errors.errors.first();
            Error::Shader {
                location: locate(&origin, &t, first.and_then(|e| e.location(&t.text))),
                message: first.map_or_else(
                    || "does not compile".into(),
                    |e| describe(&e.kind, sources.dialect()),
                ),
            }
        })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| {
        // The most specific span: the statement or expression, not the function around it.
        let span = e
            .spans()
            .filter_map(|(span, _)| span.to_range().map(|r| (r.len(), *span)))
            .min_by_key(|(len, _)| *len)
            .map(|(_, span)| span.location(&t.text));
        Error::Shader {
            location: locate(&origin, &t, span),
            message: validation_words(e.as_inner()),
        }
    })?;
    Ok(CompiledStage {
        module,
        outputs: t.outputs,
    })
}

/// Compiling the six files: every program's stages and the shading kernels, with the
/// warnings, a file that does not compile stopping only the checks that need it.
impl GlslSources {
    /// Translates and compiles every file in every mode the harness uses, with no GPU, so a
    /// shader that does not compile is reported (at the student's `file:line:column`) before any
    /// GPU work.
    pub fn check(&self) -> Result<()> {
        self.compile().map(drop)
    }

    /// Every program's stages and the shading kernels as naga modules, and the warnings: what
    /// the GPU side ([`crate::gpu::program::ShaderSet::Glsl`]) builds pipelines from. Every error names the student's
    /// `file:line:column`.
    pub fn compile(&self) -> Result<Precompiled> {
        let stage = |file: GlslFile, s: CompiledStage| StageModule {
            label: file.file_name().to_string(),
            module: s.module,
        };
        let mut programs = Vec::new();
        for program in Program::ALL {
            let ((vert, _), (frag, _)) = program_files(program);
            let (v, f) = self.compile_program(program)?;
            programs.push((program, stage(vert, v), stage(frag, f)));
        }
        let kernel = |frag: GlslFile| -> Result<StageModule> {
            let mode = Mode::Kernel {
                width: kernel::WIDTH,
            };
            Ok(stage(
                frag,
                compile_stage(self, frag, mode, Link::default())?,
            ))
        };
        Ok(Precompiled {
            programs,
            kernels: vec![kernel(GlslFile::PhongFrag)?, kernel(GlslFile::ArtsyFrag)?],
            warnings: self.warnings().iter().map(ToString::to_string).collect(),
            stopped: Vec::new(),
            dialect: self.dialect.name,
        })
    }

    /// [`GlslSources::compile_with`], where a file that does not compile stops only the checks
    /// that need it ([`GlslFile::checks`]): it is replaced by the solution's file of the same
    /// dialect, so the pipelines build, and listed in [`Precompiled::stopped`] with its error
    /// and those checks. An error that names none of the six files stops everything.
    pub fn compile_partial(&self, strict: bool) -> Result<(Precompiled, Vec<GlslWarning>)> {
        let solution = GlslSources::solution_in(self.dialect);
        let mut sources = self.clone();
        let mut stopped = Vec::new();
        loop {
            match sources.compile_with(strict) {
                Ok((mut set, warnings)) => {
                    set.stopped = stopped;
                    return Ok((set, warnings));
                }
                Err(e) => {
                    let line = e.to_string();
                    let Some(file) = GlslFile::ALL.into_iter().find(|f| {
                        let origin = format!("{}:", sources.origin(*f));
                        !stopped.iter().any(|s: &Stopped| s.file == f.file_name())
                            && (line.starts_with(&origin)
                                || line.starts_with(&format!("{} (", sources.origin(*f))))
                    }) else {
                        return Err(e);
                    };
                    stopped.push(Stopped {
                        file: file.file_name().to_string(),
                        error: line,
                        checks: file.checks().iter().map(|c| c.to_string()).collect(),
                    });
                    let path = sources.path(file);
                    sources = sources.with(file, solution.source(file));
                    sources.set_path(file, path);
                }
            }
        }
    }

    /// [`GlslSources::compile`], and the warnings; under `strict` the first warning is an
    /// error instead (exit 2), saying how many more there are.
    pub fn compile_with(&self, strict: bool) -> Result<(Precompiled, Vec<GlslWarning>)> {
        let set = self.compile()?;
        let warnings = self.warnings();
        match warnings.first() {
            Some(w) if strict => {
                let more = match warnings.len() - 1 {
                    0 => String::new(),
                    1 => ", and 1 more warning".into(),
                    n => format!(", and {n} more warnings"),
                };
                Err(Error::Shader {
                    location: w.location.clone(),
                    message: format!("{} (an error under --strict{more})", w.message),
                })
            }
            _ => Ok((set, warnings)),
        }
    }

    /// Translates and compiles the vertex and fragment stage of `program`.
    pub fn compile_program(&self, program: Program) -> Result<(CompiledStage, CompiledStage)> {
        let ((vert, vm), (frag, fm)) = program_files(program);
        let v = compile_stage(self, vert, vm, Link::default())?;
        let link = Link {
            varyings: &v.outputs,
            vertex_file: vert.file_name(),
        };
        let f = compile_stage(self, frag, fm, link)?;
        Ok((v, f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_solution_compiles_in_every_mode() {
        GlslSources::solution()
            .check()
            .unwrap_or_else(|e| panic!("{e}"));
    }
}
