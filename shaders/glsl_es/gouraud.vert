#version 300 es

// artrender's solution of the WebGL2 course's Gouraud vertex shader: Phong's lighting evaluated
// per vertex in world space, summed over the lights, the specular term by the reflection
// vector; the lit colour is interpolated.
//! A template, in Spring 2022's and Fall 2022's names: each term's file is this with the
//! term's names and MAX_LIGHTS, without the lines marked `artrender:texture` where the term has
//! no texture, and without these lines.

precision mediump float;

#define POINT_LIGHT 0
#define DIRECTIONAL_LIGHT 1

const int MAX_LIGHTS = 16;

uniform mat4 modelMatrix;
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
uniform mat4 normalMatrix;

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

in vec3 position;
in vec3 normal;
in vec4 color;
in vec2 texCoord; // artrender:texture

out vec4 vertColor;
out vec2 uv; // artrender:texture

void main()
{
    vec3 worldPosition = (modelMatrix * vec4(position, 1.0)).xyz;
    vec3 n = normalize((normalMatrix * vec4(normal, 0.0)).xyz);
    vec3 e = normalize(eyePosition - worldPosition);
    vec3 illumination = vec3(0.0);
    for (int i = 0; i < numLights; i++)
    {
        vec3 l;
        if (lightTypes[i] == DIRECTIONAL_LIGHT)
            l = normalize(lightPositions[i]);
        else
            l = normalize(lightPositions[i] - worldPosition);
        vec3 r = reflect(-l, n);
        float diffuse = max(dot(n, l), 0.0);
        float specular = pow(max(dot(e, r), 0.0), shininess);
        illumination += kAmbient * ambientIntensities[i]
            + diffuse * kDiffuse * diffuseIntensities[i]
            + specular * kSpecular * specularIntensities[i];
    }
    vertColor = color;
    vertColor.rgb *= illumination;
    uv = texCoord; // artrender:texture
    gl_Position = projectionMatrix * viewMatrix * vec4(worldPosition, 1.0);
}
