// The outline pipelines. The edge mesh (the course's outline.vert / outline.frag): every edge
// of the mesh is a quad of zero width; silhouette vertices are pushed out, so only silhouette
// quads are seen. Vertex layout: keep in sync with reference/src/edge_mesh.rs (`EdgeVertex`).

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<uniform> world_frame: WorldFrame;

struct EdgeVertex {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) left_normal: vec3f,
    @location(3) right_normal: vec3f,
}

fn outline_stage(v: EdgeVertex) -> OutlineVertex {
    return outline_vertex(frame, v.position, v.normal, v.left_normal, v.right_normal);
}

@vertex
fn vs_outline(v: EdgeVertex) -> @builtin(position) vec4f {
    return outline_stage(v).clip;
}

// The inflated outline (the WebGL2 course's since Fall 2022): the mesh's own vertices, each
// moved across the screen by world_frame's thickness.
struct MeshVertex {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
}

@vertex
fn vs_inflated(v: MeshVertex) -> @builtin(position) vec4f {
    return inflated_clip(world_frame, v.position, v.normal);
}

@fragment
fn fs_outline() -> @location(0) vec4f {
    return vec4f(0.0, 0.0, 0.0, 1.0);
}
