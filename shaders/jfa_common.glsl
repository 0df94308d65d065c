// Jump flood helpers: a seed (obstacle cell) is stored in an R32I texel as x | (y << 16);
// kNoSeed (-1) marks "no obstacle found yet". Integer textures are never filtered: always read
// them with texelFetch (the original sampled encoded indices with linear filtering, which blends
// neighbouring codes at Voronoi edges).
const highp int kNoSeed = -1;

highp int PackCell(highp ivec2 c) { return c.x | (c.y << 16); }

highp ivec2 UnpackCell(highp int v) { return ivec2(v & 0xFFFF, (v >> 16) & 0xFFFF); }

// Squared distance in cells between the cell p and the seed code s (s != kNoSeed). At most
// 2 * 32767^2 < 2^31, so no overflow for any grid a texture can hold.
highp int SeedDistance2(highp ivec2 p, highp int s) {
  highp ivec2 d = UnpackCell(s) - p;
  return d.x * d.x + d.y * d.y;
}
