#version 320 es
// Alg. 5 cube-face pass: class (and ROI texel or reachable grid cell) per fragment into an R32I
// target, packed by PackPanoramaPixel (shaders/common.glsl).
//  u_kind 1: ROI surface: class 2 if its texel is observed, else 1, and the texel's global
//            index (u_offset + row * width + column: ROIs in World order, each row-major);
//            back faces: class 0 and -(u_link + 2), as shaders/pano_obstacle.frag.
//  u_kind 3: reachable surface: class 3 and the index of the grid cell under the fragment
//            (-1 outside the grid).
#include "common.glsl"
in vec2 v_uv;
in vec3 v_position_W;
uniform int u_kind;
uniform usampler2D u_observed;  // bound by SceneGpu::DrawRois (unit 0)
uniform vec2 u_grid_origin_m;
uniform float u_grid_resolution_m;
uniform ivec2 u_grid_size;
uniform int u_offset;  // global index of this ROI's texel (0, 0)
uniform int u_link;    // World::links index of the ROI's link (SceneGpu::DrawRois)
layout(location = 0) out highp int o_pixel;
void main() {
  if (u_kind == 1) {
    if (!gl_FrontFacing) {
      o_pixel = PackPanoramaPixel(0, -(u_link + 2));
      return;
    }
    ivec2 size = textureSize(u_observed, 0);
    ivec2 t = clamp(ivec2(floor(v_uv * vec2(size))), ivec2(0), size - ivec2(1));
    o_pixel = PackPanoramaPixel(texelFetch(u_observed, t, 0).r != 0u ? 2 : 1,
                                u_offset + t.y * size.x + t.x);
  } else {
    ivec2 c = ivec2(floor((v_position_W.xy - u_grid_origin_m) / u_grid_resolution_m));
    bool inside = all(greaterThanEqual(c, ivec2(0))) && all(lessThan(c, u_grid_size));
    o_pixel = PackPanoramaPixel(3, inside ? c.y * u_grid_size.x + c.x : -1);
  }
}
