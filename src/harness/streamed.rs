//! The shading property on the fast path: batches of cases the GPU makes itself
//! ([`crate::reference::counter`]) streamed through `k_shading_counter` and judged on every
//! core; a failing case is shrunk afterwards, toward the course's scene, while it still fails.
//! A student's fragment shaders take the same batches uploaded (their kernel draws them over a
//! buffer of cases), judged and shrunk the same way.
//!
//! Batch b of a run with seed S is the stream `key_of(S, b)`: its cases, its ramps and the
//! lowest failing case are functions of the seed alone, and the shrinker is deterministic, so
//! the same seed reproduces the same minimal case exactly.

use glam::{Vec3, Vec4};
use serde_json::json;

use super::failures::{self, interval};
use super::kernels::Kernels;
use super::run::{ramp_pair, result_json, PropertyConfig, PropertyFailure, ShadingRunner};
use super::shading::{
    case_json, check_batch, describe_case, make_counter_cases, number, quantity, reference_result,
    ShadingJudge, ShadingMismatch,
};
use super::sub_texel_bits;
use crate::glsl::translate::Undefined;
use crate::reference::cases::ShadingCase;
use crate::reference::counter::{key_of, mix32, Key};
use crate::reference::ramp::Ramp;
use crate::reference::scene::Scene;

/// The ramps of the batch with this key: one of the pairs a shading batch may use (the
/// built-in toon and standard pairs, a colour ramp, random ramps), chosen by the key.
pub fn batch_ramps(key: Key) -> (Ramp, Ramp) {
    let choice = mix32(key[0] ^ 0x2545_f491) as u8;
    ramp_pair(choice, (u64::from(key[0]) << 32) | u64::from(key[1]))
}

/// `cfg.cases` batches of `cfg.batch` cases each, made on the GPU and streamed; returns the
/// samples verified. On a failure the lowest failing case of the first failing batch is
/// shrunk and recorded.
pub fn streamed_shading_property(
    kernels: &Kernels,
    cfg: &PropertyConfig,
) -> Result<u64, PropertyFailure> {
    let bits = sub_texel_bits(&kernels.gpu().info);
    run_batches(kernels.into(), cfg, |key, d, s| {
        let judge = ShadingJudge::new(d, s, bits);
        kernels.stream_counter(key, cfg.batch, d, s, |first, results| {
            judge
                .first_failure_counter(key, first as u32, results)
                .map(|(i, case, m)| (first + i, case, m))
        })
    })
}

/// [`streamed_shading_property`] for a shader that needs its cases uploaded (a student's
/// fragment shaders): the same batches made on the CPU, shaded, and judged on every core.
///
/// A student's kernels run the batches with what GLSL leaves undefined a NaN, then the first
/// tenth of them (at least one) with it 0.5 ([`Undefined`]): a colour that is right only for
/// one of them is wrong on some GPU. Such a colour is wrong wherever the undefined input
/// comes (h·n < 0 in about half the cases), so a tenth of the batches finds it.
pub fn uploaded_shading_property(
    runner: ShadingRunner<'_>,
    cfg: &PropertyConfig,
) -> Result<u64, PropertyFailure> {
    let ShadingRunner::Glsl(kernel) = runner else {
        return uploaded_batches(runner, cfg);
    };
    let verified = uploaded_batches(runner, cfg)?;
    let mut tenth = cfg.clone();
    tenth.cases = (cfg.cases / 10).max(1);
    tenth.progress = None;
    let half = kernel.with_undefined(Undefined::Half);
    // The same cases again: counted once.
    uploaded_batches(ShadingRunner::Glsl(&half), &tenth)?;
    Ok(verified)
}

/// [`uploaded_shading_property`] of one runner.
fn uploaded_batches(
    runner: ShadingRunner<'_>,
    cfg: &PropertyConfig,
) -> Result<u64, PropertyFailure> {
    let bits = sub_texel_bits(&runner.gpu().info);
    let mut cases = vec![bytemuck::Zeroable::zeroed(); cfg.batch];
    run_batches(runner, cfg, |key, d, s| {
        make_counter_cases(key, 0, &mut cases);
        let results = runner.run_shading(&cases, d, s)?;
        Ok(check_batch(&cases, &results, d, s, bits, runner.observed())
            .map(|(i, m)| (i, cases[i], m)))
    })
}

/// The batches of a shading property: batch b of the seed has the key `key_of(seed, b)` and
/// its ramps; `judge` shades and judges it and gives its lowest failing case (index, case,
/// mismatch), which is shrunk with `runner` and recorded. Returns the samples verified.
fn run_batches(
    runner: ShadingRunner<'_>,
    cfg: &PropertyConfig,
    mut judge: impl FnMut(
        Key,
        &Ramp,
        &Ramp,
    ) -> crate::error::Result<Option<(usize, ShadingCase, ShadingMismatch)>>,
) -> Result<u64, PropertyFailure> {
    let seed = cfg.seed.unwrap_or_else(rand_seed);
    let mut verified = 0u64;
    for b in 0..cfg.cases {
        let key = key_of(seed, u64::from(b));
        let (d, s) = batch_ramps(key);
        let failure = judge(key, &d, &s).map_err(|e| PropertyFailure {
            message: e.to_string(),
            record: None,
            checked: verified,
        })?;
        if let Some((index, case, mismatch)) = failure {
            return Err(record_failure(
                runner,
                cfg,
                Located {
                    seed,
                    batch: b,
                    index,
                    case,
                    mismatch,
                },
                (&d, &s),
                // The samples before it, and the failing one: judged.
                verified + index as u64 + 1,
            ));
        }
        verified += cfg.batch as u64;
        cfg.tick(b + 1);
    }
    Ok(verified)
}

/// A seed for a run that was given none.
fn rand_seed() -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(0);
    h.finish() >> 11
}

/// Where a failing case was found.
struct Located {
    seed: u64,
    batch: u32,
    index: usize,
    case: ShadingCase,
    mismatch: ShadingMismatch,
}

/// Shrinks the failing case, writes its record and says what failed, in words.
fn record_failure(
    runner: ShadingRunner<'_>,
    cfg: &PropertyConfig,
    found: Located,
    (d, s): (&Ramp, &Ramp),
    checked: u64,
) -> PropertyFailure {
    let gpu = runner.gpu();
    let bits = sub_texel_bits(&gpu.info);
    let judge = ShadingJudge::new(d, s, bits).observing(runner.observed());
    let field = found.mismatch.field.clone();
    // A shrunk case must fail as clearly as a reader can see: by a step of the course's
    // 8-bit framebuffer, or by half the found case's distance where that is less.
    let margin = clear_margin(found.mismatch.distance());
    let still_fails = |cases: &[ShadingCase]| -> Vec<Option<ShadingMismatch>> {
        match runner.run_shading(cases, d, s) {
            Ok(results) => cases
                .iter()
                .zip(&results)
                .map(|(c, r)| {
                    judge
                        .check(c, r)
                        .err()
                        .filter(|m| m.field == field && m.distance() >= margin)
                })
                .collect(),
            Err(_) => vec![None; cases.len()],
        }
    };
    let (minimal, steps) = shrink(found.case, &still_fails);
    let result = runner
        .run_shading(&[minimal], d, s)
        .ok()
        .and_then(|r| r.first().copied());
    let mismatch = result
        .and_then(|r| judge.check(&minimal, &r).err())
        .unwrap_or_else(|| found.mismatch.clone());
    let file = runner.file(&mismatch.field);
    let as_found = if minimal == found.case {
        "not shrunk: no case nearer the course's scene fails as clearly".to_string()
    } else {
        format!(
            "shrunk toward the course's scene in {steps} steps from the case as found, {}, where the GPU gave {}",
            describe_case(&found.case),
            number(f64::from(found.mismatch.gpu)),
        )
    };
    // A colour right only where what GLSL leaves undefined is a NaN depends on it.
    let undefined = match runner {
        ShadingRunner::Glsl(k) if k.undefined() != Undefined::Nan => format!(
            "; this colour comes from a result GLSL leaves undefined ({}): it was right where that result is NaN and is wrong where it is {}, and GPUs differ there, so clamp or guard the input (pow(max(dot(n, h), 0.0), s))",
            crate::glsl::translate::UNDEFINED_RESULTS,
            k.undefined().words()
        ),
        // The kernel gives what GLSL leaves undefined a NaN: a NaN colour is one reaching it.
        ShadingRunner::Glsl(_) if mismatch.gpu.is_nan() => format!(
            "; the colour is NaN: a result GLSL leaves undefined ({}) reaches it, which GPUs give differently (a quotient by zero is infinite on some, NaN on others), so guard the input",
            crate::glsl::translate::UNDEFINED_RESULTS
        ),
        _ => String::new(),
    };
    let message = format!(
        "{file}: {mismatch}; at {} ({as_found}; case {} of batch {} of seed {}){undefined}",
        describe_case(&minimal),
        found.index,
        found.batch,
        found.seed,
    );
    let record = failures::write_record_in(
        &cfg.failures,
        &cfg.name,
        &json!({
            "check": cfg.name,
            "adapter": failures::adapter(&gpu.info),
            "sub_texel_bits": bits,
            "file": file,
            "quantity": quantity(&mismatch.field),
            "seed": found.seed,
            "batch": found.batch,
            "index": found.index,
            "case": case_json(&minimal),
            "case_as_found": case_json(&found.case),
            "gpu_as_found": found.mismatch.gpu,
            "shrink_steps": steps,
            "shrink_margin": margin,
            "ramps": { "diffuse_width": d.width(), "specular_width": s.width() },
            "field": mismatch.field,
            "gpu": mismatch.gpu,
            "reference": mismatch.reference,
            "interval": interval(mismatch.interval),
            "ulps_outside": if mismatch.ulps.is_finite() { json!(mismatch.ulps) } else { json!("NaN") },
            "unwritten": mismatch.unwritten,
            "gpu_result": result.map(|r| result_json(&r)),
            "reference_result": result_json(&reference_result(&minimal, d, s)),
        }),
    )
    .ok();
    PropertyFailure {
        message,
        record,
        checked,
    }
}

/// One step of the course's 8-bit framebuffer: a colour apart by this much shows in its
/// picture, so a failure by this much is one a reader can see.
pub const CLEAR_DISTANCE: f64 = 1.0 / 255.0;

/// How far outside its interval a shrunk case must stay, given the found case's distance:
/// [`CLEAR_DISTANCE`], or half the found distance where that is less (a slip that is small
/// from the start stays at least half as large).
pub fn clear_margin(found: f64) -> f64 {
    (found / 2.0).min(CLEAR_DISTANCE)
}

/// The course's scene as a shading case: its light and material, and the point of the unit
/// sphere nearest the camera, facing it.
pub fn course_case() -> ShadingCase {
    let scene = Scene::course_default();
    let centre = scene.camera.view().transform_point3(Vec3::ZERO);
    let shading = scene.shading();
    ShadingCase {
        position_eye: (centre + Vec3::Z).extend(1.0).to_array(),
        normal_eye: [0.0, 0.0, 1.0, 0.0],
        shading,
    }
}

/// The inputs the shrinker moves, each as a group of lanes of the case.
const GROUPS: usize = 10;

fn group(c: &mut ShadingCase, g: usize) -> &mut [f32] {
    let m = &mut c.shading;
    match g {
        0 => &mut c.position_eye[..3],
        1 => &mut c.normal_eye[..3],
        2 => &mut m.light_in_eye_space[..3],
        3 => &mut m.ka[..3],
        4 => &mut m.kd[..3],
        5 => &mut m.ks[..3],
        6 => &mut m.ia[..3],
        7 => &mut m.id[..3],
        8 => &mut m.is[..3],
        _ => std::slice::from_mut(&mut m.shininess),
    }
}

/// Whether the shading functions are defined at the case: a normal that is not zero, a light
/// away from the point, and l + v away from zero (as the generator keeps them).
fn defined(c: &ShadingCase) -> bool {
    let v3 = |a: [f32; 4]| Vec4::from_array(a).truncate();
    let p = v3(c.position_eye);
    let to_light = v3(c.shading.light_in_eye_space) - p;
    let n = v3(c.normal_eye);
    n.length() > 1e-3
        && to_light.length() > 1e-3
        && p.length() > 1e-3
        && (to_light.normalize() + (-p).normalize()).length() > 1.0 / 48.0
        && c.shading.shininess >= 1.0
}

/// Fractions of the way to the course's value a move tries, largest first.
const STEPS: [f32; 5] = [1.0, 0.5, 0.25, 0.125, 0.0625];

/// Shrinks `case` toward [`course_case`] while `fails` (which judges a batch of cases on the
/// GPU) says the same output still fails: each round tries every group of inputs at every
/// step in one batch and takes the first group's largest move that still fails; then each
/// number is cut to the fewest significant digits (1 to 4) that still fail. Returns the
/// minimal case and the number of moves taken.
pub fn shrink(
    case: ShadingCase,
    fails: &dyn Fn(&[ShadingCase]) -> Vec<Option<ShadingMismatch>>,
) -> (ShadingCase, usize) {
    let target = course_case();
    let mut current = case;
    let mut steps = 0;
    for _round in 0..64 {
        let mut candidates = Vec::new();
        for g in 0..GROUPS {
            for t in STEPS {
                let mut c = current;
                let to: Vec<f32> = group(&mut target.clone(), g).to_vec();
                let lanes = group(&mut c, g);
                if lanes.iter().zip(&to).all(|(a, b)| a == b) {
                    continue;
                }
                for (a, b) in lanes.iter_mut().zip(&to) {
                    *a = if t == 1.0 { *b } else { *a + (*b - *a) * t };
                }
                if defined(&c) {
                    candidates.push(c);
                }
            }
        }
        if candidates.is_empty() {
            break;
        }
        let verdicts = fails(&candidates);
        match candidates.iter().zip(&verdicts).find(|(_, v)| v.is_some()) {
            Some((c, _)) => {
                current = *c;
                steps += 1;
            }
            None => break,
        }
    }
    // Shorter numbers: each component rounded to 1, 2, 3 or 4 significant digits.
    for g in 0..GROUPS {
        for lane in 0..group(&mut current.clone(), g).len() {
            let candidates: Vec<ShadingCase> = (1..=4)
                .filter_map(|digits| {
                    let mut c = current;
                    let x = &mut group(&mut c, g)[lane];
                    let short = significant(*x, digits);
                    let moved = short != *x;
                    *x = short;
                    moved.then_some(c)
                })
                .filter(defined)
                .collect();
            if candidates.is_empty() {
                continue;
            }
            let verdicts = fails(&candidates);
            if let Some((c, _)) = candidates.iter().zip(&verdicts).find(|(_, v)| v.is_some()) {
                current = *c;
                steps += 1;
            }
        }
    }
    (current, steps)
}

/// `x` rounded to `digits` significant decimal digits.
fn significant(x: f32, digits: i32) -> f32 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let x = f64::from(x);
    let scale = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    ((x * scale).round() / scale) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_course_case_is_defined() {
        assert!(defined(&course_case()));
    }

    #[test]
    fn shrinking_moves_what_does_not_matter_to_the_course_scene() {
        // A "GPU" that fails whenever the shininess exceeds 100: the shininess stays above
        // 100, short; everything else becomes the course's.
        let case = crate::reference::counter::shading_case_at(key_of(3, 0), 11);
        let mut case = case;
        case.shading.shininess = 777.7;
        let fails = |cs: &[ShadingCase]| -> Vec<Option<ShadingMismatch>> {
            cs.iter()
                .map(|c| {
                    (c.shading.shininess > 100.0).then(|| ShadingMismatch {
                        field: "specular".into(),
                        gpu: 0.0,
                        reference: 0.0,
                        interval: crate::reference::interval::Interval::point(0.0),
                        ulps: 1.0,
                        unwritten: false,
                    })
                })
                .collect()
        };
        let (minimal, steps) = shrink(case, &fails);
        let mut expected = course_case();
        expected.shading.shininess = minimal.shading.shininess;
        assert!(steps > 0);
        assert_eq!(minimal.position_eye, expected.position_eye);
        assert_eq!(minimal.normal_eye, expected.normal_eye);
        assert_eq!(minimal.shading.kd, expected.shading.kd);
        assert!(minimal.shading.shininess > 100.0 && minimal.shading.shininess < 777.7);
        assert_eq!(
            minimal.shading.shininess,
            significant(minimal.shading.shininess, 3)
        );
    }
}
