//! The `artrender` command line.
//!
//! Exit codes: 0 success; 1 a verification ran and found a mismatch; 2 a usage, input or
//! environment error (bad option, unreadable or malformed file, no GPU adapter).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use artrender::assets::maps::{load_map, MapRole};
use artrender::assets::ramps::{resolve_ramp, RampRole};
use artrender::assets::resolve_model;
use artrender::error::{Error, Result};
use artrender::files::{check_png_name, check_writable, ensure_dir, export_files, save_png};
use artrender::glsl::dialect::Dialect;
use artrender::glsl::GlslSources;
use artrender::gpu::program::ShaderSet;
use artrender::gpu::render::{
    normal_map_refusal, FrameRequest, OutlineStyle, Renderer, Style, NO_TEXTURE_COORDINATES,
};
use artrender::gpu::shaders::ShaderSources;
use artrender::gpu::{BackendChoice, Gpu};
use artrender::harness::es_render::NamedScene;
use artrender::reference::ramp::Ramp;
use artrender::reference::scene::Scene;
use artrender::stages::{render_stage, STAGES};

#[derive(Parser, Debug)]
#[command(
    name = "artrender",
    version,
    about = "Art Render on wgpu: Blinn-Phong, toon ramps and silhouette outlines, verified against a scalar reference"
)]
struct Cli {
    /// Print the adapter and driver used.
    #[arg(short, long, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render one frame of a model to a PNG file.
    Render(RenderArgs),
    /// Write the handout's five reference stages of the sphere into a folder.
    Stages(StagesArgs),
    /// Classify a model's edges on the GPU (compute kernel and the real outline vertex stage)
    /// and in the reference for one view, and report the counts; exit 1 on a mismatch.
    Edges(EdgesArgs),
    /// Run the whole verification suite against the built-in shaders or yours (`--shader`), and
    /// write a report; exit 1 when a check fails.
    Verify(VerifyArgs),
    /// Work with shader sets.
    #[command(subcommand)]
    Shaders(ShadersCommand),
    /// Open the interactive viewer: the course app's window, with a trackball camera,
    /// screenshots and hot reload of shader and ramp files.
    View(artrender::viewer::ViewerArgs),
    /// Grade a class: every submission of a folder verified in a child process of its own,
    /// scored by the course's rubric, and reported in one table (exit 0 once it ran).
    Grade(artrender::grade::GradeArgs),
}

#[derive(Subcommand, Debug)]
enum ShadersCommand {
    /// Write the built-in shaders into a folder, in exactly the form `verify --shader` takes
    /// (or, with `--glsl`, artrender's solution of the course's six GLSL files, in the form
    /// `verify --glsl` takes).
    Export {
        /// The folder (created if missing).
        dir: PathBuf,
        /// Write the course's GLSL files instead of the WGSL interface.
        #[arg(long)]
        glsl: bool,
        /// With `--glsl`: the naming to write them in (course, course-2018).
        #[arg(
            long,
            requires = "glsl",
            default_value = "course",
            conflicts_with = "course"
        )]
        dialect: String,
        /// With `--glsl`: a WebGL2 term's (spring-2022, fall-2022, ...) Phong and toon fragment
        /// shaders, in the term's names, instead of the C++ course's six files.
        #[arg(long, value_name = "TERM", requires = "glsl")]
        course: Option<String>,
        /// Overwrite files that differ from what would be written (your edits are lost).
        #[arg(long)]
        force: bool,
    },
}

#[derive(Args, Debug)]
struct VerifyArgs {
    /// Scale of the run: proptest cases per property (shading batches, fragment frames; edge
    /// views are 10 × N).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    cases: u32,
    /// Seed of every property: the same seed reproduces the same run (default: drawn afresh and
    /// printed). At most 2^53 - 1, so that the seed in summary.json survives any JSON reader.
    #[arg(long, value_parser = clap::value_parser!(u64).range(0..=MAX_SEED))]
    seed: Option<u64>,
    /// A model, built-in or a path (repeatable; default: sphere, cube and torus for the camera
    /// properties, every built-in model for whole frames).
    #[arg(long = "model")]
    models: Vec<String>,
    #[command(flatten)]
    shaders: ShaderArgs,
    /// The most seconds the GPU may take for one step of work (one draw of a check) before
    /// the run stops, naming the files that ran (a shader whose loop runs too long).
    #[arg(long, value_name = "SECS", default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..=86_400))]
    timeout: u64,
    /// Report folder (default: `artrender/report` in the user's cache folder,
    /// `$XDG_CACHE_HOME` or `~/.cache`, so nothing is written into the folder you run in).
    #[arg(long)]
    report: Option<PathBuf>,
    /// Print the summary as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    gpu: GpuArgs,
}

#[derive(Args, Debug)]
struct EdgesArgs {
    /// A built-in model or a path to an .obj file.
    #[arg(long, default_value = "sphere")]
    model: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    shaders: ShaderArgs,
    #[command(flatten)]
    gpu: GpuArgs,
}

#[derive(Args, Debug)]
struct ShaderArgs {
    /// Shaders: a folder of .wgsl files named as in `shaders export`, or one file; files it
    /// lacks stay built in (`--shaders` is the same option).
    #[arg(long, alias = "shaders", value_name = "PATH", conflicts_with = "glsl")]
    shader: Option<PathBuf>,
    /// The course's own GLSL shaders: a folder holding phong.vert, phong.frag, artsy.vert,
    /// artsy.frag, outline.vert and outline.frag, in the course's dialect, or a folder above
    /// it (the one folder below that holds the six is read, as `grade` finds them).
    #[arg(long, value_name = "DIR")]
    glsl: Option<PathBuf>,
    /// With `--glsl`: read the files in this naming (course, course-2018) instead of the one
    /// their declarations name.
    #[arg(long, requires = "glsl", conflicts_with = "course")]
    dialect: Option<String>,
    /// With `--glsl`: read the files as this term's (course, course-2018, spring-2022, ...)
    /// instead of the one their files and declarations show.
    #[arg(long, value_name = "TERM", requires = "glsl")]
    course: Option<String>,
    /// With `--glsl`: a construct accepted with a warning (deprecated or unportable) is an
    /// error instead (exit 2).
    #[arg(long, requires = "glsl")]
    strict: bool,
}

impl ShaderArgs {
    /// The shader set these arguments name, read and checked with naga (no GPU), and a
    /// description of where it came from.
    fn load(&self) -> Result<(ShaderSet, String)> {
        self.load_for(false)
    }

    /// [`ShaderArgs::load`]; with `partial` (verify), a GLSL file that does not compile stops
    /// only the checks that need it: its error is printed, and the set records what it stops.
    fn load_for(&self, partial: bool) -> Result<(ShaderSet, String)> {
        if let Some(given) = &self.glsl {
            use artrender::glsl::terms;
            let course = self
                .course
                .as_deref()
                .map(terms::by_name)
                .transpose()
                .map_err(Error::Usage)?;
            // A term of the WebGL2 course, chosen or shown by the files: said, not misread.
            match course {
                Some(t) if !t.verified => {
                    return Err(Error::Usage(terms::not_verified(t, "chosen with --course")))
                }
                Some(_) => {}
                None => {
                    if let Some((dir, t, why)) = terms::find_webgl(given) {
                        return Err(Error::Shader {
                            location: dir.display().to_string(),
                            message: terms::not_verified(t, &why),
                        });
                    }
                }
            }
            // The folder given, or the one below it that holds the six files.
            let dir = &artrender::glsl::find::locate(given)?;
            if dir != given {
                eprintln!(
                    "artrender: note: the six files were found in {}",
                    dir.display()
                );
            }
            let named = self.dialect.as_deref().or(course.and_then(|t| t.dialect));
            let dialect = named.map(Dialect::by_name).transpose();
            let glsl = GlslSources::from_dir_in(dir, dialect.map_err(Error::Usage)?)?;

            // Under --strict the first error or warning stops the run, as before any GPU work.
            let (set, warnings) = if partial && !self.strict {
                let (set, warnings) = glsl.compile_partial(self.strict)?;
                // Where nothing could run, the first error is the whole answer, as before any
                // GPU work.
                let all = artrender::checks::CASE_SCALES.iter().all(|(check, _, _)| {
                    set.stopped
                        .iter()
                        .any(|s| s.checks.iter().any(|c| c == check))
                });
                if let (true, Some((last, rest))) = (all, set.stopped.split_last()) {
                    // Every file that does not compile, one line each, so that one run says
                    // all there is to mend.
                    for s in rest {
                        eprintln!("artrender: {}", s.error);
                    }
                    return Err(Error::Usage(last.error.clone()));
                }
                (set, warnings)
            } else {
                glsl.compile_with(self.strict)?
            };
            for warning in warnings {
                eprintln!("{warning}");
            }
            // Which term the files were read as, and why, once they compile.
            if partial {
                let chosen = match (&self.dialect, &self.course) {
                    (Some(_), _) => Some("--dialect"),
                    (_, Some(_)) => Some("--course"),
                    _ => None,
                };
                eprintln!("course: {}", glsl.term_line(chosen));
            }

            let origin = format!("GLSL {} ({} naming)", dir.display(), set.dialect);
            return Ok((ShaderSet::Glsl(set), origin));
        }
        let (sources, origin) = match &self.shader {
            Some(p) => (ShaderSources::from_path(p)?, p.display().to_string()),
            None => (ShaderSources::builtin(), "built-in".to_string()),
        };
        if let (Some(dir), false) = (&self.shader, sources.ignored().is_empty()) {
            let names: Vec<String> = sources
                .ignored()
                .iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect();
            eprintln!(
                "artrender: note: {}: not read, not .wgsl files: {}",
                dir.display(),
                names.join(", ")
            );
        }
        for module in artrender::gpu::shaders::Module::ALL {
            sources.module_source(module)?;
        }
        Ok((ShaderSet::Wgsl(sources), origin))
    }
}

#[derive(Args, Debug)]
struct GpuArgs {
    /// GPU backend.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    backend: BackendChoice,
}

#[derive(Args, Debug)]
struct ViewArgs {
    /// Image width in pixels.
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=8192))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 768, value_parser = clap::value_parser!(u32).range(1..=8192))]
    height: u32,
    /// Orbit the camera about the model: degrees to the right.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = finite)]
    yaw: f32,
    /// Orbit the camera about the model: degrees upward (clamped to ±89).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = finite)]
    pitch: f32,
}

#[derive(Args, Debug)]
struct RenderArgs {
    /// A built-in model (sphere, cube, torus, blob) or a path to an .obj file.
    #[arg(long, default_value = "sphere")]
    model: String,
    /// Surface shading.
    #[arg(long, value_enum, default_value_t = Style::Phong)]
    shading: Style,
    /// Draw silhouette outlines: `--outline edges` the Card & Mitchell edge mesh (the C++
    /// course's and Spring 2022's), `--outline inflated` the mesh inflated in view space behind
    /// a stencil (the WebGL2 course's from Fall 2022), `--outline` alone the scene's own.
    #[arg(long, value_enum, value_name = "STYLE", num_args = 0..=1)]
    outline: Option<Option<OutlineStyle>>,
    /// Diffuse ramp for artsy shading: standard, toon, coolwarm, or a PNG path [default: toon].
    #[arg(long)]
    diffuse_ramp: Option<String>,
    /// Specular ramp for artsy shading: standard, toon, none, or a PNG path [default: toon].
    #[arg(long)]
    specular_ramp: Option<String>,
    /// A normal map (PNG) for Phong in a WebGL2 term's scene: each texel t the tangent-space
    /// normal 2t − 1, read at the model's texture coordinates.
    #[arg(long, value_name = "PNG")]
    normal_map: Option<PathBuf>,
    /// A surface texture (PNG) the colour is multiplied by, as `--normal-map` is read.
    #[arg(long, value_name = "PNG")]
    texture: Option<PathBuf>,
    /// Outline thickness: object-space units for the edge mesh, view-space units for the
    /// inflated outline [default: 0.01, or the term's with --scene].
    #[arg(long, allow_negative_numbers = true, value_parser = non_negative)]
    thickness: Option<f32>,
    /// The scene: `handout` (the C++ course's app: one light in eye space) or a WebGL2 term
    /// (spring-2022, fall-2022, ...): its app's camera, lights, material and outline
    /// thickness, lit in world space.
    #[arg(long, value_name = "SCENE", default_value = "handout")]
    scene: String,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    shaders: ShaderArgs,
    #[command(flatten)]
    gpu: GpuArgs,
    /// Output PNG file (its name must end in .png).
    #[arg(short, long)]
    output: PathBuf,
}

/// The largest seed `verify` takes or draws: 2^53 - 1, the largest integer every JSON reader
/// (JavaScript's numbers, jq) holds exactly.
const MAX_SEED: u64 = (1 << 53) - 1;

/// A number option's value: any finite number (`nan` and `inf` are refused).
fn finite(text: &str) -> std::result::Result<f32, String> {
    let value: f32 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(format!("must be a finite number, not {text}"))
    }
}

/// A number option's value that must be finite and at least 0.
fn non_negative(text: &str) -> std::result::Result<f32, String> {
    let value = finite(text)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(format!("must be a number ≥ 0, not {text}"))
    }
}

#[derive(Args, Debug)]
struct StagesArgs {
    /// Output folder (created if missing).
    #[arg(short, long)]
    output: PathBuf,
    /// The model (the handout uses the sphere).
    #[arg(long, default_value = "sphere")]
    model: String,
    #[command(flatten)]
    view: ViewArgs,
    #[command(flatten)]
    shaders: ShaderArgs,
    #[command(flatten)]
    gpu: GpuArgs,
}

fn scene(view: &ViewArgs) -> Scene {
    let mut scene = Scene::course_default();
    scene.camera = scene.camera.orbit(view.yaw, view.pitch);
    scene
}

/// The scene `--scene` names (`handout`, or a WebGL2 term with an app scene), its camera
/// orbited as `view` says.
fn named_scene(name: &str, view: &ViewArgs) -> Result<NamedScene> {
    let mut named = artrender::harness::es_render::scene_named(name).map_err(Error::Usage)?;
    named.scene.camera = named.scene.camera.orbit(view.yaw, view.pitch);
    Ok(named)
}

fn open_gpu(args: &GpuArgs, verbose: bool) -> Result<Gpu> {
    let gpu = Gpu::new(args.backend)?;
    if verbose {
        eprintln!("adapter: {}", gpu.describe());
    }
    Ok(gpu)
}

/// The ramps of a frame: read (and checked) only for artsy shading, the one style that looks
/// them up; a ramp named for another style is said to be unused.
fn frame_ramps(args: &RenderArgs) -> Result<(Ramp, Ramp)> {
    if args.shading == Style::Artsy {
        let name = |given: &Option<String>| given.clone().unwrap_or_else(|| "toon".into());
        return Ok((
            resolve_ramp(RampRole::Diffuse, &name(&args.diffuse_ramp))?,
            resolve_ramp(RampRole::Specular, &name(&args.specular_ramp))?,
        ));
    }
    for (option, given) in [
        ("--diffuse-ramp", &args.diffuse_ramp),
        ("--specular-ramp", &args.specular_ramp),
    ] {
        if given.is_some() {
            eprintln!("artrender: note: {option} is not used: only --shading artsy reads ramps");
        }
    }
    // Bound to the pipeline but never sampled.
    Ok((
        resolve_ramp(RampRole::Diffuse, "standard")?,
        resolve_ramp(RampRole::Specular, "standard")?,
    ))
}

fn render(args: &RenderArgs, verbose: bool) -> Result<()> {
    // Read every input before touching the GPU, so bad input fails fast and alone.
    let mesh = resolve_model(&args.model)?;
    let (diffuse, specular) = frame_ramps(args)?;
    check_writable(&args.output)?;
    check_png_name(&args.output)?;
    let named = named_scene(&args.scene, &args.view)?;
    let mut scene = named.scene;
    let map = |path: &Option<PathBuf>, role| path.as_deref().map(|p| load_map(p, role)).transpose();
    let normal_map = map(&args.normal_map, MapRole::NormalMap)?;
    let texture = map(&args.texture, MapRole::Texture)?;
    let mapped = normal_map.is_some() || texture.is_some();
    if mapped {
        if let Some(why) = normal_map_refusal(args.shading, &scene) {
            return Err(Error::Usage(why.into()));
        }
        if mesh.uvs.is_empty() {
            return Err(Error::Usage(format!(
                "{}: {NO_TEXTURE_COORDINATES}",
                args.model
            )));
        }
    }
    let scene_outline = match named.inflated_outline {
        true => OutlineStyle::Inflated,
        false => OutlineStyle::Edges,
    };
    let (shaders, _) = args.shaders.load()?;
    if let Some(thickness) = args.thickness {
        scene.thickness = thickness;
    }
    let gpu = open_gpu(&args.gpu, verbose)?;
    let renderer = Renderer::from_set(&gpu, &shaders)?;
    let model = renderer.upload_model(&mesh);
    let ramps = renderer.upload_ramps(&diffuse, &specular);
    let maps = mapped.then(|| renderer.upload_maps(normal_map.as_ref(), texture.as_ref()));
    let img = renderer.render(
        &model,
        &ramps,
        &FrameRequest {
            maps: maps.as_ref(),
            style: args.shading,
            outline: args.outline.map(|o| o.unwrap_or(scene_outline)),
            width: args.view.width,
            height: args.view.height,
            scene: &scene,
        },
    )?;
    save_png(&img, &args.output)
}

fn stages(args: &StagesArgs, verbose: bool) -> Result<()> {
    let mesh = resolve_model(&args.model)?;
    ensure_dir(&args.output)?;
    let (shaders, _) = args.shaders.load()?;
    let scene = scene(&args.view);
    let gpu = open_gpu(&args.gpu, verbose)?;
    let renderer = Renderer::from_set(&gpu, &shaders)?;
    let model = renderer.upload_model(&mesh);
    for stage in &STAGES {
        let img = render_stage(
            &renderer,
            &model,
            &scene,
            stage,
            args.view.width,
            args.view.height,
        )?;
        let path = args.output.join(stage.file);
        save_png(&img, &path)?;
        println!("{}", path.display());
    }
    Ok(())
}

/// Counts of `artrender edges`; exit 1 when `mismatches` is not 0.
fn edges(args: &EdgesArgs, verbose: bool) -> Result<bool> {
    use artrender::harness::capture::Capture;
    use artrender::harness::edges::check_edges;
    use artrender::harness::kernels::Kernels;
    use artrender::reference::edge_mesh::EdgeMesh;

    use artrender::harness::edges::{check_edges_by_clip, EdgeStats};

    let mesh = resolve_model(&args.model)?;
    let edge_mesh = EdgeMesh::build(&mesh);
    let scene = scene(&args.view);
    let frame = scene.frame(args.view.width as f32 / args.view.height as f32);
    let (set, _) = args.shaders.load()?;
    let gpu = open_gpu(&args.gpu, verbose)?;
    // The k_outline kernel of WGSL shaders; the course's outline.vert has no kernel, only its
    // vertex stage.
    let kernel = match &set {
        ShaderSet::Wgsl(sources) => {
            let kernels = Kernels::new(&gpu, sources)?;
            check_edges(
                &frame,
                &edge_mesh.vertices,
                &kernels.run_outline(&frame, &edge_mesh.vertices)?,
            )
        }
        ShaderSet::Glsl(_) => EdgeStats::default(),
    };
    let renderer = Renderer::from_set(&gpu, &set)?;
    let capture = Capture::from_set(&renderer, &set)?;
    let stage = if capture.can_capture_outline() {
        let model = renderer.upload_model_with_edges(&mesh, &edge_mesh);
        let results = capture.outline(&model, &scene, args.view.width, args.view.height)?;
        // artrender's WGSL exposes its decisions; the course's outline.vert only its position.
        Some(if capture.outline_decisions() {
            check_edges(&frame, &edge_mesh.vertices, &results)
        } else {
            check_edges_by_clip(&frame, &edge_mesh.vertices, &results)
        })
    } else {
        None
    };
    // The counts: the kernel's, or where there is none, the vertex stage's.
    let counts = match (&set, &stage) {
        (ShaderSet::Glsl(_), Some(s)) => s,
        _ => &kernel,
    };
    let mismatched_edges = |s: &artrender::harness::edges::EdgeStats| {
        let mut e: Vec<usize> = s.mismatches.iter().map(|m| m.vertex / 4).collect();
        e.dedup();
        e.len()
    };
    let mismatches = mismatched_edges(&kernel) + stage.as_ref().map_or(0, mismatched_edges);
    let report = serde_json::json!({
        "model": args.model,
        "adapter": gpu.describe(),
        "vertices": mesh.positions.len(),
        "triangles": mesh.triangles.len(),
        "edges": edge_mesh.edge_count(),
        "boundary_edges": edge_mesh.boundary_edges,
        "degenerate_triangles": edge_mesh.degenerate_triangles,
        "silhouette_edges": counts.silhouette_edges,
        "ambiguous_edges": counts.ambiguous_edges,
        "mismatches": mismatches,
        "vertex_stage_checked": stage.is_some(),
    });
    if args.json {
        println!("{report}");
    } else {
        for key in [
            "model",
            "vertices",
            "triangles",
            "edges",
            "boundary_edges",
            "silhouette_edges",
            "ambiguous_edges",
            "mismatches",
        ] {
            let value = &report[key];
            // Strings without their JSON quotes.
            match value.as_str() {
                Some(text) => println!("{key:>18}: {text}"),
                None => println!("{key:>18}: {value}"),
            }
        }
        for m in kernel
            .mismatches
            .iter()
            .chain(stage.iter().flat_map(|s| &s.mismatches))
            .take(10)
        {
            println!(
                "mismatch at edge {} (vertex {}): {}",
                m.vertex / 4,
                m.vertex,
                m.error
            );
        }
    }
    Ok(mismatches == 0)
}

/// Where `verify` writes its report without `--report`: `artrender/report` in the user's
/// cache folder (`$XDG_CACHE_HOME`, else `~/.cache`), else in the system's temporary folder.
/// Never under the folder the command runs in, which is often the student's homework.
fn default_report_dir() -> PathBuf {
    let absolute = |v: Option<std::ffi::OsString>| v.map(PathBuf::from).filter(|p| p.is_absolute());
    absolute(std::env::var_os("XDG_CACHE_HOME"))
        .or_else(|| absolute(std::env::var_os("HOME")).map(|h| h.join(".cache")))
        .unwrap_or_else(std::env::temp_dir)
        .join("artrender")
        .join("report")
}

fn verify(args: &VerifyArgs, verbose: bool) -> Result<bool> {
    use artrender::harness::properties::VIEW_MODELS;
    use artrender::verify::{verify, VerifyOptions};

    // Every input is read, and the report folder written, before any GPU work.
    // By default the camera properties run over the small built-in models and whole frames
    // over every built-in model (the 330k-triangle blob too); `--model` names both lists.
    let load = |names: &[String]| {
        names
            .iter()
            .map(|n| resolve_model(n).map(|m| (n.clone(), m)))
            .collect::<Result<Vec<_>>>()
    };
    let (models, frame_models) = if args.models.is_empty() {
        let names = |list: &[&str]| list.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        (
            load(&names(&VIEW_MODELS))?,
            load(&names(artrender::assets::models::BUILTIN_MODELS))?,
        )
    } else {
        let m = load(&args.models)?;
        (m.clone(), m)
    };
    // A WebGL2 term's folder, shown by its files or chosen with --course: its own run.
    if let Some(given) = &args.shaders.glsl {
        let course = args
            .shaders
            .course
            .as_deref()
            .map(artrender::glsl::terms::by_name)
            .transpose()
            .map_err(Error::Usage)?;
        if let Some((dir, term, why)) = artrender::verify_webgl::webgl_term(given, course) {
            return verify_webgl(args, dir, term, &why, verbose);
        }
    }
    let (shaders, shader_origin) = args.shaders.load_for(true)?;
    let seed = args.seed.unwrap_or_else(|| {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64)
            & MAX_SEED
    });
    let report = args.report.clone().unwrap_or_else(default_report_dir);
    let opts = VerifyOptions {
        cases: args.cases,
        seed,
        models,
        frame_models,
        shaders,
        shader_origin,
        report: report.clone(),
        progress: !args.json,
    };
    artrender::report::write_report(
        &opts.report,
        &artrender::verify::Summary::empty(seed, args.cases),
    )?;
    let mut gpu = open_gpu(&args.gpu, verbose)?;
    gpu.set_readback_timeout(std::time::Duration::from_secs(args.timeout));
    eprintln!("verifying on {} with seed {seed}", gpu.describe());
    eprintln!(
        "shader files: {}",
        artrender::verify::ShaderFiles::of(&opts.shaders).describe()
    );
    eprintln!("report: {}", report.join("index.html").display());
    artrender::verify::watch(&gpu);
    let summary = match verify(&gpu, &opts) {
        // The GPU may still be running the work that took too long, and releasing the
        // device would wait for it: say why and leave at once.
        Err(e @ Error::TooSlow(_)) => {
            eprintln!("artrender: {e}");
            std::process::exit(e.exit_code());
        }
        other => other?,
    };
    print_summary(args, &summary, &report)
}

/// Prints a `verify` run's summary: the table or `--json`, the diagnosis, the outcome; a file
/// that did not compile is then the error. Whether the run passed.
fn print_summary(
    args: &VerifyArgs,
    summary: &artrender::verify::Summary,
    report: &std::path::Path,
) -> Result<bool> {
    use artrender::verify::summary_json;
    if args.json {
        println!("{}", summary_json(summary));
    } else {
        println!(
            "{:<16} {:>12} {:<20} {:>10} {:>9} {:>8}",
            "check", "checked", "", "ambiguous", "failures", "seconds"
        );
        for c in &summary.checks {
            // The unit as the count reads it: `1 sample`, `3 samples`.
            let counted = artrender::summary::counted(c.checked, &c.unit);
            let unit = counted.split_once(' ').map_or("", |(_, u)| u);
            println!(
                "{:<16} {:>12} {:<20} {:>10} {:>9} {:>8.1}",
                c.name, c.checked, unit, c.ambiguous, c.failures, c.seconds
            );
            if let Some(m) = &c.message {
                println!("  {m}");
            }
        }
        for d in &summary.diagnosis {
            println!("{}: {}", d.verdict, d.sentence);
            for term in &d.terms {
                println!("    {term}");
            }
        }
        let outcome = summary.outcome();
        println!(
            "{}: report in {}",
            match outcome {
                artrender::summary::Outcome::Passed => "passed".to_string(),
                artrender::summary::Outcome::NotVerified =>
                    format!("NOT VERIFIED ({})", summary.unverified.join("; ")),
                other => other.word().to_uppercase(),
            },
            report.join("index.html").display()
        );
    }
    if let Some((last, rest)) = summary.stopped.split_last() {
        // A file that does not compile is an input error, whatever the other checks found:
        // its own line, as when it stops the run, after what it stopped.
        for s in &summary.stopped {
            let what = if s.error.contains(": cannot be read: ") {
                "cannot be read"
            } else {
                "does not compile"
            };
            eprintln!(
                "{} {what}: {} did not run; the other checks did",
                s.file,
                s.checks.join(", ")
            );
        }
        for s in rest {
            eprintln!("artrender: {}", s.error);
        }
        return Err(Error::Usage(last.error.clone()));
    }
    Ok(summary.passed)
}

/// `verify --glsl` of a WebGL2 term's folder (`dir`, the term chosen for `why`).
fn verify_webgl(
    args: &VerifyArgs,
    dir: std::path::PathBuf,
    term: &'static artrender::glsl::terms::Term,
    why: &str,
    verbose: bool,
) -> Result<bool> {
    use artrender::verify_webgl::{verify_webgl, WebglOptions};
    let seed = args.seed.unwrap_or_else(|| {
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos() as u64)
            & MAX_SEED
    });
    let report = args.report.clone().unwrap_or_else(default_report_dir);
    artrender::report::write_report(
        &report,
        &artrender::verify::Summary::empty(seed, args.cases),
    )?;
    let mut gpu = open_gpu(&args.gpu, verbose)?;
    gpu.set_readback_timeout(std::time::Duration::from_secs(args.timeout));
    eprintln!("verifying on {} with seed {seed}", gpu.describe());
    eprintln!("course: {} ({}): {why}", term.title, term.name);
    eprintln!("shader files: {}", dir.display());
    eprintln!("report: {}", report.join("index.html").display());
    let opts = WebglOptions {
        dir,
        term,
        cases: args.cases,
        seed,
        progress: !args.json,
        report: report.clone(),
    };
    let summary = verify_webgl(&gpu, &opts)?;
    artrender::report::write_report(&report, &summary)?;
    for w in &summary.warnings {
        eprintln!("{w}");
    }
    let passed = print_summary(args, &summary, &report)?;
    // Every check passed, but some of the term's files are not checked: not verified, which
    // is not a mismatch (exit 1) either.
    if !passed && !summary.any_check_failed() {
        return Err(Error::Usage(format!(
            "not verified: {}",
            summary.unverified.join("; ")
        )));
    }
    Ok(passed)
}

fn export_shaders(
    dir: &std::path::Path,
    glsl: bool,
    (dialect, course): (&str, Option<&str>),
    force: bool,
) -> Result<()> {
    let term = course
        .map(artrender::glsl::terms::by_name)
        .transpose()
        .map_err(Error::Usage)?;
    let files: Vec<(&str, String)> = if let Some(term) = term {
        let files: Vec<(&str, String)> = term
            .writes
            .iter()
            .filter_map(|f| artrender::glsl::es::solution(term, f).map(|s| (*f, s)))
            .collect();
        if files.is_empty() {
            return Err(Error::Usage(format!(
                "artrender has no solution of the {} files: --course takes a WebGL2 term ({})",
                term.title,
                artrender::glsl::terms::TERMS
                    .iter()
                    .filter(|t| t.era == artrender::glsl::terms::Era::WebGl2)
                    .map(|t| t.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        files
    } else if glsl {
        let solution = GlslSources::solution_in(Dialect::by_name(dialect).map_err(Error::Usage)?);
        artrender::glsl::GlslFile::ALL
            .iter()
            .map(|f| (f.file_name(), solution.source(*f).to_string()))
            .collect()
    } else {
        let builtin = ShaderSources::builtin();
        artrender::gpu::shaders::ShaderFile::ALL
            .iter()
            .map(|f| (f.file_name(), builtin.source(*f).into_owned()))
            .collect()
    };
    for path in export_files(dir, &files, force)? {
        println!("{}", path.display());
    }
    Ok(())
}

/// Keeps libwayland from printing `error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment.` on a machine without a desktop, which reads as artrender failing. Two parts of
/// Mesa probe for a Wayland display artrender never uses: its EGL, unless told the platform
/// (headless work: wgpu's GL backend makes its display on the surfaceless platform anyway; the
/// viewer needs X11 and is left alone), and its Vulkan device-selection layer, which only
/// reorders devices for `MESA_VK_DEVICE_SELECT` (left on where that is set, or a Wayland
/// session runs). Called first, while the process has no other thread.
fn quiet_display_probes(viewer: bool) {
    let unset = |name| std::env::var_os(name).is_none();
    if !viewer && unset("EGL_PLATFORM") {
        std::env::set_var("EGL_PLATFORM", "surfaceless");
    }
    if unset("XDG_RUNTIME_DIR") && unset("WAYLAND_DISPLAY") && unset("MESA_VK_DEVICE_SELECT") {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    quiet_display_probes(matches!(cli.command, Command::View(_)));
    let result = match &cli.command {
        Command::Render(args) => render(args, cli.verbose).map(|()| true),
        Command::Stages(args) => stages(args, cli.verbose).map(|()| true),
        Command::Edges(args) => edges(args, cli.verbose),
        Command::Verify(args) => verify(args, cli.verbose),
        Command::Shaders(ShadersCommand::Export {
            dir,
            glsl,
            dialect,
            course,
            force,
        }) => export_shaders(dir, *glsl, (dialect, course.as_deref()), *force).map(|()| true),
        Command::View(args) => artrender::viewer::run(args, cli.verbose),
        Command::Grade(args) => artrender::grade::run(args),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("artrender: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
