//! The six files of the course's shader interface: their names, stages, pairs, the checks
//! each feeds, and artrender's solution of each.

use crate::glsl::translate::Stage;

/// One of the six files of the course's shader interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GlslFile {
    /// `phong.vert`: eye-space position and normal out to the fragment stage.
    PhongVert,
    /// `phong.frag`: per-pixel Blinn-Phong.
    PhongFrag,
    /// `artsy.vert`: as `phong.vert`.
    ArtsyVert,
    /// `artsy.frag`: Blinn-Phong terms looked up in the ramps.
    ArtsyFrag,
    /// `outline.vert`: the silhouette test and the displacement of edge-quad vertices.
    OutlineVert,
    /// `outline.frag`: opaque black.
    OutlineFrag,
}

impl GlslFile {
    /// The six files, in the order the course lists them.
    pub const ALL: [GlslFile; 6] = [
        GlslFile::PhongVert,
        GlslFile::PhongFrag,
        GlslFile::ArtsyVert,
        GlslFile::ArtsyFrag,
        GlslFile::OutlineVert,
        GlslFile::OutlineFrag,
    ];

    /// The file's name.
    pub fn file_name(self) -> &'static str {
        match self {
            GlslFile::PhongVert => "phong.vert",
            GlslFile::PhongFrag => "phong.frag",
            GlslFile::ArtsyVert => "artsy.vert",
            GlslFile::ArtsyFrag => "artsy.frag",
            GlslFile::OutlineVert => "outline.vert",
            GlslFile::OutlineFrag => "outline.frag",
        }
    }

    /// The stage the file is compiled for.
    pub fn stage(self) -> Stage {
        match self {
            GlslFile::PhongVert | GlslFile::ArtsyVert | GlslFile::OutlineVert => Stage::Vertex,
            _ => Stage::Fragment,
        }
    }

    /// The vertex stage the course app links a fragment stage with; `None` for a vertex stage.
    pub fn vertex_pair(self) -> Option<GlslFile> {
        match self {
            GlslFile::PhongFrag => Some(GlslFile::PhongVert),
            GlslFile::ArtsyFrag => Some(GlslFile::ArtsyVert),
            GlslFile::OutlineFrag => Some(GlslFile::OutlineVert),
            _ => None,
        }
    }

    /// The checks of `verify` whose pipelines have this file as a stage: the Phong and artsy
    /// files feed the shading kernel (a fragment stage with its vertex stage's outputs), the
    /// per-pixel fragment check and whole frames; the outline's feed the edge check and whole
    /// frames (`outline.frag` is also stage 1's black fragment stage).
    pub fn checks(self) -> &'static [&'static str] {
        match self {
            GlslFile::OutlineVert | GlslFile::OutlineFrag => &["edges", "frames"],
            _ => &["shading-kernel", "fragments", "frames"],
        }
    }

    /// artrender's own solution, in the course's dialect (`shaders/glsl/`); other dialects'
    /// solutions are this one renamed by their table ([`crate::glsl::dialect::Dialect::rename_from`]).
    pub fn solution(self) -> &'static str {
        match self {
            GlslFile::PhongVert => include_str!("../../shaders/glsl/phong.vert"),
            GlslFile::PhongFrag => include_str!("../../shaders/glsl/phong.frag"),
            GlslFile::ArtsyVert => include_str!("../../shaders/glsl/artsy.vert"),
            GlslFile::ArtsyFrag => include_str!("../../shaders/glsl/artsy.frag"),
            GlslFile::OutlineVert => include_str!("../../shaders/glsl/outline.vert"),
            GlslFile::OutlineFrag => include_str!("../../shaders/glsl/outline.frag"),
        }
    }
}
