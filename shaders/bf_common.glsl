// Shared by the Bellman-Ford kernels (bf_*.frag/.geom/.comp): 8-connected grid relaxation in
// exact integer fixed point (gpu/include/articover/gpu/shortest_path.h).
//   dist >= 0 for reached cells, kBfUnreachable (INT32_MAX) otherwise; cost < 0 = impassable.
// Uniforms every user declares through this file:
uniform highp ivec2 u_size;     // grid width, height in cells
uniform highp int u_straight;   // step weight of the 4 straight neighbours
uniform highp int u_diagonal;   // step weight of the 4 diagonal neighbours

const highp int kBfUnreachable = 2147483647;

// The 8 neighbour offsets; index i < 8.
const highp ivec2 kBfOffsets[8] = ivec2[8](ivec2(-1, -1), ivec2(0, -1), ivec2(1, -1),
                                           ivec2(-1, 0), ivec2(1, 0),
                                           ivec2(-1, 1), ivec2(0, 1), ivec2(1, 1));

highp int BfStep(highp ivec2 offset) {
  return (offset.x != 0 && offset.y != 0) ? u_diagonal : u_straight;
}

bool BfInside(highp ivec2 p) {
  return all(greaterThanEqual(p, ivec2(0))) && all(lessThan(p, u_size));
}

// dist + weight, saturated at kBfUnreachable (the host checks that finite paths never get
// there, see cpu::ValidateSolveInput; the saturation only guards unreachable inputs).
highp int BfCandidate(highp int dist, highp int weight) {
  return (dist >= kBfUnreachable - weight) ? kBfUnreachable : dist + weight;
}
