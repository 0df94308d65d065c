#version 320 es
// Depth (and link) of the visual geometry, drawn by SceneGpu::DrawVisualDepth in runs of depth
// chunks (Alg. 4 pre-pass, Alg. 5 cube faces, the orientation scorer's id cubes): each vertex
// takes its link's pose X_WL from u_link_poses (4 RGBA32F texels per link: the columns of the
// matrix, exactly the floats a u_model uniform would hold), so consecutive chunks of different
// links need no uniform change between them and go out in one draw call.
#include "common.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_LINK) in highp int a_link;
uniform highp sampler2D u_link_poses;  // bound by SceneGpu::DrawVisualDepth
uniform mat4 u_view_proj;               // projection * view of the camera or cube face
flat out highp int v_link;              // World::links index (shaders/pano_obstacle.frag)
void main() {
  mat4 model = mat4(texelFetch(u_link_poses, ivec2(0, a_link), 0),
                    texelFetch(u_link_poses, ivec2(1, a_link), 0),
                    texelFetch(u_link_poses, ivec2(2, a_link), 0),
                    texelFetch(u_link_poses, ivec2(3, a_link), 0));
  v_link = a_link;
  gl_Position = u_view_proj * (model * vec4(a_position, 1.0));
}
