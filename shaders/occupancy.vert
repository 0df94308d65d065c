#version 320 es
// Occupancy by rendering (Alg. 1 line 2): link-frame positions -> grid NDC. u_M_NL maps the
// link frame straight to NDC (built on the CPU in double: NDC <- grid <- world <- link), with
// z_ndc = -1 at the bottom of the robot's height band and +1 at its top, so the orthographic
// near/far clipping keeps exactly the part of each triangle inside the band.
precision highp float;

layout(location = 0) in highp vec3 a_p_L;
uniform highp mat4 u_M_NL;

void main() { gl_Position = u_M_NL * vec4(a_p_L, 1.0); }
