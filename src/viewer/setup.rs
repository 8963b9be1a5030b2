//! What the viewer is started with: its options ([`ViewerArgs`], [`Present`]), the shaders they
//! name, and everything read from them before the window opens ([`Setup`]).

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::glsl::GlslSources;
use crate::gpu::program::ShaderSet;
use crate::gpu::shaders::ShaderSources;
use crate::gpu::BackendChoice;
use crate::harness::es_render::NamedScene;
use crate::reference::mesh::Mesh;
use crate::reference::ramp::Ramp;
use crate::viewer::catalog::Catalog;
use crate::viewer::script::Script;

/// Options of `artrender view`.
#[derive(clap::Args, Debug, Clone)]
pub struct ViewerArgs {
    /// A model to list (and show the first of): a built-in name or an .obj path (repeatable).
    #[arg(long = "model")]
    pub models: Vec<String>,
    /// A folder whose .obj files are listed too.
    #[arg(long = "models", alias = "models-dir", value_name = "DIR")]
    pub models_dir: Option<PathBuf>,
    /// A folder of .wgsl files named as in `shaders export` (files it lacks stay built in),
    /// reloaded when they change (`--shaders` is the same option).
    #[arg(
        long = "shader",
        alias = "shaders",
        value_name = "DIR",
        conflicts_with = "glsl"
    )]
    pub shaders: Option<PathBuf>,
    /// A folder of the course's six GLSL files (as `verify --glsl` takes), reloaded when they
    /// change.
    #[arg(long, value_name = "DIR")]
    pub glsl: Option<PathBuf>,
    /// Diffuse ramp: standard, toon, coolwarm, or a PNG path (reloaded when it changes).
    #[arg(long, default_value = "toon")]
    pub diffuse_ramp: String,
    /// Specular ramp: standard, toon, none, or a PNG path (reloaded when it changes).
    #[arg(long, default_value = "toon")]
    pub specular_ramp: String,
    /// The scene: `handout` (the C++ course's app) or a WebGL2 term (spring-2022, fall-2022,
    /// ...): its app's camera, lights, material and outline, lit in world space.
    #[arg(long, value_name = "SCENE", default_value = "handout")]
    pub scene: String,
    /// A normal map (PNG) for Phong shading in a WebGL2 term's scene, read at the model's
    /// texture coordinates, as `render --normal-map` takes it.
    #[arg(long, value_name = "PNG")]
    pub normal_map: Option<PathBuf>,
    /// A surface texture (PNG), as `render --texture` takes it.
    #[arg(long, value_name = "PNG")]
    pub texture: Option<PathBuf>,
    /// Where the S key writes its screenshots (created if missing).
    #[arg(long, default_value = ".")]
    pub screenshot_dir: PathBuf,
    /// Drive the window from a script of events (see the README's "The viewer"); the real
    /// mouse and keyboard are ignored while it runs. Exit 0 at its `quit`, 1 when a step fails.
    #[arg(long)]
    pub script: Option<PathBuf>,
    /// GPU backend.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// How frames reach the window: the GPU presents them to a surface, or each is read back
    /// and copied into the window over X11 (for a GPU that cannot present to the display,
    /// such as a GPU server's Xvfb).
    #[arg(long, value_enum, default_value_t = Present::Surface)]
    pub present: Present,
}

/// How the viewer's frames reach its window (`--present`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Present {
    /// The GPU presents to the window's surface.
    #[default]
    Surface,
    /// Each frame is read back and put into the window with X11's PutImage.
    Copy,
}

/// The folder of shaders the viewer watches: `--shaders` or `--glsl`.
pub(crate) fn shader_dir(args: &ViewerArgs) -> Option<&Path> {
    args.shaders.as_deref().or(args.glsl.as_deref())
}

/// The shaders `args` name, read and checked (every file compiled with naga, no GPU): the
/// built-in WGSL, a `--shaders` folder, or the course's GLSL of a `--glsl` folder.
pub(crate) fn load_shaders(args: &ViewerArgs) -> Result<ShaderSet> {
    if let Some(dir) = &args.glsl {
        return Ok(ShaderSet::Glsl(GlslSources::from_dir(dir)?.compile()?));
    }
    let shaders = match &args.shaders {
        Some(dir) => ShaderSources::from_path(dir)?,
        None => ShaderSources::builtin(),
    };
    for module in [
        crate::gpu::shaders::Module::Unlit,
        crate::gpu::shaders::Module::Phong,
        crate::gpu::shaders::Module::Artsy,
        crate::gpu::shaders::Module::Outline,
    ] {
        shaders.module_source(module)?;
    }
    Ok(ShaderSet::Wgsl(shaders))
}

/// Everything read from the command line before the window opens.
#[derive(Debug)]
pub struct Setup {
    /// The options.
    pub args: ViewerArgs,
    /// Print the adapter and surface format.
    pub verbose: bool,
    /// The model list.
    pub catalog: Catalog,
    /// The first model, already loaded.
    pub first: Mesh,
    /// The diffuse ramp.
    pub diffuse: Ramp,
    /// The specular ramp.
    pub specular: Ramp,
    /// The shaders.
    pub shaders: ShaderSet,
    /// The script, if any.
    pub script: Option<Script>,
    /// The scene `--scene` names.
    pub scene: NamedScene,
    /// The images of `--normal-map` and `--texture`.
    pub maps: (Option<image::RgbaImage>, Option<image::RgbaImage>),
}
