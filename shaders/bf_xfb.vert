#version 320 es
// Alg. 2 frontier: one point per queued cell (its index y * width + x) from the transform-
// feedback buffer of the previous pass; BF_ALL_CELLS instead enumerates every cell by
// gl_VertexID (the overflow-recovery pass).
precision highp float;
precision highp int;
#ifndef BF_ALL_CELLS
layout(location = 0) in highp int a_cell;
#endif
flat out highp int v_cell;

void main() {
#ifdef BF_ALL_CELLS
  v_cell = gl_VertexID;
#else
  v_cell = a_cell;
#endif
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
  gl_PointSize = 1.0;
}
