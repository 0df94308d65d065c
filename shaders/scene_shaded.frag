#version 320 es
// Headlight Lambert shading of non-ROI geometry: the light sits at the camera, so a surface
// facing the camera is brightest. Two-sided (scene meshes are not always consistently wound).
#include "common.glsl"
in vec3 v_position_W;
in vec3 v_normal_W;
uniform vec3 u_color;       // material diffuse colour (linear 0..1)
uniform vec3 u_camera_W;    // camera position in the world
uniform float u_ambient;    // 0..1
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal_W);
  vec3 l = normalize(u_camera_W - v_position_W);
  float lambert = abs(dot(n, l));
  float shade = u_ambient + (1.0 - u_ambient) * lambert;
  o_color = vec4(u_color * shade, 1.0);
}
