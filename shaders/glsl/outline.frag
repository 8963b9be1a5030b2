#version 330

// The course's outline.frag: outlines are opaque black.

out vec4 color;

void main() {
    color = vec4(0.0, 0.0, 0.0, 1.0);
}
