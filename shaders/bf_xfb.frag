#version 320 es
// Never runs (the Alg. 2 passes discard rasterization); ES programs need a fragment stage.
precision mediump float;
void main() {}
