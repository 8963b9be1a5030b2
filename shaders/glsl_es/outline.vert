#version 300 es

// artrender's solution of the WebGL2 course's outline vertex shader (Fall 2022 on): the mesh
// drawn again, inflated in view space; the outline shows where the base material left the
// stencil at 0.
//! A template, in Fall 2022's names: each term's file is this with the term's names, and
//! without these lines.

precision mediump float;

uniform mat4 modelMatrix;
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
uniform mat4 normalMatrix;
uniform float thickness;

in vec3 position;
in vec3 normal;

void main()
{
    // The world-space position and normal.
    vec3 worldPosition = (modelMatrix * vec4(position, 1)).xyz;
    vec3 worldNormal = normalize((normalMatrix * vec4(normal, 0)).xyz);

    // The same in view space: the normal is a direction (w = 0).
    vec4 viewPosition = viewMatrix * vec4(worldPosition, 1);
    vec3 viewNormal = (viewMatrix * vec4(worldNormal, 0)).xyz;

    // Outward across the screen: the view normal with its z set to 0, normalised.
    viewNormal.z = 0.0;
    viewNormal = normalize(viewNormal);

    // Moved by the thickness, then projected.
    viewPosition.xyz += thickness * viewNormal;
    gl_Position = projectionMatrix * viewPosition;
}
