// Normal mapping (the WebGL2 course's normal.vert and normal.frag, Fall 2022 on): the TBN
// matrix from the world tangent and normal, world-space vectors taken to tangent space through
// it, and a normal map's texel mapped to a normal. Mirrors reference/src/normal_map.rs function
// by function; the world tangent is taken by the model matrix (`TangentBy::Model`).

// The world position, (model · (p, 1)).xyz.
fn world_position(f: WorldFrame, position: vec3f) -> vec3f {
    return (f.model * vec4f(position, 1.0)).xyz;
}

// The unit world normal, normalize((normalMatrix · (n, 0)).xyz).
fn world_normal(f: WorldFrame, normal: vec3f) -> vec3f {
    return normalize((f.normal_matrix * vec4f(normal, 0.0)).xyz);
}

// The unit world tangent: the tangent attribute by the model matrix, a direction along the
// surface.
fn world_tangent(f: WorldFrame, tangent: vec3f) -> vec3f {
    return normalize((f.model * vec4f(tangent, 0.0)).xyz);
}

// Gram-Schmidt: the tangent made orthogonal to the unit normal, normalised.
fn gram_schmidt(t: vec3f, n: vec3f) -> vec3f {
    return normalize(t - dot(t, n) * n);
}

// The TBN matrix with rows T, B = N × T and N: transpose(mat3(T, B, N)), which takes world
// space to tangent space.
fn tbn(f: WorldFrame, normal: vec3f, tangent: vec3f) -> mat3x3f {
    let n = world_normal(f, normal);
    let t = gram_schmidt(world_tangent(f, tangent), n);
    return transpose(mat3x3f(t, cross(n, t), n));
}

// A world-space vector (or point) in tangent space.
fn to_tangent(rows: mat3x3f, x: vec3f) -> vec3f {
    return rows * x;
}

// The clip position: projection · view · (world position, 1).
fn clip_position(f: WorldFrame, world: vec3f) -> vec4f {
    return f.projection * (f.view * vec4f(world, 1.0));
}

// The normal a normal map's texel gives in tangent space: 2t − 1.
fn mapped_normal(texel: vec3f) -> vec3f {
    return texel * 2.0 - 1.0;
}

// The colour of a normal-mapped fragment: lit by lights.wgsl in tangent space (`lighting`
// holds the tangent-space eye and lights) with the normal of `texel` where the map is on, else
// (0, 0, 1); times the vertex colour, and the texture where one is on.
fn normal_mapped_colour(lighting: Lighting, position: vec3f, texel: vec4f, use_normal_map: bool, colour: vec4f, use_texture: bool, texture: vec4f) -> vec4f {
    let n = select(vec3f(0.0, 0.0, 1.0), mapped_normal(texel.rgb), use_normal_map);
    return fragment_colour(illumination(lighting, position, n), colour, use_texture, texture);
}
