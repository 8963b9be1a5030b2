//! The WebGL2 course's fragment shaders (GLSL ES 3.00) through artrender's front end, on
//! every adapter: artrender's own solutions pass with the specular model they use, and each
//! wrong variant fails.

use artrender::assets::ramps::{resolve_ramp, RampRole};
use artrender::assets::resolve_model;
use artrender::glsl::es::{compile_kernels, solution};
use artrender::glsl::terms::{by_name, Era, Term, TERMS};
use artrender::gpu::Gpu;
use artrender::harness::diagnose::diagnostic_ramps;
use artrender::harness::es_diagnose::diagnose;
use artrender::harness::es_frames::check_frames;
use artrender::harness::es_shading::{check_file, EsKernel, Shading, WIDTH};
use artrender::reference::lights::SpecularModel;

use crate::gpu_test;
use crate::webgl_fixtures::{Expect, FIXTURES};

/// artrender's solution of every Phong and toon fragment shader of every WebGL2 term, in the
/// term's names, passes, with the diagnosis's ramps and with the course's toon ramps.
fn solutions_pass(gpu: &Gpu) {
    let toon = (
        resolve_ramp(RampRole::Diffuse, "toon").expect("the toon ramps"),
        resolve_ramp(RampRole::Specular, "toon").expect("the toon ramps"),
    );
    let smooth = diagnostic_ramps();
    let mut checked = 0;
    for term in TERMS.iter().filter(|t| t.era == Era::WebGl2) {
        for file in term.writes.iter().filter(|f| Shading::of_file(f).is_some()) {
            let source = solution(term, file).expect("a solution");
            for (d, s) in [(&smooth.0, &smooth.1), (&toon.0, &toon.1)] {
                let shading = Shading::of_file(file).expect("a shading file");
                let v = check_file(gpu, term, file, file, &source, shading, (d, s), 5, 20_000)
                    .unwrap_or_else(|e| panic!("{} {file}: {e}\n{source}", term.name));
                assert_eq!(
                    v.model,
                    Some(SpecularModel::Reflection),
                    "{} {file}: {:?}",
                    term.name,
                    v.failure
                );
                checked += 1;
            }
        }
    }
    // Spring 2022: phong, toon; Fall 2022 and Spring 2023: toon; from Fall 2023: myphong,
    // toon (three terms); each with two pairs of ramps.
    assert_eq!(checked, 2 * (2 + 2 + 3 * 2));
}

gpu_test!(the_solutions_pass, super::solutions_pass);

/// Every fixture gets its verdict: refused with its words, or run on 20,000 cases and passing
/// with its specular model, or failing.
fn fixtures_get_their_verdicts(gpu: &Gpu) {
    let smooth = diagnostic_ramps();
    // The outline's and normal mapping's fixtures are `webgl_outline.rs`'s and
    // `webgl_normal.rs`'s.
    for f in FIXTURES
        .iter()
        .filter(|f| !f.is_vertex() && !f.is_normal_mapping())
    {
        let text = f.text();
        let compiled = compile_kernels(f.term(), f.file, f.file, &text, 256);
        match (f.expect, compiled) {
            (Expect::Refused(words), Err(e)) => assert!(
                e.to_string().contains(words),
                "{}: refused, but not for {words:?}: {e}",
                f.name
            ),
            (Expect::Refused(_), Ok(_)) => panic!("{}: accepted\n{text}", f.name),
            (_, Err(e)) => panic!("{}: refused: {e}\n{text}", f.name),
            (expect, Ok(_)) => {
                let shading = Shading::of_file(f.file).expect("a shading file");
                let v = check_file(
                    gpu,
                    f.term(),
                    f.file,
                    f.file,
                    &text,
                    shading,
                    (&smooth.0, &smooth.1),
                    11,
                    20_000,
                )
                .unwrap_or_else(|e| panic!("{}: {e}", f.name));
                match expect {
                    Expect::Passes(model) => {
                        assert_eq!(v.model, Some(model), "{}: {:?}", f.name, v.failure)
                    }
                    Expect::Fails(slip) => {
                        assert!(
                            v.model.is_none() && v.failing > 0,
                            "{}: all {} cases pass",
                            f.name,
                            v.checked
                        );
                        // The diagnosis names exactly the slip.
                        let kernels = compile_kernels(f.term(), f.file, f.file, &text, WIDTH)
                            .expect("compiles");
                        let kernel = EsKernel::new(gpu, &kernels).expect("a kernel");
                        let d = diagnose(
                            &kernel,
                            f.term(),
                            f.file,
                            shading,
                            (&smooth.0, &smooth.1),
                            3,
                        )
                        .expect("a diagnosis");
                        assert_eq!(d.slips, [slip], "{}: {}", f.name, d.sentence);
                    }
                    Expect::Refused(_) => unreachable!("refused above"),
                }
            }
        }
    }
}

gpu_test!(
    every_fixture_gets_its_verdict,
    super::fixtures_get_their_verdicts
);

/// Whole frames: artrender's solution of every term's pairs draws the expected frames; a vertex
/// shader with a slip the app's identity model matrix hides, or one it shows, does not.
fn frames_hold_vertex_shaders(gpu: &Gpu) {
    let mesh = resolve_model("sphere").expect("the sphere");
    let toon = (
        resolve_ramp(RampRole::Diffuse, "toon").expect("the toon ramps"),
        resolve_ramp(RampRole::Specular, "toon").expect("the toon ramps"),
    );
    let failures =
        std::env::temp_dir().join(format!("artrender-webgl-frames-{}", std::process::id()));
    let frames = |term: &Term, vert: &str, vsrc: &str, frag: &str| {
        let fsrc = solution(term, frag).expect("a solution");
        check_frames(
            gpu,
            term,
            (vert, vert, vsrc),
            (frag, frag, &fsrc),
            SpecularModel::Reflection,
            &mesh,
            (&toon.0, &toon.1),
            Some(&failures),
        )
        .unwrap_or_else(|e| panic!("{} {vert}: {e}", term.name))
    };
    for term in TERMS.iter().filter(|t| t.era == Era::WebGl2) {
        for frag in term.writes.iter().filter(|f| Shading::of_file(f).is_some()) {
            let vert = frag.replace(".frag", ".vert");
            let outcome = frames(
                term,
                &vert,
                &solution(term, &vert).expect("a solution"),
                frag,
            );
            assert!(
                outcome.failure.is_none(),
                "{} {vert}: {:?}",
                term.name,
                outcome.failure
            );
            assert!(
                outcome.pixels > 20_000,
                "{} {vert}: {} pixels",
                term.name,
                outcome.pixels
            );
        }
    }
    let term = by_name("fall-2024").expect("the term");
    let vert = solution(term, "myphong.vert").expect("a solution");
    for (slip, from, to) in [
        (
            "the position left in object space",
            "(modelMatrix * vec4(positionModel, 1.0)).xyz",
            "positionModel",
        ),
        (
            "the normal through the model matrix",
            "(normalMatrix * vec4(normalModel, 0.0))",
            "(modelMatrix * vec4(normalModel, 0.0))",
        ),
        (
            "the view matrix left out",
            "projectionMatrix * viewMatrix *",
            "projectionMatrix *",
        ),
        (
            "the colour not passed on",
            "interpColor = color;",
            "interpColor = vec4(1.0, 0.5, 0.5, 1.0);",
        ),
    ] {
        assert!(vert.contains(from), "{slip}: myphong.vert lacks {from:?}");
        let outcome = frames(
            term,
            "myphong.vert",
            &vert.replace(from, to),
            "myphong.frag",
        );
        assert!(
            outcome.failure.is_some(),
            "{slip}: the frames are the expected ones"
        );
    }
    // The Gouraud pair of every term that has one, and a slip in its vertex shader.
    for term in TERMS
        .iter()
        .filter(|t| t.writes.contains(&"mygouraud.frag"))
    {
        let vert = solution(term, "mygouraud.vert").expect("a solution");
        let outcome = frames(term, "mygouraud.vert", &vert, "mygouraud.frag");
        assert!(
            outcome.failure.is_none(),
            "{} mygouraud: {:?}",
            term.name,
            outcome.failure
        );
    }
    let term = by_name("fall-2023").expect("the term");
    let vert = solution(term, "mygouraud.vert").expect("a solution");
    let swizzled = vert.replace(
        "vertColor.rgb *= illumination;",
        "vertColor.rgb *= illumination.rbg;",
    );
    assert_ne!(swizzled, vert);
    let outcome = frames(term, "mygouraud.vert", &swizzled, "mygouraud.frag");
    assert!(
        outcome.failure.is_some(),
        "the Gouraud colour's green and blue exchanged pass"
    );
    let _ = std::fs::remove_dir_all(&failures);
}

gpu_test!(
    frames_hold_vertex_shaders_to_the_solution,
    super::frames_hold_vertex_shaders
);

/// Edits of a Gouraud vertex shader, each a slip a teaching assistant expects, that the
/// per-vertex check must catch (what the vertex carries is wrong, whatever the frames show),
/// with the slip the diagnosis names, where it names one.
const GOURAUD_SLIPS: &[(&str, &str, &str, Option<&str>)] = &[
    (
        "the normal not taken through the normal matrix",
        "(normalMatrix * vec4(normalModel, 0.0)).xyz",
        "(modelMatrix * vec4(normalModel, 0.0)).xyz",
        Some("the normal through the model matrix"),
    ),
    (
        "the position left in object space",
        "(modelMatrix * vec4(positionModel, 1.0)).xyz",
        "positionModel",
        Some("the position left in object space"),
    ),
    (
        "the position in view space",
        "(modelMatrix * vec4(positionModel, 1.0)).xyz",
        "(viewMatrix * modelMatrix * vec4(positionModel, 1.0)).xyz",
        None,
    ),
    (
        "the diffuse term not clamped",
        "max(dot(n, l), 0.0)",
        "dot(n, l)",
        None,
    ),
    (
        "the vertex colour dropped",
        "interpColor = color;",
        "interpColor = vec4(1.0);",
        Some("the vertex colour dropped"),
    ),
    (
        "the loop over MAX_LIGHTS",
        "i < numLights",
        "i < MAX_LIGHTS",
        Some("the loop over MAX_LIGHTS"),
    ),
    (
        "the normal not normalised",
        "vec3 n = normalize((normalMatrix * vec4(normalModel, 0.0)).xyz);",
        "vec3 n = (normalMatrix * vec4(normalModel, 0.0)).xyz;",
        Some("the normal not normalised"),
    ),
    (
        "the channels swizzled",
        "interpColor.rgb *= illumination;",
        "interpColor.rbg *= illumination;",
        Some("the channels swizzled (rbg)"),
    ),
];

/// Fall 2024's Gouraud vertex shader per vertex: artrender's solution passes with each specular
/// model, a helper function and `mat3(normalMatrix)` (the same maths written another way) pass,
/// and each slip of [`GOURAUD_SLIPS`] fails, diagnosed by its name where the catalogue has it.
fn gouraud_vertices(gpu: &Gpu) {
    use artrender::harness::es_diagnose::diagnose_vertex;
    use artrender::harness::es_gouraud::{check_gouraud_vertex, gouraud_kernel};
    let term = by_name("fall-2024").unwrap();
    let file = "mygouraud.vert";
    let solution_of = |model| artrender::glsl::es::solution_with(term, file, model).unwrap();
    // The verdict of `source`, and where it fails, the diagnosis.
    let check_and_diagnose = |source: &str| -> artrender::error::Result<_> {
        let kernel = gouraud_kernel(gpu, term, file, file, source)?;
        let v = check_gouraud_vertex(&kernel, file, 9, 20_000)?;
        let found = match v.model {
            Some(_) => None,
            None => Some(diagnose_vertex(&kernel, term, file, 9)?),
        };
        Ok((v, found))
    };
    let check = |source: &str| check_and_diagnose(source).map(|(v, _)| v);
    for model in [SpecularModel::Reflection, SpecularModel::HalfVector] {
        let v = check(&solution_of(model)).unwrap();
        assert_eq!(v.model, Some(model), "{:?}", v.failure);
    }
    let solution = solution_of(SpecularModel::Reflection);
    for (what, from, to) in [
        (
            "mat3 of the normal matrix",
            "(normalMatrix * vec4(normalModel, 0.0)).xyz",
            "mat3(normalMatrix) * normalModel",
        ),
        (
            "the world position through a helper",
            "(modelMatrix * vec4(positionModel, 1.0)).xyz",
            "toWorld(positionModel)",
        ),
    ] {
        assert!(solution.contains(from), "{what}: no {from:?}");
        let mut text = solution.replace(from, to);
        if to.starts_with("toWorld") {
            text = text.replacen(
                "void main",
                "vec3 toWorld(vec3 p) { return (modelMatrix * vec4(p, 1.0)).xyz; }\nvoid main",
                1,
            );
        }
        let v = check(&text).unwrap();
        assert!(v.model.is_some(), "{what}: {:?}", v.failure);
    }
    for (what, from, to, named) in GOURAUD_SLIPS {
        assert!(solution.contains(from), "{what}: no {from:?}");
        let text = solution.replace(from, to);
        let (v, found) = check_and_diagnose(&text).unwrap();
        assert_eq!(v.model, None, "{what} passes");
        assert!(v.failing > 0 && v.failure.is_some(), "{what}");
        let found = found.expect("a diagnosis of a failing file");
        let expected: Vec<&str> = named.iter().copied().collect();
        assert_eq!(found.slips, expected, "{what}: {}", found.sentence);
    }
}

gpu_test!(
    the_gouraud_vertex_shader_is_held_per_vertex,
    super::gouraud_vertices
);
