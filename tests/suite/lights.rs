//! The WebGL2 course's lighting (`shaders/lights.wgsl`) on the GPU against the reference's
//! bounds (`reference/src/lights_bounds.rs`), on every adapter: random lights, materials,
//! cameras, fragments and textures pass, and each wrong variant of the WGSL fails.

use artrender::gpu::shaders::{ShaderFile, ShaderSources};
use artrender::gpu::Gpu;
use artrender::harness::diagnose::diagnostic_ramps;
use artrender::harness::lights::{check_lights, LightsOutcome};

/// `check_lights` with the diagnosis's ramps (smooth, strictly increasing, different), so a
/// coordinate mistake or exchanged ramps moves the colour.
fn check(gpu: &Gpu, sources: &ShaderSources, seed: u64, n: usize) -> LightsOutcome {
    let (d, s) = diagnostic_ramps();
    check_lights(gpu, sources, (&d, &s), seed, n).expect("k_lights")
}

use crate::gpu_test;

/// Cases a run judges: enough that every kind of light, both specular models, hidden lights
/// and textures on and off occur thousands of times.
const CASES: usize = 200_000;

fn correct_lighting_passes(gpu: &Gpu) {
    // The course's own toon ramps too: hard steps, where the bounds of a lookup near a step
    // hold both sides.
    use artrender::assets::ramps::{resolve_ramp, RampRole};
    let d = resolve_ramp(RampRole::Diffuse, "toon").expect("the toon ramps");
    let s = resolve_ramp(RampRole::Specular, "toon").expect("the toon ramps");
    let toon = check_lights(gpu, &ShaderSources::builtin(), (&d, &s), 9, 50_000).expect("k_lights");
    assert!(
        toon.failures.is_empty(),
        "with the toon ramps, {} of {} cases fail; the first: {}",
        toon.failures.len(),
        toon.checked,
        toon.failures[0]
    );
    let outcome = check(gpu, &ShaderSources::builtin(), 7, CASES);
    assert_eq!(outcome.checked, CASES);
    assert!(
        outcome.failures.is_empty(),
        "{} of {} cases fail; the first: {}",
        outcome.failures.len(),
        outcome.checked,
        outcome.failures[0]
    );
}

/// Wrong lighting, each a slip a teaching assistant expects: it must fail.
const WRONG: &[(&str, &str, &str)] = &[
    (
        "the directional light's vector computed as a point light's",
        "if light.kind == DIRECTIONAL_LIGHT {",
        "if light.kind == 7u {",
    ),
    (
        "the ambient term counted once, not per light",
        "sum += light_share(lighting, light, vec3f(diffuse), vec3f(specular));",
        "sum += light_share(lighting, light, vec3f(diffuse), vec3f(specular)) - lighting.ka * light.ambient * f32(i != 0u);",
    ),
    (
        "the toon's diffuse ramp coordinate not rescaled",
        "sample_ramp(diffuse_ramp, ramp_sampler, diffuse_ramp_coord(dot(n, l)))",
        "sample_ramp(diffuse_ramp, ramp_sampler, dot(n, l))",
    ),
    (
        "the toon's ramps exchanged",
        "let diffuse = sample_ramp(diffuse_ramp, ramp_sampler,",
        "let diffuse = sample_ramp(specular_ramp, ramp_sampler,",
    ),
    (
        "the loop over MAX_LIGHTS instead of the light count",
        "i < min(lighting.count, MAX_LIGHTS)",
        "i < MAX_LIGHTS",
    ),
    (
        "the normal not normalised again",
        "let n = normalize(normal);",
        "let n = normal;",
    ),
    (
        "the vertex colour dropped",
        "vec4f(vertex_colour.rgb * illumination, vertex_colour.a)",
        "vec4f(illumination, vertex_colour.a)",
    ),
    ("the texture dropped", "return c * texture;", "return c;"),
    (
        "the eye vector reversed",
        "normalize(eye_position - position)",
        "normalize(position - eye_position)",
    ),
];

fn wrong_lighting_fails(gpu: &Gpu) {
    let text = ShaderFile::Lights.builtin();
    for (slip, from, to) in WRONG {
        assert!(text.contains(from), "lights.wgsl lacks {from:?}");
        let sources = ShaderSources::builtin().with(ShaderFile::Lights, text.replacen(from, to, 1));
        let outcome = check(gpu, &sources, 7, 20_000);
        assert!(
            !outcome.failures.is_empty(),
            "{slip}: all {} cases pass",
            outcome.checked
        );
    }
}

gpu_test!(
    correct_lighting_passes_on_random_cases,
    super::correct_lighting_passes
);
gpu_test!(each_wrong_lighting_fails, super::wrong_lighting_fails);

/// Correct lighting written another way: operands swapped, the reflection written out, the
/// three terms summed in one expression. Each must pass.
const ANOTHER_WAY: &[(&str, &str, &str)] = &[
    (
        "the half vector's operands swapped",
        "return dot(n, normalize(l + e));",
        "return dot(normalize(e + l), n);",
    ),
    (
        "the reflection written out",
        "return dot(e, reflect(-l, n));",
        "return dot(2.0 * dot(n, l) * n - l, e);",
    ),
    (
        "one light's terms in another order",
        "return lighting.ka * light.ambient + diffuse * lighting.kd * light.diffuse + specular * lighting.ks * light.specular;",
        "return light.specular * (lighting.ks * specular) + light.ambient * lighting.ka + lighting.kd * light.diffuse * diffuse;",
    ),
];

fn lighting_written_another_way_passes(gpu: &Gpu) {
    let text = ShaderFile::Lights.builtin();
    for (way, from, to) in ANOTHER_WAY {
        assert!(text.contains(from), "lights.wgsl lacks {from:?}");
        let sources = ShaderSources::builtin().with(ShaderFile::Lights, text.replacen(from, to, 1));
        let outcome = check(gpu, &sources, 8, 50_000);
        assert!(
            outcome.failures.is_empty(),
            "{way}: {} of {} cases fail; the first: {}",
            outcome.failures.len(),
            outcome.checked,
            outcome.failures[0]
        );
    }
}

gpu_test!(
    lighting_written_another_way_passes,
    super::lighting_written_another_way_passes
);
