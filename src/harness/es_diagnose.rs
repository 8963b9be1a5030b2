//! What is wrong with a failing WebGL2 fragment shader, or Gouraud vertex shader, in the
//! course's words.
//!
//! Most slips a teaching assistant of the WebGL2 course expects compute the right lighting of
//! other inputs: the point light's vector for a directional light is the right vector of a
//! point light at the same position; a loop over `MAX_LIGHTS` is the right sum with every
//! entry a light; an eye vector from the origin is the right one of an eye there. So each slip
//! of the catalogue is a change of the case (or of the ramps, or of the toon coordinates), and
//! a file shows the slip when every case of a diagnostic batch lies within the reference's
//! bounds of the changed case, under one specular model, as the bounds of the right lighting
//! hold a correct file. One slip is a probe instead: a file whose colour changes with the
//! normal's length does not normalise it.

use crate::error::Result;
use crate::glsl::terms::{Role, Term};
use crate::harness::es_shading::{EsKernel, Shading, UNSET_TEXTURE};
use crate::harness::lights::{random_cases, LightsCase};
use crate::reference::bounds::diffuse_ramp_coord;
use crate::reference::interval::Interval;
use crate::reference::lights::{LightKind, SpecularModel, Vertex, MAX_LIGHTS};
use crate::reference::lights_bounds::{
    fragment_colour, specular_intensity, toon_illumination_with, ToonCoordinates,
};
use crate::reference::ramp::Ramp;
use crate::reference::slips::holds;

/// How a slip changes what the file computes.
#[derive(Clone, Copy)]
enum Change {
    /// The right lighting of a changed case.
    Case(fn(&mut LightsCase)),
    /// The illumination's channels in another order (`fragColor.rbg *= illumination`): the
    /// right lighting of a case whose reflectances, intensities and ramps are permuted so.
    Channels([usize; 3]),
    /// The texture's colour instead of the lit colour, where the texture is on.
    TextureReplaces,
    /// The toon ramps exchanged.
    RampsExchanged,
    /// Other toon ramp coordinates.
    Coordinates(ToonCoordinates),
}

/// One slip of the catalogue.
struct Slip {
    /// Its name, as the summary lists it.
    name: &'static str,
    /// The sentence for the student; `{name}` stands for the term's name of a role
    /// ([`sentence`]).
    sentence: &'static str,
    /// Only in a toon shader.
    toon: bool,
    /// Only where the term has a texture.
    texture: bool,
    change: Change,
}

/// The catalogue.
/// The names of the slips this diagnosis can name, each once.
pub fn slip_names() -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Vec::new();
    let all = SLIPS
        .iter()
        .map(|s| s.name)
        .chain([UNNORMALISED.0])
        .chain(VERTEX_SLIPS.iter().map(|s| s.0));
    for name in all {
        if !names.contains(&name) {
            names.push(name);
        }
    }
    names
}

const SLIPS: &[Slip] = &[
    Slip {
        name: "the point light's vector for both types",
        sentence: "the light vector is a point light's for every light: a directional light's {positions}[i] is already the direction towards the light, so l = normalize({positions}[i]) for it",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            for l in &mut c.lights {
                l.kind = LightKind::Point;
            }
        }),
    },
    Slip {
        name: "the directional light's vector for both types",
        sentence: "the light vector is a directional light's for every light: for a point light it runs from the surface to the light, l = normalize({positions}[i] - {position})",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            for l in &mut c.lights {
                l.kind = LightKind::Directional;
            }
        }),
    },
    Slip {
        name: "the light vector reversed",
        sentence: "the light vector points away from the light: it runs from the surface towards the light, l = normalize({positions}[i] - {position}) for a point light, normalize({positions}[i]) for a directional one",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            let p = c.fragment.position;
            for l in &mut c.lights {
                l.position = match l.kind {
                    LightKind::Point => std::array::from_fn(|k| 2.0 * p[k] - l.position[k]),
                    LightKind::Directional => l.position.map(|x| -x),
                };
            }
        }),
    },
    Slip {
        name: "the eye vector reversed",
        sentence: "the eye vector points away from the eye: it runs from the surface to the camera, e = normalize({eye} - {position})",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            let p = c.fragment.position;
            c.eye_position = std::array::from_fn(|k| 2.0 * p[k] - c.eye_position[k]);
        }),
    },
    Slip {
        name: "the eye at the origin",
        sentence: "the eye vector is taken from the origin, as in the C++ course's eye space: lighting is in world space here, where the camera is at {eye}, e = normalize({eye} - {position})",
        toon: false,
        texture: false,
        change: Change::Case(|c| c.eye_position = [0.0; 3]),
    },
    Slip {
        name: "the diffuse and specular intensities exchanged",
        sentence: "the diffuse and specular intensities are exchanged: the diffuse term is kDiffuse * {diffuse}[i], the specular term kSpecular * {specular}[i]",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            for l in &mut c.lights {
                std::mem::swap(&mut l.diffuse, &mut l.specular);
            }
        }),
    },
    Slip {
        name: "the loop over MAX_LIGHTS",
        sentence: "the loop runs over every entry of the arrays (MAX_LIGHTS): only the first {count} are lights, so loop while i < {count}",
        toon: false,
        texture: false,
        change: Change::Case(|c| c.count = MAX_LIGHTS),
    },
    Slip {
        name: "the ambient term left out",
        sentence: "the ambient term is missing: each light adds kAmbient * {ambient}[i]",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            for l in &mut c.lights {
                l.ambient = [0.0; 3];
            }
        }),
    },
    Slip {
        name: "the ambient term counted once",
        sentence: "the ambient term is counted once, from the first light: each light adds its own, kAmbient * {ambient}[i], inside the loop",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            for l in c.lights.iter_mut().skip(1) {
                l.ambient = [0.0; 3];
            }
        }),
    },
    Slip {
        name: "the vertex colour dropped",
        sentence: "the vertex colour is dropped: the colour is {colour} with its rgb multiplied by the illumination",
        toon: false,
        texture: false,
        change: Change::Case(|c| {
            let a = c.fragment.colour[3];
            c.fragment.colour = [1.0, 1.0, 1.0, a];
        }),
    },
    Slip {
        name: "the vertex colour dropped",
        sentence: "the vertex colour is dropped: the colour is {colour} with its rgb multiplied by the illumination",
        toon: false,
        texture: false,
        change: Change::Case(|c| c.fragment.colour = [1.0; 4]),
    },
    Slip {
        name: "the texture left out",
        sentence: "the texture is left out: where {use_texture} is not 0, the colour is multiplied by texture({texture}, {uv})",
        toon: false,
        texture: true,
        change: Change::Case(|c| c.texture = None),
    },
    Slip {
        name: "the texture always on",
        sentence: "the texture is applied whether or not {use_texture} is set: multiply by texture({texture}, {uv}) only where {use_texture} is not 0",
        toon: false,
        texture: true,
        change: Change::Case(|c| {
            if c.texture.is_none() {
                c.texture = Some(UNSET_TEXTURE);
            }
        }),
    },
    Slip {
        name: "the texture replacing the colour",
        sentence: "the texture replaces the lit colour instead of multiplying it: fragColor *= texture({texture}, {uv})",
        toon: false,
        texture: true,
        change: Change::TextureReplaces,
    },
    Slip {
        name: "the channels swizzled (rbg)",
        sentence: "the illumination's green and blue are exchanged (`.rbg`): fragColor.rgb *= illumination keeps each channel with its own",
        toon: false,
        texture: false,
        change: Change::Channels([0, 2, 1]),
    },
    Slip {
        name: "the channels swizzled (grb)",
        sentence: "the illumination's red and green are exchanged (`.grb`): fragColor.rgb *= illumination keeps each channel with its own",
        toon: false,
        texture: false,
        change: Change::Channels([1, 0, 2]),
    },
    Slip {
        name: "the channels swizzled (bgr)",
        sentence: "the illumination's red and blue are exchanged (`.bgr`): fragColor.rgb *= illumination keeps each channel with its own",
        toon: false,
        texture: false,
        change: Change::Channels([2, 1, 0]),
    },
    Slip {
        name: "the ramps exchanged",
        sentence: "the diffuse and specular ramps are exchanged: the diffuse intensity is looked up in diffuseRamp, the specular in specularRamp",
        toon: true,
        texture: false,
        change: Change::RampsExchanged,
    },
    Slip {
        name: "the diffuse ramp coordinate clamped before rescaling",
        sentence: "the diffuse ramp's coordinate is clamped before it is rescaled: it is 0.5 * dot(n, l) + 0.5 of the unclamped dot product, so that the side away from the light reads the ramp's left half",
        toon: true,
        texture: false,
        change: Change::Coordinates(ToonCoordinates {
            diffuse: |n_dot_l| diffuse_ramp_coord(n_dot_l.max(Interval::point(0.0))),
            specular: specular_intensity,
        }),
    },
    Slip {
        name: "the diffuse ramp coordinate not rescaled",
        sentence: "the diffuse ramp is read at dot(n, l): its coordinate is 0.5 * dot(n, l) + 0.5",
        toon: true,
        texture: false,
        change: Change::Coordinates(ToonCoordinates {
            diffuse: |n_dot_l| n_dot_l,
            specular: specular_intensity,
        }),
    },
    Slip {
        name: "the specular ramp coordinate rescaled",
        sentence: "the specular ramp's coordinate is rescaled as the diffuse one is: it is the specular intensity itself, pow(max(dot(e, r), 0.0), shininess)",
        toon: true,
        texture: false,
        change: Change::Coordinates(ToonCoordinates {
            diffuse: diffuse_ramp_coord,
            specular: |base, s| diffuse_ramp_coord(specular_intensity(base, s)),
        }),
    },
];

/// The probe's slip: the normal not normalised.
const UNNORMALISED: (&str, &str) = (
    "the normal not normalised",
    "the interpolated normal is not normalised: {normal} is not of unit length between the vertices, so n = normalize({normal})",
);

/// A slip that is a change of the case: its name, its sentence and the change.
pub type CaseSlip = (&'static str, &'static str, fn(&mut LightsCase));

/// The catalogue's slips that are a change of the case alone (no ramps, no channels): their
/// names, sentences (for [`sentence`]) and changes, for a file that lights as Phong's does
/// (normal mapping's fragment shader).
pub fn case_slips() -> Vec<CaseSlip> {
    SLIPS
        .iter()
        .filter(|s| !s.toon)
        .filter_map(|s| match s.change {
            Change::Case(f) => Some((s.name, s.sentence, f)),
            _ => None,
        })
        .collect()
}

/// `text` with each `{role}` placeholder replaced by the term's name in `file`; the position,
/// eye and lights are the tangent-space ones in normal mapping's files.
pub fn sentence(text: &str, term: &Term, file: &str) -> String {
    let name = |role: Role, fallback: &'static str| term.name_in(file, role).unwrap_or(fallback);
    let tangent = file.starts_with("normal.");
    let (positions, position, eye) = if tangent {
        (
            name(Role::TangentLightPositions, "tangentLightPositions"),
            name(Role::TangentPosition, "tangentVertPosition"),
            name(Role::TangentEyePosition, "tangentEyePosition"),
        )
    } else {
        (
            name(Role::LightPositions, "lightPositions"),
            name(Role::WorldPosition, "vertPosition"),
            name(Role::EyePosition, "eyePosition"),
        )
    };
    text.replace("{positions}", positions)
        .replace("{position}", position)
        .replace("{eye}", eye)
        .replace("{normal}", name(Role::WorldNormal, "vertNormal"))
        .replace("{count}", name(Role::LightCount, "numLights"))
        .replace("{ambient}", name(Role::LightAmbient, "ambientIntensities"))
        .replace("{diffuse}", name(Role::LightDiffuse, "diffuseIntensities"))
        .replace(
            "{specular}",
            name(Role::LightSpecular, "specularIntensities"),
        )
        .replace("{colour}", name(Role::VertexColour, "vertColor"))
        .replace("{texture}", name(Role::SurfaceTexture, "textureImage"))
        .replace("{use_texture}", name(Role::UseTexture, "useTexture"))
        .replace("{uv}", name(Role::TexCoord, "uv"))
}

/// A ramp with its channels permuted by `p`.
fn permuted(ramp: &Ramp, p: [usize; 3]) -> Ramp {
    Ramp::new(
        ramp.texels
            .iter()
            .map(|t| [t[p[0]], t[p[1]], t[p[2]], t[3]])
            .collect(),
    )
}

/// The case's reflectances and intensities with their channels permuted by `p`.
fn permute_channels(c: &mut LightsCase, p: [usize; 3]) {
    let perm = |v: [f32; 3]| [v[p[0]], v[p[1]], v[p[2]]];
    c.material.ambient = perm(c.material.ambient);
    c.material.diffuse = perm(c.material.diffuse);
    c.material.specular = perm(c.material.specular);
    for l in &mut c.lights {
        l.ambient = perm(l.ambient);
        l.diffuse = perm(l.diffuse);
        l.specular = perm(l.specular);
    }
}

/// Bounds of the colour under `change` of one case, specular by `model`.
fn bounds_of(
    change: Change,
    case: &LightsCase,
    model: SpecularModel,
    shading: Shading,
    ramps: (&Ramp, &Ramp),
    bits: u32,
) -> [Interval; 4] {
    let mut c = LightsCase {
        specular_model: model,
        ..case.clone()
    };
    let right = |c: &LightsCase, ramps: (&Ramp, &Ramp)| match shading {
        Shading::Phong => c.bounds(),
        Shading::Toon => c.toon_bounds(ramps, bits),
    };
    match change {
        Change::Case(f) => {
            f(&mut c);
            right(&c, ramps)
        }
        Change::Channels(p) => {
            permute_channels(&mut c, p);
            let (d, s) = (permuted(ramps.0, p), permuted(ramps.1, p));
            right(&c, (&d, &s))
        }
        Change::TextureReplaces => match c.texture {
            Some(t) => t.map(Interval::point),
            None => right(&c, ramps),
        },
        Change::RampsExchanged => right(&c, (ramps.1, ramps.0)),
        Change::Coordinates(coordinates) => match shading {
            Shading::Phong => right(&c, ramps),
            Shading::Toon => fragment_colour(
                toon_illumination_with(&c.lighting(), &c.fragment, ramps, bits, coordinates),
                c.fragment.colour,
                c.texture.map(|t| t.map(Interval::point)),
            ),
        },
    }
}

/// Whether every colour lies within the bounds of `change` under one specular model.
fn explains(
    change: Change,
    cases: &[LightsCase],
    colours: &[[f32; 4]],
    shading: Shading,
    ramps: (&Ramp, &Ramp),
    bits: u32,
) -> bool {
    [SpecularModel::Reflection, SpecularModel::HalfVector]
        .iter()
        .any(|model| {
            cases.iter().zip(colours).all(|(case, colour)| {
                let b = bounds_of(change, case, *model, shading, ramps, bits);
                (0..4).all(|k| holds(b[k], colour[k]))
            })
        })
}

/// What the diagnosis found: the slips that explain the file's colours (none, one, or several
/// that explain them equally), each with its sentence in the term's names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EsDiagnosis {
    /// The slips' names.
    pub slips: Vec<&'static str>,
    /// One sentence for the student.
    pub sentence: String,
}

/// Cases of the diagnostic batch.
const BATCH: usize = 2048;

/// Diagnoses the failing file `file` of `term`, compiled as `kernel`, on a batch of `seed`
/// judged with the ramps `(diffuse, specular)`.
pub fn diagnose(
    kernel: &EsKernel,
    term: &Term,
    file: &str,
    shading: Shading,
    ramps: (&Ramp, &Ramp),
    seed: u64,
) -> Result<EsDiagnosis> {
    let textured = term.name_in(file, Role::SurfaceTexture).is_some();
    let mut cases = random_cases(seed ^ 0xd1a6, BATCH);
    for c in &mut cases {
        let n = glam::Vec3::from(c.fragment.normal).normalize();
        c.fragment.normal = n.into();
        if !textured {
            c.texture = None;
        }
    }
    // The same cases with normals 1.7 times as long, for the probe.
    let longer: Vec<LightsCase> = cases
        .iter()
        .map(|c| {
            let mut c = c.clone();
            c.fragment.normal = c.fragment.normal.map(|x| 1.7 * x);
            c
        })
        .collect();
    let all: Vec<LightsCase> = cases.iter().chain(&longer).cloned().collect();
    let colours = kernel.run(&all, ramps)?;
    // The run where GLSL's undefined results are NaN: the batch has none.
    let (unit, long) = colours[0].split_at(BATCH);
    let bits = crate::harness::sub_texel_bits(&kernel.gpu().info);
    // Right with unit normals and wrong with longer ones: the normal is not normalised.
    let right = Change::Case(|_| {});
    if explains(right, &cases, unit, shading, ramps, bits)
        && !explains(right, &longer, long, shading, ramps, bits)
    {
        return Ok(EsDiagnosis {
            slips: vec![UNNORMALISED.0],
            sentence: sentence(UNNORMALISED.1, term, file),
        });
    }
    let found: Vec<&Slip> = SLIPS
        .iter()
        .filter(|s| (!s.toon || shading == Shading::Toon) && (!s.texture || textured))
        .filter(|s| explains(s.change, &cases, unit, shading, ramps, bits))
        .collect();
    let mut slips: Vec<&'static str> = Vec::new();
    for s in &found {
        if !slips.contains(&s.name) {
            slips.push(s.name);
        }
    }
    let sentence = match found.as_slice() {
        [] => format!(
            "none of the known slips explains it: compare it with the solution `artrender shaders export DIR --glsl --course {}` writes",
            term.name
        ),
        [one] => sentence(one.sentence, term, file),
        [first, ..] if slips.len() == 1 => sentence(first.sentence, term, file),
        _ => format!(
            "one of these explains it equally well: {}",
            slips.join("; ")
        ),
    };
    Ok(EsDiagnosis { slips, sentence })
}

/// The Gouraud vertex shader's own slips: the vertex taken to world space wrongly, each a
/// change of the vertex (its name, its sentence, the change).
#[allow(clippy::type_complexity)]
const VERTEX_SLIPS: &[(&str, &str, fn(&mut Vertex))] = &[
    (
        "the normal through the model matrix",
        "the normal is taken to world space by {model}, which turns it wrongly where the model is stretched: n = normalize(({normal_matrix} * vec4({normal_attribute}, 0.0)).xyz)",
        |v| v.normal_matrix = v.model,
    ),
    (
        "the position left in object space",
        "the lighting uses the object-space position {position_attribute}: the world position is ({model} * vec4({position_attribute}, 1.0)).xyz",
        |v| v.model = glam::Mat4::IDENTITY.to_cols_array_2d(),
    ),
];

/// [`sentence`] of the Gouraud vertex shader `file`: the world position is the shader's own
/// `p`, the colour its colour attribute, the colour it writes its output.
fn vertex_sentence(text: &str, term: &Term, file: &str) -> String {
    let name = |role: Role, fallback: &'static str| term.name_in(file, role).unwrap_or(fallback);
    let model = name(Role::ModelMatrix, "modelMatrix");
    let position = name(Role::PositionAttribute, "position");
    let out = text
        .replace("{position}", "p")
        .replace("{colour}", name(Role::ColourAttribute, "color"))
        .replace("fragColor", name(Role::VertexColour, "vertColor"))
        .replace("{model}", model)
        .replace("{normal_matrix}", name(Role::NormalMatrix, "normalMatrix"))
        .replace("{normal_attribute}", name(Role::NormalAttribute, "normal"))
        .replace("{position_attribute}", position)
        .replace(
            "interpolated normal is not normalised: {normal} is not of unit length between the vertices, so n = normalize({normal})",
            &format!(
                "normal is not normalised: the normal matrix does not keep lengths, so n = normalize(({} * vec4({}, 0.0)).xyz)",
                name(Role::NormalMatrix, "normalMatrix"),
                name(Role::NormalAttribute, "normal")
            ),
        );
    let out = sentence(&out, term, file);
    if text.contains("{position}") {
        format!("{out}, with p the world position, ({model} * vec4({position}, 1.0)).xyz")
    } else {
        out
    }
}

/// Diagnoses the failing Gouraud vertex shader `file` of `term`, compiled as the per-vertex
/// `kernel`, on a batch of `seed`: the catalogue's slips that apply to a vertex (no texture,
/// no ramps), the vertex shader's own (the normal through the model matrix, the position left
/// in object space), and the probe of the normal's length.
pub fn diagnose_vertex(
    kernel: &EsKernel,
    term: &Term,
    file: &str,
    seed: u64,
) -> Result<EsDiagnosis> {
    use crate::harness::es_gouraud::{random_gouraud_cases, GouraudCase};
    // World normals of unit length, so that a shader that does not normalise is right on the
    // batch, and wrong on the same vertices with normals 1.7 times as long (the probe).
    let mut cases = random_gouraud_cases(seed ^ 0xd1a6, BATCH);
    for c in &mut cases {
        let world = glam::Vec3::from(crate::reference::lights::world_fragment(&c.vertex).normal);
        c.vertex.normal = (glam::Vec3::from(c.vertex.normal) / world.length()).into();
        c.case.fragment = crate::reference::lights::world_fragment(&c.vertex);
    }
    let longer: Vec<GouraudCase> = cases
        .iter()
        .map(|c| {
            let mut c = c.clone();
            c.vertex.normal = c.vertex.normal.map(|x| 1.7 * x);
            c
        })
        .collect();
    let all: Vec<&GouraudCase> = cases.iter().chain(&longer).collect();
    let ramp = Ramp::grey([0, 255]);
    let fill = |i: usize, slot: &mut [u32]| all[i].write(slot);
    let colours = kernel.run_with(all.len(), &fill, (&ramp, &ramp))?;
    let (unit, long) = colours[0].split_at(BATCH);
    // Whether every colour lies within the bounds of the changed vertex under one model.
    let explains =
        |cases: &[GouraudCase], colours: &[[f32; 4]], change: &dyn Fn(&mut GouraudCase)| {
            [SpecularModel::Reflection, SpecularModel::HalfVector]
                .iter()
                .any(|model| {
                    cases.iter().zip(colours).all(|(g, colour)| {
                        let mut c = g.clone();
                        c.case.specular_model = *model;
                        change(&mut c);
                        let b = crate::reference::lights_bounds::gouraud_vertex_colour(
                            &c.case.lighting(),
                            &c.vertex,
                        );
                        (0..4).all(|k| holds(b[k], colour[k]))
                    })
                })
        };
    let right = |_: &mut GouraudCase| {};
    if explains(&cases, unit, &right) && !explains(&longer, long, &right) {
        return Ok(EsDiagnosis {
            slips: vec![UNNORMALISED.0],
            sentence: vertex_sentence(UNNORMALISED.1, term, file),
        });
    }
    let mut found: Vec<(&'static str, &'static str)> = Vec::new();
    for slip in SLIPS.iter().filter(|s| !s.toon && !s.texture) {
        let change: Box<dyn Fn(&mut GouraudCase)> = match slip.change {
            Change::Case(f) => Box::new(move |c: &mut GouraudCase| {
                f(&mut c.case);
                c.vertex.colour = c.case.fragment.colour;
            }),
            Change::Channels(p) => {
                Box::new(move |c: &mut GouraudCase| permute_channels(&mut c.case, p))
            }
            _ => continue,
        };
        if explains(&cases, unit, &*change) {
            found.push((slip.name, slip.sentence));
        }
    }
    for (name, text, change) in VERTEX_SLIPS {
        let change = |c: &mut GouraudCase| change(&mut c.vertex);
        if explains(&cases, unit, &change) {
            found.push((name, text));
        }
    }
    let mut slips: Vec<&'static str> = Vec::new();
    for (name, _) in &found {
        if !slips.contains(name) {
            slips.push(name);
        }
    }
    let sentence = match found.as_slice() {
        [] => format!(
            "none of the known slips explains it: compare it with the solution `artrender shaders export DIR --glsl --course {}` writes",
            term.name
        ),
        [(_, one), ..] if slips.len() == 1 => vertex_sentence(one, term, file),
        _ => format!(
            "one of these explains it equally well: {}",
            slips.join("; ")
        ),
    };
    Ok(EsDiagnosis { slips, sentence })
}
