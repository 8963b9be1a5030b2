//! Whether a WebGL2 term's file is still the course's starter, decided from its text as for
//! the C++ course ([`crate::glsl::starter`]): the rubric's "modified in some way" is about what
//! the student wrote, not about what the file draws.
//!
//! The course's starters of the files students write do almost nothing: a fragment shader
//! writes the vertex colour (Spring 2022) or one constant colour (later terms); a vertex shader
//! writes one constant position (Spring 2024 on) or passes the position attribute through the
//! matrices. A file is the starter when, comments and `#` lines aside,
//! it defines no function but `main`, and `main` reads only its own locals, constants,
//! constructors, its outputs and those names.

use crate::glsl::es::translate::blank_directives;
use crate::glsl::starter::reads_only;
use crate::glsl::terms::{Role, Term};
use crate::glsl::translate::lex::strip_comments;

/// The names a starter's `main` may read in a fragment shader: the vertex colour.
const FRAGMENT_READS: [Role; 1] = [Role::VertexColour];

/// The names a starter's `main` may read in a vertex shader: the position through the
/// matrices.
const VERTEX_READS: [Role; 5] = [
    Role::PositionAttribute,
    Role::ModelMatrix,
    Role::ViewMatrix,
    Role::ProjectionMatrix,
    Role::ModelViewMatrix,
];

/// Whether `text`, the term's `file`, is the course's starter; `None` for a file the students
/// of `term` do not write, or one that cannot be read this far (its translation says why).
pub fn is_starter(term: &Term, file: &str, text: &str) -> Option<bool> {
    if !term.writes.contains(&file) {
        return None;
    }
    let (roles, builtin): (&[Role], &str) = if file.ends_with(".frag") {
        (&FRAGMENT_READS, "gl_FragColor")
    } else {
        (&VERTEX_READS, "gl_Position")
    };
    let allowed: Vec<String> = roles
        .iter()
        .filter_map(|r| term.name_in(file, *r))
        .map(String::from)
        .chain([builtin.to_string()])
        .collect();
    let code = strip_comments(text.strip_prefix('\u{feff}').unwrap_or(text));
    reads_only(&blank_directives(&code), &allowed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glsl::es::solution;
    use crate::glsl::terms::{by_name, Era, TERMS};

    /// Spring 2022's starter `phong.frag`, in its shape: the declarations, and a `main` that
    /// writes the vertex colour.
    const SPRING_2022_PHONG: &str = "#version 300 es\n// Modify this shader.\nprecision mediump float;\n\n#define POINT_LIGHT 0\nconst int MAX_LIGHTS = 16;\nuniform vec3 kAmbient;\nuniform int numLights;\nuniform vec3 lightPositions[MAX_LIGHTS];\nin vec3 vertPosition;\nin vec3 vertNormal;\nin vec4 vertColor;\nout vec4 fragColor;\n\nvoid main()\n{\n    fragColor = vertColor;\n}\n";

    #[test]
    fn the_starters_shapes_are_starters_and_changed_ones_are_not() {
        let s22 = by_name("spring-2022").unwrap();
        assert_eq!(is_starter(s22, "phong.frag", SPRING_2022_PHONG), Some(true));
        let constant = SPRING_2022_PHONG.replace("= vertColor", "= vec4(0, 0, 0, 1)");
        assert_eq!(is_starter(s22, "toon.frag", &constant), Some(true));
        let crlf = SPRING_2022_PHONG.replace('\n', "\r\n");
        assert_eq!(is_starter(s22, "phong.frag", &crlf), Some(true));
        let lit = SPRING_2022_PHONG.replace("= vertColor", "= vertColor * vec4(kAmbient, 1)");
        assert_eq!(is_starter(s22, "phong.frag", &lit), Some(false));
        // The vertex shader given whole is no question.
        assert_eq!(is_starter(s22, "phong.vert", SPRING_2022_PHONG), None);
        let f24 = by_name("fall-2024").unwrap();
        let empty_vert = "#version 300 es\nprecision mediump float;\nin vec3 positionModel;\nout vec3 interpPositionWorld;\nvoid main() {\n    gl_Position = vec4(0, 0, 0, 1);\n}\n";
        assert_eq!(is_starter(f24, "myphong.vert", empty_vert), Some(true));
    }

    #[test]
    fn every_solution_is_modified() {
        for term in TERMS.iter().filter(|t| t.era == Era::WebGl2) {
            for file in term.writes {
                if let Some(text) = solution(term, file) {
                    assert_eq!(
                        is_starter(term, file, &text),
                        Some(false),
                        "{} {file}",
                        term.name
                    );
                }
            }
        }
    }
}
