#version 320 es
// Alg. 4 depth pre-pass: depth only (no colour attachment).
#include "common.glsl"
void main() {}
