//! The course's own GLSL shaders: the six files students write, read from a folder, translated
//! from the course's dialect ([`translate`], with the names of [`dialect`]) and compiled with
//! naga's GLSL front end ([`compile`]), so `verify --glsl` runs the same checks on them as on
//! WGSL.

pub mod compile;
pub mod dialect;
pub mod es;
pub mod file;
pub mod find;
pub mod kernel;
pub mod starter;
pub mod terms;
pub mod translate;
pub mod types;

use std::collections::BTreeSet;
use std::fmt;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::gpu::program::Program;
use dialect::{Dialect, COURSE, DIALECTS};
pub use file::GlslFile;
pub use translate::{Link, Mode, Stage};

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
        // The WebGL2 course's pipelines have no C++ course file: they are WGSL only.
        Program::Inflated | Program::WorldPhong | Program::WorldArtsy | Program::NormalMapped => {
            ((OutlineVert, r), (OutlineFrag, r))
        }
    }
}

/// A construct accepted with a warning, at the student's `file:line:column`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct GlslWarning {
    /// `file:line:column`.
    pub location: String,
    /// What is deprecated or unportable about it.
    pub message: String,
}

impl fmt::Display for GlslWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: warning: {}", self.location, self.message)
    }
}

/// The six GLSL files, where each came from, and the dialect they are read in.
#[derive(Clone, Debug)]
pub struct GlslSources {
    files: Vec<(GlslFile, String, Option<PathBuf>)>,
    dialect: &'static Dialect,
}

impl GlslSources {
    /// artrender's own solution, in the course's dialect.
    pub fn solution() -> GlslSources {
        GlslSources::solution_in(&COURSE)
    }

    /// artrender's own solution in `dialect`: the course's, renamed by the dialect's table.
    pub fn solution_in(dialect: &'static Dialect) -> GlslSources {
        GlslSources {
            files: GlslFile::ALL
                .iter()
                .map(|f| (*f, dialect.rename_from(&COURSE, f.solution()), None))
                .collect(),
            dialect,
        }
    }

    /// The dialect the files are read in.
    pub fn dialect(&self) -> &'static Dialect {
        self.dialect
    }

    /// These sources read in `dialect`, whatever their declarations say (`--dialect`).
    pub fn with_dialect(mut self, dialect: &'static Dialect) -> GlslSources {
        self.dialect = dialect;
        self
    }

    /// The dialect the declarations of the files name: the one whose names they use (a name
    /// both dialects share tells nothing), the course's where none tells. Names of two dialects
    /// are an error naming one declaration of each. A file that cannot be read this far is
    /// left to the translation, which says why.
    fn detect(files: &[(GlslFile, String, Option<PathBuf>)]) -> Result<&'static Dialect> {
        GlslSources::detect_why(files).map(|(d, _)| d)
    }

    /// [`GlslSources::detect`], and why in words: the first declaration that told.
    fn detect_why(
        files: &[(GlslFile, String, Option<PathBuf>)],
    ) -> Result<(&'static Dialect, String)> {
        let mut first: Option<(&'static Dialect, String, String)> = None;
        for (file, text, path) in files {
            let origin = origin_of(*file, path.as_deref(), &COURSE);
            for (name, line, column) in translate::declared_names(text) {
                let Some(d) = DIALECTS.iter().copied().find(|d| d.tells(&name)) else {
                    continue;
                };
                let here = format!("{origin}:{line}:{column}");
                match &first {
                    None => first = Some((d, here, name)),
                    Some((fd, _, _)) if *fd == d => {}
                    Some((fd, there, other)) => {
                        return Err(Error::Shader {
                            location: here,
                            message: format!(
                                "`{name}` is a name of the {} dialect, but {there} declares `{other}`, a name of the {} dialect: use one naming in all six files (or choose one with --dialect)",
                                d.name, fd.name
                            ),
                        })
                    }
                }
            }
        }
        Ok(match first {
            Some((d, here, name)) => (d, format!("{here} declares `{name}`")),
            None => (&COURSE, "no declaration names another naming".to_string()),
        })
    }

    /// The six files from `dir`, or from the one folder below it that holds them
    /// ([`find::locate`]), in the dialect their declarations name; a missing one is an error
    /// that names it, or says what was found instead.
    pub fn from_dir(dir: &Path) -> Result<GlslSources> {
        GlslSources::from_dir_in(dir, None)
    }

    /// The six files from `dir`, read in `dialect` (`--dialect`), or in the dialect their
    /// declarations name where it is `None`.
    pub fn from_dir_in(dir: &Path, dialect: Option<&'static Dialect>) -> Result<GlslSources> {
        let dir = find::locate(dir)?;
        let mut files = Vec::new();
        for f in GlslFile::ALL {
            let path = dir.join(f.file_name());
            let text = std::fs::read_to_string(&path).map_err(|source| Error::Read {
                path: path.clone(),
                source,
            })?;
            files.push((f, text, Some(path)));
        }
        let dialect = match dialect {
            Some(d) => d,
            None => GlslSources::detect(&files)?,
        };
        Ok(GlslSources { files, dialect })
    }

    /// The course term these files are read as, in one line: which, and why (`chosen`: the
    /// option that chose it, where one did).
    pub fn term_line(&self, chosen: Option<&str>) -> String {
        let term = terms::of_dialect(self.dialect);
        let why = match chosen {
            Some(option) => format!("chosen with {option}"),
            None => GlslSources::detect_why(&self.files)
                .map(|(_, why)| why)
                .unwrap_or_default(),
        };
        format!("{} ({}): {why}", term.title, term.name)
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

    /// The files students write that are still the handout's starter by their text
    /// ([`starter::is_starter`]), by name.
    pub fn starters(&self) -> Vec<String> {
        GlslFile::ALL
            .iter()
            .filter(|f| starter::is_starter(**f, self.source(**f), self.dialect) == Some(true))
            .map(|f| f.file_name().to_string())
            .collect()
    }

    /// Where a file came from, for messages: the user's path, or `shaders/glsl/NAME` (for
    /// another dialect, `shaders/glsl/DIALECT/NAME`, the built-in solution renamed).
    pub fn origin(&self, file: GlslFile) -> String {
        let path = self
            .files
            .iter()
            .find(|e| e.0 == file)
            .and_then(|e| e.2.as_deref());
        origin_of(file, path, self.dialect)
    }

    /// Every warning of every file, in every mode the harness translates it in, once each.
    /// A file that does not translate gives none (its error comes from [`GlslSources::check`]).
    pub fn warnings(&self) -> Vec<GlslWarning> {
        // In the files' order, then by line and column; each once.
        let mut out = BTreeSet::new();
        let mut add = |file: GlslFile, t: &translate::Translated| {
            let index = GlslFile::ALL.iter().position(|f| *f == file);
            for w in &t.warnings {
                let warning = GlslWarning {
                    location: format!("{}:{}:{}", self.origin(file), w.line, w.column),
                    message: w.message.clone(),
                };
                out.insert((index, w.line, w.column, warning));
            }
        };
        for program in Program::ALL {
            let ((vert, vm), (frag, fm)) = program_files(program);
            let Ok(v) = translate::translate(
                self.source(vert),
                Stage::Vertex,
                vm,
                self.dialect,
                Link::default(),
            ) else {
                continue;
            };
            add(vert, &v);
            let link = Link {
                varyings: &v.outputs,
                vertex_file: vert.file_name(),
            };
            if let Ok(f) =
                translate::translate(self.source(frag), Stage::Fragment, fm, self.dialect, link)
            {
                add(frag, &f);
            }
        }
        out.into_iter().map(|(_, _, _, w)| w).collect()
    }

    /// Where a file was read from.
    fn path(&self, file: GlslFile) -> Option<PathBuf> {
        self.files
            .iter()
            .find(|e| e.0 == file)
            .and_then(|e| e.2.clone())
    }

    /// Keeps the origin of a file replaced by a stand-in, so messages still name it.
    fn set_path(&mut self, file: GlslFile, path: Option<PathBuf>) {
        if let Some(entry) = self.files.iter_mut().find(|e| e.0 == file) {
            entry.2 = path;
        }
    }

    /// Writes the six files into `dir`, in the form [`GlslSources::from_dir`] takes.
    pub fn export(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        crate::gpu::shaders::write_files(
            dir,
            GlslFile::ALL.map(|f| (f.file_name(), self.source(f).to_string())),
        )
    }
}

/// Where a file came from: its path, or the built-in solution of `dialect`.
fn origin_of(file: GlslFile, path: Option<&Path>, dialect: &Dialect) -> String {
    match path {
        Some(p) => p.display().to_string(),
        None if *dialect == COURSE => format!("shaders/glsl/{}", file.file_name()),
        None => format!("shaders/glsl/{}/{}", dialect.name, file.file_name()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::program::{ShaderSet, Stopped};

    #[test]
    fn a_broken_file_stops_only_the_checks_that_need_it() {
        let broken = GlslSources::solution().with(
            GlslFile::OutlineVert,
            GlslFile::OutlineVert
                .solution()
                .replace("uniform float thickness;", "uniform float thickness"),
        );
        assert!(broken.compile_with(false).is_err());
        let (set, warnings) = broken.compile_partial(false).unwrap();
        assert!(warnings.is_empty());
        assert_eq!(
            set.stopped,
            [Stopped {
                file: "outline.vert".into(),
                error: "shaders/glsl/outline.vert:13:24: expected `;` after the declaration of `thickness`, found `void`".into(),
                checks: vec!["edges".into(), "frames".into()],
            }]
        );
        let set = ShaderSet::Glsl(set);
        assert_eq!(
            set.stopped_by("edges").map(|s| s.file.as_str()),
            Some("outline.vert")
        );
        assert_eq!(set.stopped_by("fragments"), None);
        assert_eq!(set.stopped_by("shading-kernel"), None);
        // Two broken files: both named, every check they need stopped.
        let both = broken.with(
            GlslFile::PhongFrag,
            GlslFile::PhongFrag
                .solution()
                .replace("normalize(", "normalise("),
        );
        let (set, _) = both.compile_partial(false).unwrap();
        let files: Vec<&str> = set.stopped.iter().map(|s| s.file.as_str()).collect();
        assert_eq!(files, ["phong.frag", "outline.vert"]);
        assert!(
            set.stopped[0]
                .error
                .starts_with("shaders/glsl/phong.frag:18:14: Unknown function"),
            "{}",
            set.stopped[0].error
        );
        // The solution stops nothing.
        assert!(GlslSources::solution()
            .compile_partial(true)
            .unwrap()
            .0
            .stopped
            .is_empty());
    }
}
