//! The terms of the course as data: for each offering, the files students write, every uniform,
//! attribute and varying with its meaning, the app's scene and the rubric, and the evidence by
//! which a folder of shaders is recognised as that term's.
//!
//! Two eras: the C++ course (2017 to 2021: GLSL 3.30, eye space, one light, `artsy.frag`), whose
//! namings are the [`Dialect`]s of [`crate::glsl::dialect`]; and the WebGL2 course on GopherGfx
//! (from spring 2022: GLSL ES 3.00, world space, arrays of point and directional lights,
//! `toon.frag`). A new term is a new entry of [`TERMS`], not new code.

use std::path::{Path, PathBuf};

use crate::glsl::dialect::Dialect;
use crate::glsl::translate::lex::{parse_statement, statements, strip_comments};

/// The course's two eras.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Era {
    /// The C++ course (MinGfx, GLSL 3.30), 2017 to 2021.
    Cpp,
    /// The WebGL2 course (GopherGfx, GLSL ES 3.00), from spring 2022.
    WebGl2,
}

/// How the app feeds a name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    /// A uniform.
    Uniform,
    /// A vertex attribute.
    Attribute,
    /// A varying, from the vertex to the fragment stage.
    Varying,
    /// The fragment colour.
    Output,
}

/// What a name of a term's interface is to the harness: the value it feeds a uniform, attribute
/// or varying, or what it reads from an output. Names differ between terms; roles do not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The material's ambient reflectance (RGB).
    AmbientReflectance,
    /// The material's diffuse reflectance (RGB).
    DiffuseReflectance,
    /// The material's specular reflectance (RGB).
    SpecularReflectance,
    /// The specular exponent.
    Shininess,
    /// How many entries of the light arrays are lights.
    LightCount,
    /// Each light's type: 0 point, 1 directional.
    LightTypes,
    /// Each light's world-space position, or for a directional light the direction towards it.
    LightPositions,
    /// Each light's ambient intensity (RGB).
    LightAmbient,
    /// Each light's diffuse intensity (RGB).
    LightDiffuse,
    /// Each light's specular intensity (RGB).
    LightSpecular,
    /// The camera's world-space position.
    EyePosition,
    /// The fragment's interpolated world-space position.
    WorldPosition,
    /// The fragment's interpolated world-space normal.
    WorldNormal,
    /// The interpolated vertex colour (RGBA).
    VertexColour,
    /// The interpolated texture coordinate.
    TexCoord,
    /// Whether the surface texture is on (an `int`).
    UseTexture,
    /// The surface texture.
    SurfaceTexture,
    /// The toon shader's diffuse ramp.
    DiffuseRamp,
    /// The toon shader's specular ramp.
    SpecularRamp,
    /// The fragment colour.
    FragmentColour,
    /// Object to world space.
    ModelMatrix,
    /// World to view space.
    ViewMatrix,
    /// View to clip space.
    ProjectionMatrix,
    /// The model matrix's inverse transpose.
    NormalMatrix,
    /// Object to view space (the edge mesh's).
    ModelViewMatrix,
    /// The model-view matrix's inverse transpose (the edge mesh's).
    ModelViewNormalMatrix,
    /// The outline's thickness.
    Thickness,
    /// The outline's colour.
    OutlineColour,
    /// The vertex position attribute, object space.
    PositionAttribute,
    /// The vertex normal attribute, object space.
    NormalAttribute,
    /// The vertex colour attribute.
    ColourAttribute,
    /// The texture coordinate attribute.
    TexCoordAttribute,
    /// The edge mesh's left face normal.
    LeftNormal,
    /// The edge mesh's right face normal.
    RightNormal,
    /// The vertex tangent attribute, object space.
    TangentAttribute,
    /// The position in tangent space (normal mapping's varying).
    TangentPosition,
    /// The eye in tangent space.
    TangentEyePosition,
    /// The lights in tangent space.
    TangentLightPositions,
    /// Whether the normal map is on.
    UseNormalMap,
    /// The normal map.
    NormalMap,
}

/// One name of a term's shader interface.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    /// The name, as the term's starters declare it.
    pub name: &'static str,
    /// How the app feeds it.
    pub storage: Storage,
    /// Its GLSL type (`vec3`, `int[MAX_LIGHTS]`).
    pub ty: &'static str,
    /// What the harness feeds it or reads from it.
    pub role: Role,
    /// What it means: space, units, which light type.
    pub meaning: &'static str,
}

/// What shows that a folder holds a term's files.
#[derive(Clone, Copy, Debug)]
pub enum Evidence {
    /// The file is there.
    File(&'static str),
    /// The file is not there.
    NoFile(&'static str),
    /// The file declares an `in`, `out` or `uniform` of this name.
    Declares(&'static str, &'static str),
    /// Some file sets `MAX_LIGHTS` (a `const int` or a `#define`) to this.
    MaxLights(u32),
}

/// The app's scene of a term, as far as its sources tell.
#[derive(Clone, Copy, Debug)]
pub struct SceneFacts {
    /// The orbit camera's distance from its target, the origin.
    pub distance: f32,
    /// The vertical field of view, degrees.
    pub fovy_degrees: f32,
    /// The orbit: degrees about x, then about y (R = Ry · Rx).
    pub orbit_degrees: (f32, f32),
    /// The far plane.
    pub far: f32,
    /// The ambient light's intensity (one light of its own).
    pub ambient: f32,
    /// The point light's world position; the directional light's direction towards the light
    /// is the same vector.
    pub light: [f32; 3],
    /// The material: ambient, diffuse and specular reflectance and the shininess.
    pub material: ([f32; 3], [f32; 3], [f32; 3], f32),
    /// The outline's thickness.
    pub thickness: f32,
    /// The term whose app these facts were read from, where this term's app is not public.
    pub read_from: Option<&'static str>,
}

/// One offering of the course.
#[derive(Clone, Copy, Debug)]
pub struct Term {
    /// Its name, as `--course` takes it.
    pub name: &'static str,
    /// The offering in words.
    pub title: &'static str,
    /// The era.
    pub era: Era,
    /// The files' `#version` line.
    pub version: &'static str,
    /// The shader files of the assignment's folder.
    pub files: &'static [&'static str],
    /// Those the students write (the others the starter gives whole).
    pub writes: &'static [&'static str],
    /// The size of the light arrays (0: one light, the C++ course).
    pub max_lights: u32,
    /// The C++ course's naming the translation reads it in (`None` for the WebGL2 era).
    pub dialect: Option<&'static str>,
    /// What must hold of a folder for it to be this term's.
    pub evidence: &'static [Evidence],
    /// The shader interface, in groups (for the C++ era, the [`Dialect`]'s table is the
    /// interface).
    pub interface: &'static [&'static [Entry]],
    /// The app's scene.
    pub scene: Option<SceneFacts>,
    /// The rubric, as the course wrote it (or the closest term's, said so).
    pub rubric: TermRubric,
    /// Whether `verify --glsl` checks this term's files.
    pub verified: bool,
    /// What the course's build does to a shader before the browser compiles it.
    pub build: ShaderBuild,
    /// Files whose names differ from the rest of the term's: the groups their names come from
    /// first, before `interface`'s.
    pub file_names: &'static [(&'static str, &'static [&'static [Entry]])],
}

/// A term's rubric: where its rows come from, in words, and the rows.
#[derive(Clone, Copy, Debug)]
pub struct TermRubric {
    /// Its name and source ("the course's rubric", or the closest known, said so).
    pub name: &'static str,
    /// The rows, in the course's order.
    pub rows: &'static [RubricRow],
}

/// One row of a rubric: what the grader reads, its points, the file it is about, and the
/// conditions on `verify`'s verdicts that award it (their grammar: `crate::grade::rubric`).
#[derive(Clone, Copy, Debug)]
pub struct RubricRow {
    /// The row as the course wrote it.
    pub name: &'static str,
    /// Its points.
    pub points: u32,
    /// The file it is about.
    pub file: &'static str,
    /// Its conditions, all of which must hold.
    pub requires: &'static [&'static str],
}

/// A rubric row.
const fn row(
    name: &'static str,
    points: u32,
    file: &'static str,
    requires: &'static [&'static str],
) -> RubricRow {
    RubricRow {
        name,
        points,
        file,
        requires,
    }
}

/// What the course's build does to a shader's text before WebGL2 compiles it (facts: the
/// course's `package-lock.json` of each term and `vite-plugin-glsl`'s source).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShaderBuild {
    /// Nothing: the C++ app reads the file as written.
    AsWritten,
    /// `vite-plugin-glsl` 0.1.2 (Spring 2022): every line cut at its first `//`, then the text
    /// trimmed and runs of three or more line breaks made two. Block comments stay.
    VitePluginGlsl012,
    /// `vite-plugin-glsl` 0.3.0 (Fall 2022 on): as 0.1.2, after removing the first `/* … */`.
    VitePluginGlsl030,
}

impl Term {
    /// The interface entry of `name`: the first of the term's groups that has it.
    pub fn entry(&self, name: &str) -> Option<&'static Entry> {
        self.interface
            .iter()
            .flat_map(|g| g.iter())
            .find(|e| e.name == name)
    }

    /// The term's name for `role` (the first group's that has one).
    pub fn name_of(&self, role: Role) -> Option<&'static str> {
        self.name_in("", role)
    }

    /// The groups of names `file` reads, in order: its own first, then the term's.
    fn groups_of<'a>(&'a self, file: &'a str) -> impl Iterator<Item = &'static Entry> + 'a {
        let own = self
            .file_names
            .iter()
            .filter(move |(f, _)| *f == file)
            .flat_map(|(_, groups)| groups.iter());
        own.chain(self.interface.iter()).flat_map(|g| g.iter())
    }

    /// The name `file` declares for `role`, as the term's starters have it.
    pub fn name_in(&self, file: &str, role: Role) -> Option<&'static str> {
        self.groups_of(file)
            .find(|e| e.role == role)
            .map(|e| e.name)
    }

    /// The entry of `name` as `file` reads it.
    pub fn entry_in(&self, file: &str, name: &str) -> Option<&'static Entry> {
        self.groups_of(file).find(|e| e.name == name)
    }
}

/// The C++ course's six files.
const CPP_FILES: &[&str] = &[
    "phong.vert",
    "phong.frag",
    "artsy.vert",
    "artsy.frag",
    "outline.vert",
    "outline.frag",
];

/// The C++ course's rubric, per band (see `docs/grading.md`).
const CPP_RUBRIC: TermRubric = TermRubric {
    name: "the course's rubric",
    rows: &[
        row(
            "phong.frag has been modified in some way",
            3,
            "phong.frag",
            &["phong.frag is not starter"],
        ),
        row(
            "Phong shader properly implemented",
            5,
            "phong.frag",
            &["phong.frag is pass"],
        ),
        row(
            "Phong shader functions properly after camera manipulation",
            2,
            "phong.frag",
            &["phong.frag is pass", "phong.vert is pass"],
        ),
        row(
            "artsy.frag has been modified in some way",
            3,
            "artsy.frag",
            &["artsy.frag is not starter"],
        ),
        row(
            "Artsy shader properly implemented",
            5,
            "artsy.frag",
            &["artsy.frag is pass"],
        ),
        row(
            "Artsy shader functions properly after camera manipulation",
            2,
            "artsy.frag",
            &["artsy.frag is pass", "artsy.vert is pass"],
        ),
        row(
            "outline.vert has been modified in some way",
            3,
            "outline.vert",
            &["outline.vert is not starter"],
        ),
        row(
            "Outlines are displayed on the mesh",
            5,
            "outline.vert",
            &["outline.vert displaces silhouette vertices"],
        ),
        row(
            "Only silhouette edges are outlined",
            2,
            "outline.vert",
            &["outline.vert displaces only silhouette vertices"],
        ),
    ],
};

/// Spring 2022's Phong rows (its README: per-pixel illumination, "Correctly compute different
/// values of l to support both point and directional lights") for `file`, with the C++
/// course's points.
macro_rules! phong_rows {
    ($file:literal, $what:literal) => {
        [
            row(concat!($file, " has been modified in some way"), 3, $file, &[concat!($file, " is not starter")]),
            row(concat!($what, ": per-pixel illumination"), 5, $file, &[concat!($file, " is pass")]),
            row(
                concat!($what, ": correctly compute different values of l to support both point and directional lights"),
                2,
                $file,
                &[
                    concat!($file, " is not starter"),
                    concat!($file, " has no slip the point light's vector for both types"),
                    concat!($file, " has no slip the directional light's vector for both types"),
                ],
            ),
        ]
    };
}

/// Spring 2022's toon rows (its README: the diffuse and specular intensities looked up in the
/// ramps), with the C++ course's points.
const TOON_ROWS: [RubricRow; 3] = [
    row("toon.frag has been modified in some way", 3, "toon.frag", &["toon.frag is not starter"]),
    row("Toon: the diffuse and specular intensities looked up in the ramps", 5, "toon.frag", &["toon.frag is pass"]),
    row(
        "Toon: correctly compute different values of l to support both point and directional lights",
        2,
        "toon.frag",
        &[
            "toon.frag is not starter",
            "toon.frag has no slip the point light's vector for both types",
            "toon.frag has no slip the directional light's vector for both types",
        ],
    ),
];

/// Spring 2023's outline rows, with their points (its README).
const INFLATED_OUTLINE_ROWS: [RubricRow; 2] = [
    row(
        "Calculate the vertex position and normal in view space",
        2,
        "outline.vert",
        &["outline.vert is pass"],
    ),
    row(
        "Displace the view space position by the correct direction and distance",
        2,
        "outline.vert",
        &["outline.vert is pass"],
    ),
];

/// Spring 2022's rows.
const SPRING_2022_ROWS: [RubricRow; 9] = {
    let p = phong_rows!("phong.frag", "Phong");
    [
        p[0],
        p[1],
        p[2],
        TOON_ROWS[0],
        TOON_ROWS[1],
        TOON_ROWS[2],
        row(
            "outline.vert has been modified in some way",
            3,
            "outline.vert",
            &["outline.vert is not starter"],
        ),
        row(
            "Outline: the silhouette test",
            5,
            "outline.vert",
            &["outline.vert is pass"],
        ),
        row(
            "Outline: the displacement",
            2,
            "outline.vert",
            &["outline.vert is pass"],
        ),
    ]
};

/// Fall 2022's and Spring 2023's rows.
const NORMAL_MAP_ROWS: [RubricRow; 5] = [
    TOON_ROWS[0],
    TOON_ROWS[1],
    TOON_ROWS[2],
    INFLATED_OUTLINE_ROWS[0],
    INFLATED_OUTLINE_ROWS[1],
];

/// From Fall 2023: the students' Phong and Gouraud pairs as Spring 2022's Phong, the toon and
/// outline rows as before.
const OWN_PHONG_ROWS: [RubricRow; 12] = {
    let p = phong_rows!("myphong.frag", "Phong");
    [
        p[0],
        p[1],
        p[2],
        row(
            "Phong shader functions properly after camera manipulation",
            2,
            "myphong.vert",
            &["myphong.frag is pass", "myphong.vert is pass"],
        ),
        row(
            "mygouraud.vert has been modified in some way",
            3,
            "mygouraud.vert",
            &["mygouraud.vert is not starter"],
        ),
        row(
            "Gouraud: per-vertex illumination, both light types",
            5,
            "mygouraud.vert",
            &["mygouraud.vert is pass", "mygouraud.frag is pass"],
        ),
        TOON_ROWS[0],
        TOON_ROWS[1],
        TOON_ROWS[2],
        row(
            "Toon shader functions properly after camera manipulation",
            2,
            "toon.vert",
            &["toon.frag is pass", "toon.vert is pass"],
        ),
        INFLATED_OUTLINE_ROWS[0],
        INFLATED_OUTLINE_ROWS[1],
    ]
};

/// The lights and material of the WebGL2 era's Phong and toon fragment shaders.
const LIGHTING: &[Entry] = &[
    entry("kAmbient", Storage::Uniform, "vec3", Role::AmbientReflectance, "the ambient reflectance, RGB"),
    entry("kDiffuse", Storage::Uniform, "vec3", Role::DiffuseReflectance, "the diffuse reflectance, RGB"),
    entry("kSpecular", Storage::Uniform, "vec3", Role::SpecularReflectance, "the specular reflectance, RGB"),
    entry("shininess", Storage::Uniform, "float", Role::Shininess, "the specular exponent"),
    entry("numLights", Storage::Uniform, "int", Role::LightCount, "how many entries of the light arrays are lights (3 in the app: ambient, point, directional)"),
    entry("lightTypes", Storage::Uniform, "int[MAX_LIGHTS]", Role::LightTypes, "each light's type: 0 a point light (the ambient light is one, with zero diffuse and specular), 1 a directional light"),
    entry("lightPositions", Storage::Uniform, "vec3[MAX_LIGHTS]", Role::LightPositions, "world space: a point light's position; for a directional light the direction towards the light"),
    entry("ambientIntensities", Storage::Uniform, "vec3[MAX_LIGHTS]", Role::LightAmbient, "each light's ambient intensity, RGB (zero for a hidden light)"),
    entry("diffuseIntensities", Storage::Uniform, "vec3[MAX_LIGHTS]", Role::LightDiffuse, "each light's diffuse intensity, RGB (zero for a hidden light)"),
    entry("specularIntensities", Storage::Uniform, "vec3[MAX_LIGHTS]", Role::LightSpecular, "each light's specular intensity, RGB (zero for a hidden light)"),
    entry("eyePosition", Storage::Uniform, "vec3", Role::EyePosition, "the camera's position, world space"),
    entry("vertPosition", Storage::Varying, "vec3", Role::WorldPosition, "the position, world space"),
    entry("vertNormal", Storage::Varying, "vec3", Role::WorldNormal, "the normal through the normal matrix (the model matrix's inverse transpose), world space, interpolated"),
    entry("vertColor", Storage::Varying, "vec4", Role::VertexColour, "the vertex colour, RGBA (white where the model has none)"),
    entry("fragColor", Storage::Output, "vec4", Role::FragmentColour, "the colour: the vertex colour with its RGB times the illumination (times the texture where one is on)"),
];

/// The surface vertex stage's inputs of the WebGL2 era.
const SURFACE_VERTEX: &[Entry] = &[
    entry(
        "modelMatrix",
        Storage::Uniform,
        "mat4",
        Role::ModelMatrix,
        "object to world space",
    ),
    entry(
        "viewMatrix",
        Storage::Uniform,
        "mat4",
        Role::ViewMatrix,
        "world to view space",
    ),
    entry(
        "projectionMatrix",
        Storage::Uniform,
        "mat4",
        Role::ProjectionMatrix,
        "view to clip space",
    ),
    entry(
        "normalMatrix",
        Storage::Uniform,
        "mat4",
        Role::NormalMatrix,
        "the inverse transpose of the model matrix (object to world space for normals)",
    ),
    entry(
        "position",
        Storage::Attribute,
        "vec3",
        Role::PositionAttribute,
        "the vertex position, object space",
    ),
    entry(
        "normal",
        Storage::Attribute,
        "vec3",
        Role::NormalAttribute,
        "the vertex normal, object space",
    ),
    entry(
        "color",
        Storage::Attribute,
        "vec4",
        Role::ColourAttribute,
        "the vertex colour, RGBA",
    ),
];

/// The toon shader's ramps.
const RAMPS: &[Entry] = &[
    entry(
        "diffuseRamp",
        Storage::Uniform,
        "sampler2D",
        Role::DiffuseRamp,
        "the diffuse ramp, read at u = 0.5 (n·l) + 0.5",
    ),
    entry(
        "specularRamp",
        Storage::Uniform,
        "sampler2D",
        Role::SpecularRamp,
        "the specular ramp, read at u = the clamped, exponentiated specular intensity",
    ),
];

/// The texture of Fall 2022 on.
const TEXTURE: &[Entry] = &[
    entry(
        "texCoord",
        Storage::Attribute,
        "vec2",
        Role::TexCoordAttribute,
        "the texture coordinate",
    ),
    entry(
        "uv",
        Storage::Varying,
        "vec2",
        Role::TexCoord,
        "the texture coordinate, interpolated",
    ),
    entry(
        "useTexture",
        Storage::Uniform,
        "int",
        Role::UseTexture,
        "whether the texture is on (non-zero): the colour is then multiplied by it",
    ),
    entry(
        "textureImage",
        Storage::Uniform,
        "sampler2D",
        Role::SurfaceTexture,
        "the surface texture, RGBA",
    ),
];

/// Spring 2022's edge-mesh outline (Card and Mitchell, as the C++ course).
const EDGE_OUTLINE: &[Entry] = &[
    entry(
        "modelViewMatrix",
        Storage::Uniform,
        "mat4",
        Role::ModelViewMatrix,
        "object to view space (V · M)",
    ),
    entry(
        "projectionMatrix",
        Storage::Uniform,
        "mat4",
        Role::ProjectionMatrix,
        "view to clip space",
    ),
    entry(
        "normalMatrix",
        Storage::Uniform,
        "mat4",
        Role::ModelViewNormalMatrix,
        "the inverse transpose of the model-view matrix",
    ),
    entry(
        "thickness",
        Storage::Uniform,
        "float",
        Role::Thickness,
        "the outline's width, object space",
    ),
    entry(
        "position",
        Storage::Attribute,
        "vec3",
        Role::PositionAttribute,
        "the edge-quad vertex, object space",
    ),
    entry(
        "normal",
        Storage::Attribute,
        "vec3",
        Role::NormalAttribute,
        "the direction a silhouette vertex moves, object space",
    ),
    entry(
        "leftNormal",
        Storage::Attribute,
        "vec3",
        Role::LeftNormal,
        "the normal of the face on one side of the edge, object space",
    ),
    entry(
        "rightNormal",
        Storage::Attribute,
        "vec3",
        Role::RightNormal,
        "the normal of the face on the other side, object space",
    ),
    entry(
        "color",
        Storage::Uniform,
        "vec3",
        Role::OutlineColour,
        "outline.frag: the outline's colour",
    ),
];

/// The inflated outline of Fall 2022 on.
const INFLATED_OUTLINE: &[Entry] = &[
    entry("modelMatrix", Storage::Uniform, "mat4", Role::ModelMatrix, "object to world space"),
    entry("viewMatrix", Storage::Uniform, "mat4", Role::ViewMatrix, "world to view space"),
    entry("projectionMatrix", Storage::Uniform, "mat4", Role::ProjectionMatrix, "view to clip space"),
    entry("normalMatrix", Storage::Uniform, "mat4", Role::NormalMatrix, "the inverse transpose of the model matrix"),
    entry("thickness", Storage::Uniform, "float", Role::Thickness, "how far the mesh is inflated, view space"),
    entry("position", Storage::Attribute, "vec3", Role::PositionAttribute, "the vertex position, object space"),
    entry("normal", Storage::Attribute, "vec3", Role::NormalAttribute, "the vertex normal, object space: taken to view space, its z set to 0, normalised, it is the direction of the inflation"),
    entry("materialColor", Storage::Uniform, "vec4", Role::OutlineColour, "outline.frag: the outline's colour"),
];

/// Normal mapping (Fall 2022 on).
const NORMAL_MAP: &[Entry] = &[
    entry(
        "tangent",
        Storage::Attribute,
        "vec3",
        Role::TangentAttribute,
        "the vertex tangent, object space",
    ),
    entry(
        "tangentVertPosition",
        Storage::Varying,
        "vec3",
        Role::TangentPosition,
        "the position, tangent space",
    ),
    entry(
        "tangentEyePosition",
        Storage::Varying,
        "vec3",
        Role::TangentEyePosition,
        "the camera's position, tangent space",
    ),
    entry(
        "tangentLightPositions",
        Storage::Varying,
        "vec3[MAX_LIGHTS]",
        Role::TangentLightPositions,
        "the lights' positions (directions for directional lights), tangent space",
    ),
    entry(
        "useNormalMap",
        Storage::Uniform,
        "int",
        Role::UseNormalMap,
        "whether the normal map is on: off, the normal is (0, 0, 1)",
    ),
    entry(
        "normalMap",
        Storage::Uniform,
        "sampler2D",
        Role::NormalMap,
        "the normal map, each texel mapped from [0, 1] to [−1, 1]",
    ),
];

/// The world-space varyings of the students' own Phong pair (Fall 2023 on), which Spring
/// 2024's toon.frag reads too.
const WORLD_VARYINGS: &[Entry] = &[
    entry(
        "vertPositionWorld",
        Storage::Varying,
        "vec3",
        Role::WorldPosition,
        "the position, world space",
    ),
    entry(
        "vertNormalWorld",
        Storage::Varying,
        "vec3",
        Role::WorldNormal,
        "the normal, world space",
    ),
];

/// Fall 2023's own Phong pair: the names that differ from the library's.
const MYPHONG_2023: &[Entry] = &[
    entry(
        "normalModelMatrix",
        Storage::Uniform,
        "mat4",
        Role::NormalMatrix,
        "myphong.vert: the inverse transpose of the model matrix",
    ),
    entry(
        "eyePositionWorld",
        Storage::Uniform,
        "vec3",
        Role::EyePosition,
        "myphong.frag: the camera's position, world space",
    ),
    entry(
        "lightPositionsWorld",
        Storage::Uniform,
        "vec3[MAX_LIGHTS]",
        Role::LightPositions,
        "myphong.frag: the lights' positions (directions towards directional lights), world space",
    ),
];

/// Spring 2024's own Phong pair: as Fall 2023's, with the library's `normalMatrix`.
const MYPHONG_2024: &[Entry] = &[
    entry(
        "normalMatrix",
        Storage::Uniform,
        "mat4",
        Role::NormalMatrix,
        "myphong.vert: the inverse transpose of the model matrix",
    ),
    entry(
        "eyePositionWorld",
        Storage::Uniform,
        "vec3",
        Role::EyePosition,
        "the camera's position, world space",
    ),
    entry(
        "lightPositionsWorld",
        Storage::Uniform,
        "vec3[MAX_LIGHTS]",
        Role::LightPositions,
        "the lights' positions (directions towards directional lights), world space",
    ),
];

/// Fall 2024's names, which differ throughout.
const NAMES_2024: &[Entry] = &[
    entry(
        "positionModel",
        Storage::Attribute,
        "vec3",
        Role::PositionAttribute,
        "the vertex position, object space",
    ),
    entry(
        "normalModel",
        Storage::Attribute,
        "vec3",
        Role::NormalAttribute,
        "the vertex normal, object space",
    ),
    entry(
        "color",
        Storage::Attribute,
        "vec4",
        Role::ColourAttribute,
        "the vertex colour, RGBA",
    ),
    entry(
        "texCoords",
        Storage::Attribute,
        "vec2",
        Role::TexCoordAttribute,
        "the texture coordinate",
    ),
    entry(
        "interpPositionWorld",
        Storage::Varying,
        "vec3",
        Role::WorldPosition,
        "the position, world space",
    ),
    entry(
        "interpNormalWorld",
        Storage::Varying,
        "vec3",
        Role::WorldNormal,
        "the normal, world space",
    ),
    entry(
        "interpColor",
        Storage::Varying,
        "vec4",
        Role::VertexColour,
        "the vertex colour",
    ),
    entry(
        "interpTexCoords",
        Storage::Varying,
        "vec2",
        Role::TexCoord,
        "the texture coordinate",
    ),
    entry(
        "eyePositionWorld",
        Storage::Uniform,
        "vec3",
        Role::EyePosition,
        "the camera's position, world space",
    ),
    entry(
        "lightPositionsWorld",
        Storage::Uniform,
        "vec3[MAX_LIGHTS]",
        Role::LightPositions,
        "the lights' positions (directions towards directional lights), world space",
    ),
    entry(
        "lightAmbientIntensities",
        Storage::Uniform,
        "vec3[MAX_LIGHTS]",
        Role::LightAmbient,
        "each light's ambient intensity, RGB",
    ),
    entry(
        "lightDiffuseIntensities",
        Storage::Uniform,
        "vec3[MAX_LIGHTS]",
        Role::LightDiffuse,
        "each light's diffuse intensity, RGB",
    ),
    entry(
        "lightSpecularIntensities",
        Storage::Uniform,
        "vec3[MAX_LIGHTS]",
        Role::LightSpecular,
        "each light's specular intensity, RGB",
    ),
    entry(
        "surfaceTexture",
        Storage::Uniform,
        "sampler2D",
        Role::SurfaceTexture,
        "the surface texture, RGBA",
    ),
    entry(
        "outlineThickness",
        Storage::Uniform,
        "float",
        Role::Thickness,
        "how far the outline's mesh is inflated, view space",
    ),
];

const fn entry(
    name: &'static str,
    storage: Storage,
    ty: &'static str,
    role: Role,
    meaning: &'static str,
) -> Entry {
    Entry {
        name,
        storage,
        ty,
        role,
        meaning,
    }
}

/// Spring 2022's scene (`ArtRenderApp.ts`).
const SPRING_2022_SCENE: SceneFacts = SceneFacts {
    distance: 2.5,
    fovy_degrees: 60.0,
    orbit_degrees: (-30.0, 15.0),
    far: 100.0,
    ambient: 0.3,
    light: [0.75, 1.1, 1.0],
    material: ([1.0, 0.4, 0.4], [1.0, 0.4, 0.4], [1.0, 1.0, 1.0], 50.0),
    thickness: 0.01,
    read_from: None,
};

/// Fall 2022's and Spring 2023's scene (`MeshViewer.ts`).
const FALL_2022_SCENE: SceneFacts = SceneFacts {
    distance: 2.0,
    fovy_degrees: 60.0,
    orbit_degrees: (-30.0, 15.0),
    far: 10.0,
    ambient: 0.2,
    light: [0.75, 1.1, 1.0],
    material: ([1.0, 0.4, 0.4], [1.0, 0.4, 0.4], [1.0, 1.0, 1.0], 50.0),
    thickness: 0.02,
    read_from: None,
};

/// Fall 2022's and Spring 2023's files: normal mapping, Phong given as library code.
const NORMAL_MAP_FILES: &[&str] = &[
    "toon.vert",
    "toon.frag",
    "outline.vert",
    "outline.frag",
    "normal.vert",
    "normal.frag",
];

/// What students write of them.
const NORMAL_MAP_WRITES: &[&str] = &["toon.frag", "outline.vert", "normal.vert", "normal.frag"];

/// From Fall 2023: the students' own Phong and Gouraud pairs beside them.
const OWN_PHONG_FILES: &[&str] = &[
    "myphong.vert",
    "myphong.frag",
    "mygouraud.vert",
    "mygouraud.frag",
    "toon.vert",
    "toon.frag",
    "outline.vert",
    "outline.frag",
    "normal.vert",
    "normal.frag",
];

/// What students write from Spring 2024: every file but outline.frag.
const OWN_PHONG_FILES_BUT_OUTLINE_FRAG: &[&str] = &[
    "myphong.vert",
    "myphong.frag",
    "mygouraud.vert",
    "mygouraud.frag",
    "toon.vert",
    "toon.frag",
    "outline.vert",
    "normal.vert",
    "normal.frag",
];

/// The scene from Fall 2023, whose apps are not public: Spring 2023's, said so.
const LATER_SCENE: SceneFacts = SceneFacts {
    read_from: Some("spring-2023"),
    ..FALL_2022_SCENE
};

/// Fall 2023's rubric, not public: the closest known, said so. Its toon.vert is given whole.
const FALL_2023_RUBRIC: TermRubric = TermRubric {
    name: "the closest rubric known (Fall 2023's is not public): Spring 2022's Phong rows for myphong.frag and the Gouraud pair, its toon rows, Spring 2023's outline rows; points as the C++ course's bands; normal mapping has no known row (add it with --rubric)",
    rows: &[
        OWN_PHONG_ROWS[0], OWN_PHONG_ROWS[1], OWN_PHONG_ROWS[2], OWN_PHONG_ROWS[3], OWN_PHONG_ROWS[4],
        OWN_PHONG_ROWS[5], OWN_PHONG_ROWS[6], OWN_PHONG_ROWS[7], OWN_PHONG_ROWS[8], OWN_PHONG_ROWS[10],
        OWN_PHONG_ROWS[11],
    ],
};

/// The rubric from Spring 2024, not public: the closest known, said so.
const LATER_RUBRIC: TermRubric = TermRubric {
    name: "the closest rubric known (this term's is not public): Spring 2022's Phong rows for myphong.frag and the Gouraud pair, its toon rows, Spring 2023's outline rows; points as the C++ course's bands; normal mapping has no known row (add it with --rubric)",
    rows: &OWN_PHONG_ROWS,
};

/// Fall 2022: normal mapping, the inflated outline, 16 lights.
const FALL_2022: Term = Term {
    name: "fall-2022",
    title: "Fall 2022 (WebGL2)",
    era: Era::WebGl2,
    version: "#version 300 es",
    files: NORMAL_MAP_FILES,
    writes: NORMAL_MAP_WRITES,
    max_lights: 16,
    dialect: None,
    evidence: &[
        Evidence::File("toon.frag"),
        Evidence::File("normal.frag"),
        Evidence::NoFile("myphong.frag"),
        Evidence::MaxLights(16),
    ],
    interface: &[SURFACE_VERTEX, LIGHTING, RAMPS, TEXTURE, INFLATED_OUTLINE, NORMAL_MAP],
    file_names: &[],
    scene: Some(FALL_2022_SCENE),
    rubric: TermRubric {
        name: "the closest rubric known (Fall 2022's is not public): Spring 2022's toon rows and Spring 2023's outline rows; toon's points as the C++ course's bands; normal mapping has no known row (add it with --rubric)",
        rows: &NORMAL_MAP_ROWS,
    },
    verified: false,
    build: ShaderBuild::VitePluginGlsl030,
};

/// Every term, in the order they were taught.
pub const TERMS: &[Term] = &[
    Term {
        name: "course-2018",
        title: "the C++ course of spring 2018 (camelCase names)",
        era: Era::Cpp,
        version: "#version 330",
        files: CPP_FILES,
        writes: &["phong.frag", "artsy.frag", "outline.vert"],
        max_lights: 0,
        dialect: Some("course-2018"),
        evidence: &[Evidence::File("artsy.frag")],
        interface: &[],
        file_names: &[],
        scene: None,
        rubric: CPP_RUBRIC,
        verified: true,
        build: ShaderBuild::AsWritten,
    },
    Term {
        name: "course",
        title: "the C++ course of fall 2018 to fall 2020 (the handout's names)",
        era: Era::Cpp,
        version: "#version 330",
        files: CPP_FILES,
        writes: &["phong.frag", "artsy.frag", "outline.vert"],
        max_lights: 0,
        dialect: Some("course"),
        evidence: &[Evidence::File("artsy.frag")],
        interface: &[],
        file_names: &[],
        scene: None,
        rubric: CPP_RUBRIC,
        verified: true,
        build: ShaderBuild::AsWritten,
    },
    Term {
        name: "spring-2022",
        title: "Spring 2022 (WebGL2)",
        era: Era::WebGl2,
        version: "#version 300 es",
        files: &["phong.vert", "phong.frag", "toon.vert", "toon.frag", "outline.vert", "outline.frag"],
        writes: &["phong.frag", "toon.frag", "outline.vert"],
        max_lights: 16,
        dialect: None,
        evidence: &[
            Evidence::File("toon.frag"),
            Evidence::Declares("outline.vert", "leftNormal"),
            Evidence::NoFile("normal.frag"),
        ],
        interface: &[SURFACE_VERTEX, LIGHTING, RAMPS, EDGE_OUTLINE],
        file_names: &[],
        scene: Some(SPRING_2022_SCENE),
        rubric: TermRubric {
            name: "Spring 2022's rubric rows (its README), with the C++ course's points: 3 for a file modified, 5 for it right, 2 for the row's own point",
            rows: &SPRING_2022_ROWS,
        },
        verified: false,
        build: ShaderBuild::VitePluginGlsl012,
    },
    FALL_2022,
    Term {
        name: "spring-2023",
        title: "Spring 2023 (WebGL2)",
        max_lights: 8,
        evidence: &[
            Evidence::File("toon.frag"),
            Evidence::File("normal.frag"),
            Evidence::NoFile("myphong.frag"),
            Evidence::MaxLights(8),
        ],
        rubric: TermRubric {
            name: "Spring 2023's outline rows (its README, with their points) and the closest toon rows known, Spring 2022's, with the C++ course's points; normal mapping has no known row (add it with --rubric)",
            rows: &NORMAL_MAP_ROWS,
        },
        ..FALL_2022
    },
    Term {
        name: "fall-2023",
        title: "Fall 2023 (WebGL2)",
        era: Era::WebGl2,
        version: "#version 300 es",
        files: OWN_PHONG_FILES,
        writes: &[
            "myphong.vert", "myphong.frag", "mygouraud.vert", "mygouraud.frag", "toon.frag",
            "outline.vert", "normal.vert", "normal.frag",
        ],
        max_lights: 8,
        dialect: None,
        evidence: &[
            Evidence::File("myphong.frag"),
            Evidence::Declares("myphong.vert", "normalModelMatrix"),
        ],
        interface: &[SURFACE_VERTEX, LIGHTING, RAMPS, TEXTURE, INFLATED_OUTLINE, NORMAL_MAP, MYPHONG_2023, WORLD_VARYINGS],
        file_names: &[
            ("myphong.vert", &[MYPHONG_2023, WORLD_VARYINGS]),
            ("myphong.frag", &[MYPHONG_2023, WORLD_VARYINGS]),
            ("mygouraud.vert", &[MYPHONG_2023]),
            ("mygouraud.frag", &[MYPHONG_2023]),
        ],
        scene: Some(LATER_SCENE),
        rubric: FALL_2023_RUBRIC,
        verified: false,
        build: ShaderBuild::VitePluginGlsl030,
    },
    Term {
        name: "spring-2024",
        title: "Spring 2024 (WebGL2)",
        era: Era::WebGl2,
        version: "#version 300 es",
        files: OWN_PHONG_FILES,
        writes: OWN_PHONG_FILES_BUT_OUTLINE_FRAG,
        max_lights: 8,
        dialect: None,
        evidence: &[
            Evidence::File("myphong.frag"),
            Evidence::Declares("myphong.vert", "normalMatrix"),
            Evidence::Declares("myphong.frag", "eyePositionWorld"),
        ],
        interface: &[SURFACE_VERTEX, LIGHTING, RAMPS, TEXTURE, INFLATED_OUTLINE, NORMAL_MAP, MYPHONG_2024, WORLD_VARYINGS],
        file_names: &[
            ("myphong.vert", &[MYPHONG_2024, WORLD_VARYINGS]),
            ("myphong.frag", &[MYPHONG_2024, WORLD_VARYINGS]),
            ("mygouraud.vert", &[MYPHONG_2024]),
            ("mygouraud.frag", &[MYPHONG_2024]),
            ("toon.vert", &[WORLD_VARYINGS]),
            ("toon.frag", &[WORLD_VARYINGS]),
        ],
        scene: Some(LATER_SCENE),
        rubric: LATER_RUBRIC,
        verified: false,
        build: ShaderBuild::VitePluginGlsl030,
    },
    Term {
        name: "fall-2024",
        title: "Fall 2024 and Fall 2025 (WebGL2)",
        era: Era::WebGl2,
        version: "#version 300 es",
        files: OWN_PHONG_FILES,
        writes: OWN_PHONG_FILES_BUT_OUTLINE_FRAG,
        max_lights: 8,
        dialect: None,
        evidence: &[
            Evidence::File("myphong.frag"),
            Evidence::Declares("myphong.vert", "positionModel"),
        ],
        interface: &[NAMES_2024, LIGHTING, RAMPS, TEXTURE, INFLATED_OUTLINE, NORMAL_MAP],
        file_names: &[],
        scene: Some(LATER_SCENE),
        rubric: LATER_RUBRIC,
        verified: false,
        build: ShaderBuild::VitePluginGlsl030,
    },
];

/// The shader files any term's folder may hold.
pub fn all_files() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for t in TERMS {
        for f in t.files {
            if !out.contains(f) {
                out.push(f);
            }
        }
    }
    out
}

/// What a folder holds that tells its term: which shader files, what each declares, and the
/// value `MAX_LIGHTS` is set to.
#[derive(Clone, Debug, Default)]
pub struct Folder {
    /// The folder.
    pub dir: PathBuf,
    /// Each shader file there, with the names it declares.
    pub files: Vec<(&'static str, Vec<String>)>,
    /// `MAX_LIGHTS` where a file sets it.
    pub max_lights: Option<u32>,
}

impl Folder {
    /// Reads what `dir` holds (nothing for a file that cannot be read: its reader says why).
    pub fn read(dir: &Path) -> Folder {
        let mut folder = Folder {
            dir: dir.to_path_buf(),
            ..Folder::default()
        };
        for name in all_files() {
            let Ok(text) = std::fs::read_to_string(dir.join(name)) else {
                continue;
            };
            folder.max_lights = folder.max_lights.or_else(|| max_lights(&text));
            let names = declared(&text);
            folder.files.push((name, names));
        }
        folder
    }

    fn has(&self, file: &str) -> bool {
        self.files.iter().any(|(f, _)| *f == file)
    }

    fn declares(&self, file: &str, name: &str) -> bool {
        self.files
            .iter()
            .any(|(f, names)| *f == file && names.iter().any(|n| n == name))
    }

    /// Whether `evidence` holds here.
    fn shows(&self, evidence: &Evidence) -> bool {
        match *evidence {
            Evidence::File(f) => self.has(f),
            Evidence::NoFile(f) => !self.has(f),
            Evidence::Declares(f, n) => self.declares(f, n),
            Evidence::MaxLights(n) => self.max_lights == Some(n),
        }
    }
}

/// The names of the `in`, `out` and `uniform` variables `text` declares, whatever its
/// `#version` (the preprocessor's lines are left out; a declaration that cannot be read is
/// skipped).
fn declared(text: &str) -> Vec<String> {
    let code: String = strip_comments(text)
        .lines()
        .map(|l| {
            if l.trim_start().starts_with('#') {
                ""
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    statements(&code)
        .into_iter()
        .filter_map(|(s, e)| parse_statement(&code, s, e).ok())
        .flatten()
        .map(|d| d.name)
        .collect()
}

/// The value `MAX_LIGHTS` is set to in `text` (`const int MAX_LIGHTS = 8;` or
/// `#define MAX_LIGHTS 8`), if it is.
fn max_lights(text: &str) -> Option<u32> {
    text.lines().find_map(|line| {
        let rest = line.split("MAX_LIGHTS").nth(1)?;
        let before = line.split("MAX_LIGHTS").next()?;
        if !(before.contains("const") || before.contains("#define")) {
            return None;
        }
        let digits: String = rest
            .trim_start_matches(|c: char| c == '=' || c.is_whitespace())
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        digits.parse().ok()
    })
}

/// The evidence in words: "outline.vert declares `leftNormal`".
fn words(evidence: &Evidence) -> String {
    match *evidence {
        Evidence::File(f) => format!("{f} is there"),
        Evidence::NoFile(f) => format!("no {f}"),
        Evidence::Declares(f, n) => format!("{f} declares `{n}`"),
        Evidence::MaxLights(n) => format!("MAX_LIGHTS is {n}"),
    }
}

/// The WebGL2 term whose evidence `folder` shows, and why in words; `None` where the folder
/// holds none (a C++ folder, whose naming [`Dialect`] detection reads).
pub fn recognise_webgl(folder: &Folder) -> Option<(&'static Term, String)> {
    // The latest term first: later terms' evidence is the more specific.
    TERMS
        .iter()
        .rev()
        .filter(|t| t.era == Era::WebGl2)
        .find(|t| t.evidence.iter().all(|e| folder.shows(e)))
        .map(|t| {
            let why: Vec<String> = t.evidence.iter().map(words).collect();
            (t, why.join(", "))
        })
}

/// Folders not read when looking for a term's files below a folder: a repository's packages,
/// builds and history.
const NOT_READ: [&str; 5] = ["node_modules", "dist", "build", "target", ".git"];

/// The WebGL2 term whose files `dir` holds, or the first folder below it (up to four levels,
/// in name order) that holds toon.frag or myphong.frag: that folder, the term and why.
pub fn find_webgl(dir: &Path) -> Option<(PathBuf, &'static Term, String)> {
    webgl_folders(dir)
        .into_iter()
        .find_map(|(here, term)| term.map(|(t, why)| (here, t, why)))
}

/// Every folder in `dir` and below it (up to four levels, in name order; hidden folders,
/// `__MACOSX` and a repository's `node_modules`, `dist`, `build`, `target` and `.git` passed
/// over, links not followed) that holds toon.frag or myphong.frag, each with the WebGL2 term its
/// files show and why, where they show one.
#[allow(clippy::type_complexity)]
pub fn webgl_folders(dir: &Path) -> Vec<(PathBuf, Option<(&'static Term, String)>)> {
    let mut out = Vec::new();
    let mut queue = vec![(dir.to_path_buf(), 0)];
    while let Some((here, depth)) = queue.pop() {
        if here.join("toon.frag").is_file() || here.join("myphong.frag").is_file() {
            out.push((here.clone(), recognise_webgl(&Folder::read(&here))));
        }
        if depth == 4 {
            continue;
        }
        let Ok(entries) = std::fs::read_dir(&here) else {
            continue;
        };
        let mut below: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
            .map(|e| e.path())
            .filter(|p| {
                p.file_name().is_some_and(|n| {
                    let n = n.to_string_lossy();
                    !NOT_READ.contains(&n.as_ref()) && !n.starts_with('.') && n != "__MACOSX"
                })
            })
            .collect();
        // Popped from the end: reversed, so the first in name order comes first.
        below.sort();
        below.reverse();
        queue.extend(below.into_iter().map(|p| (p, depth + 1)));
    }
    out
}

/// The term named `name` (`--course`), or an error listing the names.
pub fn by_name(name: &str) -> Result<&'static Term, String> {
    TERMS.iter().find(|t| t.name == name).ok_or_else(|| {
        let names: Vec<&str> = TERMS.iter().map(|t| t.name).collect();
        format!(
            "unknown course term `{name}`: the terms are {}",
            names.join(", ")
        )
    })
}

/// The C++ term read in `dialect`.
pub fn of_dialect(dialect: &Dialect) -> &'static Term {
    TERMS
        .iter()
        .find(|t| t.dialect == Some(dialect.name))
        .unwrap_or(&TERMS[1])
}

/// The sentence for a WebGL2 term's folder where a command takes only the C++ course's six
/// files (`render`, `stages`, `grade`): what it is, why, and what is checked.
pub fn not_verified(term: &Term, why: &str) -> String {
    format!(
        "the {} course's files ({}; students write {}), as {why}; this takes only the C++ course's six files (2017 to 2021): `verify --glsl` checks this term's Phong, toon and Gouraud shaders and its inflated outline",
        term.title,
        term.version,
        term.writes.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(files: &[(&'static str, &[&str])], max: Option<u32>) -> Folder {
        Folder {
            dir: PathBuf::new(),
            files: files
                .iter()
                .map(|(f, names)| (*f, names.iter().map(|n| n.to_string()).collect()))
                .collect(),
            max_lights: max,
        }
    }

    #[test]
    fn each_webgl_term_is_told_by_its_evidence() {
        let cases: [(&str, Folder); 6] = [
            (
                "spring-2022",
                folder(
                    &[("toon.frag", &[]), ("outline.vert", &["leftNormal"])],
                    Some(16),
                ),
            ),
            (
                "fall-2022",
                folder(
                    &[
                        ("toon.frag", &[]),
                        ("normal.frag", &[]),
                        ("outline.vert", &["position"]),
                    ],
                    Some(16),
                ),
            ),
            (
                "spring-2023",
                folder(&[("toon.frag", &[]), ("normal.frag", &[])], Some(8)),
            ),
            (
                "fall-2023",
                folder(
                    &[
                        ("toon.frag", &[]),
                        ("myphong.frag", &[]),
                        ("myphong.vert", &["normalModelMatrix"]),
                    ],
                    Some(8),
                ),
            ),
            (
                "spring-2024",
                folder(
                    &[
                        ("myphong.frag", &["eyePositionWorld"]),
                        ("myphong.vert", &["normalMatrix"]),
                    ],
                    Some(8),
                ),
            ),
            (
                "fall-2024",
                folder(
                    &[("myphong.frag", &[]), ("myphong.vert", &["positionModel"])],
                    Some(8),
                ),
            ),
        ];
        for (name, f) in cases {
            let (term, why) = recognise_webgl(&f).unwrap_or_else(|| panic!("{name}: none"));
            assert_eq!(term.name, name, "{why}");
        }
        let cpp = folder(&[("artsy.frag", &[]), ("phong.frag", &[])], None);
        assert!(recognise_webgl(&cpp).is_none());
    }

    #[test]
    fn declarations_are_read_whatever_the_version() {
        let text = "#version 300 es\nprecision mediump float;\n// in vec3 no;\nin vec3 leftNormal;\nuniform vec3 lightPositions[MAX_LIGHTS];\nout vec4 fragColor;\n";
        assert_eq!(
            declared(text),
            ["leftNormal", "lightPositions", "fragColor"]
        );
    }

    #[test]
    fn max_lights_is_read_from_a_constant_or_a_define() {
        assert_eq!(max_lights("const int MAX_LIGHTS = 8;\n"), Some(8));
        assert_eq!(max_lights("#define MAX_LIGHTS 16\n"), Some(16));
        assert_eq!(max_lights("uniform vec3 p[MAX_LIGHTS];\n"), None);
    }

    #[test]
    fn every_term_names_its_files_and_a_verified_term_has_a_dialect() {
        for t in TERMS {
            assert!(t.writes.iter().all(|w| t.files.contains(w)), "{}", t.name);
            assert_eq!(t.verified, t.dialect.is_some(), "{}", t.name);
            assert_eq!(t.era == Era::Cpp, t.max_lights == 0, "{}", t.name);
            assert!(by_name(t.name).is_ok());
        }
        // The C++ terms' files are the six the GLSL front end reads.
        assert_eq!(CPP_FILES, crate::glsl::find::file_names());
        for d in crate::glsl::dialect::DIALECTS {
            assert_eq!(of_dialect(d).dialect, Some(d.name));
        }
    }
}
