//! A student's WebGL2 fragment shader (`phong.frag`, `toon.frag`, `myphong.frag`) against the
//! reference: the file, compiled as shading kernels ([`crate::glsl::es`]), runs one random
//! case of [`crate::harness::lights`] per pixel of a full-screen draw, and each colour is held
//! to the bounds of `reference/src/lights_bounds.rs`.
//!
//! The course accepts the specular term by the reflection vector or by the half vector, so a
//! file is correct when every case lies within the bounds of one of the two; the verdict says
//! which. Every case is run with NaN for what GLSL leaves undefined, and a tenth of them again
//! with a number ([`Undefined`]): a colour that depends on it is wrong on some GPU.

use crate::error::{Error, Result};
use crate::glsl::es::EsKernels;
use crate::glsl::kernel::{record_kernel_draw, KernelLayout};
use crate::glsl::translate::Undefined;
use crate::gpu::program::StageModule;
use crate::gpu::render::{ramp_bind_group, ramp_sampler, ramp_texture, read_texture, target};
use crate::gpu::Gpu;
use crate::harness::lights::{LightsCase, CASE_WORDS};
use crate::reference::interval::Interval;
use crate::reference::lights::SpecularModel;
use crate::reference::ramp::Ramp;
use crate::reference::slips::holds;

/// Cases written at a time into a small buffer before they are copied into the GPU's.
const FILL_BLOCK: usize = 64;

/// The width of the case grid: case i is pixel (i mod WIDTH, i / WIDTH).
pub const WIDTH: u32 = 256;

/// The runs with what GLSL leaves undefined a number draw one row in this many.
const UNDEFINED_SHARE: u32 = 10;

/// What a lookup of the surface texture gives in a case with the texture off.
pub const UNSET_TEXTURE: [f32; 4] = [0.5, 0.25, 0.75, 0.6];

/// The target's format: the colour's f32 bit patterns.
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Uint;

/// Which colour the file computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// Phong's (`phong.frag`, `myphong.frag`).
    Phong,
    /// The toon colour, from the ramps (`toon.frag`).
    Toon,
}

impl Shading {
    /// What a WebGL2 term's fragment shader `file` computes: `None` for a file that is not a
    /// Phong or toon fragment shader.
    pub fn of_file(file: &str) -> Option<Shading> {
        match file {
            "phong.frag" | "myphong.frag" => Some(Shading::Phong),
            "toon.frag" => Some(Shading::Toon),
            _ => None,
        }
    }
}

/// The student's file as pipelines, one for each value of [`Undefined`].
pub struct EsKernel {
    gpu: Gpu,
    pipelines: Vec<(Undefined, wgpu::RenderPipeline)>,
    cases_layout: wgpu::BindGroupLayout,
    ramp_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    /// How many `uvec4`s one case takes.
    case_vec4s: u32,
    /// How many pixels (results) one case writes.
    parts: u32,
}

/// Writes case `index`'s words into a slot of the kernel's buffer.
pub type FillCase<'a> = dyn Fn(usize, &mut [u32]) + Sync + 'a;

impl EsKernel {
    /// The pipelines of `kernels`.
    pub fn new(gpu: &Gpu, kernels: &EsKernels) -> Result<EsKernel> {
        let layout = KernelLayout::new(&gpu.device, "es kernel");
        let mut pipelines = Vec::new();
        for (undefined, module) in &kernels.modules {
            let stage = StageModule {
                label: kernels.file.clone(),
                module: module.clone(),
            };
            pipelines.push((*undefined, layout.pipeline(gpu, &stage, FORMAT)?));
        }
        gpu.take_error()?;
        Ok(EsKernel {
            gpu: gpu.clone(),
            pipelines,
            cases_layout: layout.cases,
            ramp_layout: layout.ramps,
            sampler: ramp_sampler(&gpu.device),
            case_vec4s: kernels.case_vec4s,
            parts: kernels.parts,
        })
    }

    /// The device.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// The most rows of [`WIDTH`] pixels one draw takes: their cases fit one storage binding,
    /// and the rows one texture.
    fn rows_per_draw(&self) -> u32 {
        let limits = self.gpu.device.limits();
        let by_binding = limits.max_storage_buffer_binding_size * u64::from(self.parts)
            / (u64::from(WIDTH) * u64::from(self.case_vec4s) * 16);
        (by_binding as u32)
            .min(limits.max_texture_dimension_2d)
            .max(1)
    }

    /// The colour of every case, for each value of [`Undefined`] (in [`Undefined::ALL`]'s
    /// order), with the ramps `(diffuse, specular)`.
    pub fn run(&self, cases: &[LightsCase], ramps: (&Ramp, &Ramp)) -> Result<Vec<Vec<[f32; 4]>>> {
        let fill = |i: usize, slot: &mut [u32]| {
            let case = &cases[i];
            slot[..CASE_WORDS].copy_from_slice(&case.words());
            // With the texture off, a lookup of it gives whatever the texture unit holds (the
            // app's unit 0 is the diffuse ramp): a colour a file must not let through.
            if case.texture.is_none() {
                slot[160..164].copy_from_slice(&UNSET_TEXTURE.map(f32::to_bits));
            }
        };
        self.run_with(cases.len(), &fill, ramps)
    }

    /// The colour of each of `n` cases whose words `fill` writes, for each value of
    /// [`Undefined`], with the ramps `(diffuse, specular)`: `parts` results a case, one after
    /// another, where the kernel writes several ([`crate::glsl::es::EsKernels::parts`]).
    pub fn run_with(
        &self,
        n: usize,
        fill: &FillCase<'_>,
        ramps: (&Ramp, &Ramp),
    ) -> Result<Vec<Vec<[f32; 4]>>> {
        let d = ramp_texture(&self.gpu, ramps.0);
        let s = ramp_texture(&self.gpu, ramps.1);
        let ramps = ramp_bind_group(&self.gpu.device, &self.ramp_layout, &d, &s, &self.sampler);
        let per_draw = ((self.rows_per_draw() * WIDTH) / self.parts).max(1) as usize;
        let mut out = vec![Vec::with_capacity(n); self.pipelines.len()];
        let mut first = 0;
        while first < n {
            let count = per_draw.min(n - first);
            let part = |i: usize, slot: &mut [u32]| fill(first + i, slot);
            for (k, colours) in self.draw(count, &part, &ramps)?.into_iter().enumerate() {
                out[k].extend(colours);
            }
            first += count;
        }
        Ok(out)
    }

    /// One full-screen draw of each pipeline over `n` cases, `parts` pixels each (padded to
    /// whole rows with copies of the first case, whose pixels are not read).
    fn draw(
        &self,
        n: usize,
        fill: &FillCase<'_>,
        ramps: &wgpu::BindGroup,
    ) -> Result<Vec<Vec<[f32; 4]>>> {
        let gpu = &self.gpu;
        gpu.check_alive()?;
        let device = &gpu.device;
        let pixels = n * self.parts as usize;
        let rows = (pixels as u32).div_ceil(WIDTH).max(1);
        let per_case = (self.case_vec4s * 4) as usize;
        // Every pixel's case, the padding's too.
        let cases = ((rows * WIDTH) as usize).div_ceil(self.parts as usize);
        let total = cases * per_case;
        // Written straight into the buffer's mapping, on two cores: a draw's cases are
        // hundreds of megabytes, and a copy of them costs as much as writing them.
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("es kernel cases"),
            size: (total * 4) as u64,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: true,
        });
        {
            let mut mapped = buffer
                .get_mapped_range_mut(..)
                .map_err(|e| Error::Gpu(format!("buffer mapping failed: {e}")))?;
            let blocks = cases.div_ceil(FILL_BLOCK);
            // Two workers fill blocks of cases, each the other block; this thread copies each
            // into the mapping while it is in the cache.
            let (tx, rx) = std::sync::mpsc::sync_channel::<(usize, Vec<u32>)>(4);
            std::thread::scope(|scope| {
                for part in 0..2 {
                    let tx = tx.clone();
                    scope.spawn(move || {
                        for b in (part..blocks).step_by(2) {
                            let at = b * FILL_BLOCK;
                            let m = FILL_BLOCK.min(cases - at);
                            let mut block = vec![0u32; m * per_case];
                            for (k, slot) in block.chunks_mut(per_case).enumerate() {
                                let i = at + k;
                                fill(if i < n { i } else { 0 }, slot);
                            }
                            if tx.send((at, block)).is_err() {
                                return;
                            }
                        }
                    });
                }
                drop(tx);
                let mut out = mapped.slice(..);
                for (at, block) in rx {
                    let bytes = at * per_case * 4..at * per_case * 4 + block.len() * 4;
                    out.slice(bytes)
                        .copy_from_slice(bytemuck::cast_slice(&block));
                }
            });
        }
        buffer.unmap();
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("es kernel cases"),
            layout: &self.cases_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: buffer.as_entire_binding(),
            }],
        });
        let size = wgpu::Extent3d {
            width: WIDTH,
            height: rows,
            depth_or_array_layers: 1,
        };
        let textures: Vec<wgpu::Texture> = self
            .pipelines
            .iter()
            .map(|_| {
                target(
                    device,
                    size,
                    FORMAT,
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                )
            })
            .collect();
        let mut encoder = device.create_command_encoder(&Default::default());
        // The runs after the first (what GLSL leaves undefined a number) over the first tenth
        // of the rows, as the C++ course's shading check does.
        let tenth = rows.div_ceil(UNDEFINED_SHARE).max(1);
        for (k, ((_, pipeline), texture)) in self.pipelines.iter().zip(&textures).enumerate() {
            let rows = (k > 0).then_some(tenth);
            record_kernel_draw(&mut encoder, texture, pipeline, (&group, ramps), rows);
        }
        // The first readback submits every draw; the others only copy. A case a later run
        // did not draw has the first run's colour, which judges it again as the first.
        let mut out: Vec<Vec<[f32; 4]>> = Vec::new();
        for (k, texture) in textures.iter().enumerate() {
            let bytes = read_texture(gpu, &mut encoder, texture, size, 16)?;
            let mut colours: Vec<[f32; 4]> = bytemuck::pod_collect_to_vec(&bytes);
            colours.truncate(pixels);
            if k > 0 {
                let drawn = ((tenth * WIDTH) as usize).min(colours.len());
                colours[drawn..].copy_from_slice(&out[0][drawn..]);
            }
            out.push(colours);
        }
        Ok(out)
    }
}

/// What the check found of one file.
#[derive(Clone, Debug, PartialEq)]
pub struct EsVerdict {
    /// The file's name.
    pub file: String,
    /// Cases run (a tenth of them with both values of [`Undefined`]).
    pub checked: usize,
    /// The specular model every case holds to: `None` where the file fails.
    pub model: Option<SpecularModel>,
    /// Of the model the file comes closest to, the first failing case with the fewest lights,
    /// in words.
    pub failure: Option<String>,
    /// How many cases fail under that model.
    pub failing: usize,
    /// The model every case holds to, or the one the file comes closest to.
    pub closest: SpecularModel,
}

/// The bounds of one case's colour under `model`.
fn bounds(
    case: &LightsCase,
    model: SpecularModel,
    shading: Shading,
    ramps: (&Ramp, &Ramp),
    bits: u32,
) -> [Interval; 4] {
    let case = LightsCase {
        specular_model: model,
        ..case.clone()
    };
    match shading {
        Shading::Phong => case.bounds(),
        Shading::Toon => case.toon_bounds(ramps, bits),
    }
}

/// The specular model in words.
pub fn model_words(model: SpecularModel) -> &'static str {
    match model {
        SpecularModel::Reflection => "the reflection vector",
        SpecularModel::HalfVector => "the half vector",
    }
}

/// The cases judged so far under each specular model: how many fail, and the first failure in
/// words. Tallies of parts of a run add up ([`Tally::add`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Cases judged.
    pub checked: usize,
    /// Failing cases under the reflection vector's and the half vector's bounds.
    pub failing: [usize; 2],
    /// The first failure under each.
    pub first: [Option<String>; 2],
}

/// The two specular models, in [`Tally`]'s order.
const MODELS: [SpecularModel; 2] = [SpecularModel::Reflection, SpecularModel::HalfVector];

impl Tally {
    /// The tally of `other` added to this one's.
    pub fn add(&mut self, other: Tally) {
        self.checked += other.checked;
        for m in 0..2 {
            self.failing[m] += other.failing[m];
            if self.first[m].is_none() {
                self.first[m] = other.first[m].clone();
            }
        }
    }

    /// Whether both models failed, so that a quick pass's counts are partial.
    pub fn needs_full(&self) -> bool {
        self.failing.iter().all(|&f| f > 0)
    }

    /// The tally of `pass` (a judging, `full` or not; see [`judge`]): the quick pass, and the
    /// full one only where both models failed it.
    pub fn of(pass: impl Fn(bool) -> Tally) -> Tally {
        let quick = pass(false);
        if quick.needs_full() {
            pass(true)
        } else {
            quick
        }
    }

    /// The verdict: the model every case holds to, else the one the file comes closest to
    /// and its first failure.
    pub fn verdict(&self, file: &str) -> EsVerdict {
        let passing = (0..2).find(|&m| self.failing[m] == 0);
        let closest = passing.unwrap_or(if self.failing[0] <= self.failing[1] {
            0
        } else {
            1
        });
        EsVerdict {
            file: file.to_string(),
            checked: self.checked,
            model: passing.map(|m| MODELS[m]),
            failure: self.first[closest].clone().filter(|_| passing.is_none()),
            failing: if passing.is_some() {
                0
            } else {
                self.failing[closest]
            },
            closest: MODELS[closest],
        }
    }
}

/// A failing case: its index, the run (of [`Undefined::ALL`]) and channel that fail, and the
/// value.
#[derive(Clone, Copy)]
struct Failed {
    case: usize,
    undefined: usize,
    channel: usize,
    got: f32,
}

/// Judges `colours` (per value of [`Undefined`], per case) against the bounds of both
/// specular models. Without `full`, a model is judged no further once a case has failed it:
/// a correct file pays for one model's bounds. Where both models fail, only a `full` pass
/// counts the failures of each ([`Tally::needs_full`]).
pub fn judge(
    cases: &[LightsCase],
    colours: &[Vec<[f32; 4]>],
    shading: Shading,
    ramps: (&Ramp, &Ramp),
    bits: u32,
    full: bool,
) -> Tally {
    judge_by(
        cases,
        colours,
        Judged {
            bounds: &|case, model| bounds(case, model, shading, ramps, bits),
            lights: &|case| case.count,
            describe: &|case| case.describe_with(false),
        },
        full,
    )
}

/// The term's vertex shader `file` (`source`, read from `origin`) compiled to be drawn, which
/// holds it to GLSL ES's own rules, then as per-vertex kernels that write `output`, and their
/// pipelines.
pub fn checked_vertex_kernel(
    gpu: &Gpu,
    term: &crate::glsl::terms::Term,
    (file, origin, source): (&str, &str, &str),
    output: crate::glsl::es::VertexOutput,
) -> Result<EsKernel> {
    crate::glsl::es::compile_stage(
        term,
        (file, origin, source),
        crate::glsl::translate::Stage::Vertex,
    )?;
    let kernels =
        crate::glsl::es::compile_vertex_kernels(term, (file, origin, source), WIDTH, output)?;
    EsKernel::new(gpu, &kernels)
}

/// `n` cases drawn by `draw(seed, m)` in two halves on two cores, the second half's seed with
/// bit 32 flipped, each half kept where it was drawn (one copy of hundreds of megabytes fewer).
pub fn draw_in_halves<C: Send>(
    seed: u64,
    n: usize,
    draw: impl Fn(u64, usize) -> Vec<C> + Sync,
) -> Vec<Vec<C>> {
    let draw = &draw;
    std::thread::scope(|scope| {
        let jobs: Vec<_> = [n.div_ceil(2), n / 2]
            .into_iter()
            .enumerate()
            .map(|(k, m)| scope.spawn(move || draw(seed ^ ((k as u64) << 32), m)))
            .collect();
        jobs.into_iter()
            .map(|h| h.join().expect("a case-drawing thread"))
            .collect()
    })
}

/// Each half of [`draw_in_halves`] run by `run` (on the GPU, in turn), then judged by `judge`
/// with its results, the halves on two cores.
pub fn run_and_judge_halves<C: Sync, T: Send>(
    halves: &[Vec<C>],
    run: impl Fn(&[C]) -> Result<Vec<Vec<[f32; 4]>>>,
    judge: impl Fn(&[C], &[Vec<[f32; 4]>]) -> T + Sync,
) -> Result<Vec<T>> {
    let runs = halves
        .iter()
        .map(|half| run(half))
        .collect::<Result<Vec<_>>>()?;
    let judge = &judge;
    Ok(std::thread::scope(|scope| {
        let jobs: Vec<_> = halves
            .iter()
            .zip(&runs)
            .map(|(half, results)| scope.spawn(move || judge(half, results)))
            .collect();
        jobs.into_iter()
            .map(|h| h.join().expect("a judging thread"))
            .collect()
    }))
}

/// Judges a part of the cases with their colours (per value of [`Undefined`], per case).
pub type JudgePart<'a, C> = dyn Fn(&[C], &[Vec<[f32; 4]>]) -> Tally + Sync + 'a;

/// Judges `cases` and their `colours` (per value of [`Undefined`], per case) on two cores:
/// each half by `judge`, their tallies added. The reference's bounds are the cost of a check.
pub fn judge_on_two_cores<C: Sync>(
    cases: &[C],
    colours: &[Vec<[f32; 4]>],
    judge: &JudgePart<'_, C>,
) -> Tally {
    let half = cases.len().div_ceil(2).max(1);
    let mut tally = Tally::default();
    std::thread::scope(|scope| {
        let jobs: Vec<_> = cases
            .chunks(half)
            .enumerate()
            .map(|(k, chunk)| {
                let colours: Vec<Vec<[f32; 4]>> = colours
                    .iter()
                    .map(|c| c[k * half..k * half + chunk.len()].to_vec())
                    .collect();
                scope.spawn(move || judge(chunk, &colours))
            })
            .collect();
        for job in jobs {
            tally.add(job.join().expect("a judging thread"));
        }
    });
    tally
}

/// How [`judge_by`] reads a case: its bounds under a specular model, its number of lights and
/// its words for a failure.
pub struct Judged<'a, C> {
    /// The bounds of the case's colour under a specular model.
    pub bounds: &'a (dyn Fn(&C, SpecularModel) -> [Interval; 4] + Sync),
    /// How many lights it has (the failure shown is one with the fewest).
    pub lights: &'a (dyn Fn(&C) -> usize + Sync),
    /// The case in words.
    pub describe: &'a (dyn Fn(&C) -> String + Sync),
}

/// [`judge`] of cases of any kind, read through `judged`.
pub fn judge_by<C>(
    cases: &[C],
    colours: &[Vec<[f32; 4]>],
    judged: Judged<'_, C>,
    full: bool,
) -> Tally {
    let alive_only = !full;
    let mut tally = Tally {
        checked: cases.len(),
        ..Tally::default()
    };
    // The failure shown is the one with the fewest lights: the simplest to read.
    let mut simplest: [Option<Failed>; 2] = [None, None];
    for (i, case) in cases.iter().enumerate() {
        for (m, model) in MODELS.iter().enumerate() {
            if alive_only && tally.failing[m] > 0 {
                continue;
            }
            let b = (judged.bounds)(case, *model);
            let wrong = colours.iter().enumerate().find_map(|(u, c)| {
                let k = (0..4).find(|&k| !holds(b[k], c[i][k]))?;
                Some((u, k, c[i][k]))
            });
            let Some((u, k, got)) = wrong else {
                continue;
            };
            tally.failing[m] += 1;
            if simplest[m].is_none_or(|f| (judged.lights)(case) < (judged.lights)(&cases[f.case])) {
                simplest[m] = Some(Failed {
                    case: i,
                    undefined: u,
                    channel: k,
                    got,
                });
            }
        }
    }
    for (m, found) in simplest.iter().enumerate() {
        let Some(Failed {
            case: i,
            undefined: u,
            channel: k,
            got,
        }) = *found
        else {
            continue;
        };
        let case = &cases[i];
        let b = (judged.bounds)(case, MODELS[m]);
        // Only where the run with a number for GLSL's undefined results fails and the NaN
        // run does not, the colour depends on what GLSL leaves undefined.
        let undefined = match Undefined::ALL.get(u) {
            Some(Undefined::Half) => format!(
                " only where what GLSL leaves undefined ({}) is {}",
                crate::glsl::translate::UNDEFINED_RESULTS,
                Undefined::Half.words()
            ),
            _ => String::new(),
        };
        tally.first[m] = Some(format!(
            "the {} channel is {got:.6}{undefined}, and the reference allows {:.6} to {:.6} (specular by {}); at {}",
            ["red", "green", "blue", "alpha"][k],
            b[k].lo,
            b[k].hi,
            model_words(MODELS[m]),
            (judged.describe)(case)
        ));
    }
    tally
}

/// Compiles the term's fragment shader `file` (`source`, read from `origin`) and judges `n`
/// random cases of `seed` with the ramps `(diffuse, specular)`. A term without the surface
/// texture gets no texture in any case.
#[allow(clippy::too_many_arguments)]
pub fn check_file(
    gpu: &Gpu,
    term: &crate::glsl::terms::Term,
    file: &str,
    origin: &str,
    source: &str,
    shading: Shading,
    ramps: (&Ramp, &Ramp),
    seed: u64,
    n: usize,
) -> Result<EsVerdict> {
    use crate::glsl::terms::Role;
    let kernels = crate::glsl::es::compile_kernels(term, file, origin, source, WIDTH)?;
    let kernel = EsKernel::new(gpu, &kernels)?;
    let textured = term.name_of(Role::SurfaceTexture).is_some();
    let mut cases = crate::harness::lights::random_cases(seed, n);
    if !textured {
        for c in &mut cases {
            c.texture = None;
        }
    }
    let colours = kernel.run(&cases, ramps)?;
    let bits = crate::harness::sub_texel_bits(&gpu.info);
    let tally = Tally::of(|full| judge(&cases, &colours, shading, ramps, bits, full));
    Ok(tally.verdict(file))
}
