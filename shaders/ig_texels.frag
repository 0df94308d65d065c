#version 320 es
// The vertex pass of Alg. 4's texels mode draws with rasterisation discarded; this stage only
// completes the program.
#include "common.glsl"
void main() {}
