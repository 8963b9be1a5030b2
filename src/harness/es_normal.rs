//! A student's normal-mapping fragment shader (`normal.frag`, Fall 2022 on) against the
//! reference: Phong's illumination in tangent space, where the surface's normal is (0, 0, 1),
//! or with the normal map on its texel mapped from [0, 1] to [−1, 1].
//!
//! The file, compiled as shading kernels ([`crate::glsl::es::compile_kernels`]), runs one
//! random case per pixel: the lights, material, eye, position and vertex colour of
//! [`crate::harness::lights`]'s cases, read as tangent-space vectors, the texture on or off,
//! and the normal map on in half the cases, its lookup giving a random 8-bit texel (off, the
//! lookup gives a texel whose normal is not (0, 0, 1), which a file must not let through).
//! Each colour is held to the reference's bounds
//! ([`crate::reference::lights_bounds::normal_mapped_illumination`]), the texel's mapping
//! correctly rounded, the normal normalised or not, under either specular model.

use crate::error::Result;
use crate::glsl::terms::Term;
use crate::gpu::Gpu;
use crate::harness::es_diagnose::{case_slips, sentence, EsDiagnosis};
use crate::harness::es_shading::{
    draw_in_halves, judge_by, judge_on_two_cores, EsKernel, EsVerdict, Judged, Tally,
    UNSET_TEXTURE, WIDTH,
};
use crate::harness::lights::{case_stream, LightsCase, CASE_WORDS};
use crate::harness::shading::Rng;
use crate::reference::interval::Interval;
use crate::reference::lights::SpecularModel;
use crate::reference::lights_bounds::{fragment_colour, normal_mapped_illumination};
use crate::reference::ramp::Ramp;
use crate::reference::slips::holds;

/// The word where the case says whether the normal map is on (`useNormalMap`).
const USE_NORMAL_MAP_WORD: usize = 146;

/// What the normal map's lookup gives where the map is off: a texel whose normal leans away
/// from (0, 0, 1).
pub const UNSET_NORMAL_TEXEL: [f32; 4] = [0.9, 0.3, 0.6, 1.0];

/// One case: the lighting (in tangent space) and the normal map's texel where the map is on.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalCase {
    /// The lights, material, eye, fragment and texture; the fragment's normal is unused.
    pub case: LightsCase,
    /// The normal map's texel (RGBA, each k/255), where the map is on.
    pub texel: Option<[f32; 4]>,
}

/// How a case's texel becomes its normal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mapping {
    /// The course's: 2·texel − 1.
    Remapped,
    /// The texel as it is (a slip).
    AsRead,
}

impl NormalCase {
    /// Writes the case's words: [`LightsCase::words`], the flag, then the texel the lookup of
    /// the normal map gives.
    pub fn write(&self, slot: &mut [u32]) {
        slot[..CASE_WORDS].copy_from_slice(&self.case.words());
        if self.case.texture.is_none() {
            slot[160..164].copy_from_slice(&UNSET_TEXTURE.map(f32::to_bits));
        }
        slot[USE_NORMAL_MAP_WORD] = u32::from(self.texel.is_some());
        let texel = self.texel.unwrap_or(UNSET_NORMAL_TEXEL);
        slot[CASE_WORDS..CASE_WORDS + 4].copy_from_slice(&texel.map(f32::to_bits));
    }

    /// The normal the shader lights with: (0, 0, 1), or the texel mapped as `mapping` says,
    /// each component correctly rounded (`2.0 * t - 1.0`, `(t - 0.5) * 2.0` or fused).
    fn normal(&self, mapping: Mapping) -> [Interval; 3] {
        match self.texel {
            None => [0.0, 0.0, 1.0].map(Interval::point),
            Some(t) => std::array::from_fn(|k| match mapping {
                Mapping::Remapped => {
                    let exact = 2.0 * f64::from(t[k]) - 1.0;
                    Interval::new(exact, exact).round_out()
                }
                Mapping::AsRead => Interval::point(t[k]),
            }),
        }
    }

    /// The bounds of the colour with the specular term by `model` and the texel mapped as
    /// `mapping` says.
    fn bounds_with(&self, model: SpecularModel, mapping: Mapping) -> [Interval; 4] {
        let case = LightsCase {
            specular_model: model,
            ..self.case.clone()
        };
        let illumination =
            normal_mapped_illumination(&case.lighting(), &case.fragment, self.normal(mapping));
        let texture = case.texture.map(|t| t.map(Interval::point));
        fragment_colour(illumination, case.fragment.colour, texture)
    }

    /// The bounds of the colour with the specular term by `model`.
    pub fn bounds(&self, model: SpecularModel) -> [Interval; 4] {
        self.bounds_with(model, Mapping::Remapped)
    }

    /// The case in words: the lighting in tangent space, the fragment and the normal map.
    pub fn describe(&self) -> String {
        let c = &self.case;
        let v = |a: [f32; 3]| format!("({:.4}, {:.4}, {:.4})", a[0], a[1], a[2]);
        format!(
            "{} (tangent space); the fragment at {}, colour ({:.4}, {:.4}, {:.4}, {:.4}); {}; {}",
            c.describe_lighting(),
            v(c.fragment.position),
            c.fragment.colour[0],
            c.fragment.colour[1],
            c.fragment.colour[2],
            c.fragment.colour[3],
            match c.texture {
                Some(t) => format!(
                    "texture ({:.4}, {:.4}, {:.4}, {:.4})",
                    t[0], t[1], t[2], t[3]
                ),
                None => "no texture".into(),
            },
            match self.texel {
                Some(t) => format!(
                    "the normal map on, its texel ({:.4}, {:.4}, {:.4})",
                    t[0], t[1], t[2]
                ),
                None => "the normal map off".into(),
            },
        )
    }
}

/// `n` random cases from `seed`: the lighting cases of [`case_stream`], and in half of them
/// the normal map on with the 8-bit texel of a random direction away from the surface (its
/// z at least 0.1 of its length), as normal maps hold.
pub fn random_normal_cases(seed: u64, n: usize) -> Vec<NormalCase> {
    let mut rng = Rng::new(seed ^ 0x6e6f_726d);
    case_stream(seed)
        .take(n)
        .map(|case| {
            let mut r = |lo: f32, hi: f32| lo + (hi - lo) * rng.unit();
            let texel = (r(0.0, 1.0) < 0.5).then(|| {
                let d = glam::Vec3::new(r(-1.0, 1.0), r(-1.0, 1.0), r(0.1, 1.0)).normalize();
                let byte = |x: f32| ((0.5 * (x + 1.0) * 255.0).round() / 255.0).clamp(0.0, 1.0);
                [byte(d.x), byte(d.y), byte(d.z), 1.0]
            });
            NormalCase { case, texel }
        })
        .collect()
}

/// `normal.frag` of `term` (`source`, read from `origin`) compiled as shading kernels.
pub fn normal_kernel(
    gpu: &Gpu,
    term: &Term,
    (file, origin, source): (&str, &str, &str),
) -> Result<(EsKernel, Vec<crate::glsl::GlslWarning>)> {
    let kernels = crate::glsl::es::compile_kernels(term, file, origin, source, WIDTH)?;
    Ok((EsKernel::new(gpu, &kernels)?, kernels.warnings))
}

/// The colour of each case, for each value of what GLSL leaves undefined.
fn run(kernel: &EsKernel, cases: &[NormalCase]) -> Result<Vec<Vec<[f32; 4]>>> {
    // No ramp lookup in normal.frag: the ramps are bound only because the layout has them.
    let ramp = Ramp::grey([0, 255]);
    let fill = |i: usize, slot: &mut [u32]| cases[i].write(slot);
    kernel.run_with(cases.len(), &fill, (&ramp, &ramp))
}

/// Judges `normal.frag` (`file`), compiled as `kernel`, on `n` random cases of `seed` under
/// both specular models, drawn and judged in two halves on two cores.
pub fn check_normal_fragment(
    kernel: &EsKernel,
    file: &str,
    seed: u64,
    n: usize,
) -> Result<EsVerdict> {
    let halves: Vec<Vec<NormalCase>> = draw_in_halves(seed, n, random_normal_cases);
    let mut runs = Vec::new();
    for half in &halves {
        runs.push(run(kernel, half)?);
    }
    let pass = |full: bool| -> Tally {
        let mut tally = Tally::default();
        for (half, colours) in halves.iter().zip(&runs) {
            tally.add(judge_on_two_cores(half, colours, &|chunk, colours| {
                let judged = Judged {
                    bounds: &|c: &NormalCase, m| c.bounds(m),
                    lights: &|c: &NormalCase| c.case.count,
                    describe: &|c: &NormalCase| c.describe(),
                };
                judge_by(chunk, colours, judged, full)
            }));
        }
        tally
    };
    Ok(Tally::of(pass).verdict(file))
}

/// A slip of `normal.frag`: its name, its sentence (`{map}` and `{use_map}` stand for the
/// term's names) and how it changes a case's bounds.
struct NormalSlip {
    name: &'static str,
    sentence: &'static str,
    bounds: fn(&NormalCase, SpecularModel) -> [Interval; 4],
}

const SLIPS: &[NormalSlip] = &[
    NormalSlip {
        name: "the normal map not remapped",
        sentence: "the normal map's texel is used as it is read, in [0, 1]: map it to [-1, 1], n = texture({map}, uv).rgb * 2.0 - 1.0",
        bounds: |c, m| c.bounds_with(m, Mapping::AsRead),
    },
    NormalSlip {
        name: "the normal map ignored",
        sentence: "the normal stays (0, 0, 1) where {use_map} is on: it is the normal map's texel, mapped to [-1, 1]",
        bounds: |c, m| {
            NormalCase {
                texel: None,
                ..c.clone()
            }
            .bounds(m)
        },
    },
    NormalSlip {
        name: "the normal map always on",
        sentence: "the normal map is read whether or not {use_map} is on: where it is 0, the normal is (0, 0, 1)",
        bounds: |c, m| {
            NormalCase {
                texel: Some(c.texel.unwrap_or(UNSET_NORMAL_TEXEL)),
                ..c.clone()
            }
            .bounds(m)
        },
    },
];

/// The names of the slips of normal mapping's own the diagnosis can name (beside the
/// lighting's, [`case_slips`]).
pub fn slip_names() -> Vec<&'static str> {
    SLIPS.iter().map(|s| s.name).collect()
}

/// What is wrong with a failing `normal.frag` of `term`, compiled as `kernel`: the slips whose
/// bounds hold every case of a batch of `seed` under one specular model.
pub fn diagnose_normal_fragment(
    kernel: &EsKernel,
    term: &Term,
    file: &str,
    seed: u64,
) -> Result<EsDiagnosis> {
    use crate::glsl::terms::Role;
    let cases = random_normal_cases(seed ^ 0xd1a6_0e05, 2048);
    let colours = &run(kernel, &cases)?[0];
    let name = |role: Role, fallback: &'static str| term.name_in(file, role).unwrap_or(fallback);
    let explains = |bounds: &dyn Fn(&NormalCase, SpecularModel) -> [Interval; 4]| {
        [SpecularModel::Reflection, SpecularModel::HalfVector]
            .iter()
            .any(|model| {
                cases.iter().zip(colours).all(|(c, colour)| {
                    let b = bounds(c, *model);
                    (0..4).all(|k| holds(b[k], colour[k]))
                })
            })
    };
    let mut slips = Vec::new();
    let mut sentences = Vec::new();
    for slip in SLIPS {
        if explains(&slip.bounds) {
            slips.push(slip.name);
            sentences.push(
                slip.sentence
                    .replace("{map}", name(Role::NormalMap, "normalMap"))
                    .replace("{use_map}", name(Role::UseNormalMap, "useNormalMap")),
            );
        }
    }
    // The lighting's own slips, as in a Phong shader, in tangent space.
    for (slip, text, change) in case_slips() {
        let changed = |c: &NormalCase, m: SpecularModel| {
            let mut c = c.clone();
            change(&mut c.case);
            c.bounds(m)
        };
        if !slips.contains(&slip) && explains(&changed) {
            slips.push(slip);
            sentences.push(sentence(text, term, file));
        }
    }
    let sentence = match sentences.as_slice() {
        [] => format!(
            "none of the known slips explains it: compare it with the solution `artrender shaders export DIR --glsl --course {}` writes",
            term.name
        ),
        [one] => one.clone(),
        _ => format!("one of these explains it equally well: {}", slips.join("; ")),
    };
    Ok(EsDiagnosis { slips, sentence })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar reference's colour (the normal normalised) lies in every case's bounds.
    #[test]
    fn random_cases_are_in_their_own_bounds() {
        for c in random_normal_cases(3, 2000) {
            let normal = match c.texel {
                None => [0.0, 0.0, 1.0],
                Some(t) => [2.0 * t[0] - 1.0, 2.0 * t[1] - 1.0, 2.0 * t[2] - 1.0],
            };
            for model in [SpecularModel::Reflection, SpecularModel::HalfVector] {
                let mut case = c.case.clone();
                case.specular_model = model;
                case.fragment.normal = normal;
                let colour =
                    crate::reference::lights::phong(&case.lighting(), &case.fragment, case.texture);
                let b = c.bounds(model);
                for k in 0..4 {
                    assert!(
                        b[k].contains(colour[k]),
                        "{k}: {} not in {:?}",
                        colour[k],
                        b[k]
                    );
                }
            }
        }
    }
}
