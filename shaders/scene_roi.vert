#version 320 es
// ROI surfaces for the camera view: positions + atlas uvs (location 2).
#include "common.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_NORMAL) in vec3 a_normal;
layout(location = ATTR_UV) in vec2 a_uv;
uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec2 v_uv;
void main() {
  v_uv = a_uv;
  gl_Position = u_view_proj * (u_model * vec4(a_position, 1.0));
}
