//! The WebGL2 course's fragment shaders (GLSL ES 3.00) through artrender's front end, on
//! every adapter: artrender's own solutions pass with the specular model they use, and each
//! wrong variant fails.

use artrender::assets::ramps::{resolve_ramp, RampRole};
use artrender::glsl::es::solution;
use artrender::glsl::terms::{by_name, Era, TERMS};
use artrender::gpu::Gpu;
use artrender::harness::diagnose::diagnostic_ramps;
use artrender::harness::es_shading::{check_file, EsVerdict, Shading};
use artrender::reference::lights::SpecularModel;

use crate::gpu_test;

fn check(gpu: &Gpu, file: &str, source: &str, n: usize) -> EsVerdict {
    let term = by_name("spring-2022").expect("the term");
    let (d, s) = diagnostic_ramps();
    let shading = if file.starts_with("toon") {
        Shading::Toon
    } else {
        Shading::Phong
    };
    check_file(gpu, term, file, file, source, shading, (&d, &s), 5, n)
        .unwrap_or_else(|e| panic!("{file}: {e}"))
}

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

/// Wrong variants of the solutions, each a slip a teaching assistant of the WebGL2 course
/// expects: each must fail.
const WRONG: &[(&str, &str, &str, &str)] = &[
    (
        "phong.frag",
        "the point light's vector used for both types",
        "if (lightTypes[i] == DIRECTIONAL_LIGHT)",
        "if (lightTypes[i] == 7)",
    ),
    (
        "phong.frag",
        "the directional light's vector used for both types",
        "if (lightTypes[i] == DIRECTIONAL_LIGHT)",
        "if (true)",
    ),
    (
        "phong.frag",
        "the loop over MAX_LIGHTS instead of numLights",
        "i < numLights",
        "i < MAX_LIGHTS",
    ),
    (
        "phong.frag",
        "the interpolated normal not normalised",
        "vec3 n = normalize(vertNormal);",
        "vec3 n = vertNormal;",
    ),
    (
        "phong.frag",
        "the vertex colour dropped",
        "fragColor = vertColor;",
        "fragColor = vec4(1.0);",
    ),
    (
        "phong.frag",
        "the channels swizzled",
        "fragColor.rgb *= illumination;",
        "fragColor.rbg *= illumination;",
    ),
    (
        "phong.frag",
        "the ambient term counted once, outside the loop",
        "illumination += kAmbient * ambientIntensities[i]\n            + diffuse",
        "illumination += diffuse",
    ),
    (
        "phong.frag",
        "the eye vector from the origin",
        "vec3 e = normalize(eyePosition - vertPosition);",
        "vec3 e = normalize(-vertPosition);",
    ),
    (
        "toon.frag",
        "the diffuse ramp coordinate clamped before rescaling",
        "float diffuse = 0.5 * dot(n, l) + 0.5;",
        "float diffuse = 0.5 * max(dot(n, l), 0.0) + 0.5;",
    ),
    (
        "toon.frag",
        "the ramps exchanged",
        "texture(diffuseRamp, vec2(diffuse, 0.0))",
        "texture(specularRamp, vec2(diffuse, 0.0))",
    ),
];

fn wrong_variants_fail(gpu: &Gpu) {
    for (file, slip, from, to) in WRONG {
        let term = by_name("spring-2022").expect("the term");
        let base = solution(term, file).expect("a solution");
        assert!(base.contains(from), "{file} lacks {from:?}");
        let v = check(gpu, file, &base.replacen(from, to, 1), 20_000);
        assert!(v.model.is_none(), "{slip}: all {} cases pass", v.checked);
        assert!(v.failure.is_some() && v.failing > 0, "{slip}: {v:?}");
    }
}

gpu_test!(each_wrong_variant_fails, super::wrong_variants_fail);
