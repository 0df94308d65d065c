#version 320 es
// Occupancy by rendering: every fragment of an obstacle is an occupied cell.
precision mediump float;
layout(location = 0) out mediump vec4 o_occupied;
void main() { o_occupied = vec4(1.0); }
