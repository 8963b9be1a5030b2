//! The shaders a set of pipelines is built from: artrender's WGSL interface, or stages another
//! front end has already compiled to naga modules (the course's six GLSL files, which
//! [`crate::glsl`] turns into a [`Precompiled`] set). Each pipeline asks for its [`Program`]'s
//! two stages; everything else about the pipeline (layouts, vertex buffers, GL state) is the
//! same for both. The GPU side knows nothing of GLSL: the arrow runs from `glsl` to `gpu`.

use std::borrow::Cow;

use crate::error::{Error, Result};
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;

/// Where the shaders come from.
#[derive(Clone, Debug)]
pub enum ShaderSet {
    /// artrender's WGSL files (built in, or replaced with `--shader`).
    Wgsl(ShaderSources),
    /// Stages compiled by another front end (`--glsl`).
    Glsl(Precompiled),
}

/// One stage as a naga module (entry point `main`), and the label it goes by (the file it was
/// compiled from).
#[derive(Clone, Debug)]
pub struct StageModule {
    /// The file's name, the label of the device's module.
    pub label: String,
    /// The validated module.
    pub module: naga::Module,
}

/// A shader set compiled outside the GPU side, and what the harness must know of it.
#[derive(Clone, Debug)]
pub struct Precompiled {
    /// Each program's vertex and fragment stage.
    pub programs: Vec<(Program, StageModule, StageModule)>,
    /// The Phong and the artsy fragment stage, in that order, as shading kernels: their inputs
    /// and uniforms set from a storage buffer of cases (group 0, binding 0) at the pixel's
    /// index, the colour out as bit patterns to one `Rgba32Uint` target; the pair once for
    /// each value of what GLSL leaves undefined (`crate::glsl::translate::Undefined::ALL`).
    pub kernels: Vec<StageModule>,
    /// What the front end accepted with a warning, one `file:line:column: warning: ...` line
    /// each.
    pub warnings: Vec<String>,
    /// Files that did not compile, each replaced by a stand-in so the pipelines build, and the
    /// checks that need them (which must not run: they would see the stand-in).
    pub stopped: Vec<Stopped>,
    /// The files students write whose text is still the handout's starter (comments and
    /// whitespace aside), by name: the rubric's "modified in some way" is about the text.
    pub starters: Vec<String>,
    /// The name of the naming the files were read in (`course`, `course-2018`), so that what
    /// people read about them uses their names.
    pub dialect: &'static str,
}

/// A file that did not compile and the checks it stops.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stopped {
    /// The file's name.
    pub file: String,
    /// Its error, one line: `file:line:column: message`.
    pub error: String,
    /// The checks of `verify` that need it.
    pub checks: Vec<String>,
}

/// Creates the device's shader module from a naga module, inside an error scope so a driver's
/// refusal is an error, never a panic.
pub fn naga_shader_module(gpu: &Gpu, stage: &StageModule) -> Result<wgpu::ShaderModule> {
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let module = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&stage.label),
            source: wgpu::ShaderSource::Naga(Cow::Owned(stage.module.clone())),
        });
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(Error::Shader {
            location: stage.label.clone(),
            message: e.to_string(),
        }),
        None => Ok(module),
    }
}

impl From<ShaderSources> for ShaderSet {
    fn from(s: ShaderSources) -> ShaderSet {
        ShaderSet::Wgsl(s)
    }
}

/// A pipeline's pair of stages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Program {
    /// Stage 1: the surface vertex stage and a black fragment.
    Unlit,
    /// Blinn-Phong.
    Phong,
    /// Toon ramps.
    Artsy,
    /// Silhouette outlines.
    Outline,
    /// Blinn-Phong, also writing its colour and inputs as bit patterns to three targets.
    PhongCapture,
    /// The same for the artsy fragment stage.
    ArtsyCapture,
    /// The outline, its vertex stage also writing to a storage buffer (group 1, binding 0).
    OutlineCapture,
    /// The inflated outline of the WebGL2 course. Not in [`Program::ALL`], the programs of
    /// the C++ course's files, which have none; nor are the two below.
    Inflated,
    /// Phong in the WebGL2 course's scene: lit in world space by several lights.
    WorldPhong,
    /// Toon ramps in the WebGL2 course's scene.
    WorldArtsy,
    /// Phong with a normal map in the WebGL2 course's scene.
    NormalMapped,
}

/// Two compiled stages and their entry points.
#[derive(Debug)]
pub struct Stages {
    /// The vertex stage's module.
    pub vertex: wgpu::ShaderModule,
    /// Its entry point.
    pub vs: &'static str,
    /// The fragment stage's module.
    pub fragment: wgpu::ShaderModule,
    /// Its entry point.
    pub fs: &'static str,
}

impl Program {
    /// Every program of the C++ course's files.
    pub const ALL: [Program; 7] = [
        Program::Unlit,
        Program::Phong,
        Program::Artsy,
        Program::Outline,
        Program::PhongCapture,
        Program::ArtsyCapture,
        Program::OutlineCapture,
    ];
}

impl ShaderSet {
    /// Whether the outline capture observes the vertex stage's silhouette decision itself
    /// (artrender's interface writes it); the course's `outline.vert` exposes only
    /// `gl_Position`, from which the harness tells which way the vertex went.
    pub fn outline_writes_decisions(&self) -> bool {
        matches!(self, ShaderSet::Wgsl(_))
    }

    /// What the front end accepted with a warning, one `file:line:column: warning: ...` line
    /// each (only the course's GLSL has any).
    pub fn warnings(&self) -> Vec<String> {
        match self {
            ShaderSet::Wgsl(_) => Vec::new(),
            ShaderSet::Glsl(s) => s.warnings.clone(),
        }
    }

    /// The file that stops `check` (a check of `verify`), where one does: the checks that need
    /// only the other files still run.
    pub fn stopped_by(&self, check: &str) -> Option<&Stopped> {
        match self {
            ShaderSet::Wgsl(_) => None,
            ShaderSet::Glsl(s) => s
                .stopped
                .iter()
                .find(|f| f.checks.iter().any(|c| c == check)),
        }
    }

    /// Compiles the two stages of `program`.
    pub fn stages(&self, gpu: &Gpu, program: Program) -> Result<Stages> {
        match self {
            ShaderSet::Wgsl(sources) => {
                let (module, vs, fs) = match program {
                    Program::Unlit => (Module::Unlit, "vs_surface", "fs_unlit"),
                    Program::Phong => (Module::Phong, "vs_surface", "fs_phong"),
                    Program::Artsy => (Module::Artsy, "vs_surface", "fs_artsy"),
                    Program::Outline => (Module::Outline, "vs_outline", "fs_outline"),
                    Program::Inflated => (Module::Outline, "vs_inflated", "fs_outline"),
                    Program::WorldPhong => (Module::World, "vs_world", "fs_world_phong"),
                    Program::WorldArtsy => (Module::World, "vs_world", "fs_world_artsy"),
                    Program::NormalMapped => {
                        (Module::NormalMapped, "vs_normal_mapped", "fs_normal_mapped")
                    }
                    Program::PhongCapture => (Module::Capture, "vs_surface", "fs_phong_capture"),
                    Program::ArtsyCapture => (Module::Capture, "vs_surface", "fs_artsy_capture"),
                    Program::OutlineCapture => {
                        (Module::OutlineCapture, "vs_outline_capture", "fs_outline")
                    }
                };
                let m = compile(gpu, sources, module)?;
                Ok(Stages {
                    vertex: m.clone(),
                    vs,
                    fragment: m,
                    fs,
                })
            }
            ShaderSet::Glsl(set) => {
                let (_, v, f) = set
                    .programs
                    .iter()
                    .find(|(p, _, _)| *p == program)
                    .ok_or_else(|| Error::Shader {
                        location: format!("{program:?}"),
                        message: "not among the precompiled programs".into(),
                    })?;
                Ok(Stages {
                    vertex: naga_shader_module(gpu, v)?,
                    vs: "main",
                    fragment: naga_shader_module(gpu, f)?,
                    fs: "main",
                })
            }
        }
    }
}

/// Compiles one module of `sources`: checked by naga first (errors name the user's file and
/// line), then created on the device inside an error scope (a driver's own refusal is reported
/// too, never a panic).
pub fn compile(gpu: &Gpu, sources: &ShaderSources, module: Module) -> Result<wgpu::ShaderModule> {
    let text = sources.module_source(module)?;
    let label = format!("{module:?}");
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let shader = gpu
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(&label),
            source: wgpu::ShaderSource::Wgsl(text.into()),
        });
    match pollster::block_on(scope.pop()) {
        Some(e) => Err(Error::Shader {
            location: format!("{label} module"),
            message: e.to_string(),
        }),
        None => Ok(shader),
    }
}
