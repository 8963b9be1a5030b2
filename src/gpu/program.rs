//! The shaders a set of pipelines is built from: artrender's WGSL interface, or the course's
//! six GLSL files. Each pipeline asks for its [`Program`]'s two stages; everything else about
//! the pipeline (layouts, vertex buffers, GL state) is the same for both.

use crate::error::Result;
use crate::glsl::compile::shader_module;
use crate::glsl::{program_files, GlslSources};
use crate::gpu::render::compile;
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;

/// Where the shaders come from.
#[derive(Clone, Debug)]
pub enum ShaderSet {
    /// artrender's WGSL files (built in, or replaced with `--shader`).
    Wgsl(ShaderSources),
    /// The course's GLSL files (`--glsl`).
    Glsl(GlslSources),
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
    /// Every program.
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
            ShaderSet::Glsl(s) => s.warnings().iter().map(ToString::to_string).collect(),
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
            ShaderSet::Glsl(sources) => {
                let ((vert, _), (frag, _)) = program_files(program);
                let (v, f) = sources.compile_program(program)?;
                Ok(Stages {
                    vertex: shader_module(gpu, vert.file_name(), v)?,
                    vs: "main",
                    fragment: shader_module(gpu, frag.file_name(), f)?,
                    fs: "main",
                })
            }
        }
    }
}
