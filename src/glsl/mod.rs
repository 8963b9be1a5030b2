//! The course's own GLSL shaders: the six files students write, read from a folder, translated
//! from the course's dialect ([`translate`]) and compiled with naga's GLSL front end
//! ([`compile`]), so `verify --glsl` runs the same checks on them as on WGSL.

pub mod compile;
pub mod kernel;
pub mod translate;

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::gpu::program::Program;
use compile::CompiledStage;
pub use translate::{Mode, Stage};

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

    /// artrender's own solution, in the course's dialect (`shaders/glsl/`).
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

/// The files and modes of a pipeline's vertex and fragment stages. Stage 1 is `phong.vert` with
/// the course's black `outline.frag`; a capture mode is used only where the harness reads that
/// stage (the outline's capture is of its vertex stage).
pub fn program_files(program: Program) -> ((GlslFile, Mode), (GlslFile, Mode)) {
    use GlslFile::*;
    let (r, c) = (Mode::Render, Mode::Capture);
    match program {
        Program::Unlit => ((PhongVert, r), (OutlineFrag, r)),
        Program::Phong => ((PhongVert, r), (PhongFrag, r)),
        Program::Artsy => ((ArtsyVert, r), (ArtsyFrag, r)),
        Program::Outline => ((OutlineVert, r), (OutlineFrag, r)),
        Program::PhongCapture => ((PhongVert, r), (PhongFrag, c)),
        Program::ArtsyCapture => ((ArtsyVert, r), (ArtsyFrag, c)),
        Program::OutlineCapture => ((OutlineVert, c), (OutlineFrag, r)),
    }
}

/// The six GLSL files and where each came from.
#[derive(Clone, Debug)]
pub struct GlslSources {
    files: Vec<(GlslFile, String, Option<PathBuf>)>,
}

impl GlslSources {
    /// artrender's own solution.
    pub fn solution() -> GlslSources {
        GlslSources {
            files: GlslFile::ALL
                .iter()
                .map(|f| (*f, f.solution().to_string(), None))
                .collect(),
        }
    }

    /// The six files from `dir`; a missing one is an error that names it.
    pub fn from_dir(dir: &Path) -> Result<GlslSources> {
        if !dir.is_dir() {
            return Err(Error::Shader {
                location: dir.display().to_string(),
                message: "not a folder (verify --glsl takes the folder holding phong.vert, phong.frag, artsy.vert, artsy.frag, outline.vert and outline.frag)".into(),
            });
        }
        let mut files = Vec::new();
        for f in GlslFile::ALL {
            let path = dir.join(f.file_name());
            if !path.is_file() {
                return Err(Error::Shader {
                    location: path.display().to_string(),
                    message: format!(
                        "missing: verify --glsl needs all six course files ({})",
                        GlslFile::ALL.map(|f| f.file_name()).join(", ")
                    ),
                });
            }
            let text = std::fs::read_to_string(&path).map_err(|source| Error::Read {
                path: path.clone(),
                source,
            })?;
            files.push((f, text, Some(path)));
        }
        Ok(GlslSources { files })
    }

    /// These sources with `file` replaced by `text` (a variant under test).
    pub fn with(mut self, file: GlslFile, text: impl Into<String>) -> GlslSources {
        for entry in &mut self.files {
            if entry.0 == file {
                entry.1 = text.into();
                entry.2 = None;
                break;
            }
        }
        self
    }

    /// One file's text.
    pub fn source(&self, file: GlslFile) -> &str {
        self.files
            .iter()
            .find(|e| e.0 == file)
            .map_or("", |e| e.1.as_str())
    }

    /// Where a file came from, for messages: the user's path, or `shaders/glsl/NAME`.
    pub fn origin(&self, file: GlslFile) -> String {
        match self
            .files
            .iter()
            .find(|e| e.0 == file)
            .and_then(|e| e.2.as_ref())
        {
            Some(p) => p.display().to_string(),
            None => format!("shaders/glsl/{}", file.file_name()),
        }
    }

    /// Translates and compiles every file in every mode the harness uses, with no GPU, so a
    /// shader that does not compile is reported (at the student's `file:line:column`) before any
    /// GPU work.
    pub fn check(&self) -> Result<()> {
        for program in Program::ALL {
            self.compile_program(program)?;
        }
        for frag in [GlslFile::PhongFrag, GlslFile::ArtsyFrag] {
            compile::compile_stage(
                self,
                frag,
                Mode::Kernel {
                    width: kernel::WIDTH,
                },
                &[],
            )?;
        }
        Ok(())
    }

    /// Translates and compiles the vertex and fragment stage of `program`.
    pub fn compile_program(&self, program: Program) -> Result<(CompiledStage, CompiledStage)> {
        let ((vert, vm), (frag, fm)) = program_files(program);
        let v = compile::compile_stage(self, vert, vm, &[])?;
        let f = compile::compile_stage(self, frag, fm, &v.outputs)?;
        Ok((v, f))
    }

    /// Writes the six files into `dir`, in the form [`GlslSources::from_dir`] takes.
    pub fn export(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        crate::gpu::shaders::write_files(
            dir,
            GlslFile::ALL.map(|f| (f.file_name(), self.source(f).to_string())),
        )
    }
}
