//! Whether a file is still the handout's starter, decided from its text: the rubric's
//! "modified in some way" is about what the student wrote, not about what the file draws.
//!
//! The C++ course's starters of the three files students write do almost nothing, and that is
//! what this module knows of them: `phong.frag` and `artsy.frag` write one constant colour;
//! `outline.vert` writes `gl_Position` from the position attribute through the model-view and
//! projection matrices, moving nothing. A file is the starter when, comments and whitespace
//! aside, it defines no function but `main`, and `main` reads nothing else: only its own locals,
//! constants, constructors and those names. Any other name read (an input, a uniform, a
//! built-in function), or a function of the student's own, makes it modified, whatever it draws.

use crate::glsl::dialect::{Dialect, Meaning};
use crate::glsl::file::GlslFile;
use crate::glsl::translate::lex::{
    blank_directives, parse_statement, statements, strip_comments, tokens,
};

/// The constructors and type names a starter's `main` may use.
const CONSTRUCTORS: [&str; 6] = ["float", "vec2", "vec3", "vec4", "mat4", "const"];

/// Whether `text`, the student's `file` read in `dialect`, is the handout's starter; `None` for
/// a file students are not asked to write (the starter gives it whole) or one that cannot be read
/// this far (its translation says why).
pub fn is_starter(file: GlslFile, text: &str, dialect: &Dialect) -> Option<bool> {
    let mut allowed: Vec<String> = Vec::new();
    match file {
        GlslFile::PhongFrag | GlslFile::ArtsyFrag => allowed.push("gl_FragColor".into()),
        GlslFile::OutlineVert => {
            allowed.push("gl_Position".into());
            for m in [
                Meaning::Vertex,
                Meaning::ModelViewMatrix,
                Meaning::ProjectionMatrix,
            ] {
                allowed.push(dialect.name_of(m).into());
            }
        }
        _ => return None,
    }
    let code = strip_comments(text.strip_prefix('\u{feff}').unwrap_or(text));
    let (blanked, _) = blank_directives(&code).ok()?;
    reads_only(&blanked, &allowed)
}

/// Whether `blanked` (a file's code with its comments and preprocessor lines blanked) defines
/// no function but `main`, and `main` reads only its own locals, constants, constructors, the
/// file's `out` variables and `allowed`; `None` where a declaration cannot be read.
pub(crate) fn reads_only(blanked: &str, allowed: &[String]) -> Option<bool> {
    let mut allowed: Vec<String> = CONSTRUCTORS
        .iter()
        .map(|s| s.to_string())
        .chain(allowed.iter().cloned())
        .collect();
    let mut functions = 0;
    let mut body = None;
    for (start, end) in statements(blanked) {
        let toks = tokens(blanked, start, end);
        if toks.iter().any(|t| t.text == "{") {
            functions += 1;
            if toks
                .windows(2)
                .any(|w| w[0].text == "main" && w[1].text == "(")
            {
                body = Some(toks);
            }
            continue;
        }
        for d in parse_statement(blanked, start, end).ok()? {
            if d.storage == "out" {
                allowed.push(d.name);
            }
        }
    }
    let body = body?;
    if functions > 1 {
        return Some(false);
    }
    let open = body.iter().position(|t| t.text == "{")?;
    let body = &body[open..];
    // Locals: a name right after a type name.
    let locals: Vec<&str> = body
        .windows(2)
        .filter(|w| CONSTRUCTORS.contains(&w[0].text))
        .map(|w| w[1].text)
        .collect();
    let reads_only_allowed = body.iter().all(|t| {
        let name = t.text.split('.').next().unwrap_or("");
        let starts_name = name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
        !starts_name || allowed.iter().any(|a| a == name) || locals.contains(&name)
    });
    Some(reads_only_allowed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glsl::dialect::COURSE;

    const STARTER_FRAG: &str = "#version 330\n\nin vec3 position_in_eye_space;\nin vec3 normal_in_eye_space;\n\nout vec4 color;\n\nuniform vec3 light_in_eye_space;\nuniform vec4 Ia, Id, Is;\nuniform vec4 ka, kd, ks;\nuniform float s;\n\nvoid main() {\n    // TODO: Blinn-Phong here.\n    color = vec4(0.0, 0.0, 0.0, 1.0);\n}\n";

    const STARTER_OUTLINE: &str = "#version 330\n\nlayout(location = 0) in vec3 vertex;\nlayout(location = 1) in vec3 normal;\nlayout(location = 2) in vec3 left_normal;\nlayout(location = 3) in vec3 right_normal;\n\nuniform mat4 model_view_matrix, normal_matrix, proj_matrix;\nuniform float thickness;\n\nvoid main() {\n    // TODO: displace silhouette vertices.\n    vec4 p = model_view_matrix * vec4(vertex, 1);\n    gl_Position = proj_matrix * p;\n}\n";

    #[test]
    fn a_starter_is_the_starter_whatever_its_comments_and_spacing() {
        for file in [GlslFile::PhongFrag, GlslFile::ArtsyFrag] {
            assert_eq!(is_starter(file, STARTER_FRAG, &COURSE), Some(true));
            let spaced = STARTER_FRAG
                .replace("\n", "\r\n")
                .replace("// TODO", "/* mine */ //");
            assert_eq!(is_starter(file, &spaced, &COURSE), Some(true));
        }
        assert_eq!(
            is_starter(GlslFile::OutlineVert, STARTER_OUTLINE, &COURSE),
            Some(true)
        );
    }

    #[test]
    fn a_file_that_reads_more_or_defines_a_function_is_modified() {
        let reads = STARTER_FRAG.replace("vec4(0.0, 0.0, 0.0, 1.0)", "vec4(ka.rgb, 1.0)");
        assert_eq!(
            is_starter(GlslFile::PhongFrag, &reads, &COURSE),
            Some(false)
        );
        let helper = STARTER_FRAG.replace("void main", "vec3 f() { return vec3(0.0); }\nvoid main");
        assert_eq!(
            is_starter(GlslFile::PhongFrag, &helper, &COURSE),
            Some(false)
        );
        let outline = STARTER_OUTLINE.replace(
            "gl_Position = proj_matrix * p;",
            "vec3 n = (model_view_matrix * vec4(left_normal, 1)).xyz;\n    gl_Position = proj_matrix * p;",
        );
        assert_eq!(
            is_starter(GlslFile::OutlineVert, &outline, &COURSE),
            Some(false)
        );
    }

    #[test]
    fn the_solution_is_modified_and_the_given_files_have_no_starter_question() {
        for file in [
            GlslFile::PhongFrag,
            GlslFile::ArtsyFrag,
            GlslFile::OutlineVert,
        ] {
            assert_eq!(is_starter(file, file.solution(), &COURSE), Some(false));
        }
        for file in [
            GlslFile::PhongVert,
            GlslFile::ArtsyVert,
            GlslFile::OutlineFrag,
        ] {
            assert_eq!(is_starter(file, file.solution(), &COURSE), None);
        }
    }
}
