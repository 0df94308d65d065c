#version 320 es
// Conservative pass of the occupancy render: clips each triangle to the height band
// (-1 <= z_ndc <= 1, the same slab the fill pass's near/far clipping keeps) and draws the
// outline of the clipped polygon as a closed line strip, so that geometry thinner than a cell
// (down to zero-thickness vertical walls, whose triangles have no projected area) still marks
// the cells its outline crosses under the GL line rule (diamond exit).
precision highp float;

layout(triangles) in;
layout(line_strip, max_vertices = 6) out;

void main() {
  highp vec3 a[5];
  highp vec3 b[5];
  highp int na = 0;
  // z >= -1
  for (highp int i = 0; i < 3; ++i) {
    highp vec3 p = gl_in[i].gl_Position.xyz;
    highp vec3 q = gl_in[(i + 1) % 3].gl_Position.xyz;
    highp float dp = p.z + 1.0;
    highp float dq = q.z + 1.0;
    if (dp >= 0.0) a[na++] = p;
    if ((dp >= 0.0) != (dq >= 0.0)) a[na++] = mix(p, q, dp / (dp - dq));
  }
  if (na < 3) return;
  // z <= 1
  highp int nb = 0;
  for (highp int i = 0; i < na; ++i) {
    highp vec3 p = a[i];
    highp vec3 q = a[(i + 1) % na];
    highp float dp = 1.0 - p.z;
    highp float dq = 1.0 - q.z;
    if (dp >= 0.0 && nb < 5) b[nb++] = p;
    if ((dp >= 0.0) != (dq >= 0.0) && nb < 5) b[nb++] = mix(p, q, dp / (dp - dq));
  }
  if (nb < 3) return;
  for (highp int i = 0; i <= nb; ++i) {
    gl_Position = vec4(b[i % nb].xy, 0.0, 1.0);
    EmitVertex();
  }
  EndPrimitive();
}
