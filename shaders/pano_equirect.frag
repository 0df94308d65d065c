#version 320 es
// Alg. 5 lines 6-7: cube map -> equirectangular (convention in articover/gpu/panorama.h).
// Drawn with fullscreen.vert into a W x H R32I target; window row y is panorama row y from the
// TOP (so that a plain glReadPixels gives row 0 = top first). Integer cube map, nearest only.
#include "common.glsl"
precision highp isamplerCube;
uniform isamplerCube u_cube;
uniform ivec2 u_size;  // W, H
layout(location = 0) out highp int o_pixel;  // packed (PackPanoramaPixel)
const float kPi = 3.14159265358979323846;
void main() {
  vec2 p = gl_FragCoord.xy;  // pixel centre (c + 0.5, r + 0.5)
  float lon = kPi - 2.0 * kPi * p.x / float(u_size.x);
  float lat = 0.5 * kPi - kPi * p.y / float(u_size.y);
  vec3 d = vec3(cos(lat) * cos(lon), cos(lat) * sin(lon), sin(lat));
  o_pixel = texture(u_cube, d).r;
}
