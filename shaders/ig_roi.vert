#version 320 es
// Alg. 4 ROI surfaces. The same program draws them in the depth pre-pass (u_count = 0) and in
// the marking/counting pass (u_count = 1); gl_Position is invariant so that both passes produce
// bit-identical depths and the LEQUAL test of the second pass keeps exactly the front-most ROI
// fragments.
#include "common.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_UV) in vec2 a_uv;
uniform mat4 u_model;      // X_WL of the ROI's link
uniform mat4 u_view_proj;  // projection * view
out vec2 v_uv;             // atlas coordinates
out vec3 v_position_W;
invariant gl_Position;
void main() {
  vec4 p_W = u_model * vec4(a_position, 1.0);
  v_uv = a_uv;
  v_position_W = p_W.xyz;
  gl_Position = u_view_proj * p_W;
}
