//! The WGSL sources and how they are put together into modules.
//!
//! WGSL has no include mechanism, so each pipeline's module is the concatenation of a fixed
//! list of files: the pure-function files (`blinn_phong.wgsl`, `ramp.wgsl`,
//! `silhouette.wgsl`), the structs in `common.wgsl`, and the entry-point file. The render
//! pipelines and the test kernels concatenate the very same function files, so what the
//! harness checks is what the renderer runs.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// One WGSL file of the shader interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ShaderFile {
    /// Uniform structs `Frame` and `Shading`.
    Common,
    /// `lighting_terms`, `specular_intensity`, `blinn_phong`.
    BlinnPhong,
    /// `diffuse_ramp_coord`, `specular_ramp_coord`, `sample_ramp`, `artsy`.
    Ramp,
    /// `is_silhouette`, `outline_displace`, `eye_normal`, `outline_vertex`.
    Silhouette,
    /// The inflated outline: `view_position`, `view_normal`, `inflate_direction`,
    /// `inflated_clip`.
    Inflate,
    /// The mesh vertex stage `vs_surface` and the bindings of the surface pipelines.
    Surface,
    /// `fs_unlit`: stage 1, solid black.
    Unlit,
    /// `fs_phong`.
    Phong,
    /// `fs_artsy` and the ramp bindings.
    Artsy,
    /// `outline_stage`, `vs_outline`, `vs_inflated`, `fs_outline`.
    Outline,
    /// Test entry points `fs_phong_capture`, `fs_artsy_capture`.
    Capture,
    /// Test entry point `vs_outline_capture`.
    OutlineCapture,
    /// Shading cases made on the GPU from a key and an index (`shading_case_at`).
    Counter,
    /// Test kernels `k_shading`, `k_shading_counter`, `k_counter_cases`, `k_outline`.
    Kernels,
    /// The WebGL2 course's lighting: `light_vector`, `eye_vector`, `specular_base`,
    /// `diffuse_intensity`, `light_share`, `illumination`, `toon_illumination`,
    /// `fragment_colour`.
    Lights,
    /// Test kernel `k_lights`.
    LightsKernel,
    /// The WebGL2 course's scene: `world_vertex`, `vs_world`, `fs_world_phong`,
    /// `fs_world_artsy`.
    World,
    /// Normal mapping: `world_position`, `world_normal`, `world_tangent`, `gram_schmidt`,
    /// `tbn`, `to_tangent`, `clip_position`, `mapped_normal`, `normal_mapped_colour`.
    NormalMap,
    /// The normal-mapped surface: `vs_normal_mapped`, `fs_normal_mapped`.
    NormalMapped,
    /// Test kernels `k_tangent`, `k_normal_mapped`.
    NormalMapKernel,
}

impl ShaderFile {
    /// Every file, in concatenation order.
    pub const ALL: [ShaderFile; 20] = [
        ShaderFile::Common,
        ShaderFile::BlinnPhong,
        ShaderFile::Ramp,
        ShaderFile::Silhouette,
        ShaderFile::Inflate,
        ShaderFile::Surface,
        ShaderFile::Unlit,
        ShaderFile::Phong,
        ShaderFile::Artsy,
        ShaderFile::Outline,
        ShaderFile::Capture,
        ShaderFile::OutlineCapture,
        ShaderFile::Counter,
        ShaderFile::Kernels,
        ShaderFile::Lights,
        ShaderFile::LightsKernel,
        ShaderFile::World,
        ShaderFile::NormalMap,
        ShaderFile::NormalMapped,
        ShaderFile::NormalMapKernel,
    ];

    /// The file name under `shaders/`.
    pub fn file_name(self) -> &'static str {
        match self {
            ShaderFile::Common => "common.wgsl",
            ShaderFile::BlinnPhong => "blinn_phong.wgsl",
            ShaderFile::Ramp => "ramp.wgsl",
            ShaderFile::Silhouette => "silhouette.wgsl",
            ShaderFile::Inflate => "inflate.wgsl",
            ShaderFile::Surface => "surface.wgsl",
            ShaderFile::Unlit => "unlit.wgsl",
            ShaderFile::Phong => "phong.wgsl",
            ShaderFile::Artsy => "artsy.wgsl",
            ShaderFile::Outline => "outline.wgsl",
            ShaderFile::Capture => "capture.wgsl",
            ShaderFile::OutlineCapture => "outline_capture.wgsl",
            ShaderFile::Counter => "counter.wgsl",
            ShaderFile::Kernels => "kernels.wgsl",
            ShaderFile::Lights => "lights.wgsl",
            ShaderFile::LightsKernel => "lights_kernel.wgsl",
            ShaderFile::World => "world.wgsl",
            ShaderFile::NormalMap => "normal_map.wgsl",
            ShaderFile::NormalMapped => "normal_mapped.wgsl",
            ShaderFile::NormalMapKernel => "normal_map_kernel.wgsl",
        }
    }

    /// The built-in source of this file.
    pub fn builtin(self) -> &'static str {
        match self {
            ShaderFile::Common => include_str!("../../shaders/common.wgsl"),
            ShaderFile::BlinnPhong => include_str!("../../shaders/blinn_phong.wgsl"),
            ShaderFile::Ramp => include_str!("../../shaders/ramp.wgsl"),
            ShaderFile::Silhouette => include_str!("../../shaders/silhouette.wgsl"),
            ShaderFile::Inflate => include_str!("../../shaders/inflate.wgsl"),
            ShaderFile::Surface => include_str!("../../shaders/surface.wgsl"),
            ShaderFile::Unlit => include_str!("../../shaders/unlit.wgsl"),
            ShaderFile::Phong => include_str!("../../shaders/phong.wgsl"),
            ShaderFile::Artsy => include_str!("../../shaders/artsy.wgsl"),
            ShaderFile::Outline => include_str!("../../shaders/outline.wgsl"),
            ShaderFile::Capture => include_str!("../../shaders/capture.wgsl"),
            ShaderFile::OutlineCapture => include_str!("../../shaders/outline_capture.wgsl"),
            ShaderFile::Counter => include_str!("../../shaders/counter.wgsl"),
            ShaderFile::Kernels => include_str!("../../shaders/kernels.wgsl"),
            ShaderFile::Lights => include_str!("../../shaders/lights.wgsl"),
            ShaderFile::LightsKernel => include_str!("../../shaders/lights_kernel.wgsl"),
            ShaderFile::World => include_str!("../../shaders/world.wgsl"),
            ShaderFile::NormalMap => include_str!("../../shaders/normal_map.wgsl"),
            ShaderFile::NormalMapped => include_str!("../../shaders/normal_mapped.wgsl"),
            ShaderFile::NormalMapKernel => include_str!("../../shaders/normal_map_kernel.wgsl"),
        }
    }
}

/// The pipelines' modules, each a list of files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Module {
    /// Stage 1.
    Unlit,
    /// Blinn-Phong.
    Phong,
    /// Toon ramps.
    Artsy,
    /// Silhouette outlines.
    Outline,
    /// The fragment stages with their inputs captured (tests).
    Capture,
    /// The outline vertex stage with its decisions captured (tests).
    OutlineCapture,
    /// The compute kernels (tests).
    Kernels,
    /// The WebGL2 course's lighting as a compute kernel (tests).
    LightsKernel,
    /// The WebGL2 course's scene: its surface lit in world space.
    World,
    /// The WebGL2 course's scene: its surface normal-mapped.
    NormalMapped,
    /// Normal mapping's vertex maths as a compute kernel (tests).
    NormalMapKernel,
}

impl Module {
    /// Every module.
    pub const ALL: [Module; 11] = [
        Module::Unlit,
        Module::Phong,
        Module::Artsy,
        Module::Outline,
        Module::Capture,
        Module::OutlineCapture,
        Module::Kernels,
        Module::LightsKernel,
        Module::World,
        Module::NormalMapped,
        Module::NormalMapKernel,
    ];

    /// The files this module is made of, in order.
    pub fn files(self) -> &'static [ShaderFile] {
        use ShaderFile::*;
        match self {
            Module::Unlit => &[Common, Surface, Unlit],
            Module::Phong => &[Common, BlinnPhong, Surface, Phong],
            Module::Artsy => &[Common, BlinnPhong, Ramp, Surface, Artsy],
            Module::Outline => &[Common, Silhouette, Inflate, Outline],
            Module::Capture => &[Common, BlinnPhong, Ramp, Surface, Phong, Artsy, Capture],
            Module::OutlineCapture => &[Common, Silhouette, Inflate, Outline, OutlineCapture],
            Module::Kernels => &[Common, BlinnPhong, Ramp, Silhouette, Counter, Kernels],
            Module::LightsKernel => &[Common, BlinnPhong, Ramp, Lights, LightsKernel],
            Module::World => &[Common, BlinnPhong, Ramp, Lights, World],
            Module::NormalMapped => &[Common, BlinnPhong, Ramp, Lights, NormalMap, NormalMapped],
            Module::NormalMapKernel => {
                &[Common, BlinnPhong, Ramp, Lights, NormalMap, NormalMapKernel]
            }
        }
    }
}

impl Module {
    /// The entry points a shader set must define for this module.
    pub fn entry_points(self) -> &'static [&'static str] {
        match self {
            Module::Unlit => &["vs_surface", "fs_unlit"],
            Module::Phong => &["vs_surface", "fs_phong"],
            Module::Artsy => &["vs_surface", "fs_artsy"],
            Module::Outline => &["vs_outline", "vs_inflated", "fs_outline"],
            Module::Capture => &["vs_surface", "fs_phong_capture", "fs_artsy_capture"],
            Module::OutlineCapture => &["vs_outline_capture", "fs_outline"],
            Module::Kernels => &[
                "k_shading",
                "k_shading_counter",
                "k_counter_cases",
                "k_outline",
            ],
            Module::LightsKernel => &["k_lights"],
            Module::World => &["vs_world", "fs_world_phong", "fs_world_artsy"],
            Module::NormalMapped => &["vs_normal_mapped", "fs_normal_mapped"],
            Module::NormalMapKernel => &["k_tangent", "k_normal_mapped"],
        }
    }
}

/// naga names a called function by its arena index ("Call to [2] is invalid"); put the
/// function's name in, so a wrong signature is named in the error.
fn name_calls(message: &str, module: &naga::Module) -> String {
    let mut out = String::new();
    let mut rest = message;
    while let Some(at) = rest.find("Call to [") {
        let (before, after) = rest.split_at(at + "Call to [".len());
        out.push_str(&before[..before.len() - 1]);
        let digits: String = after.chars().take_while(char::is_ascii_digit).collect();
        let name = digits
            .parse::<usize>()
            .ok()
            .and_then(|i| module.functions.iter().nth(i))
            .and_then(|(_, f)| f.name.clone());
        match (name, after[digits.len()..].strip_prefix(']')) {
            (Some(name), Some(tail)) => {
                out.push_str(&format!("`{name}`"));
                rest = tail;
            }
            _ => {
                out.push('[');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// An error and its chain of sources, one line: `error: source: source`.
pub(crate) fn error_chain(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        message.push_str(&format!(": {s}"));
        source = s.source();
    }
    message
}

/// Writes `(name, text)` files into `dir` (created if missing), overwriting what is there;
/// returns their paths.
pub(crate) fn write_files<const N: usize>(
    dir: &Path,
    files: [(&str, String); N],
) -> Result<Vec<PathBuf>> {
    crate::files::export_files(dir, &files, true)
}

/// The error for a folder given as WGSL shaders that holds none: it names the folder, and
/// where it holds the course's GLSL files, the option that takes those.
fn no_interface_files(dir: &Path, files: &[PathBuf]) -> Error {
    let glsl: Vec<String> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "vert" || x == "frag"))
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let message = if glsl.is_empty() {
        format!(
            "no .wgsl file of the shader interface in this folder (expected one or more of {})",
            ShaderFile::ALL.map(|f| f.file_name()).join(", ")
        )
    } else {
        format!(
            "no .wgsl file in this folder, but GLSL files ({}): the course's GLSL files are given with --glsl, not --shader",
            glsl.join(", ")
        )
    };
    Error::Shader {
        location: dir.display().to_string(),
        message,
    }
}

/// One file's text and where it came from.
#[derive(Clone, Debug)]
struct Source {
    file: ShaderFile,
    text: String,
    origin: Option<PathBuf>,
}

/// A full set of shader sources: the built-in ones, with any file replaced.
#[derive(Clone, Debug, Default)]
pub struct ShaderSources {
    overrides: Vec<Source>,
    /// Files of the user's folder that are not part of the interface (no `.wgsl` ending).
    ignored: Vec<PathBuf>,
}

impl ShaderSources {
    /// The built-in shaders.
    pub fn builtin() -> Self {
        ShaderSources::default()
    }

    /// The built-in shaders with the files at `path` in place of theirs: a folder of `.wgsl`
    /// files named as in `shaders/` (files it lacks stay built in), or one such file. A `.wgsl`
    /// file of another name is an error, so a misnamed file is never silently ignored, and so
    /// is a folder without any `.wgsl` file (the built-in shaders would pass in its name); its
    /// other files are kept in [`ShaderSources::ignored`].
    pub fn from_path(path: &Path) -> Result<Self> {
        let read = |p: &Path| {
            std::fs::read_to_string(p).map_err(|source| Error::Read {
                path: p.to_path_buf(),
                source,
            })
        };
        let by_name = |p: &Path| {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            ShaderFile::ALL
                .into_iter()
                .find(|f| f.file_name() == name)
                .ok_or_else(|| Error::Shader {
                    location: p.display().to_string(),
                    message: format!(
                        "not a file of the shader interface (expected one of {})",
                        ShaderFile::ALL.map(|f| f.file_name()).join(", ")
                    ),
                })
        };
        let mut sources = ShaderSources::builtin();
        let meta = std::fs::metadata(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let files: Vec<PathBuf> = if meta.is_dir() {
            let entries = std::fs::read_dir(path).map_err(|source| Error::Read {
                path: path.to_path_buf(),
                source,
            })?;
            let (mut files, mut ignored): (Vec<PathBuf>, Vec<PathBuf>) = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file())
                .partition(|p| p.extension().is_some_and(|x| x == "wgsl"));
            files.sort();
            ignored.sort();
            if files.is_empty() {
                return Err(no_interface_files(path, &ignored));
            }
            sources.ignored = ignored;
            files
        } else {
            vec![path.to_path_buf()]
        };
        for f in files {
            let file = by_name(&f)?;
            let text = read(&f)?;
            sources.overrides.retain(|s| s.file != file);
            sources.overrides.push(Source {
                file,
                text,
                origin: Some(f),
            });
        }
        Ok(sources)
    }

    /// The files of the user's folder that were not read: they do not end in `.wgsl`.
    pub fn ignored(&self) -> &[PathBuf] {
        &self.ignored
    }

    /// The files that came from the user (interface file, path), in interface order.
    pub fn user_files(&self) -> Vec<(ShaderFile, PathBuf)> {
        let mut files: Vec<_> = self
            .overrides
            .iter()
            .filter_map(|s| s.origin.clone().map(|p| (s.file, p)))
            .collect();
        files.sort();
        files
    }

    /// These sources with `file` replaced by `source` (a shader variant under test).
    pub fn with(mut self, file: ShaderFile, source: impl Into<String>) -> Self {
        self.overrides.retain(|s| s.file != file);
        self.overrides.push(Source {
            file,
            text: source.into(),
            origin: None,
        });
        self
    }

    /// The current source of one file.
    pub fn source(&self, file: ShaderFile) -> Cow<'_, str> {
        match self.overrides.iter().find(|s| s.file == file) {
            Some(s) => Cow::Borrowed(&s.text),
            None => Cow::Borrowed(file.builtin()),
        }
    }

    /// Where a file came from, for messages: the user's path, or `shaders/NAME` (built in or
    /// replaced in code).
    pub fn origin(&self, file: ShaderFile) -> String {
        match self
            .overrides
            .iter()
            .find(|s| s.file == file)
            .and_then(|s| s.origin.as_ref())
        {
            Some(p) => p.display().to_string(),
            None => format!("shaders/{}", file.file_name()),
        }
    }

    /// Writes every file of the current set into `dir`, in exactly the form
    /// [`ShaderSources::from_path`] takes.
    pub fn export(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        write_files(
            dir,
            ShaderFile::ALL.map(|f| (f.file_name(), self.source(f).into_owned())),
        )
    }

    /// The WGSL text of a module made of `files`.
    pub fn compose(&self, files: &[ShaderFile]) -> String {
        self.compose_mapped(files).0
    }

    /// The WGSL text of `files` and, for each, the composed line its first line lands on.
    fn compose_mapped(&self, files: &[ShaderFile]) -> (String, Vec<(ShaderFile, u32)>) {
        let mut out = String::new();
        let mut starts = Vec::new();
        let mut line = 1;
        for file in files {
            out.push_str(&format!("// ---- {} ----\n", file.file_name()));
            line += 1;
            starts.push((*file, line));
            let text = self.source(*file);
            out.push_str(&text);
            out.push('\n');
            line += text.matches('\n').count() as u32 + 1;
        }
        (out, starts)
    }

    /// `file:line:column` in the file a composed line came from.
    fn locate(&self, starts: &[(ShaderFile, u32)], line: u32, column: u32) -> String {
        match starts.iter().rev().find(|(_, start)| *start <= line) {
            Some((file, start)) => {
                format!("{}:{}:{}", self.origin(*file), line - start + 1, column)
            }
            None => format!("line {line}"),
        }
    }

    /// The checked WGSL of one module: parsed and validated by naga (the compiler wgpu uses),
    /// with every entry point the interface needs. Errors point into the file they come from.
    pub fn module_source(&self, module: Module) -> Result<String> {
        let (text, starts) = self.compose_mapped(module.files());
        let parsed = naga::front::wgsl::parse_str(&text).map_err(|e| {
            let location = match e.location(&text) {
                Some(l) => self.locate(&starts, l.line_number, l.line_position),
                None => format!("{module:?} module"),
            };
            let labels: Vec<String> = e
                .labels()
                .map(|(_, l)| l.to_string())
                .filter(|l| !l.is_empty())
                .collect();
            let detail = if labels.is_empty() {
                String::new()
            } else {
                format!(" ({})", labels.join("; "))
            };
            Error::Shader {
                location,
                message: format!("{}{detail}", e.message()),
            }
        })?;
        let mut validator = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        );
        validator.validate(&parsed).map_err(|e| {
            let location = match e.location(&text) {
                Some(l) => self.locate(&starts, l.line_number, l.line_position),
                None => format!("{module:?} module"),
            };
            Error::Shader {
                location,
                message: name_calls(&error_chain(e.as_inner()), &parsed),
            }
        })?;
        for entry in module.entry_points() {
            if !parsed.entry_points.iter().any(|e| e.name == *entry) {
                let owner = module.files().last().copied().unwrap_or(ShaderFile::Common);
                return Err(Error::Shader {
                    location: self.origin(owner),
                    message: format!("missing entry point `{entry}`"),
                });
            }
        }
        Ok(text)
    }
}
