// Uniform blocks shared by every pipeline and test kernel.
// Keep in sync with reference/src/scene.rs (`Frame`, `WorldFrame`, `Shading`); a layout test
// checks both sides.

struct Frame {
    model_view: mat4x4f,
    // Inverse transpose of model_view; normals go through it with w = 0.
    normal_matrix: mat4x4f,
    proj: mat4x4f,
    // Outline thickness in object-space units.
    thickness: f32,
}

// The WebGL2 course's matrices, each apart as its uniforms are, and the inflated outline's
// thickness in view-space units.
struct WorldFrame {
    model: mat4x4f,
    // Inverse transpose of model.
    normal_matrix: mat4x4f,
    view: mat4x4f,
    projection: mat4x4f,
    // How far each vertex moves across the screen, in view-space units.
    thickness: f32,
}

struct Shading {
    light_in_eye_space: vec4f,
    ia: vec4f,
    id: vec4f,
    is: vec4f,
    ka: vec4f,
    kd: vec4f,
    ks: vec4f,
    shininess: f32,
}

// Test-kernel records. Keep in sync with reference/src/cases.rs.

// One shading sample: an interpolated fragment input and its light and material.
struct ShadingCase {
    position_eye: vec4f,
    normal_eye: vec4f,
    shading: Shading,
}

// Every intermediate the shading functions produce for one sample.
struct ShadingResult {
    n_dot_l: f32,
    h_dot_n: f32,
    specular: f32,
    diffuse_coord: f32,
    specular_coord: f32,
    phong: vec4f,
    artsy: vec4f,
}

// A batch of cases the GPU makes itself (counter.wgsl): cases first .. first + count of the
// stream key.
struct CounterBatch {
    key: vec2u,
    first: u32,
    count: u32,
}

// What the outline vertex stage decided for one edge-quad vertex.
struct OutlineResult {
    clip: vec4f,
    displaced: vec3f,
    silhouette: u32,
}
