// Compute kernels: the shading and silhouette functions on storage buffers of cases, one
// invocation per case. Dispatches may be two-dimensional for large batches.

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> shading_cases: array<ShadingCase>;
@group(0) @binding(2) var<storage, read_write> shading_results: array<ShadingResult>;
@group(0) @binding(3) var<storage, read> edge_vertices: array<f32>;
@group(0) @binding(4) var<storage, read_write> outline_results: array<OutlineResult>;
@group(0) @binding(5) var<uniform> counter: CounterBatch;
@group(0) @binding(6) var<storage, read_write> counter_cases: array<ShadingCase>;

@group(1) @binding(0) var diffuse_ramp: texture_2d<f32>;
@group(1) @binding(1) var specular_ramp: texture_2d<f32>;
@group(1) @binding(2) var ramp_sampler: sampler;

const WORKGROUP: u32 = 64u;

fn case_index(id: vec3u, groups: vec3u) -> u32 {
    return id.x + id.y * groups.x * WORKGROUP;
}

@compute @workgroup_size(64)
fn k_shading(@builtin(global_invocation_id) id: vec3u, @builtin(num_workgroups) groups: vec3u) {
    let i = case_index(id, groups);
    if i >= arrayLength(&shading_results) {
        return;
    }
    shading_results[i] = shade_case(shading_cases[i]);
}

// Every intermediate of one shading sample.
fn shade_case(c: ShadingCase) -> ShadingResult {
    let t = lighting_terms(c.position_eye.xyz, c.normal_eye.xyz, c.shading.light_in_eye_space.xyz);
    return ShadingResult(
        t.n_dot_l,
        t.h_dot_n,
        specular_intensity(t.h_dot_n, c.shading.shininess),
        diffuse_ramp_coord(t.n_dot_l),
        specular_ramp_coord(t.h_dot_n, c.shading.shininess),
        vec4f(blinn_phong(t, c.shading), 1.0),
        vec4f(artsy(t, c.shading, diffuse_ramp, specular_ramp, ramp_sampler), 1.0),
    );
}

// k_shading on cases the GPU makes itself: only the results travel.
@compute @workgroup_size(64)
fn k_shading_counter(@builtin(global_invocation_id) id: vec3u, @builtin(num_workgroups) groups: vec3u) {
    let i = case_index(id, groups);
    if i >= min(counter.count, arrayLength(&shading_results)) {
        return;
    }
    shading_results[i] = shade_case(shading_case_at(counter.key, counter.first + i));
}

// The cases k_shading_counter makes, written out (to test that the CPU makes the same).
@compute @workgroup_size(64)
fn k_counter_cases(@builtin(global_invocation_id) id: vec3u, @builtin(num_workgroups) groups: vec3u) {
    let i = case_index(id, groups);
    if i >= min(counter.count, arrayLength(&counter_cases)) {
        return;
    }
    counter_cases[i] = shading_case_at(counter.key, counter.first + i);
}

fn edge_vec3(i: u32, field: u32) -> vec3f {
    let b = i * 12u + field * 3u;
    return vec3f(edge_vertices[b], edge_vertices[b + 1u], edge_vertices[b + 2u]);
}

@compute @workgroup_size(64)
fn k_outline(@builtin(global_invocation_id) id: vec3u, @builtin(num_workgroups) groups: vec3u) {
    let i = case_index(id, groups);
    if i >= arrayLength(&outline_results) {
        return;
    }
    let o = outline_vertex(frame, edge_vec3(i, 0u), edge_vec3(i, 1u), edge_vec3(i, 2u), edge_vec3(i, 3u));
    outline_results[i] = OutlineResult(o.clip, o.displaced, select(0u, 1u, o.silhouette));
}
