#version 300 es

// artrender's outline fragment shader of the WebGL2 course (Fall 2022 on): the material's colour,
// unlit. The course gives this file whole.
//! A template, in Fall 2022's names: each term's file is this with the term's names, and
//! without these lines.

precision mediump float;

uniform vec4 materialColor;

out vec4 fragColor;

void main()
{
    fragColor = materialColor;
}
