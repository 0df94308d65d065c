#version 320 es
// Alg. 5 cube-face pass: ROI surfaces and reachable quads (obstacles use ig_depth.vert).
// u_view_proj is the face's clip matrix (gpu/src/panorama.cpp: rows from the cube-map face
// selection table applied to p_W - centre).
#include "common.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_UV) in vec2 a_uv;
uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec2 v_uv;
out vec3 v_position_W;
void main() {
  vec4 p_W = u_model * vec4(a_position, 1.0);
  v_uv = a_uv;
  v_position_W = p_W.xyz;
  gl_Position = u_view_proj * p_W;
}
