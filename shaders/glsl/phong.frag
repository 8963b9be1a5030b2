#version 330

// The course's phong.frag: per-pixel Blinn-Phong with the half vector,
// colour = ka·Ia + kd·Id·max(n·l, 0) + ks·Is·max(h·n, 0)^s.

in vec3 position_in_eye_space;
in vec3 normal_in_eye_space;

uniform vec3 light_in_eye_space;
uniform vec4 Ia, Id, Is;
uniform vec4 ka, kd, ks;
uniform float s;

out vec4 color;

void main() {
    // Interpolation shortens the normal: normalise it again.
    vec3 n = normalize(normal_in_eye_space);
    vec3 l = normalize(light_in_eye_space - position_in_eye_space);
    vec3 v = normalize(-position_in_eye_space);
    vec3 h = normalize(l + v);
    float diffuse = max(dot(n, l), 0.0);
    // pow(0, s) is undefined (it is exp2(s * log2(0))): its limit is 0.
    float x = max(dot(h, n), 0.0);
    float specular = x == 0.0 ? 0.0 : pow(x, s);
    vec3 c = ka.rgb * Ia.rgb + kd.rgb * Id.rgb * diffuse + ks.rgb * Is.rgb * specular;
    color = vec4(c, 1.0);
}
