// The surface in the WebGL2 course's scene (GopherGfx, since 2022): position and normal taken
// to world space, where lights.wgsl lights them with several point and directional lights.
// Mirrored by the reference rasterizer's world vertex stage (reference/src/raster/setup.rs).

@group(0) @binding(0) var<uniform> world: WorldFrame;
@group(0) @binding(1) var<uniform> lighting: Lighting;

@group(1) @binding(0) var diffuse_ramp: texture_2d<f32>;
@group(1) @binding(1) var specular_ramp: texture_2d<f32>;
@group(1) @binding(2) var ramp_sampler: sampler;

struct WorldVertex {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
}

struct WorldVaryings {
    @builtin(position) clip: vec4f,
    @location(0) position_world: vec3f,
    @location(1) normal_world: vec3f,
}

// The world position, (model · (p, 1)).xyz, the unit world normal,
// normalize((normalMatrix · (n, 0)).xyz), and the clip position projection · view · world.
fn world_vertex(f: WorldFrame, position: vec3f, normal: vec3f) -> WorldVaryings {
    let p = f.model * vec4f(position, 1.0);
    let n = normalize((f.normal_matrix * vec4f(normal, 0.0)).xyz);
    return WorldVaryings(f.projection * (f.view * p), p.xyz, n);
}

@vertex
fn vs_world(v: WorldVertex) -> WorldVaryings {
    return world_vertex(world, v.position, v.normal);
}

// The app's models carry no vertex colours (the library fills white) and no texture is on.
@fragment
fn fs_world_phong(in: WorldVaryings) -> @location(0) vec4f {
    let c = illumination(lighting, in.position_world, in.normal_world);
    return fragment_colour(c, vec4f(1.0), false, vec4f(1.0));
}

@fragment
fn fs_world_artsy(in: WorldVaryings) -> @location(0) vec4f {
    let c = toon_illumination(lighting, in.position_world, in.normal_world, diffuse_ramp, specular_ramp, ramp_sampler);
    return fragment_colour(c, vec4f(1.0), false, vec4f(1.0));
}
