//! What real submissions of the assignment contain besides the maths, each construct as an edit
//! of the exported solution, with what `verify --glsl` does with it: accepted (with exactly these
//! warnings) or refused (with exactly this line). `tests/suite/glsl.rs` runs each through the command
//! line; `tests/suite/glsl_gl.rs` compiles and links each with Mesa's GL, which must agree.

#![allow(dead_code, unreachable_pub)]

use std::path::{Path, PathBuf};

use artrender::glsl::GlslSources;

/// One change to the six files.
#[derive(Clone, Copy)]
pub enum Edit {
    /// In `file`, `from` (which must be there) becomes `to`.
    Replace(&'static str, &'static str, &'static str),
    /// Every file's text through a function.
    Every(fn(&str) -> String),
}

/// What artrender does with the files.
#[derive(Clone, Copy, Debug)]
pub enum Verdict {
    /// Verified and passing, with these warnings (`FILE:line:col: warning: ...`, the folder
    /// left out).
    Accepted(&'static [&'static str]),
    /// Verified and failing a check (exit 1), with these warnings.
    Failing(&'static [&'static str]),
    /// Refused, exit 2, with this one line (`FILE:line:col: ...`, the folder left out).
    Refused(&'static str),
}

/// A construct and its verdict.
#[derive(Clone, Copy)]
pub struct Fixture {
    /// A short name, for folders and messages.
    pub name: &'static str,
    /// The edits of the exported solution.
    pub edits: &'static [Edit],
    /// What `verify --glsl` does.
    pub verdict: Verdict,
}

impl Fixture {
    /// The six files, edited, in a fresh folder under `root`.
    pub fn write(&self, root: &Path) -> PathBuf {
        let dir = root.join(self.name);
        let _ = std::fs::remove_dir_all(&dir);
        GlslSources::solution().export(&dir).unwrap();
        for edit in self.edits {
            match edit {
                Edit::Replace(file, from, to) => {
                    let path = dir.join(file);
                    let text = std::fs::read_to_string(&path).unwrap();
                    assert!(text.contains(from), "{}: {file} lacks {from:?}", self.name);
                    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
                }
                Edit::Every(f) => {
                    for entry in std::fs::read_dir(&dir).unwrap() {
                        let path = entry.unwrap().path();
                        let text = std::fs::read_to_string(&path).unwrap();
                        std::fs::write(&path, f(&text)).unwrap();
                    }
                }
            }
        }
        dir
    }

    /// Whether artrender accepts it.
    pub fn accepted(&self) -> bool {
        !matches!(self.verdict, Verdict::Refused(_))
    }
}

use Edit::{Every, Replace};
use Verdict::{Accepted, Failing, Refused};

/// Every construct.
pub const FIXTURES: &[Fixture] = &[
    Fixture {
        name: "version-core",
        edits: &[Every(|t| t.replace("#version 330\n", "#version 330 core\n"))],
        verdict: Accepted(&[]),
    },
    Fixture {
        name: "precision",
        edits: &[Replace(
            "phong.frag",
            "#version 330\n",
            "#version 330\nprecision highp float;\nprecision mediump int;\n",
        )],
        verdict: Accepted(&[]),
    },
    Fixture {
        name: "output-location",
        edits: &[Replace(
            "phong.frag",
            "out vec4 color;",
            "layout(location = 0) out vec4 color;",
        )],
        verdict: Accepted(&[]),
    },
    Fixture {
        name: "crlf",
        edits: &[Every(|t| t.replace('\n', "\r\n"))],
        verdict: Accepted(&[]),
    },
    Fixture {
        name: "byte-order-mark",
        edits: &[Every(|t| format!("\u{feff}{t}"))],
        verdict: Refused("phong.vert:1:1: the file starts with a byte order mark (U+FEFF), which GL compilers refuse (Mesa's preprocessor stops at it): save it as UTF-8 without a BOM"),
    },
    Fixture {
        name: "no-final-newline",
        edits: &[Every(|t| t.trim_end().to_string())],
        verdict: Accepted(&[]),
    },
    Fixture {
        name: "starter-comments",
        edits: &[
            Replace(
                "phong.frag",
                "#version 330\n",
                "// CS 4620 starter code: phong.frag.\n/* Don't change the uniform names:\n   uniform vec4 unused;  the app sets them. */\n#version 330 // GLSL 3.30\n",
            ),
            Replace(
                "phong.frag",
                "    vec3 n = normalize(normal_in_eye_space);",
                "    // TODO: Implement Blinn-Phong shading here (it's per pixel).\n    vec3 n = /* unit */ normalize(normal_in_eye_space); // n\n",
            ),
        ],
        verdict: Accepted(&[]),
    },
    Fixture {
        name: "texture2D",
        edits: &[
            Replace("artsy.frag", "texture(diffuse_ramp", "texture2D(diffuse_ramp"),
            Replace("artsy.frag", "texture(specular_ramp", "texture2D(specular_ramp"),
        ],
        verdict: Accepted(&[
            "artsy.frag:27:14: warning: `texture2D` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as `texture` (write `texture`: drivers need not compile `texture2D`)",
            "artsy.frag:28:15: warning: `texture2D` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as `texture` (write `texture`: drivers need not compile `texture2D`)",
        ]),
    },
    Fixture {
        name: "texture2DLod",
        edits: &[Replace(
            "artsy.frag",
            "texture(diffuse_ramp, vec2(0.5 * dot(n, l) + 0.5, 0.5))",
            "texture2DLod(diffuse_ramp, vec2(0.5 * dot(n, l) + 0.5, 0.5), 0.0)",
        )],
        verdict: Accepted(&[
            "artsy.frag:27:14: warning: `texture2DLod` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as `textureLod` (write `textureLod`: drivers need not compile `texture2DLod`)",
        ]),
    },
    Fixture {
        name: "unused-input",
        edits: &[Replace(
            "phong.frag",
            "in vec3 normal_in_eye_space;\n",
            "in vec3 normal_in_eye_space;\nin vec2 tex_coords;\n",
        )],
        verdict: Accepted(&[
            "phong.frag:8:9: warning: fragment input `tex_coords` is not written by phong.vert and never read: fed zero (GL links it; remove the declaration)",
        ]),
    },
    Fixture {
        name: "undeclared",
        edits: &[Replace(
            "phong.frag",
            "vec3 n = normalize(normal_in_eye_space);",
            "vec3 n = normalize(normal_eye);",
        )],
        verdict: Refused("phong.frag:18:24: `normal_eye` is not declared"),
    },
    Fixture {
        name: "used-unwritten-input",
        edits: &[
            Replace(
                "phong.frag",
                "in vec3 normal_in_eye_space;\n",
                "in vec3 normal_in_eye_space;\nin vec2 tex_coords;\n",
            ),
            Replace(
                "phong.frag",
                "color = vec4(c, 1.0);",
                "color = vec4(c, tex_coords.x);",
            ),
        ],
        // Mesa links it: the value is undefined, and zero makes the colour transparent.
        verdict: Failing(&[
            "phong.frag:8:9: warning: fragment input `tex_coords` is read, but phong.vert does not write it: its value is undefined in GL (Mesa links it, GL ES refuses it); read as zero",
        ]),
    },
    // GL links a varying by its name: any name, the same in both files.
    Fixture {
        name: "renamed-varyings",
        edits: &[Every(|t| {
            t.replace("position_in_eye_space", "vPosition")
                .replace("normal_in_eye_space", "vNormal")
        })],
        verdict: Accepted(&[]),
    },
    // Renamed, and the position read where the normal belongs: the checks judge the shader.
    Fixture {
        name: "renamed-varyings-misused",
        edits: &[
            Every(|t| {
                t.replace("position_in_eye_space", "vPosition")
                    .replace("normal_in_eye_space", "vNormal")
            }),
            Replace(
                "phong.frag",
                "vec3 n = normalize(vNormal);",
                "vec3 n = normalize(vPosition);",
            ),
        ],
        verdict: Failing(&[]),
    },
    // Renamed in one file only: GL ES refuses the link, Mesa's GL reads an undefined value.
    Fixture {
        name: "varying-renamed-in-one-file",
        edits: &[
            Replace("phong.frag", "in vec3 normal_in_eye_space;", "in vec3 vNormal;"),
            Replace(
                "phong.frag",
                "normalize(normal_in_eye_space)",
                "normalize(vNormal)",
            ),
        ],
        verdict: Failing(&[
            "phong.frag:7:9: warning: fragment input `vNormal` is read, but phong.vert does not write it (it writes `normal_in_eye_space`, which this file does not declare: GL links a varying by its name, the same in both files): its value is undefined in GL (Mesa links it, GL ES refuses it); read as zero",
        ]),
    },
    Fixture {
        name: "no-version",
        edits: &[Replace("phong.vert", "#version 330\n", "\n")],
        verdict: Refused("phong.vert:1:1: no #version line: GL reads a file without one as GLSL 1.10, where global `in` and `out` variables do not exist (the course's files start with #version 330)"),
    },
    Fixture {
        name: "texture2D-at-420",
        edits: &[
            Replace("artsy.frag", "#version 330", "#version 420"),
            Replace("artsy.frag", "texture(diffuse_ramp", "texture2D(diffuse_ramp"),
        ],
        verdict: Refused("artsy.frag:27:14: `texture2D` is a GLSL 1.x lookup that GLSL 420 and later no longer have (at #version 420): use `texture`"),
    },
    Fixture {
        name: "version-300-es",
        edits: &[Replace("outline.frag", "#version 330", "#version 300 es")],
        verdict: Refused("outline.frag:1:1: #version 300 es: the course's dialect is #version 330 (330 to 460 are taken)"),
    },
    Fixture {
        name: "compatibility-profile",
        edits: &[Replace("outline.frag", "#version 330", "#version 330 compatibility")],
        verdict: Refused("outline.frag:1:1: #version 330 compatibility: the course app's GL context is a core profile, which compiles no compatibility-profile shader: write #version 330 or #version 330 core"),
    },
    Fixture {
        name: "missing-semicolon",
        edits: &[Replace("outline.vert", "uniform float thickness;", "uniform float thickness")],
        verdict: Refused("outline.vert:13:24: expected `;` after the declaration of `thickness`, found `void`"),
    },

    Fixture {
        name: "assigned-uniform",
        edits: &[Replace("phong.frag", "    color = vec4(c, 1.0);", "    s = 2.0;\n    color = vec4(c, 1.0);")],
        verdict: Refused("phong.frag:27:5: `s` is a uniform, which a shader cannot assign to: the course app sets it (GL refuses this too)"),
    },
    Fixture {
        name: "assigned-input",
        edits: &[Replace("phong.frag", "    color = vec4(c, 1.0);", "    normal_in_eye_space.x += 1.0;\n    color = vec4(c, 1.0);")],
        verdict: Refused("phong.frag:27:5: `normal_in_eye_space` is an input, which a shader cannot assign to: copy it into a local variable (GL refuses this too)"),
    },
    Fixture {
        name: "type-mismatch",
        edits: &[Replace("phong.frag", "    color = vec4(c, 1.0);", "    color = c;")],
        verdict: Refused("phong.frag:27:13: type mismatch: a vec3 is assigned to a vec4 (GL refuses this too)"),
    },
    Fixture {
        name: "no-overload",
        edits: &[Replace("artsy.frag", "texture(diffuse_ramp, vec2(0.5 * dot(n, l) + 0.5, 0.5))", "texture(diffuse_ramp, 0.5 * dot(n, l) + 0.5)")],
        verdict: Refused("artsy.frag:27:14: no overload of `texture` takes these arguments"),
    },
    Fixture {
        name: "gl_FragColor",
        edits: &[
            Replace("outline.frag", "out vec4 color;\n", ""),
            Replace("outline.frag", "    color = vec4(0.0, 0.0, 0.0, 1.0);", "    gl_FragColor = vec4(0.0, 0.0, 0.0, 1.0);"),
        ],
        verdict: Accepted(&[
            "outline.frag:7:5: warning: `gl_FragColor` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as the fragment output (declare `out vec4 color;` and write `color`: drivers need not compile `gl_FragColor`)",
        ]),
    },
    Fixture {
        name: "gl_FragColor-at-420",
        edits: &[
            Replace("outline.frag", "#version 330", "#version 420"),
            Replace("outline.frag", "out vec4 color;\n", ""),
            Replace("outline.frag", "    color = vec4(0.0, 0.0, 0.0, 1.0);", "    gl_FragColor = vec4(0.0, 0.0, 0.0, 1.0);"),
        ],
        verdict: Refused("outline.frag:7:5: `gl_FragColor` is GLSL 1.20's fragment colour that GLSL 420 and later no longer have (at #version 420): use an `out vec4` variable"),
    },
    Fixture {
        name: "varying",
        edits: &[
            Replace("phong.vert", "out vec3 normal_in_eye_space;", "varying vec3 normal_in_eye_space;"),
            Replace("phong.frag", "in vec3 normal_in_eye_space;", "varying vec3 normal_in_eye_space;"),
        ],
        verdict: Accepted(&[
            "phong.vert:12:1: warning: `varying` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as `out` (write `out`: drivers need not compile `varying`)",
            "phong.frag:7:1: warning: `varying` is deprecated since GLSL 1.30 and removed from the core profile at GLSL 420: read as `in` (write `in`: drivers need not compile `varying`)",
        ]),
    },
    Fixture {
        name: "varying-at-420",
        edits: &[
            Replace("phong.vert", "#version 330", "#version 420"),
            Replace("phong.vert", "out vec3 normal_in_eye_space;", "varying vec3 normal_in_eye_space;"),
        ],
        verdict: Refused("phong.vert:12:1: `varying` is a GLSL 1.20 storage word that GLSL 420 and later no longer have (at #version 420): use `out`"),
    },

    Fixture {
        name: "extra-uniform",
        edits: &[Replace("phong.frag", "uniform float s;\n", "uniform float s;\nuniform float time;\n")],
        verdict: Accepted(&[
            "phong.frag:13:15: warning: uniform `time` is not one the course app sets (it sets model_view_matrix, normal_matrix, proj_matrix, thickness, light_in_eye_space, Ia, Id, Is, ka, kd, ks, s, diffuse_ramp, specular_ramp), so GL leaves it zero: read as zero",
        ]),
    },
    Fixture {
        name: "renamed-uniform",
        // The exponent under another name: the app never sets it, pow(x, 0) is 1, and the
        // specular term is wrong, which the checks see.
        edits: &[
            Replace("phong.frag", "uniform float s;", "uniform float shininess;"),
            Replace("phong.frag", "pow(x, s)", "pow(x, shininess)"),
        ],
        verdict: Failing(&[
            "phong.frag:12:15: warning: uniform `shininess` is not one the course app sets (it sets model_view_matrix, normal_matrix, proj_matrix, thickness, light_in_eye_space, Ia, Id, Is, ka, kd, ks, s, diffuse_ramp, specular_ramp), so GL leaves it zero: read as zero",
        ]),
    },
];
