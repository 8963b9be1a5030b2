#version 300 es

// artrender's vertex shader of the WebGL2 course's Phong and toon programs: the position and
// normal taken to world space, the vertex colour and texture coordinate passed on.
//! A template, in Spring 2022's and Fall 2022's names: each term's file is this with the
//! term's names, without the lines marked `artrender:texture` where the term has no texture,
//! and without these lines.

precision mediump float;

uniform mat4 modelMatrix;
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
uniform mat4 normalMatrix;

in vec3 position;
in vec3 normal;
in vec4 color;
in vec2 texCoord; // artrender:texture

out vec3 vertPosition;
out vec3 vertNormal;
out vec4 vertColor;
out vec2 uv; // artrender:texture

void main()
{
    vertPosition = (modelMatrix * vec4(position, 1.0)).xyz;
    vertNormal = normalize((normalMatrix * vec4(normal, 0.0)).xyz);
    vertColor = color;
    uv = texCoord; // artrender:texture
    gl_Position = projectionMatrix * viewMatrix * vec4(vertPosition, 1.0);
}
