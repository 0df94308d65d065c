#version 320 es
// Alg. 4 depth pre-pass of the non-ROI geometry (obstacles, floor, visual-only): positions only.
#include "common.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
uniform mat4 u_model;      // X_WL
uniform mat4 u_view_proj;  // projection * view of the information-gain camera
void main() { gl_Position = u_view_proj * (u_model * vec4(a_position, 1.0)); }
