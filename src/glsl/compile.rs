//! Compiling the translated GLSL with naga's GLSL front end, errors mapped back to the
//! student's own file and line.

use crate::error::{Error, Result};
use crate::glsl::dialect::{Dialect, Kind};
use crate::glsl::kernel;
use crate::glsl::translate::lex::{position, strip_comments};
use crate::glsl::translate::{translate, Link, Mode, Stage, TranslateError, Translated, Undefined};
use crate::glsl::{program_files, types, GlslFile, GlslSources, GlslWarning};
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

/// The most specific place of a validation error: naga lists the function first and the
/// statement or expression inside it after, so the last span it gives. An expression that
/// starts with a swizzle or field (naga's span of `ka.rgb * x` starts at `.rgb`) is taken
/// from the start of the name before it.
///
/// Where naga gives only the function's span, an operator whose operand types do not match is
/// placed from its operands' spans.
fn innermost(
    e: &naga::WithSpan<naga::valid::ValidationError>,
    module: &naga::Module,
    text: &str,
) -> Option<naga::SourceLocation> {
    use naga::valid::{ExpressionError as X, FunctionError as F};
    let mut ranges: Vec<_> = e.spans().filter_map(|(span, _)| span.to_range()).collect();
    if ranges.len() == 1 {
        if let Some((
            function,
            F::Expression {
                source:
                    X::InvalidBinaryOperandTypes {
                        lhs_expr, rhs_expr, ..
                    },
                ..
            },
        )) = function_of(module, e.as_inner())
        {
            let (l, r) = (
                function.expressions.get_span(*lhs_expr).to_range(),
                function.expressions.get_span(*rhs_expr).to_range(),
            );
            if let (Some(l), Some(r)) = (l, r) {
                ranges.push(l.start.min(r.start)..l.end.max(r.end));
            }
        }
    }
    let range = ranges.pop()?;
    let b = text.as_bytes();
    let mut start = range.start.min(b.len());
    if b.get(start) == Some(&b'.') {
        while start > 0 && (b[start - 1].is_ascii_alphanumeric() || b[start - 1] == b'_') {
            start -= 1;
        }
    }
    Some(naga::Span::new(start as u32, range.end as u32).location(text))
}

/// A missing `;` where naga finds the next statement's first token: placed just past the last
/// token before it, on that token's line, where that is an earlier line (naga reports it at
/// the start of the next line).
fn missing_semicolon(
    kind: &naga::front::glsl::ErrorKind,
    t: &Translated,
    at: naga::SourceLocation,
) -> Option<TranslateError> {
    use naga::front::glsl::{ErrorKind as K, ExpectedToken, TokenValue};
    let K::InvalidToken(_, expected) = kind else {
        return None;
    };
    if !expected.contains(&ExpectedToken::Token(TokenValue::Semicolon)) {
        return None;
    }
    let code = strip_comments(&t.text);
    let (start, end) = previous_token(&code, at.offset as usize)?;
    let (line, column) = position(&code, end);
    if line >= at.line_number {
        return None;
    }
    let line = t.original_line(line)?;
    Some(TranslateError {
        line,
        column,
        message: format!(
            "expected `;` at the end of line {line} (after `{}`)",
            &code[start..end]
        ),
    })
}

/// The byte range of the last token before `offset` in `code` (comments blanked), preprocessor
/// lines skipped.
fn previous_token(code: &str, offset: usize) -> Option<(usize, usize)> {
    let b = code.as_bytes();
    let mut end = offset.min(b.len());
    loop {
        while end > 0 && b[end - 1].is_ascii_whitespace() {
            end -= 1;
        }
        if end == 0 {
            return None;
        }
        let line_start = code[..end].rfind('\n').map_or(0, |n| n + 1);
        if code[line_start..end].trim_start().starts_with('#') {
            end = line_start;
            continue;
        }
        break;
    }
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let mut start = end - 1;
    if word(b[start]) {
        while start > 0 && word(b[start - 1]) {
            start -= 1;
        }
    } else {
        while !code.is_char_boundary(start) {
            start -= 1;
        }
    }
    Some((start, end))
}

/// naga's message in words about the student's code: no Rust names of tokens or errors.
fn describe(
    kind: &naga::front::glsl::ErrorKind,
    dialect: Option<&Dialect>,
    span_text: &str,
) -> String {
    use naga::front::glsl::{ErrorKind as K, ExpectedToken};
    match kind {
        K::UnknownVariable(name) => match dialect.and_then(|d| d.slot(name)).map(|s| s.kind) {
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
                _ => semantic_words(message, span_text),
            }
        }
        other => types::in_glsl_names(&other.to_string()),
    }
}

/// The one binary operator outside parentheses in an expression's text (`m * q`), if there is
/// exactly one.
fn single_operator(text: &str) -> Option<&'static str> {
    const OPERATORS: [&str; 10] = ["*", "/", "+", "-", "%", "<", ">", "==", "!=", "&&"];
    let mut depth = 0i32;
    let mut found = None;
    let b = text.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        match c {
            b'(' | b'[' => depth += 1,
            b')' | b']' => depth -= 1,
            _ if depth == 0 && i > 0 => {
                let two = text.get(i..i + 2).unwrap_or("");
                let one = text.get(i..i + 1).unwrap_or("");
                let op = OPERATORS
                    .iter()
                    .find(|o| **o == two)
                    .or_else(|| OPERATORS.iter().find(|o| **o == one));
                if let Some(op) = op {
                    if found.is_some_and(|f| f != *op) {
                        return None;
                    }
                    found = Some(*op);
                }
            }
            _ => {}
        }
    }
    found
}

/// naga's front end's semantic messages that show Rust `Debug` text, in words; every other
/// one with its types in GLSL's names.
fn semantic_words(message: &str, span_text: &str) -> String {
    let message = types::in_glsl_names(message);
    if let Some(operands) = message.strip_prefix("Cannot apply operation to ") {
        if let Some((l, r)) = operands.split_once(" and ") {
            return match single_operator(span_text) {
                Some(op) => format!("type mismatch: `{l} {op} {r}` (GL refuses this too)"),
                None => format!("type mismatch: a {l} and a {r} (GL refuses this too)"),
            };
        }
    }
    if let Some(error) = message.strip_prefix("Can't resolve type: ") {
        // `IncompatibleOperands("LogicalAnd(float, _)")` or `...("vec3 * vec4")`.
        if let Some(inner) = error
            .strip_prefix("IncompatibleOperands(\"")
            .and_then(|e| e.strip_suffix("\")"))
        {
            if let Some((op, args)) = inner.split_once('(') {
                let args: Vec<&str> = args
                    .trim_end_matches(')')
                    .split(", ")
                    .filter(|a| *a != "_")
                    .collect();
                if let Some(symbol) = operator_symbol(op) {
                    return format!(
                        "`{symbol}` does not take a {} (GL refuses this too)",
                        args.join(" and a ")
                    );
                }
            }
            return format!(
                "`{inner}`: these operand types do not go together (GL refuses this too)"
            );
        }
        return format!(
            "the type of this expression cannot be worked out: {}",
            words(error)
        );
    }
    message
}

/// The function a validation error is in.
fn function_of<'m>(
    module: &'m naga::Module,
    e: &'m naga::valid::ValidationError,
) -> Option<(&'m naga::Function, &'m naga::valid::FunctionError)> {
    use naga::valid::{EntryPointError, ValidationError as V};
    match e {
        V::Function { handle, source, .. } => module
            .functions
            .iter()
            .find(|(h, _)| h == handle)
            .map(|(_, f)| (f, source)),
        V::EntryPoint {
            name,
            source: EntryPointError::Function(source),
            ..
        } => module
            .entry_points
            .iter()
            .find(|ep| ep.name == *name)
            .map(|ep| (&ep.function, source)),
        _ => None,
    }
}

/// GLSL's name of the type of `expression` in `function`.
fn type_of(
    module: &naga::Module,
    function: &naga::Function,
    expression: naga::Handle<naga::Expression>,
) -> Option<String> {
    let ctx = naga::proc::ResolveContext::with_locals(
        module,
        &function.local_variables,
        &function.arguments,
    );
    let mut typifier = naga::front::Typifier::new();
    typifier
        .grow(expression, &function.expressions, &ctx)
        .ok()?;
    Some(types::glsl_name(
        typifier.get(expression, &module.types),
        &module.types,
    ))
}

/// A binary operator as GLSL writes it.
fn binary_symbol(op: naga::BinaryOperator) -> &'static str {
    use naga::BinaryOperator as B;
    match op {
        B::Add => "+",
        B::Subtract => "-",
        B::Multiply => "*",
        B::Divide => "/",
        B::Modulo => "%",
        B::Equal => "==",
        B::NotEqual => "!=",
        B::Less => "<",
        B::LessEqual => "<=",
        B::Greater => ">",
        B::GreaterEqual => ">=",
        B::And => "&",
        B::ExclusiveOr => "^",
        B::InclusiveOr => "|",
        B::LogicalAnd => "&&",
        B::LogicalOr => "||",
        B::ShiftLeft => "<<",
        B::ShiftRight => ">>",
    }
}

/// An operator's name in naga's `Debug` (`Multiply`, `LogicalNot`) as GLSL writes it.
fn operator_symbol(name: &str) -> Option<&'static str> {
    use naga::BinaryOperator as B;
    let binary = [
        B::Add,
        B::Subtract,
        B::Multiply,
        B::Divide,
        B::Modulo,
        B::Equal,
        B::NotEqual,
        B::Less,
        B::LessEqual,
        B::Greater,
        B::GreaterEqual,
        B::And,
        B::ExclusiveOr,
        B::InclusiveOr,
        B::LogicalAnd,
        B::LogicalOr,
        B::ShiftLeft,
        B::ShiftRight,
    ];
    binary
        .into_iter()
        .find(|op| format!("{op:?}") == name)
        .map(binary_symbol)
        .or(match name {
            "Negate" => Some("-"),
            "LogicalNot" => Some("!"),
            "BitwiseNot" => Some("~"),
            _ => None,
        })
}

/// A validation error in words about the student's code, types in GLSL's names: no handles
/// of naga's IR, no Rust `Debug` text.
fn validation_words(e: &naga::valid::ValidationError, module: &naga::Module) -> String {
    use naga::valid::{CallError, ExpressionError as X, FunctionError as F};
    if let Some((function, source)) = function_of(module, e) {
        let ty = |h| type_of(module, function, h).unwrap_or_else(|| "a value".into());
        match source {
            F::InvalidStoreTypes { pointer, value } => {
                return format!(
                    "type mismatch: a {} is assigned to a {} (GL refuses this too)",
                    ty(*value),
                    ty(*pointer)
                )
            }
            F::InvalidStorePointer(_) => {
                return "this cannot be assigned to: uniforms and inputs are read-only (GL refuses this too)".into()
            }
            F::Expression {
                source:
                    X::InvalidBinaryOperandTypes {
                        op,
                        lhs_type,
                        rhs_type,
                        ..
                    },
                ..
            } => {
                let (l, r) = (
                    types::glsl_name(lhs_type, &module.types),
                    types::glsl_name(rhs_type, &module.types),
                );
                return format!(
                    "type mismatch: `{l} {} {r}` (GL refuses this too)",
                    binary_symbol(*op)
                );
            }
            F::Expression {
                source: X::InvalidUnaryOperandType(op, operand),
                ..
            } => {
                let symbol = operator_symbol(&format!("{op:?}")).unwrap_or("the operator");
                return format!(
                    "`{symbol}` does not take a {} (GL refuses this too)",
                    ty(*operand)
                );
            }
            F::Expression {
                source: X::SelectValuesTypeMismatch { accept, reject },
                ..
            } => {
                return format!(
                    "the two values of `?:` differ in type: a {} and a {} (GL refuses this too)",
                    types::glsl_name(accept, &module.types),
                    types::glsl_name(reject, &module.types)
                )
            }
            F::InvalidIfType(condition) => {
                return format!(
                    "the condition is a {}, not a bool (GL refuses this too)",
                    ty(*condition)
                )
            }
            F::InvalidReturnType {
                expression,
                expected_ty,
            } => {
                let expected = expected_ty.map_or_else(
                    || "void".to_string(),
                    |t| types::glsl_name(&module.types[t].inner, &module.types),
                );
                return match expression {
                    Some(value) => format!(
                        "`return` of a {} from a function whose type is {expected} (GL refuses this too)",
                        ty(*value)
                    ),
                    None => format!(
                        "`return` without a value from a function whose type is {expected} (GL refuses this too)"
                    ),
                };
            }
            F::InvalidCall {
                function: called,
                error:
                    CallError::ArgumentType {
                        index,
                        required,
                        seen_expression,
                    },
            } => {
                let name = module.functions[*called].name.as_deref().unwrap_or("the function");
                return format!(
                    "argument {} of `{name}` is a {}, but `{name}` takes a {} (GL refuses this too)",
                    index + 1,
                    ty(*seen_expression),
                    types::glsl_name(&module.types[*required].inner, &module.types)
                );
            }
            _ => {}
        }
    }
    // Otherwise naga's own chain, with the IR's handles (`[12]`) and function wrapper taken
    // out, and types in GLSL's names.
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
    let out = match out.split_once(" is invalid: ") {
        Some((head, tail)) if head.starts_with("Function") => tail.to_string(),
        _ => out,
    };
    types::in_glsl_names(&out)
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
        T::TypeName(ty) => {
            return types::plain_name(&ty.inner)
                .map_or_else(|| "a type name".into(), |name| format!("`{name}`"))
        }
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
    let module = parse_translated(&origin, &t, file.stage(), Some(sources.dialect()))?;
    Ok(CompiledStage {
        module,
        outputs: t.outputs,
    })
}

/// Parses and validates a translated stage with naga, every error at the student's
/// `origin:line:column`; `dialect` names the C++ course's declarations in messages.
pub(crate) fn parse_translated(
    origin: &str,
    t: &Translated,
    stage: Stage,
    dialect: Option<&Dialect>,
) -> Result<naga::Module> {
    let origin = origin.to_string();
    let stage = match stage {
        Stage::Vertex => naga::ShaderStage::Vertex,
        Stage::Fragment => naga::ShaderStage::Fragment,
    };
    let module = naga::front::glsl::Frontend::default()
        .parse(&naga::front::glsl::Options::from(stage), &t.text)
        .map_err(|errors| {
            let Some(first) = errors.errors.first() else {
                return Error::Shader {
                    location: origin.clone(),
                    message: "does not compile".into(),
                };
            };
            let location = first.location(&t.text);
            if let Some(missing) = location.and_then(|l| missing_semicolon(&first.kind, t, l)) {
                return Error::Shader {
                    location: format!("{origin}:{}:{}", missing.line, missing.column),
                    message: missing.message,
                };
            }
            Error::Shader {
                location: locate(&origin, t, location),
                message: describe(
                    &first.kind,
                    dialect,
                    first
                        .meta
                        .to_range()
                        .and_then(|r| t.text.get(r))
                        .unwrap_or(""),
                ),
            }
        })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| Error::Shader {
        location: locate(&origin, t, innermost(&e, &module, &t.text)),
        message: validation_words(e.as_inner(), &module),
    })?;
    Ok(module)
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
        let kernel = |frag: GlslFile, undefined| -> Result<StageModule> {
            let mode = Mode::Kernel {
                width: kernel::WIDTH,
                undefined,
            };
            Ok(stage(
                frag,
                compile_stage(self, frag, mode, Link::default())?,
            ))
        };
        let mut kernels = Vec::new();
        for undefined in Undefined::ALL {
            kernels.push(kernel(GlslFile::PhongFrag, undefined)?);
            kernels.push(kernel(GlslFile::ArtsyFrag, undefined)?);
        }
        Ok(Precompiled {
            programs,
            kernels,
            warnings: self.warnings().iter().map(ToString::to_string).collect(),
            stopped: Vec::new(),
            starters: self.starters(),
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
                Ok((mut set, mut warnings)) => {
                    // A stand-in's warnings are about the solution's file, not the student's.
                    let stand_in = |location: &str| {
                        stopped.iter().any(|s: &Stopped| {
                            GlslFile::ALL.iter().any(|f| {
                                f.file_name() == s.file
                                    && location.starts_with(&format!("{}:", self.origin(*f)))
                            })
                        })
                    };
                    warnings.retain(|w| !stand_in(&w.location));
                    set.warnings = warnings.iter().map(ToString::to_string).collect();
                    set.stopped = stopped;
                    set.starters = self.starters();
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
