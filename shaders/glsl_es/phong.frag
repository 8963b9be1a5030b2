#version 300 es

// artrender's solution of the WebGL2 course's Phong fragment shader: per-pixel
// illumination in world space, summed over the lights, the specular term by the
// reflection vector.
//! A template, in Spring 2022's and Fall 2022's names: each term's file is this with the
//! term's names and MAX_LIGHTS, without the lines marked `artrender:texture` where the
//! term has no texture, and without these lines.

precision mediump float;

#define POINT_LIGHT 0
#define DIRECTIONAL_LIGHT 1

const int MAX_LIGHTS = 16;

uniform vec3 kAmbient;
uniform vec3 kDiffuse;
uniform vec3 kSpecular;
uniform float shininess;

uniform int numLights;
uniform int lightTypes[MAX_LIGHTS];
uniform vec3 lightPositions[MAX_LIGHTS];
uniform vec3 ambientIntensities[MAX_LIGHTS];
uniform vec3 diffuseIntensities[MAX_LIGHTS];
uniform vec3 specularIntensities[MAX_LIGHTS];
uniform vec3 eyePosition;

uniform int useTexture; // artrender:texture
uniform sampler2D textureImage; // artrender:texture

in vec3 vertPosition;
in vec3 vertNormal;
in vec4 vertColor;
in vec2 uv; // artrender:texture

out vec4 fragColor;

void main()
{
    vec3 n = normalize(vertNormal);
    vec3 e = normalize(eyePosition - vertPosition);
    vec3 illumination = vec3(0.0);
    for (int i = 0; i < numLights; i++)
    {
        vec3 l;
        if (lightTypes[i] == DIRECTIONAL_LIGHT)
            l = normalize(lightPositions[i]);
        else
            l = normalize(lightPositions[i] - vertPosition);
        vec3 r = reflect(-l, n);
        float diffuse = max(dot(n, l), 0.0);
        float specular = pow(max(dot(e, r), 0.0), shininess);
        illumination += kAmbient * ambientIntensities[i]
            + diffuse * kDiffuse * diffuseIntensities[i]
            + specular * kSpecular * specularIntensities[i];
    }
    fragColor = vertColor;
    fragColor.rgb *= illumination;
    if (useTexture != 0) fragColor *= texture(textureImage, uv); // artrender:texture
}
