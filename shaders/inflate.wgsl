// The outline of the WebGL2 course from Fall 2022 (outline.vert): the mesh drawn again, each
// vertex taken to view space with its normal, the normal's z set to 0 and the rest normalised,
// the vertex moved by the thickness along it, then projected. The outline shows where the
// surface left the stencil at 0. Mirrors reference/src/inflate.rs function by function.

// The view-space position: view · model · (p, 1).
fn view_position(f: WorldFrame, position: vec3f) -> vec4f {
    return f.view * (f.model * vec4f(position, 1.0));
}

// The view-space normal: the world normal, normalize((normalMatrix · (n, 0)).xyz), through the
// view matrix as a vector (w = 0).
fn view_normal(f: WorldFrame, normal: vec3f) -> vec3f {
    let world = normalize((f.normal_matrix * vec4f(normal, 0.0)).xyz);
    return (f.view * vec4f(world, 0.0)).xyz;
}

// The direction of the inflation: the view normal with its z set to 0, normalised. Undefined
// where its x and y are both 0.
fn inflate_direction(view_normal: vec3f) -> vec3f {
    return normalize(vec3f(view_normal.xy, 0.0));
}

// The clip position of an inflated vertex: the view position moved by the thickness along
// inflate_direction, projected.
fn inflated_clip(f: WorldFrame, position: vec3f, normal: vec3f) -> vec4f {
    let direction = inflate_direction(view_normal(f, normal));
    let moved = view_position(f, position) + vec4f(f.thickness * direction, 0.0);
    return f.projection * moved;
}
