// Test kernel: the lighting of the course since 2022 on a storage buffer of cases, one
// invocation a case (the cases of src/harness/lights.rs, in this layout).

struct LightsCase {
    lighting: Lighting,
    use_texture: u32,
    position: vec3f,
    normal: vec3f,
    colour: vec4f,
    texture: vec4f,
}

// The Phong and the toon colour of one case.
struct LightsResult {
    phong: vec4f,
    toon: vec4f,
}

@group(0) @binding(0) var<storage, read> lights_cases: array<LightsCase>;
@group(0) @binding(1) var<storage, read_write> lights_results: array<LightsResult>;

@group(1) @binding(0) var diffuse_ramp: texture_2d<f32>;
@group(1) @binding(1) var specular_ramp: texture_2d<f32>;
@group(1) @binding(2) var ramp_sampler: sampler;

@compute @workgroup_size(64)
fn k_lights(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&lights_results) {
        return;
    }
    let c = lights_cases[i];
    let texture_on = c.use_texture != 0u;
    let phong = illumination(c.lighting, c.position, c.normal);
    let toon = toon_illumination(c.lighting, c.position, c.normal, diffuse_ramp, specular_ramp, ramp_sampler);
    lights_results[i] = LightsResult(
        fragment_colour(phong, c.colour, texture_on, c.texture),
        fragment_colour(toon, c.colour, texture_on, c.texture),
    );
}
