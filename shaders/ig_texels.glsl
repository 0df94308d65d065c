// Alg. 4 in texels mode (gpu/src/info_gain.cpp, docs/observation.md), shared by the compute
// pass (ig_texels.comp) and, where compute shaders are unavailable, a vertex pass over points
// with rasterisation discarded (ig_texels.vert), after the depth pre-pass of the view: one
// invocation per texel sample, of every ROI in view in one compute dispatch, of one ROI
// (u_first .. u_first + u_count - 1) per vertex pass.
// A texel counts when its centre is in the frustum and in range, its surface faces the camera
// at an incidence below the limit, and the depth buffer shows nothing in front of the texel's
// tangent plane along the ray of the pixel the centre falls in (by more than the tolerance).
// Marking and counting as in shaders/ig_roi.frag: state bit 31 blocked, bits 0..30 seen by
// evaluation slot k, one count per texel and evaluation, independent of execution order.
struct Sample {
  vec3 p_L;    // texel centre, link frame
  uint index;  // global texel index (the ROI's offset + j * W + i)
  vec3 n_L;    // unit normal, link frame
  uint pad;
};
layout(std430, binding = 0) buffer TexelState { uint state[]; };
layout(std430, binding = 1) buffer Counters { uint counter[]; };
layout(std430, binding = 2) readonly buffer Samples { Sample samples[]; };
uniform highp sampler2D u_depth;  // the pre-pass, window depth in [0, 1]
uniform mat4 u_model_view;        // link frame -> eye frame (looks down -Z)
uniform mat4 u_inv_proj;          // clip -> eye
uniform vec2 u_tan_half_fov;      // tan(fov_h / 2), tan(fov_v / 2)
uniform ivec2 u_size;             // depth buffer size
uniform float u_near_m;
uniform float u_far_m;
uniform float u_cos_max_incidence;
uniform vec2 u_occlusion;  // abs (m), rel (of the distance)
uniform uint u_first;
uniform uint u_count;
uniform uint u_bit;   // this evaluation's bit (1 << k, k < 31), or 0x80000000 for a commit
uniform uint u_slot;  // counter index of this evaluation
const uint kBlocked = 0x80000000u;

bool Visible(Sample s, mat4 model_view) {
  vec3 p = (model_view * vec4(s.p_L, 1.0)).xyz;
  vec3 n = normalize(mat3(model_view) * s.n_L);
  float dist = length(p);
  if (dist > u_far_m) return false;
  if (dot(n, -p) <= u_cos_max_incidence * dist) return false;
  float depth = -p.z;
  if (depth < u_near_m) return false;
  vec2 ndc = p.xy / (depth * u_tan_half_fov);
  if (abs(ndc.x) > 1.0 || abs(ndc.y) > 1.0) return false;
  ivec2 px = clamp(ivec2(floor((ndc * 0.5 + 0.5) * vec2(u_size))), ivec2(0), u_size - ivec2(1));
  float d = texelFetch(u_depth, px, 0).r;
  vec2 centre = (vec2(px) + 0.5) / vec2(u_size) * 2.0 - 1.0;
  vec4 q = u_inv_proj * vec4(centre, d * 2.0 - 1.0, 1.0);
  vec3 seen = q.xyz / q.w;  // what the pixel's ray hit first (eye frame)
  float tol = u_occlusion.x + u_occlusion.y * dist;
  float along = dot(n, seen);
  // The ray of the pixel meets the texel's plane at t * seen; hidden when seen is nearer.
  if (along < 0.0) {
    float t = dot(n, p) / along;
    return (t - 1.0) * length(seen) <= tol;
  }
  return length(p) <= length(seen) + tol;  // the ray runs away from the plane: plain depths
}


// Sample k of the samples buffer, in the link frame that model_view takes to the eye frame.
void TestAndMarkSample(uint k, mat4 model_view) {
  Sample s = samples[k];
  if ((state[s.index] & (kBlocked | u_bit)) != 0u) return;
  if (!Visible(s, model_view)) return;
  uint previous = atomicOr(state[s.index], u_bit);
  if ((previous & (kBlocked | u_bit)) == 0u) atomicAdd(counter[u_slot], 1u);
}

// Invocation i of one ROI's pass (u_first, u_count, u_model_view).
void TestAndMark(uint i) {
  if (i >= u_count) return;
  TestAndMarkSample(u_first + i, u_model_view);
}
