#version 320 es
// Orientation scorer id cube (gpu/src/orientation_scorer.cpp): per ROI fragment the global id
// of its texel, or 0xFFFFFFFF ("none") for a back face, a fragment beyond the sensing range
// (Euclidean distance from the cube centre), a texel outside the ROI mask or already observed.
// Drawn after a depth pass of all other geometry, both sides, depth test LESS with the ROI
// polygon offset, so the front-most surface decides; the integer target is never blended.
// Vertex stage: pano_scene.vert (v_uv = atlas coordinates, v_position_W).
#include "common.glsl"
in vec2 v_uv;
in vec3 v_position_W;
uniform usampler2D u_observed;  // bound by SceneGpu::DrawRois (unit 0)
uniform usampler2D u_mask;      // unit 1
uniform uint u_offset;          // global id of this ROI's texel (0, 0)
uniform vec3 u_center_W;        // cube centre (the camera position)
uniform float u_far_m;          // sensing range
layout(location = 0) out uint o_id;
const uint kNone = 0xFFFFFFFFu;
void main() {
  if (!gl_FrontFacing || distance(v_position_W, u_center_W) > u_far_m) {
    o_id = kNone;
    return;
  }
  ivec2 size = textureSize(u_mask, 0);
  ivec2 t = clamp(ivec2(floor(v_uv * vec2(size))), ivec2(0), size - ivec2(1));
  if (texelFetch(u_mask, t, 0).r == 0u || texelFetch(u_observed, t, 0).r != 0u) {
    o_id = kNone;
    return;
  }
  o_id = u_offset + uint(t.y * size.x + t.x);
}
