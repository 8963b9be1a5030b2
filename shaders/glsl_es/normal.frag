#version 300 es

// artrender's solution of the WebGL2 course's normal-mapping fragment shader (Fall 2022 on):
// Phong's illumination in tangent space, where the surface's normal is (0, 0, 1), or with a
// normal map its texel mapped from [0, 1] to [-1, 1]; the specular term by the reflection
// vector.
//! A template, in Fall 2022's names: each term's file is this with the term's names and
//! MAX_LIGHTS, and without these lines.

precision mediump float;

#define POINT_LIGHT 0
#define DIRECTIONAL_LIGHT 1

const int MAX_LIGHTS = 16;

uniform int numLights;
uniform int lightTypes[MAX_LIGHTS];
uniform vec3 ambientIntensities[MAX_LIGHTS];
uniform vec3 diffuseIntensities[MAX_LIGHTS];
uniform vec3 specularIntensities[MAX_LIGHTS];

uniform vec3 kAmbient;
uniform vec3 kDiffuse;
uniform vec3 kSpecular;
uniform float shininess;

uniform int useTexture;
uniform sampler2D textureImage;

uniform int useNormalMap;
uniform sampler2D normalMap;

in vec4 vertColor;
in vec2 uv;
in vec3 tangentVertPosition;
in vec3 tangentEyePosition;
in vec3 tangentLightPositions[MAX_LIGHTS];

out vec4 fragColor;

void main()
{
    vec3 n = vec3(0.0, 0.0, 1.0);
    if (useNormalMap != 0)
        n = normalize(texture(normalMap, uv).rgb * 2.0 - 1.0);
    vec3 e = normalize(tangentEyePosition - tangentVertPosition);
    vec3 illumination = vec3(0.0);
    for (int i = 0; i < numLights; i++)
    {
        vec3 l;
        if (lightTypes[i] == DIRECTIONAL_LIGHT)
            l = normalize(tangentLightPositions[i]);
        else
            l = normalize(tangentLightPositions[i] - tangentVertPosition);
        vec3 r = reflect(-l, n);
        float diffuse = max(dot(n, l), 0.0);
        float specular = pow(max(dot(e, r), 0.0), shininess);
        illumination += kAmbient * ambientIntensities[i]
            + diffuse * kDiffuse * diffuseIntensities[i]
            + specular * kSpecular * specularIntensities[i];
    }
    fragColor = vertColor;
    fragColor.rgb *= illumination;
    if (useTexture != 0)
        fragColor *= texture(textureImage, uv);
}
