#version 330

// The course's artsy.frag: the Blinn-Phong terms looked up in two ramp textures. The diffuse
// coordinate is n·l rescaled from [-1, 1] to [0, 1]; the specular one, max(h·n, 0)^s, is
// already in [0, 1].

in vec3 position_in_eye_space;
in vec3 normal_in_eye_space;

uniform vec3 light_in_eye_space;
uniform vec4 Ia, Id, Is;
uniform vec4 ka, kd, ks;
uniform float s;

uniform sampler2D diffuse_ramp;
uniform sampler2D specular_ramp;

out vec4 color;

void main() {
    vec3 n = normalize(normal_in_eye_space);
    vec3 l = normalize(light_in_eye_space - position_in_eye_space);
    vec3 v = normalize(-position_in_eye_space);
    vec3 h = normalize(l + v);
    float x = max(dot(h, n), 0.0);
    float specular = x == 0.0 ? 0.0 : pow(x, s);
    vec3 d = texture(diffuse_ramp, vec2(0.5 * dot(n, l) + 0.5, 0.5)).rgb;
    vec3 sp = texture(specular_ramp, vec2(specular, 0.5)).rgb;
    vec3 c = ka.rgb * Ia.rgb + kd.rgb * Id.rgb * d + ks.rgb * Is.rgb * sp;
    color = vec4(c, 1.0);
}
