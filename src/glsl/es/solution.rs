//! artrender's own solutions of the WebGL2 course's fragment shaders, one template for each
//! (`shaders/glsl_es/`), made each term's file by the term's table.

use crate::glsl::terms::{Era, Role, Term, TERMS};
use crate::glsl::translate::lex::{strip_comments, tokens};
use crate::reference::lights::SpecularModel;

/// artrender's own solution of the term's `file`: a Phong or toon fragment shader
/// (`phong.frag`, `myphong.frag`, `toon.frag`), their vertex shader (`phong.vert`,
/// `myphong.vert`, `toon.vert`), the Gouraud pair (`mygouraud.vert`, `mygouraud.frag`), the inflated outline (`outline.vert`, and `outline.frag`, which the course gives, Fall 2022 on), Spring 2022's edge-mesh `outline.vert`, or normal mapping's pair (`normal.vert`, `normal.frag`): the template of `shaders/glsl_es/` in the term's names, with
/// its `MAX_LIGHTS`, and without the texture where the term has none. `None` for another file.
pub fn solution(term: &Term, file: &str) -> Option<String> {
    solution_with(term, file, SpecularModel::Reflection)
}

/// [`solution`] with the specular term by `model`.
pub fn solution_with(term: &Term, file: &str, model: SpecularModel) -> Option<String> {
    // The inflated outline is the WebGL2 course's from Fall 2022; Spring 2022's outline is the
    // edge mesh's, and the C++ course's another file.
    let inflated = term.era == Era::WebGl2 && term.name_in(file, Role::LeftNormal).is_none();
    let template = match file {
        "phong.frag" | "myphong.frag" => include_str!("../../../shaders/glsl_es/phong.frag"),
        "toon.frag" => include_str!("../../../shaders/glsl_es/toon.frag"),
        "phong.vert" | "myphong.vert" | "toon.vert" => {
            include_str!("../../../shaders/glsl_es/phong.vert")
        }
        "mygouraud.vert" => include_str!("../../../shaders/glsl_es/gouraud.vert"),
        "mygouraud.frag" => include_str!("../../../shaders/glsl_es/gouraud.frag"),
        "outline.vert" if inflated => {
            include_str!("../../../shaders/glsl_es/outline.vert")
        }
        "outline.vert" if term.era == Era::WebGl2 => {
            include_str!("../../../shaders/glsl_es/edge_outline.vert")
        }
        "normal.vert" if term.era == Era::WebGl2 => {
            include_str!("../../../shaders/glsl_es/normal.vert")
        }
        "normal.frag" if term.era == Era::WebGl2 => {
            include_str!("../../../shaders/glsl_es/normal.frag")
        }
        "outline.frag" if inflated => {
            include_str!("../../../shaders/glsl_es/outline.frag")
        }
        _ => return None,
    };
    const MARK: &str = " // artrender:texture";
    let textured = term.name_in(file, Role::SurfaceTexture).is_some();
    let text: String = template
        .split_inclusive('\n')
        .filter(|line| !line.starts_with("//!"))
        .filter_map(|line| match line.trim_end().strip_suffix(MARK) {
            Some(kept) if textured => Some(format!("{kept}\n")),
            Some(_) => None,
            None => Some(line.to_string()),
        })
        .collect();
    let text = match model {
        SpecularModel::Reflection => text,
        SpecularModel::HalfVector => text
            .replace("vec3 r = reflect(-l, n);", "vec3 h = normalize(l + e);")
            .replace("max(dot(e, r), 0.0)", "max(dot(n, h), 0.0)"),
    };
    let text = text.replace(
        "const int MAX_LIGHTS = 16;",
        &format!("const int MAX_LIGHTS = {};", term.max_lights),
    );
    // Each name of the template (Spring 2022's and Fall 2022's) as the term's file calls it.
    let code = strip_comments(&text);
    let mut out = String::with_capacity(text.len());
    let mut last = 0;
    for t in tokens(&code, 0, code.len()) {
        // A name with a swizzle (`vertColor.rgb`) is one token: its name is before the dot.
        let base = t.text.split('.').next().unwrap_or(t.text);
        let role = TERMS
            .iter()
            .find_map(|other| other.entry_in("", base))
            .map(|e| e.role);
        if let Some(name) = role.and_then(|r| term.name_in(file, r)) {
            out.push_str(&text[last..t.at]);
            out.push_str(name);
            last = t.at + base.len();
        }
    }
    out.push_str(&text[last..]);
    Some(out)
}
