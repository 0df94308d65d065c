#version 320 es
// A full-screen triangle from gl_VertexID alone: draw 3 vertices with an empty vertex array.
// Fragment shaders then address their cell with ivec2(gl_FragCoord.xy) (viewport = grid size).
void main() {
  vec2 p = vec2(float((gl_VertexID & 1) << 2), float((gl_VertexID & 2) << 1)) - 1.0;
  gl_Position = vec4(p, 0.0, 1.0);
}
