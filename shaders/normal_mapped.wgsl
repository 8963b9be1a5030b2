// The normal-mapped surface in a WebGL2 term's scene (the course's NormalMapMaterial): the
// position, eye and lights taken to tangent space per vertex (normal_map.wgsl), the normal read
// from the normal map, lit by lights.wgsl there, and the surface texture where one is on.

@group(0) @binding(0) var<uniform> world: WorldFrame;
@group(0) @binding(1) var<uniform> lighting: Lighting;
@group(0) @binding(2) var<uniform> maps: MapFlags;

@group(1) @binding(0) var normal_map: texture_2d<f32>;
@group(1) @binding(1) var surface_texture: texture_2d<f32>;
@group(1) @binding(2) var map_sampler: sampler;

// Whether the normal map and the texture are on (`useNormalMap`, `useTexture`).
struct MapFlags {
    use_normal_map: u32,
    use_texture: u32,
}

struct TangentVertex {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) tangent: vec3f,
    @location(3) uv: vec2f,
}

// The tangent-space position, eye and lights (one varying a light, as MAX_LIGHTS of the
// lighting's arrays), and the texture coordinate.
struct TangentVaryings {
    @builtin(position) clip: vec4f,
    @location(0) uv: vec2f,
    @location(1) position: vec3f,
    @location(2) eye: vec3f,
    @location(3) light0: vec3f,
    @location(4) light1: vec3f,
    @location(5) light2: vec3f,
    @location(6) light3: vec3f,
    @location(7) light4: vec3f,
    @location(8) light5: vec3f,
    @location(9) light6: vec3f,
    @location(10) light7: vec3f,
}

@vertex
fn vs_normal_mapped(v: TangentVertex) -> TangentVaryings {
    let rows = tbn(world, v.normal, v.tangent);
    let p = world_position(world, v.position);
    var out: TangentVaryings;
    out.clip = clip_position(world, p);
    out.uv = v.uv;
    out.position = to_tangent(rows, p);
    out.eye = to_tangent(rows, lighting.eye_position);
    out.light0 = to_tangent(rows, lighting.lights[0].position);
    out.light1 = to_tangent(rows, lighting.lights[1].position);
    out.light2 = to_tangent(rows, lighting.lights[2].position);
    out.light3 = to_tangent(rows, lighting.lights[3].position);
    out.light4 = to_tangent(rows, lighting.lights[4].position);
    out.light5 = to_tangent(rows, lighting.lights[5].position);
    out.light6 = to_tangent(rows, lighting.lights[6].position);
    out.light7 = to_tangent(rows, lighting.lights[7].position);
    return out;
}

@fragment
fn fs_normal_mapped(in: TangentVaryings) -> @location(0) vec4f {
    // The lighting with the tangent-space eye and lights in place of the world-space ones.
    var l = lighting;
    l.eye_position = in.eye;
    l.lights[0].position = in.light0;
    l.lights[1].position = in.light1;
    l.lights[2].position = in.light2;
    l.lights[3].position = in.light3;
    l.lights[4].position = in.light4;
    l.lights[5].position = in.light5;
    l.lights[6].position = in.light6;
    l.lights[7].position = in.light7;
    let texel = textureSample(normal_map, map_sampler, in.uv);
    let texture = textureSample(surface_texture, map_sampler, in.uv);
    let on = maps.use_normal_map != 0u;
    return normal_mapped_colour(l, in.position, texel, on, vec4f(1.0), maps.use_texture != 0u, texture);
}
