#version 320 es
// Alg. 5 cube-face pass of the non-ROI geometry (drawn with ig_depth.vert in runs of chunks; colour
// writes on for the movable links' chunks only, SceneGpu::DrawVisualDepth): class 0 and value
// -(link + 2) (PackPanoramaPixel) for the link the geometry belongs to, so that a panorama knows
// which movable links it shows (Panorama::links_seen); static geometry keeps the clear value
// (class 0, -1).
#include "common.glsl"
flat in highp int v_link;  // World::links index of the fragment's chunk (ig_depth.vert)
layout(location = 0) out highp int o_pixel;
void main() { o_pixel = PackPanoramaPixel(0, -(v_link + 2)); }
