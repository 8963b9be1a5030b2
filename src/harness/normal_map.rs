//! artrender's own normal mapping (`shaders/normal_map.wgsl`) per vertex and per fragment: the
//! `k_tangent` kernel runs the vertex maths of the normal-mapped pipeline on the random
//! vertices of normal.vert's check ([`crate::harness::es_tangent`]), and the same judge holds
//! each result to the reference's bounds ([`crate::reference::normal_map_bounds`]); the WGSL
//! takes the world tangent by the model matrix, so every vertex must hold to that way. The
//! `k_normal_mapped` kernel runs the fragment's colour (`normal_mapped_colour`) on the
//! tangent-space cases of normal.frag's check ([`crate::harness::es_normal`]), each channel
//! held to the case's bounds.

use crate::error::Result;
use crate::glsl::es::translate::TANGENT_PARTS;
use crate::gpu::program::compile;
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;
use crate::harness::es_normal::{random_normal_cases, NormalCase};
use crate::harness::es_tangent::{
    judge_results, random_tangent_cases, TangentCase, TangentVerdict,
};
use crate::harness::lights::dispatch;

/// One case in `k_tangent`'s layout, in 32-bit words ([`TangentCase::write`]).
const CASE_WORDS: usize = 244;

/// Runs `k_tangent` of `sources` on `cases`: [`TANGENT_PARTS`] results a case.
pub fn run_tangents(
    gpu: &Gpu,
    sources: &ShaderSources,
    cases: &[TangentCase],
) -> Result<Vec<[f32; 4]>> {
    let parts = TANGENT_PARTS as usize;
    run_cases(
        gpu,
        sources,
        "k_tangent",
        (cases, CASE_WORDS, TangentCase::write),
        parts,
    )
}

/// How a case is written into its words.
type Write<C> = fn(&C, &mut [u32]);

/// Runs the kernel `entry` of normal mapping's module on `cases`, each written into
/// `words` 32-bit words by `write`, with `parts` `vec4f` results a case.
fn run_cases<C>(
    gpu: &Gpu,
    sources: &ShaderSources,
    entry: &str,
    (cases, words, write): (&[C], usize, Write<C>),
    parts: usize,
) -> Result<Vec<[f32; 4]>> {
    let module = compile(gpu, sources, Module::NormalMapKernel)?;
    let mut input = vec![0u32; cases.len() * words];
    for (case, slot) in cases.iter().zip(input.chunks_exact_mut(words)) {
        write(case, slot);
    }
    let bytes = dispatch(
        gpu,
        (&module, entry),
        (&input, cases.len()),
        (cases.len() * parts * 16) as u64,
        None,
    )?;
    Ok(bytemuck::cast_slice::<u8, f32>(&bytes)
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect())
}

/// Judges `k_tangent` of `sources` on `n` random vertices of `seed`.
pub fn check_tangents(
    gpu: &Gpu,
    sources: &ShaderSources,
    seed: u64,
    n: usize,
) -> Result<TangentVerdict> {
    let cases = random_tangent_cases(seed, n);
    let results = run_tangents(gpu, sources, &cases)?;
    Ok(judge_results(&cases, results))
}

/// One case in `k_normal_mapped`'s layout, in 32-bit words ([`NormalCase::write`]).
const NORMAL_CASE_WORDS: usize = 168;

/// Runs `k_normal_mapped` of `sources` on `cases`: each case's colour (RGBA).
pub fn run_normal_mapped(
    gpu: &Gpu,
    sources: &ShaderSources,
    cases: &[NormalCase],
) -> Result<Vec<[f32; 4]>> {
    let input = (
        cases,
        NORMAL_CASE_WORDS,
        NormalCase::write as Write<NormalCase>,
    );
    run_cases(gpu, sources, "k_normal_mapped", input, 1)
}

/// What the fragment check found.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMappedOutcome {
    /// Cases judged.
    pub checked: usize,
    /// Cases with a channel outside its bounds.
    pub failing: usize,
    /// The first of them, in words.
    pub first: Option<String>,
}

/// Judges `k_normal_mapped` of `sources` on `n` random cases of `seed`, each with the specular
/// model of its case.
pub fn check_normal_mapped(
    gpu: &Gpu,
    sources: &ShaderSources,
    seed: u64,
    n: usize,
) -> Result<NormalMappedOutcome> {
    let cases = random_normal_cases(seed, n);
    let results = run_normal_mapped(gpu, sources, &cases)?;
    let channels = ["red", "green", "blue", "alpha"];
    let mut outcome = NormalMappedOutcome {
        checked: n,
        failing: 0,
        first: None,
    };
    for (case, got) in cases.iter().zip(results) {
        let bounds = case.bounds(case.case.specular_model);
        let Some(c) = (0..4).find(|&c| !bounds[c].contains(got[c])) else {
            continue;
        };
        outcome.failing += 1;
        outcome.first.get_or_insert_with(|| {
            format!(
                "the {} channel is {:.6}, and the reference allows {:.6} to {:.6}; at {}",
                channels[c],
                got[c],
                bounds[c].lo,
                bounds[c].hi,
                case.describe()
            )
        });
    }
    Ok(outcome)
}
