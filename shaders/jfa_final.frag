#version 320 es
// JFA final pass (Alg. 1 line 14): the seed code -> Euclidean distance in metres between cell
// centres and the nearest obstacle's cell index (y * width + x). No seed: +inf and -1.
// Radius-bounded variant: seeds farther than u_keep_d2 (squared cells; < 0 = unbounded) are
// dropped the same way, since the bounded flood does not guarantee them.
precision highp float;
precision highp int;
#include "jfa_common.glsl"

uniform highp isampler2D u_seeds;
uniform highp float u_resolution_m;
uniform highp int u_keep_d2;
layout(location = 0) out highp float o_distance_m;
layout(location = 1) out highp int o_nearest;

void main() {
  highp ivec2 p = ivec2(gl_FragCoord.xy);
  highp int width = textureSize(u_seeds, 0).x;
  highp int s = texelFetch(u_seeds, p, 0).r;
  highp int d2 = s == kNoSeed ? 0 : SeedDistance2(p, s);
  if (s == kNoSeed || (u_keep_d2 >= 0 && d2 > u_keep_d2)) {
    o_distance_m = uintBitsToFloat(0x7F800000u);  // +inf
    o_nearest = -1;
  } else {
    highp ivec2 c = UnpackCell(s);
    o_distance_m = sqrt(float(d2)) * u_resolution_m;
    o_nearest = c.y * width + c.x;
  }
}
