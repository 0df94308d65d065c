#version 320 es
// ROI texels of the camera view: red = unobserved, green = observed, from the per-ROI
// "observed" texture (R8UI, 1 = observed) and the texel mask (R8UI, 1 = ROI texel). Texels
// outside the mask (atlas gaps) are drawn dark red so gaps stay visible but distinct.
#include "common.glsl"
in vec2 v_uv;
uniform usampler2D u_observed;
uniform usampler2D u_mask;
out vec4 o_color;
void main() {
  ivec2 size = textureSize(u_observed, 0);
  ivec2 t = clamp(ivec2(floor(v_uv * vec2(size))), ivec2(0), size - ivec2(1));
  uint observed = texelFetch(u_observed, t, 0).r;
  uint mask = texelFetch(u_mask, t, 0).r;
  vec3 red = vec3(1.0, 0.0, 0.0);
  vec3 green = vec3(0.0, 1.0, 0.0);
  vec3 gap = vec3(0.35, 0.0, 0.0);
  o_color = vec4(mask == 0u ? gap : (observed != 0u ? green : red), 1.0);
}
