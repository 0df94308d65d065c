#version 320 es
// Alg. 5 cube-face pass of the non-ROI geometry (drawn with ig_depth.vert, chunk by chunk; colour
// writes on for the movable links' chunks only, SceneGpu::DrawVisualDepth): class 0 and, in the
// second channel, -(link + 2) for the link the geometry belongs to, so that a panorama knows
// which movable links it shows (Panorama::links_seen); static geometry keeps the clear value
// (class 0, -1).
#include "common.glsl"
uniform int u_link;  // World::links index of the drawn chunk (SceneGpu::DrawVisualDepth)
layout(location = 0) out ivec2 o_class_cell;
void main() { o_class_cell = ivec2(0, -(u_link + 2)); }
