//! Diagnosis of a failing shader: which term is wrong, and which known slip explains it.
//!
//! After a check fails, the shader runs once more on a diagnostic batch: cases built to
//! separate the terms of the colour (only ambient light, only diffuse with the light in front
//! of or behind the surface, only specular with h·n above or below 0, n·l near 0, h·n near 1,
//! the course's own material) and random cases; for outlines, random views of the built-in
//! models. Each output is then held against the correct reference's bounds and against those of
//! every slip of [`crate::reference::slips`] made in that file, alone and in pairs. A slip
//! *explains* a file when every output lies within its bounds and some output lies outside the
//! correct reference's: the evidence rule of `docs/diagnosis.md`.

use glam::{Vec3, Vec4};
use serde::Serialize;

use crate::error::Result;
use crate::harness::capture::Capture;
use crate::harness::properties::{Models, ShadingRunner, View};
use crate::harness::shading::{make_case, Rng, UNIFORMS_PER_CASE};
use crate::reference::blinn_phong as bp;
use crate::reference::cases::{OutlineResult, ShadingCase};
use crate::reference::edge_mesh::{EdgeMesh, EdgeVertex};
use crate::reference::interval::Interval;
use crate::reference::ramp::Ramp;
use crate::reference::scene::{Frame, Scene};
use crate::reference::slips::{self, colour_holds, holds, Colours, Slip};

/// What the diagnosis found for one file of the student's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FileDiagnosis {
    /// The file (`phong.frag`), or for WGSL the function's file and what it computes.
    pub file: String,
    /// `pass`, `fail` or `starter`.
    pub verdict: &'static str,
    /// The names of the slips that explain the file's outputs (one, or a pair), if any.
    pub slips: Vec<&'static str>,
    /// Other sets of slips that explain them equally well.
    pub alternatives: Vec<Vec<&'static str>>,
    /// One sentence for the student.
    pub sentence: String,
    /// What each term (or each part of the outline) does: "the diffuse term is right", ...
    pub terms: Vec<String>,
    /// The stem of the pictures of the course's scene drawn with the file (`course-stage2-phong`:
    /// `-gpu.png`, `-reference.png`, `-mask.png`, `-heat.png` in the report's failure folder).
    pub pictures: Option<String>,
}

/// The cases of the diagnostic batch, each tagged with what it isolates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Group {
    Random,
    AmbientOnly,
    DiffuseInFront,
    DiffuseBehind,
    SpecularAbove,
    SpecularBelow,
    Grazing,
    Highlight,
    CourseScene,
}

const PER_GROUP: usize = 256;

/// Smooth, strictly increasing and different colour ramps, so that every coordinate mistake and
/// an exchange of the two moves the colour looked up.
pub fn diagnostic_ramps() -> (Ramp, Ramp) {
    let ramp = |powers: [f32; 3]| {
        Ramp::new(
            (0..256)
                .map(|i| {
                    let x = i as f32 / 255.0;
                    let c = powers.map(|p| (x.powf(p) * 255.0).round() as u8);
                    [c[0], c[1], c[2], 255]
                })
                .collect(),
        )
    };
    (ramp([0.6, 0.9, 1.3]), ramp([2.0, 1.5, 3.0]))
}

/// The diagnostic shading cases.
fn shading_cases(seed: u64) -> Vec<(Group, ShadingCase)> {
    let mut rng = Rng::new(seed ^ 0xD1A6_0515);
    let mut out = Vec::new();
    let course = Scene::course_default().shading();
    let terms = |c: &ShadingCase| {
        let v = |a: [f32; 4]| Vec3::new(a[0], a[1], a[2]);
        bp::lighting_terms(
            v(c.position_eye),
            v(c.normal_eye),
            v(c.shading.light_in_eye_space),
        )
    };
    let groups = [
        Group::Random,
        Group::AmbientOnly,
        Group::DiffuseInFront,
        Group::DiffuseBehind,
        Group::SpecularAbove,
        Group::SpecularBelow,
        Group::Grazing,
        Group::Highlight,
        Group::CourseScene,
    ];
    for group in groups {
        let mut made = 0;
        let mut tries = 0;
        while made < PER_GROUP && tries < PER_GROUP * 50 {
            tries += 1;
            let mut u = [0.0f32; UNIFORMS_PER_CASE];
            for x in &mut u {
                *x = rng.unit();
            }
            // Normals: a random direction, grazing the light, or near the half vector.
            u[6] = match group {
                Group::Grazing => 0.6,
                Group::Highlight => 0.9,
                Group::SpecularAbove => 0.75 + 0.25 * u[6],
                _ => 0.5 * u[6],
            };
            // Materials away from 0, so every term shows.
            for x in &mut u[11..29] {
                *x = 0.2 + 0.8 * *x;
            }
            // Exponents from 1 to 100: above that the highlight is a needle no case hits.
            u[29] *= 0.66;
            let mut c = make_case(&u);
            let zero = [0.0, 0.0, 0.0, 1.0];
            let t = terms(&c);
            let keep = match group {
                Group::AmbientOnly => {
                    c.shading.kd = zero;
                    c.shading.ks = zero;
                    true
                }
                Group::DiffuseInFront | Group::DiffuseBehind => {
                    c.shading.ka = zero;
                    c.shading.ks = zero;
                    (t.n_dot_l > 0.05) == (group == Group::DiffuseInFront) && t.n_dot_l.abs() > 0.05
                }
                Group::SpecularAbove | Group::SpecularBelow => {
                    c.shading.ka = zero;
                    c.shading.kd = zero;
                    (t.h_dot_n > 0.05) == (group == Group::SpecularAbove) && t.h_dot_n.abs() > 0.05
                }
                Group::CourseScene => {
                    let light = c.shading.light_in_eye_space;
                    c.shading = course;
                    c.shading.light_in_eye_space = light;
                    true
                }
                _ => true,
            };
            if keep {
                out.push((group, c));
                made += 1;
            }
        }
    }
    out
}

/// Which colour a file computes.
#[derive(Clone, Copy)]
enum Output {
    Phong,
    Artsy,
}

impl Output {
    fn of(self, c: &Colours) -> [Interval; 3] {
        match self {
            Output::Phong => c.phong,
            Output::Artsy => c.artsy,
        }
    }
}

/// Per-case bounds of one slip set, computed once for both outputs.
struct Bounded {
    colours: Vec<Colours>,
}

fn bounded(cases: &[(Group, ShadingCase)], d: &Ramp, s: &Ramp, bits: u32, set: &[Slip]) -> Bounded {
    Bounded {
        colours: cases
            .iter()
            .map(|(_, c)| slips::shade(c, d, s, bits, set))
            .collect(),
    }
}

/// Whether every GPU colour of `output` lies within `b`'s bounds.
fn consistent(b: &Bounded, gpu: &[[f32; 3]], output: Output) -> bool {
    b.colours
        .iter()
        .zip(gpu)
        .all(|(c, g)| (0..3).all(|k| colour_holds(output.of(c)[k], g[k])))
}

/// The slip sets (single slips first, pairs where none alone) that explain `gpu`.
fn explaining<F: Fn(&[Slip]) -> bool>(candidates: &[Slip], explains: F) -> Vec<Vec<Slip>> {
    let singles: Vec<Vec<Slip>> = candidates
        .iter()
        .filter(|s| explains(&[**s]))
        .map(|s| vec![*s])
        .collect();
    if !singles.is_empty() {
        return singles;
    }
    let mut pairs = Vec::new();
    for (i, a) in candidates.iter().enumerate() {
        for b in &candidates[i + 1..] {
            if explains(&[*a, *b]) {
                pairs.push(vec![*a, *b]);
            }
        }
    }
    pairs
}

/// The sentence and slips of a diagnosis from the explaining sets.
fn conclude(file: &str, sets: &[Vec<Slip>]) -> (Vec<&'static str>, Vec<Vec<&'static str>>, String) {
    let names = |set: &Vec<Slip>| set.iter().map(|s| s.name()).collect::<Vec<_>>();
    match sets.first() {
        None => (
            Vec::new(),
            Vec::new(),
            format!(
                "{file} computes something that none of the known slips explains (alone or in pairs); see the terms below and the failing case"
            ),
        ),
        Some(first) => {
            let sentence = first
                .iter()
                .map(|s| s.info().sentence)
                .collect::<Vec<_>>()
                .join("; and ");
            (
                names(first),
                sets[1..].iter().map(names).collect(),
                format!("{file}: {sentence}"),
            )
        }
    }
}

/// The sentence for a file whose text was changed from the starter's while it still does what
/// the starter does (`does`): that, then what the slips that explain it say, if any.
fn changed_like_the_starter(
    file: &str,
    does: &str,
    sets: &[Vec<Slip>],
    sentence: String,
) -> String {
    let head = format!(
        "{file} has been changed from the starter, but it still {does}, as the starter does"
    );
    match sets.first() {
        Some(_) => format!(
            "{head}: {}",
            sentence.trim_start_matches(&format!("{file}: "))
        ),
        None => head,
    }
}

/// Whether two bounds are apart: no value lies in both (a bound that admits every value is
/// apart from a finite one).
fn apart(a: Interval, b: Interval) -> bool {
    let any = |i: Interval| !(i.lo.is_finite() && i.hi.is_finite());
    any(a) != any(b) || a.hi < b.lo || b.hi < a.lo
}

/// What each term does where `slips` explain the file: a term is wrong where the slips' bounds
/// of that term alone lie apart from the correct reference's (each term bounded on its own, so
/// a mistake in one term is never blamed on another), and where that is: the sign of n·l for
/// the diffuse term, of h·n for the specular one.
fn slip_term_lines(
    cases: &[(Group, ShadingCase)],
    correct: &Bounded,
    slipped: &Bounded,
    output: Output,
) -> Vec<String> {
    let terms = |c: &Colours| match output {
        Output::Phong => c.phong_terms,
        Output::Artsy => c.artsy_terms,
    };
    slips::TERMS
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let (mut above, mut below) = (false, false);
            for (((_, case), right), wrong) in
                cases.iter().zip(&correct.colours).zip(&slipped.colours)
            {
                let (r, w) = (terms(right)[k], terms(wrong)[k]);
                if (0..3).any(|ch| apart(r[ch], w[ch])) {
                    let t = lighting(case);
                    let sign = if k == 2 { t.h_dot_n } else { t.n_dot_l };
                    if sign > 0.0 {
                        above = true;
                    } else {
                        below = true;
                    }
                }
            }
            let (var, op) = if k == 2 {
                ("h·n", ["> 0", "< 0"])
            } else {
                ("n·l", ["> 0", "< 0"])
            };
            match (above, below, k) {
                (false, false, _) => format!("the {name} term is right"),
                (_, _, 0) | (true, true, _) => format!("the {name} term is wrong"),
                (true, false, _) => format!("the {name} term is wrong wherever {var} {}", op[0]),
                (false, true, _) => format!("the {name} term is wrong wherever {var} {}", op[1]),
            }
        })
        .collect()
}

/// The reference's lighting terms of a case.
fn lighting(c: &ShadingCase) -> bp::LightingTerms {
    let v = |a: [f32; 4]| Vec3::new(a[0], a[1], a[2]);
    bp::lighting_terms(
        v(c.position_eye),
        v(c.normal_eye),
        v(c.shading.light_in_eye_space),
    )
}

/// The isolating groups and the condition each stands for, in the order the lines are said.
const CONDITIONS: [(Group, &str); 8] = [
    (Group::AmbientOnly, "with only ambient light (kd = ks = 0)"),
    (
        Group::DiffuseInFront,
        "with only diffuse light, the light in front (n·l > 0)",
    ),
    (
        Group::DiffuseBehind,
        "with only diffuse light, the light behind (n·l < 0)",
    ),
    (Group::SpecularAbove, "with only specular light, h·n > 0"),
    (Group::SpecularBelow, "with only specular light, h·n < 0"),
    (
        Group::Grazing,
        "where the light grazes the surface (n·l near 0)",
    ),
    (
        Group::Highlight,
        "at the centre of the highlight (h·n near 1)",
    ),
    (Group::CourseScene, "with the course's material and light"),
];

/// Where the output was right and wrong in each of `groups`: said of the conditions, not of the
/// terms, since without a slip that explains the file a wrong term can show where another is
/// lit (a specular term without ks·Is shows with ks = 0).
fn group_lines(cases: &[(Group, ShadingCase)], ok: &[bool], groups: &[Group]) -> Vec<String> {
    CONDITIONS
        .iter()
        .filter(|(g, _)| groups.contains(g))
        .map(|(g, what)| {
            let (mut n, mut bad) = (0, 0);
            for ((group, _), good) in cases.iter().zip(ok) {
                if group == g {
                    n += 1;
                    bad += usize::from(!good);
                }
            }
            if bad == 0 {
                format!("right {what} ({n} cases)")
            } else {
                format!("wrong {what} ({bad} of {n} cases)")
            }
        })
        .collect()
}

/// The first alpha among `alphas` that the framebuffer does not keep as 1 (a fragment shader
/// writes `vec4(c, 1.0)`), if any.
fn wrong_alpha(mut alphas: impl Iterator<Item = f32>) -> Option<f32> {
    alphas.find(|a| crate::reference::bounds::stored(*a) != 1.0)
}

/// What a wrong alpha means, in the course's words.
fn alpha_sentence(alpha: f32) -> String {
    format!(
        "the colour's alpha (its fourth channel) is {} where it must be 1: the course's framebuffer stores it, so write color = vec4(c, 1.0)",
        crate::harness::shading::number(f64::from(alpha))
    )
}

/// The places where mistakes show: where the light grazes, at the highlight's centre, and with
/// the course's own material.
const PLACES: [Group; 3] = [Group::Grazing, Group::Highlight, Group::CourseScene];

/// Diagnoses the fragment shaders `shader` runs (a student's phong.frag and artsy.frag, or
/// artrender's WGSL functions): one [`FileDiagnosis`] per colour. `files` names the files of the
/// two colours as the user knows them.
pub fn diagnose_shading(
    shader: ShadingRunner<'_>,
    bits: u32,
    seed: u64,
    files: [&str; 2],
    edited: [Option<bool>; 2],
) -> Result<Vec<FileDiagnosis>> {
    let cases = shading_cases(seed);
    let (d, s) = diagnostic_ramps();
    let plain: Vec<ShadingCase> = cases.iter().map(|(_, c)| *c).collect();
    let results = shader.run_shading(&plain, &d, &s)?;
    // What the files give where what GLSL leaves undefined is 0.5 rather than NaN.
    let half = match shader.with_undefined_half() {
        Some(k) => Some(k.run_shading(&plain, &d, &s)?),
        None => None,
    };
    let correct = bounded(&cases, &d, &s, bits, &[]);
    let mut out = Vec::new();
    for (output, file, edited) in [
        (Output::Phong, files[0], edited[0]),
        (Output::Artsy, files[1], edited[1]),
    ] {
        let rgba = |r: &crate::reference::cases::ShadingResult| match output {
            Output::Phong => r.phong,
            Output::Artsy => r.artsy,
        };
        let gpu: Vec<[f32; 3]> = results
            .iter()
            .map(|r| {
                let c = rgba(r);
                [c[0], c[1], c[2]]
            })
            .collect();
        let alpha = wrong_alpha(results.iter().map(|r| rgba(r)[3]));
        // Each case's colour inside the correct bounds.
        let right = |results: &[crate::reference::cases::ShadingResult]| -> Vec<bool> {
            correct
                .colours
                .iter()
                .zip(results)
                .map(|(c, r)| (0..3).all(|k| colour_holds(output.of(c)[k], rgba(r)[k])))
                .collect()
        };
        let ok = right(&results);
        if ok.iter().all(|g| *g)
            && alpha.is_none()
            && half.as_deref().is_some_and(|h| right(h).contains(&false))
        {
            out.push(FileDiagnosis {
                file: file.to_string(),
                verdict: "fail",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!(
                    "{file}: its colour comes from a result GLSL leaves undefined ({}): right where that result is NaN, wrong where it is {}, and GPUs differ there; clamp or guard the input, as in pow(max(dot(n, h), 0.0), s)",
                    crate::glsl::translate::UNDEFINED_RESULTS,
                    crate::glsl::translate::Undefined::Half.words()
                ),
                terms: vec!["right on every diagnostic case where the undefined result is NaN".into()],
                pictures: None,
            });
            continue;
        }
        if ok.iter().all(|g| *g) && alpha.is_none() {
            out.push(FileDiagnosis {
                file: file.to_string(),
                verdict: "pass",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!("{file}: right on every diagnostic case"),
                terms: Vec::new(),
                pictures: None,
            });
            continue;
        }
        // The starter writes one colour whatever the inputs.
        if let (true, Some(a)) = (ok.iter().all(|g| *g), alpha) {
            out.push(FileDiagnosis {
                file: file.to_string(),
                verdict: "fail",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!("{file}: {}", alpha_sentence(a)),
                terms: vec![
                    "the colour's red, green and blue channels are right on every diagnostic case"
                        .into(),
                ],
                pictures: None,
            });
            continue;
        }
        // One colour whatever the inputs: the starter, unless its text says it was changed
        // (then a fail of its own, and the slip search goes on).
        let constant = gpu.windows(2).all(|w| w[0] == w[1]);
        if constant && edited != Some(true) {
            out.push(FileDiagnosis {
                file: file.to_string(),
                verdict: "starter",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!(
                    "{file} writes the same colour everywhere, whatever the light and material: it looks like the unmodified starter file"
                ),
                terms: Vec::new(),
                pictures: None,
            });
            continue;
        }
        let course_file = match output {
            Output::Phong => "phong.frag",
            Output::Artsy => "artsy.frag",
        };
        let candidates = slips::slips_of(course_file);
        let sets = explaining(&candidates, |set| {
            consistent(&bounded(&cases, &d, &s, bits, set), &gpu, output)
        });
        let terms = match sets.first() {
            Some(set) => {
                let slipped = bounded(&cases, &d, &s, bits, set);
                let mut lines = slip_term_lines(&cases, &correct, &slipped, output);
                lines.extend(group_lines(&cases, &ok, &PLACES));
                lines
            }
            None => group_lines(&cases, &ok, &CONDITIONS.map(|(g, _)| g)),
        };
        let (slips, alternatives, mut sentence) = conclude(file, &sets);
        // Unexplained, and NaN: what GLSL leaves undefined reaches the colour (the kernels give
        // it a NaN).
        let nan = gpu.iter().filter(|c| c.iter().any(|x| x.is_nan())).count();
        if sets.is_empty() && nan > 0 {
            sentence = format!(
                "{file}: its colour is NaN on {nan} of {} diagnostic cases: a result GLSL leaves undefined ({}) reaches it, which GPUs give differently, so guard the input (a division by zero, pow of a negative number)",
                gpu.len(),
                crate::glsl::translate::UNDEFINED_RESULTS
            );
        }
        if constant {
            sentence = changed_like_the_starter(
                file,
                "writes the same colour everywhere, whatever the light and material",
                &sets,
                sentence,
            );
        }
        if let Some(a) = alpha {
            sentence = format!("{sentence}; and {}", alpha_sentence(a));
        }
        out.push(FileDiagnosis {
            file: file.to_string(),
            verdict: "fail",
            slips,
            alternatives,
            sentence,
            terms,
            pictures: None,
        });
    }
    Ok(out)
}

/// Views of the outline diagnosis: random orbits, distances, fields of view, model transforms
/// (non-uniform scale, so the normal matrix differs from the model-view matrix) and thicknesses.
pub fn outline_views(seed: u64, models: usize) -> Vec<View> {
    let mut rng = Rng::new(seed ^ 0x0071_11E5);
    let mut r = |lo: f32, hi: f32| lo + (hi - lo) * rng.unit();
    (0..12)
        .map(|k| View {
            model: k % models,
            yaw: r(-180.0, 180.0),
            pitch: r(-80.0, 80.0),
            distance: r(2.5, 6.0),
            fovy: r(20.0, 60.0),
            scale: [r(0.5, 1.8), r(0.5, 1.8), r(0.5, 1.8)],
            rotation: (
                [r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0)],
                r(0.0, std::f32::consts::TAU),
            ),
            translation: [r(-0.3, 0.3), r(-0.3, 0.3), r(-0.3, 0.3)],
            thickness: r(0.005, 0.05),
        })
        .collect()
}

/// One vertex of the outline diagnosis: its frame, its edge vertex and the GPU's clip position.
struct OutlineSample {
    frame: usize,
    vertex: EdgeVertex,
    clip: [f32; 4],
}

fn clip_holds(bounds: Option<[Interval; 4]>, clip: [f32; 4]) -> bool {
    match bounds {
        // The decision may go either way: nothing to hold against.
        None => true,
        Some(b) => (0..4).all(|k| holds(b[k], clip[k])),
    }
}

/// Diagnoses the outline vertex stage (`file`, the user's name for it) on random views of
/// `models`, through the real vertex stage `capture` runs.
pub fn diagnose_outline(
    capture: &Capture,
    models: &Models,
    seed: u64,
    file: &str,
    edited: Option<bool>,
) -> Result<FileDiagnosis> {
    let edges: Vec<&EdgeMesh> = (0..models.len()).map(|i| models.get(i).1).collect();
    diagnose_outline_by(
        &edges,
        &|model, scene| capture.outline(models.get(model).2, scene, OUTLINE_W, OUTLINE_H),
        seed,
        file,
        edited,
    )
}

/// The size of the outline diagnosis's frames.
const OUTLINE_W: u32 = 64;
const OUTLINE_H: u32 = 48;

/// [`diagnose_outline`] of a stage that `outline` runs: each edge-quad vertex's result for the
/// edge mesh `model` (an index into `edges`) seen in `scene`, in a frame of 64 × 48.
pub fn diagnose_outline_by(
    edges: &[&EdgeMesh],
    outline: &dyn Fn(usize, &Scene) -> Result<Vec<OutlineResult>>,
    seed: u64,
    file: &str,
    edited: Option<bool>,
) -> Result<FileDiagnosis> {
    let views = outline_views(seed, edges.len());
    let mut frames: Vec<Frame> = Vec::new();
    let mut samples = Vec::new();
    for view in &views {
        let model = view.model % edges.len();
        let edges = edges[model];
        let scene = view.scene();
        let frame = scene.frame(OUTLINE_W as f32 / OUTLINE_H as f32);
        let results: Vec<OutlineResult> = outline(model, &scene)?;
        // Every fourth quad keeps the batch small; the displaced corners are the ones that tell.
        for (quad, res) in edges.vertices.chunks(4).zip(results.chunks(4)).step_by(3) {
            for (v, r) in quad.iter().zip(res) {
                if v.normal != [0.0; 3] {
                    samples.push(OutlineSample {
                        frame: frames.len(),
                        vertex: *v,
                        clip: r.clip,
                    });
                }
            }
        }
        frames.push(frame);
    }
    let holds_for = |set: &[Slip], s: &OutlineSample| {
        clip_holds(
            slips::outline_clip(&frames[s.frame], &s.vertex, set),
            s.clip,
        )
    };
    let ok: Vec<bool> = samples.iter().map(|s| holds_for(&[], s)).collect();
    if ok.iter().all(|g| *g) {
        return Ok(FileDiagnosis {
            file: file.to_string(),
            verdict: "pass",
            slips: Vec::new(),
            alternatives: Vec::new(),
            sentence: format!("{file}: right on every diagnostic vertex"),
            terms: Vec::new(),
            pictures: None,
        });
    }
    let candidates: Vec<Slip> = slips::slips_of("outline.vert");
    let sets = explaining(&candidates, |set| samples.iter().all(|s| holds_for(set, s)));
    // Displacing nothing is the starter, unless its text says it was changed.
    let still = sets
        .first()
        .is_some_and(|s| s == &[Slip::NoVertexDisplaced]);
    let starter = still && edited != Some(true);
    let (slips, alternatives, mut sentence) = conclude(file, &sets);
    if still && !starter {
        sentence = changed_like_the_starter(file, "displaces no vertex", &sets, sentence);
    }
    Ok(FileDiagnosis {
        file: file.to_string(),
        verdict: if starter { "starter" } else { "fail" },
        slips,
        alternatives,
        sentence,
        terms: outline_terms(&frames, &samples),
        pictures: None,
    })
}

/// The silhouette decision, and for vertices both sides displace, the move backed out into
/// object space: its length against thickness and its angle to the vertex normal.
fn outline_terms(frames: &[Frame], samples: &[OutlineSample]) -> Vec<String> {
    let still = [Slip::NoVertexDisplaced];
    let (mut on, mut on_moved, mut off, mut off_moved) = (0, 0, 0, 0);
    let mut lengths = Vec::new();
    let mut angles = Vec::new();
    for s in samples {
        let frame = &frames[s.frame];
        let Some(correct) = slips::outline_clip(frame, &s.vertex, &[]) else {
            continue;
        };
        let Some(stay) = slips::outline_clip(frame, &s.vertex, &still) else {
            continue;
        };
        let stays_put = clip_holds(Some(stay), s.clip);
        let reference_moves = !(0..4).all(|k| correct[k] == stay[k]);
        if reference_moves {
            on += 1;
            on_moved += usize::from(!stays_put);
            if !stays_put {
                // Back into object space through the inverse of proj · model_view.
                let t = frame.transforms();
                let m = (t.proj * t.model_view).inverse();
                let p = m * Vec4::from(s.clip);
                if p.w.abs() > 1e-6 {
                    let moved = p.truncate() / p.w - Vec3::from(s.vertex.position);
                    let n = Vec3::from(s.vertex.normal);
                    lengths.push(moved.length() / (frame.thickness * n.length()));
                    angles.push(moved.angle_between(n).to_degrees());
                }
            }
        } else {
            off += 1;
            off_moved += usize::from(!stays_put);
        }
    }
    let median = |v: &mut Vec<f32>| {
        v.sort_by(f32::total_cmp);
        v.get(v.len() / 2).copied()
    };
    let mut lines = vec![if on_moved == on && off_moved == 0 {
        format!(
            "the silhouette decision is right: {on} silhouette vertices moved, {off} others stayed"
        )
    } else {
        format!(
                "the silhouette decision is wrong: {on_moved} of {on} silhouette vertices moved, and {off_moved} of {off} vertices off the silhouette moved too"
            )
    }];
    if let (Some(length), Some(angle)) = (median(&mut lengths), median(&mut angles)) {
        lines.push(format!(
            "a moved silhouette vertex, seen back in object space, moves {length:.2} × thickness (1 is right), {angle:.1}° from its normal (0 is right; median of {})",
            lengths.len()
        ));
    }
    lines
}

/// Diagnoses the surface vertex stages (`files`: the user's names for phong.vert and
/// artsy.vert) from whole frames: random views of `models` with a non-uniformly scaled model,
/// drawn with the shaders under test, and judged by the reference rasterizer with the correct
/// matrices and with those each slip of the vertex stage puts in their place
/// ([`slips::surface_frame`]). Only where the fragment shader of the same pipeline was found
/// right (`fragment_wrong` names it where it was not), since a wrong fragment stage shows in
/// these frames too: the vertex stage is then `unjudged`, said in a few words.
pub fn diagnose_surface(
    renderer: &crate::gpu::render::Renderer,
    models: &Models,
    seed: u64,
    files: [&str; 2],
    fragment_wrong: [Option<&str>; 2],
) -> Result<Vec<FileDiagnosis>> {
    use crate::assets::ramps::{resolve_ramp, RampRole};
    use crate::gpu::render::{FrameRequest, Style};
    use crate::harness::frames::{verify_frame_as, FrameSpec, Precision};
    const W: u32 = 128;
    const H: u32 = 96;
    let mut views = outline_views(seed ^ 0x5EED, models.len());
    views.truncate(6);
    let precision = Precision::of(&renderer.gpu.info);
    let d = resolve_ramp(RampRole::Diffuse, "standard")?;
    let s = resolve_ramp(RampRole::Specular, "standard")?;
    let ramps = renderer.upload_ramps(&d, &s);
    let mut out = Vec::new();
    for ((file, style), wrong) in files
        .into_iter()
        .zip([Style::Phong, Style::Artsy])
        .zip(fragment_wrong)
    {
        if let Some(fragment) = wrong {
            out.push(FileDiagnosis {
                file: file.to_string(),
                verdict: "unjudged",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!("{file} is not judged until {fragment} passes"),
                terms: vec![format!(
                    "whole frames show {file} only through {fragment}: mend that first"
                )],
                pictures: None,
            });
            continue;
        }
        // Pixels failed by the correct reference and by each slip set, over every view.
        let candidates = slips::slips_of("phong.vert");
        let mut frames = Vec::new();
        for view in &views {
            let (mesh, edges, gpu_model) = models.get(view.model % models.len());
            let scene = view.scene();
            let image = renderer.render(
                gpu_model,
                &ramps,
                &FrameRequest {
                    maps: None,
                    style,
                    outline: None,
                    width: W,
                    height: H,
                    scene: &scene,
                },
            )?;
            frames.push((mesh, edges, scene, image));
        }
        let failed = |set: &[Slip]| {
            frames.iter().any(|(mesh, edges, scene, image)| {
                let spec = FrameSpec {
                    mesh,
                    edges,
                    scene,
                    style,
                    outline: None,
                    diffuse: &d,
                    specular: &s,
                    width: W,
                    height: H,
                };
                let frame = slips::surface_frame(&scene.frame(W as f32 / H as f32), set);
                !verify_frame_as(image, &spec, &frame, precision).passed()
            })
        };
        if !failed(&[]) {
            out.push(FileDiagnosis {
                file: file.to_string(),
                verdict: "pass",
                slips: Vec::new(),
                alternatives: Vec::new(),
                sentence: format!("{file}: right on every diagnostic frame"),
                terms: Vec::new(),
                pictures: None,
            });
            continue;
        }
        let sets = explaining(&candidates, |set| !failed(set));
        let (slips, alternatives, sentence) = conclude(file, &sets);
        out.push(FileDiagnosis {
            file: file.to_string(),
            verdict: "fail",
            slips,
            alternatives,
            sentence,
            terms: vec![format!(
                "whole frames drawn with it differ from the reference's, while its fragment shader is right on every diagnostic case: the position or normal it passes on is wrong"
            )],
            pictures: None,
        });
    }
    Ok(out)
}
