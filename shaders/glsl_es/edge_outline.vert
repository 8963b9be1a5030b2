#version 300 es

// artrender's solution of Spring 2022's outline vertex shader: the Card & Mitchell edge mesh.
// An edge is on the silhouette when its two faces lie on either side of the eye; its outer
// vertices then move by thickness along the normal, in object space, before any transform.
//! A template, in Spring 2022's names, and without these lines.

precision mediump float;

uniform mat4 modelViewMatrix;
uniform mat4 projectionMatrix;
uniform mat4 normalMatrix;
uniform float thickness;

in vec3 position;
in vec3 normal;
in vec3 leftNormal;
in vec3 rightNormal;

void main()
{
    // The eye is at the origin of eye space: e runs from the vertex to it.
    vec3 e = -(modelViewMatrix * vec4(position, 1)).xyz;
    vec3 left = (normalMatrix * vec4(leftNormal, 0)).xyz;
    vec3 right = (normalMatrix * vec4(rightNormal, 0)).xyz;
    bool silhouette = (dot(left, e) > 0.0) != (dot(right, e) > 0.0);

    vec3 p = position;
    if (silhouette)
        p += thickness * normal;
    gl_Position = projectionMatrix * modelViewMatrix * vec4(p, 1);
}
