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

@group(0) @binding(0) var<storage, read> lights_cases: array<LightsCase>;
@group(0) @binding(1) var<storage, read_write> lights_results: array<vec4f>;

@compute @workgroup_size(64)
fn k_lights(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&lights_results) {
        return;
    }
    let c = lights_cases[i];
    let light = illumination(c.lighting, c.position, c.normal);
    lights_results[i] = fragment_colour(light, c.colour, c.use_texture != 0u, c.texture);
}
