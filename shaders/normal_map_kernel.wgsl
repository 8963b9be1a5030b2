// Test kernels of normal_map.wgsl. `k_tangent`: the vertex maths on a storage buffer of
// vertices, one invocation a vertex, in the layout of src/harness/es_tangent.rs
// (`TangentCase::write`): the tangent-space position, eye and lights, and the clip position, as
// normal.vert passes them on. `k_normal_mapped`: the fragment's colour on tangent-space cases in
// the layout of src/harness/es_normal.rs (`NormalCase::write`), as normal.frag gives it.

struct TangentCase {
    lighting: Lighting,
    use_texture: u32,
    fragment_position: vec3f,
    fragment_normal: vec3f,
    colour: vec4f,
    texture: vec4f,
    model: mat4x4f,
    view: mat4x4f,
    projection: mat4x4f,
    normal_matrix: mat4x4f,
    position: vec3f,
    normal: vec3f,
    tangent: vec3f,
    unused: vec3f,
}

// The results of one vertex: position, eye, the MAX_LIGHTS lights, clip position.
const TANGENT_PARTS: u32 = 11u;

@group(0) @binding(0) var<storage, read> tangent_cases: array<TangentCase>;
@group(0) @binding(1) var<storage, read_write> tangent_results: array<vec4f>;

@compute @workgroup_size(64)
fn k_tangent(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&tangent_cases) {
        return;
    }
    let c = tangent_cases[i];
    let f = WorldFrame(c.model, c.normal_matrix, c.view, c.projection, 0.0);
    let rows = tbn(f, c.normal, c.tangent);
    let p = world_position(f, c.position);
    let at = i * TANGENT_PARTS;
    tangent_results[at] = vec4f(to_tangent(rows, p), 0.0);
    tangent_results[at + 1u] = vec4f(to_tangent(rows, c.lighting.eye_position), 0.0);
    for (var k = 0u; k < MAX_LIGHTS; k++) {
        tangent_results[at + 2u + k] = vec4f(to_tangent(rows, c.lighting.lights[k].position), 0.0);
    }
    tangent_results[at + TANGENT_PARTS - 1u] = clip_position(f, p);
}

// A tangent-space fragment and the texel its normal map gives.
struct NormalMapCase {
    lighting: Lighting,
    use_texture: u32,
    spare: u32,
    use_normal_map: u32,
    position: vec3f,
    normal: vec3f,
    colour: vec4f,
    texture: vec4f,
    texel: vec4f,
}

@group(0) @binding(0) var<storage, read> normal_cases: array<NormalMapCase>;
@group(0) @binding(1) var<storage, read_write> normal_results: array<vec4f>;

@compute @workgroup_size(64)
fn k_normal_mapped(@builtin(global_invocation_id) id: vec3u) {
    let i = id.x;
    if i >= arrayLength(&normal_cases) {
        return;
    }
    let c = normal_cases[i];
    normal_results[i] = normal_mapped_colour(c.lighting, c.position, c.texel, c.use_normal_map != 0u, c.colour, c.use_texture != 0u, c.texture);
}
