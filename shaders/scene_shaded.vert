#version 320 es
// Scene geometry for the camera view: link-frame positions/normals -> clip space.
// Layout fixed by SceneGpu (gpu/src/scene_gpu.h): location 0 position, 1 normal;
// u_model = X_WL (link -> world), u_view_proj = projection * view.
#include "common.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_NORMAL) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec3 v_position_W;
out vec3 v_normal_W;
void main() {
  vec4 p_W = u_model * vec4(a_position, 1.0);
  v_position_W = p_W.xyz;
  v_normal_W = mat3(u_model) * a_normal;  // u_model is rigid: its rotation maps normals
  gl_Position = u_view_proj * p_W;
}
