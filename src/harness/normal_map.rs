//! artrender's own normal mapping (`shaders/normal_map.wgsl`) per vertex: the `k_tangent`
//! kernel runs the vertex maths of the normal-mapped pipeline on the random vertices of
//! normal.vert's check ([`crate::harness::es_tangent`]), and the same judge holds each result
//! to the reference's bounds ([`crate::reference::normal_map_bounds`]). The WGSL takes the world
//! tangent by the model matrix, so every vertex must hold to that way.

use crate::error::Result;
use crate::glsl::es::translate::TANGENT_PARTS;
use crate::gpu::program::compile;
use crate::gpu::shaders::{Module, ShaderSources};
use crate::gpu::Gpu;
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
    let module = compile(gpu, sources, Module::NormalMapKernel)?;
    let mut words = vec![0u32; cases.len() * CASE_WORDS];
    for (case, slot) in cases.iter().zip(words.chunks_exact_mut(CASE_WORDS)) {
        case.write(slot);
    }
    let parts = TANGENT_PARTS as usize;
    let bytes = dispatch(
        gpu,
        (&module, "k_tangent"),
        (&words, cases.len()),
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
