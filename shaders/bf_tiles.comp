#version 320 es
// Bellman-Ford beyond the hop-depth floor (GLES 3.1 compute). One work group owns a
// BF_TILE x BF_TILE tile: it loads the tile and a 1-cell halo of distances from u_src into
// shared memory, relaxes the tile to convergence against that (fixed) halo -- Jacobi steps
// separated by barriers, at most BF_TILE^2 + 1 of them -- and writes the tile to u_dst
// (ping-pong: no work group reads what another one writes in the same dispatch).
// A tile is relaxed in pass k only if it or one of its 8 neighbour tiles changed in pass k - 1
// (tile_stamp == u_pass - 1); otherwise it is copied. Changed tiles set their stamp to u_pass
// and are counted in changed_tiles (read back by the host a few passes late). No changed tile
// in a pass = every tile is relaxed against its current halo = the exact fixpoint.
precision highp float;
precision highp int;
#include "bf_common.glsl"

#ifndef BF_TILE
#define BF_TILE 16
#endif
#ifndef BF_THREADS_Y
#define BF_THREADS_Y BF_TILE
#endif
#define BF_THREADS (BF_TILE * BF_THREADS_Y)
#define BF_HALO (BF_TILE + 2)
#define BF_CELLS_PER_THREAD ((BF_TILE * BF_TILE) / BF_THREADS)

layout(local_size_x = BF_TILE, local_size_y = BF_THREADS_Y, local_size_z = 1) in;

layout(r32i, binding = 0) readonly uniform highp iimage2D u_src;
layout(r32i, binding = 1) writeonly uniform highp iimage2D u_dst;
uniform highp isampler2D u_cost;
uniform highp int u_pass;       // >= 1
uniform highp ivec2 u_tiles;    // tiles in x and y

layout(std430, binding = 0) buffer TileStamps { highp int tile_stamp[]; };
layout(std430, binding = 1) buffer Changed { highp uint changed_tiles; };

shared highp int s_dist[BF_HALO * BF_HALO];
shared highp int s_cost[BF_TILE * BF_TILE];
shared highp int s_flag[2];
shared highp int s_active;

int HaloIndex(int x, int y) { return (y + 1) * BF_HALO + (x + 1); }

void main() {
  int lid = int(gl_LocalInvocationIndex);
  ivec2 tile = ivec2(gl_WorkGroupID.xy);
  ivec2 origin = tile * BF_TILE;

  if (lid == 0) {
    int any_active = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        ivec2 t = tile + ivec2(dx, dy);
        if (all(greaterThanEqual(t, ivec2(0))) && all(lessThan(t, u_tiles)) &&
            tile_stamp[t.y * u_tiles.x + t.x] == u_pass - 1) {
          any_active = 1;
        }
      }
    }
    s_active = any_active;
    s_flag[0] = 0;
    s_flag[1] = 0;
  }
  barrier();

  if (s_active == 0) {
    // Nothing around this tile changed: carry it over unchanged.
    for (int i = lid; i < BF_TILE * BF_TILE; i += BF_THREADS) {
      ivec2 g = origin + ivec2(i % BF_TILE, i / BF_TILE);
      if (BfInside(g)) imageStore(u_dst, g, imageLoad(u_src, g));
    }
  } else {
    for (int i = lid; i < BF_HALO * BF_HALO; i += BF_THREADS) {
      ivec2 g = origin + ivec2(i % BF_HALO, i / BF_HALO) - ivec2(1);
      s_dist[i] = BfInside(g) ? imageLoad(u_src, g).r : kBfUnreachable;
    }
    for (int i = lid; i < BF_TILE * BF_TILE; i += BF_THREADS) {
      ivec2 g = origin + ivec2(i % BF_TILE, i / BF_TILE);
      s_cost[i] = BfInside(g) ? texelFetch(u_cost, g, 0).r : -1;
    }
    barrier();

    bool tile_changed = false;
    int best[BF_CELLS_PER_THREAD];
    for (int it = 0; it <= BF_TILE * BF_TILE; ++it) {
      int cur = it & 1;
      // Read phase: candidates from the neighbours' current shared values.
      for (int j = 0; j < BF_CELLS_PER_THREAD; ++j) {
        int i = lid + j * BF_THREADS;
        int x = i % BF_TILE, y = i / BF_TILE;
        int h = HaloIndex(x, y);
        int d = s_dist[h];
        int c = s_cost[i];
        if (c >= 0) {
          for (int k = 0; k < 8; ++k) {
            ivec2 o = kBfOffsets[k];
            d = min(d, BfCandidate(s_dist[h + o.y * BF_HALO + o.x], BfStep(o) + c));
          }
        }
        best[j] = d;
      }
      barrier();
      // Write phase. s_flag[cur ^ 1] is idle now (last read before the barrier above).
      if (lid == 0) s_flag[cur ^ 1] = 0;
      for (int j = 0; j < BF_CELLS_PER_THREAD; ++j) {
        int i = lid + j * BF_THREADS;
        int h = HaloIndex(i % BF_TILE, i / BF_TILE);
        if (best[j] < s_dist[h]) {
          s_dist[h] = best[j];
          atomicOr(s_flag[cur], 1);
        }
      }
      barrier();
      if (s_flag[cur] == 0) break;  // dynamically uniform: every invocation reads it here
      tile_changed = true;
    }

    for (int i = lid; i < BF_TILE * BF_TILE; i += BF_THREADS) {
      ivec2 g = origin + ivec2(i % BF_TILE, i / BF_TILE);
      if (BfInside(g)) imageStore(u_dst, g, ivec4(s_dist[HaloIndex(i % BF_TILE, i / BF_TILE)]));
    }
    if (lid == 0 && tile_changed) {
      tile_stamp[tile.y * u_tiles.x + tile.x] = u_pass;
      atomicAdd(changed_tiles, 1u);
    }
  }
}
