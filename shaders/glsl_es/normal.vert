#version 300 es

// artrender's solution of the WebGL2 course's normal-mapping vertex shader (Fall 2022 on): the
// TBN matrix from the world tangent and normal (the tangent made orthogonal to the normal),
// and the position, eye and lights taken to tangent space through it.
//! A template, in Fall 2022's names: each term's file is this with the term's names and
//! MAX_LIGHTS, and without these lines.

precision mediump int;
precision mediump float;

const int MAX_LIGHTS = 16;

uniform int numLights;
uniform vec3 lightPositions[MAX_LIGHTS];
uniform vec3 eyePosition;

uniform mat4 modelMatrix;
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
uniform mat4 normalMatrix;

in vec3 position;
in vec3 normal;
in vec3 tangent;
in vec4 color;
in vec2 texCoord;

out vec4 vertColor;
out vec2 uv;
out vec3 tangentVertPosition;
out vec3 tangentEyePosition;
out vec3 tangentLightPositions[MAX_LIGHTS];

void main()
{
    vertColor = color;
    uv = texCoord.xy;

    vec3 worldPosition = (modelMatrix * vec4(position, 1)).xyz;

    // The world normal, and the world tangent made orthogonal to it (Gram-Schmidt).
    vec3 n = normalize((normalMatrix * vec4(normal, 0)).xyz);
    vec3 t = normalize((modelMatrix * vec4(tangent, 0)).xyz);
    t = normalize(t - dot(t, n) * n);
    vec3 b = cross(n, t);

    // mat3(t, b, n) takes tangent space to world space; its transpose, the other way.
    mat3 tbn = transpose(mat3(t, b, n));

    tangentVertPosition = tbn * worldPosition;
    tangentEyePosition = tbn * eyePosition;
    for (int i = 0; i < numLights; i++)
    {
        tangentLightPositions[i] = tbn * lightPositions[i];
    }

    gl_Position = projectionMatrix * viewMatrix * vec4(worldPosition, 1);
}
