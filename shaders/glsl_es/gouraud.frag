#version 300 es

// artrender's solution of the WebGL2 course's Gouraud fragment shader: the interpolated lit
// colour, times the texture where one is on.
//! A template, in Spring 2022's and Fall 2022's names: each term's file is this with the
//! term's names, without the lines marked `artrender:texture` where the term has no texture,
//! and without these lines.

precision mediump float;

uniform int useTexture; // artrender:texture
uniform sampler2D textureImage; // artrender:texture

in vec4 vertColor;
in vec2 uv; // artrender:texture

out vec4 fragColor;

void main()
{
    fragColor = vertColor;
    if (useTexture != 0) fragColor *= texture(textureImage, uv); // artrender:texture
}
