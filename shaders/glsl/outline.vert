#version 330

// The course's outline.vert: every edge of the mesh is a quad of zero width. An edge is on the
// silhouette when its two faces, seen from the eye, face opposite ways; its displaced vertices
// then move by thickness along the normal, in object space, before any transform.

layout(location = 0) in vec3 vertex;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 left_normal;
layout(location = 3) in vec3 right_normal;

uniform mat4 model_view_matrix, normal_matrix, proj_matrix;
uniform float thickness;

void main() {
    vec3 position_in_eye_space = (model_view_matrix * vec4(vertex, 1.0)).xyz;
    // The eye sits at the origin of eye space.
    vec3 e = -position_in_eye_space;
    vec3 left = (normal_matrix * vec4(left_normal, 0.0)).xyz;
    vec3 right = (normal_matrix * vec4(right_normal, 0.0)).xyz;
    bool silhouette = (dot(left, e) > 0.0) != (dot(right, e) > 0.0);
    vec3 displaced = silhouette ? vertex + thickness * normal : vertex;
    gl_Position = proj_matrix * (model_view_matrix * vec4(displaced, 1.0));
}
