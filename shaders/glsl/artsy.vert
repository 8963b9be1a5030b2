#version 330

// The course's artsy.vert: the vertex in eye space, and its normal through the normal matrix
// (w = 0, then normalised), out to the fragment stage.

layout(location = 0) in vec3 vertex;
layout(location = 1) in vec3 normal;

uniform mat4 model_view_matrix, normal_matrix, proj_matrix;

out vec3 position_in_eye_space;
out vec3 normal_in_eye_space;

void main() {
    vec4 p = model_view_matrix * vec4(vertex, 1.0);
    position_in_eye_space = p.xyz;
    normal_in_eye_space = normalize((normal_matrix * vec4(normal, 0.0)).xyz);
    gl_Position = proj_matrix * p;
}
