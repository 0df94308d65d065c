// Shared declarations for articover shaders. Include with `#include "common.glsl"` after the
// #version line and any #extension lines (gl::Program resolves it from the embedded table).
// Default precisions: ESSL requires one for float in fragment shaders and for every opaque type
// used; highp everywhere keeps llvmpipe and embedded GPUs in agreement.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp usampler2D;
precision highp isampler2D;
precision highp image2D;
precision highp uimage2D;
precision highp iimage2D;

// Vertex attribute locations of SceneGpu::DrawGeometry / DrawRois (gpu/src/scene_gpu.h).
#define ATTR_POSITION 0
#define ATTR_NORMAL 1
#define ATTR_UV 2
// SceneGpu::DrawVisualDepth: the World::links index of the vertex (integer attribute).
#define ATTR_LINK 3

// A panorama pixel (Alg. 5, gpu/src/panorama.cpp): class c in [0, 3] and value v in
// [-2^29, 2^29) packed into one R32I texel as v * 4 + c (c = p & 3, v = p >> 2, sign-extended).
// One int instead of an RG32I pair halves the bytes the faces clear, write and read back.
highp int PackPanoramaPixel(highp int c, highp int v) { return v * 4 + c; }
