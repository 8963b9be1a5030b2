//! The course app's shader interface as data: what each uniform, attribute and varying means,
//! how the app feeds it, and, per dialect (offering of the course), the name students give it.
//!
//! The translation works only with [`Meaning`]s and the [`SLOTS`] table; a dialect is a list of
//! names. A third naming of the assignment is a new entry of [`DIALECTS`], not new code.

/// What a name of the course's interface means to the course app.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Meaning {
    /// The model-view matrix (`mat4`).
    ModelViewMatrix,
    /// The normal matrix, the inverse transpose of the model-view matrix (`mat4`).
    NormalMatrix,
    /// The projection matrix (`mat4`).
    ProjectionMatrix,
    /// The outline's thickness, in object space (`float`).
    Thickness,
    /// The light's position in eye space (`vec3`).
    Light,
    /// The ambient light's intensity.
    AmbientLight,
    /// The diffuse light's intensity.
    DiffuseLight,
    /// The specular light's intensity.
    SpecularLight,
    /// The ambient reflectance.
    Ambient,
    /// The diffuse reflectance.
    Diffuse,
    /// The specular reflectance.
    Specular,
    /// The specular exponent.
    Shininess,
    /// The diffuse ramp texture.
    DiffuseRamp,
    /// The specular ramp texture.
    SpecularRamp,
    /// The vertex position in object space (attribute 0).
    Vertex,
    /// The vertex normal in object space (attribute 1).
    Normal,
    /// An edge quad's left face normal (attribute 2).
    LeftNormal,
    /// An edge quad's right face normal (attribute 3).
    RightNormal,
    /// The eye-space position, from the vertex to the fragment stage.
    EyePosition,
    /// The eye-space normal, from the vertex to the fragment stage.
    EyeNormal,
}

/// Which of artrender's uniform bindings a uniform lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// artrender's `Frame` struct (group 0, binding 0).
    Frame,
    /// artrender's `Shading` struct (group 0, binding 1).
    Shading,
    /// The ramp textures (group 1), at this binding.
    Ramp(u32),
}

/// How the course app feeds a name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A uniform: its binding and the types the app's data can be read as (the course's type
    /// first; a `vec3` reads the first three components of a `vec4` slot: std140 gives both a
    /// 16-byte alignment, so the offsets are the same).
    Uniform {
        /// Where the value lives.
        block: Block,
        /// The accepted types.
        types: &'static [&'static str],
    },
    /// A vertex attribute at this location.
    Attribute {
        /// The course app's location.
        location: u32,
    },
    /// A varying from the vertex to the fragment stage, at this location: the fragment capture
    /// reads these two.
    Varying {
        /// The location the translation gives it.
        location: u32,
    },
}

/// One entry of the interface.
#[derive(Clone, Copy, Debug)]
pub struct Slot {
    /// What it means.
    pub meaning: Meaning,
    /// How the app feeds it.
    pub kind: Kind,
    /// The field of a shading case (`ShadingCase` in shaders/common.wgsl) that feeds it when a
    /// fragment shader runs as a shading kernel; `None` where the kernel has no value for it.
    pub kernel_field: Option<&'static str>,
}

const fn uniform(
    meaning: Meaning,
    block: Block,
    types: &'static [&'static str],
    kernel_field: Option<&'static str>,
) -> Slot {
    Slot {
        meaning,
        kind: Kind::Uniform { block, types },
        kernel_field,
    }
}

const fn attribute(meaning: Meaning, location: u32) -> Slot {
    Slot {
        meaning,
        kind: Kind::Attribute { location },
        kernel_field: None,
    }
}

const fn varying(meaning: Meaning, location: u32, kernel_field: &'static str) -> Slot {
    Slot {
        meaning,
        kind: Kind::Varying { location },
        kernel_field: Some(kernel_field),
    }
}

const COLOUR: &[&str] = &["vec4", "vec3"];

/// The course app's interface. Uniforms come in the member order of `Frame` and `Shading`
/// (shaders/common.wgsl), so a block of them in this order has those structs' layout.
pub const SLOTS: [Slot; 20] = {
    use Meaning::*;
    [
        uniform(ModelViewMatrix, Block::Frame, &["mat4"], None),
        uniform(NormalMatrix, Block::Frame, &["mat4"], None),
        uniform(ProjectionMatrix, Block::Frame, &["mat4"], None),
        uniform(Thickness, Block::Frame, &["float"], None),
        uniform(Light, Block::Shading, &["vec3", "vec4"], Some("light")),
        uniform(AmbientLight, Block::Shading, COLOUR, Some("ia")),
        uniform(DiffuseLight, Block::Shading, COLOUR, Some("id")),
        uniform(SpecularLight, Block::Shading, COLOUR, Some("is")),
        uniform(Ambient, Block::Shading, COLOUR, Some("ka")),
        uniform(Diffuse, Block::Shading, COLOUR, Some("kd")),
        uniform(Specular, Block::Shading, COLOUR, Some("ks")),
        uniform(Shininess, Block::Shading, &["float"], Some("shininess")),
        uniform(DiffuseRamp, Block::Ramp(0), &["sampler2D"], None),
        uniform(SpecularRamp, Block::Ramp(1), &["sampler2D"], None),
        attribute(Vertex, 0),
        attribute(Normal, 1),
        attribute(LeftNormal, 2),
        attribute(RightNormal, 3),
        varying(EyePosition, 0, "position_eye"),
        varying(EyeNormal, 1, "normal_eye"),
    ]
};

/// One naming of the course's interface.
#[derive(Debug, PartialEq, Eq)]
pub struct Dialect {
    /// Its name, as `--dialect` takes it.
    pub name: &'static str,
    /// Which offerings of the course used it.
    pub offerings: &'static str,
    /// The name of each entry of [`SLOTS`], in its order.
    pub names: [&'static str; 20],
}

/// The names of fall 2018 to fall 2020, those of the handout.
pub const COURSE: Dialect = Dialect {
    name: "course",
    offerings: "fall 2018 to fall 2020, the handout's",
    names: [
        "model_view_matrix",
        "normal_matrix",
        "proj_matrix",
        "thickness",
        "light_in_eye_space",
        "Ia",
        "Id",
        "Is",
        "ka",
        "kd",
        "ks",
        "s",
        "diffuse_ramp",
        "specular_ramp",
        "vertex",
        "normal",
        "left_normal",
        "right_normal",
        "position_in_eye_space",
        "normal_in_eye_space",
    ],
};

/// The camelCase names of spring 2018.
pub const COURSE_2018: Dialect = Dialect {
    name: "course-2018",
    offerings: "spring 2018, camelCase",
    names: [
        "modelViewMatrix",
        "normalMatrix",
        "projectionMatrix",
        "thickness",
        "lightPosition",
        "Ia",
        "Id",
        "Is",
        "ka",
        "kd",
        "ks",
        "s",
        "diffuseRamp",
        "specularRamp",
        "vertex",
        "normal",
        "leftNormal",
        "rightNormal",
        "Position",
        "Normal",
    ],
};

/// Every dialect; the first is the default where the declarations do not tell.
pub const DIALECTS: [&Dialect; 2] = [&COURSE, &COURSE_2018];

impl Dialect {
    /// The dialect called `name`, or an error listing them.
    pub fn by_name(name: &str) -> Result<&'static Dialect, String> {
        DIALECTS
            .iter()
            .copied()
            .find(|d| d.name == name)
            .ok_or_else(|| {
                format!(
                    "unknown GLSL dialect '{name}' (the dialects are {})",
                    DIALECTS.map(|d| d.name).join(", ")
                )
            })
    }

    /// The student's name for `meaning`.
    pub fn name_of(&self, meaning: Meaning) -> &'static str {
        SLOTS
            .iter()
            .zip(self.names)
            .find(|(s, _)| s.meaning == meaning)
            .map_or("", |(_, n)| n)
    }

    /// The slot a name of this dialect stands for.
    pub fn slot(&self, name: &str) -> Option<&'static Slot> {
        SLOTS
            .iter()
            .zip(self.names)
            .find(|(_, n)| *n == name)
            .map(|(s, _)| s)
    }

    /// The names of the entries of one kind (`uniform`, `attribute`), comma separated, for
    /// messages.
    pub fn names_where(&self, keep: impl Fn(&Kind) -> bool) -> String {
        SLOTS
            .iter()
            .zip(self.names)
            .filter(|(s, _)| keep(&s.kind))
            .map(|(_, n)| n)
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Whether `name` is this dialect's and no other dialect's: a name that tells the dialect.
    pub fn tells(&self, name: &str) -> bool {
        self.slot(name).is_some()
            && DIALECTS
                .iter()
                .all(|d| *d == self || d.slot(name).is_none())
    }

    /// `text` in this dialect: every word that is a name of `from` is replaced by this
    /// dialect's name for the same meaning (how the solution of each dialect is made from the
    /// course's).
    pub fn rename_from(&self, from: &Dialect, text: &str) -> String {
        let mut out = String::with_capacity(text.len());
        let mut word = String::new();
        let flush = |word: &mut String, out: &mut String| {
            match from.slot(word) {
                Some(slot) => out.push_str(self.name_of(slot.meaning)),
                None => out.push_str(word),
            }
            word.clear();
        };
        for c in text.chars() {
            if c.is_ascii_alphanumeric() || c == '_' {
                word.push(c);
            } else {
                flush(&mut word, &mut out);
                out.push(c);
            }
        }
        flush(&mut word, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_dialect_names_each_slot_once() {
        for d in DIALECTS {
            for (k, n) in d.names.iter().enumerate() {
                assert_eq!(
                    d.names.iter().position(|m| m == n),
                    Some(k),
                    "{}: {n}",
                    d.name
                );
                assert_eq!(d.slot(n).map(|s| s.meaning), Some(SLOTS[k].meaning));
            }
        }
    }

    #[test]
    fn names_that_tell_the_dialect() {
        assert!(COURSE.tells("model_view_matrix"));
        assert!(COURSE_2018.tells("lightPosition"));
        assert!(!COURSE.tells("Ia") && !COURSE_2018.tells("Ia"));
        assert!(!COURSE_2018.tells("model_view_matrix"));
    }

    #[test]
    fn renaming_keeps_what_is_not_a_name() {
        let text = "uniform mat4 model_view_matrix;\nout vec3 normal_in_eye_space; // normal\n";
        assert_eq!(
            COURSE_2018.rename_from(&COURSE, text),
            "uniform mat4 modelViewMatrix;\nout vec3 Normal; // normal\n"
        );
        assert_eq!(Dialect::by_name("course-2018"), Ok(&COURSE_2018));
        assert!(Dialect::by_name("2018")
            .unwrap_err()
            .contains("course, course-2018"));
    }
}
