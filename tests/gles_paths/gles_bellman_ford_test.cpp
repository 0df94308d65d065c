// gles-bf-flags / gles-bf-xfb / gles-bf-tiles against cpu-dijkstra: exact equality of every
// cell's fixed-point distance on mazes, rooms with doors, open fields, unreachable pockets,
// sources at the border and in a corner, non-power-of-two sizes and a random field.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "cpu/cpu_backends.h"
#include "gles_bellman_ford.h"

namespace articover::gpu {
namespace {

GlContext* Ctx() {
  static std::unique_ptr<GlContext> ctx = GlContext::Create();  // throws -> the test fails
  ctx->MakeCurrent();
  return ctx.get();
}

Grid<uint8_t> Nav2(int w, int h, uint8_t fill = 0) {
  GridGeometry g;
  g.width = w;
  g.height = h;
  g.resolution_m = 0.05;
  g.origin_m = {-1.0, 0.5};
  return Grid<uint8_t>(g, fill);
}

void Box(Grid<uint8_t>& m, int x0, int y0, int x1, int y1, uint8_t v) {  // inclusive
  for (int y = std::max(0, y0); y <= std::min(m.height() - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(m.width() - 1, x1); ++x) m.at(x, y) = v;
}

// Random soft costs (0..252) on every free cell: makes ties rare and paths non-straight.
void SoftCosts(Grid<uint8_t>& m, uint32_t seed, int max_cost = 252) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(0, max_cost);
  for (auto& v : m.data)
    if (v < kInscribedCost) v = static_cast<uint8_t>(c(rng));
}

// Perfect maze (DFS) on odd coordinates; walls are lethal. Corridors 1 cell wide: the hop depth
// is close to the number of free cells, the worst case for Bellman-Ford.
Grid<uint8_t> Maze(int w, int h, uint32_t seed) {
  Grid<uint8_t> m = Nav2(w, h, kLethalCost);
  std::mt19937 rng(seed);
  const int cw = (w - 1) / 2, ch = (h - 1) / 2;
  std::vector<char> seen(static_cast<size_t>(cw) * ch, 0);
  std::vector<std::pair<int, int>> stack{{0, 0}};
  seen[0] = 1;
  m.at(1, 1) = 0;
  while (!stack.empty()) {
    auto [cx, cy] = stack.back();
    std::vector<std::pair<int, int>> next;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (auto& o : d) {
      const int nx = cx + o[0], ny = cy + o[1];
      if (nx >= 0 && ny >= 0 && nx < cw && ny < ch && !seen[ny * cw + nx]) next.push_back({nx, ny});
    }
    if (next.empty()) {
      stack.pop_back();
      continue;
    }
    auto [nx, ny] = next[std::uniform_int_distribution<size_t>(0, next.size() - 1)(rng)];
    seen[ny * cw + nx] = 1;
    m.at(2 * nx + 1, 2 * ny + 1) = 0;
    m.at(cx + nx + 1, cy + ny + 1) = 0;  // the wall between
    stack.push_back({nx, ny});
  }
  return m;
}

// Rooms of `room` cells separated by 1-cell walls, one door (2 cells) per wall segment.
Grid<uint8_t> Rooms(int w, int h, int room, uint32_t seed) {
  Grid<uint8_t> m = Nav2(w, h, 0);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> door(1, room - 3);
  for (int x = room; x < w; x += room + 1) Box(m, x, 0, x, h - 1, kLethalCost);
  for (int y = room; y < h; y += room + 1) Box(m, 0, y, w - 1, y, kLethalCost);
  for (int x = room; x < w; x += room + 1)
    for (int y0 = 0; y0 < h; y0 += room + 1) {
      const int y = y0 + door(rng);
      Box(m, x, y, x, y + 1, 0);
    }
  for (int y = room; y < h; y += room + 1)
    for (int x0 = 0; x0 < w; x0 += room + 1) {
      const int x = x0 + door(rng);
      Box(m, x, y, x + 1, y, 0);
    }
  SoftCosts(m, seed + 1, 40);
  return m;
}

Grid<uint8_t> RandomField(int w, int h, double lethal, uint32_t seed) {
  Grid<uint8_t> m = Nav2(w, h, 0);
  std::mt19937 rng(seed);
  std::bernoulli_distribution wall(lethal);
  std::uniform_int_distribution<int> c(0, 254);
  for (auto& v : m.data) v = wall(rng) ? kLethalCost : static_cast<uint8_t>(c(rng));
  return m;
}

int FirstFree(const EdgeWeights& w) {
  for (size_t i = 0; i < w.cell_cost.size(); ++i)
    if (w.cell_cost[i] >= 0) return static_cast<int>(i);
  return -1;
}

std::unique_ptr<GlesBellmanFord> Make(GlesBfVariant v, GlesBfOptions o = {}) {
  return std::make_unique<GlesBellmanFord>(Ctx(), v, o);
}

struct Variant {
  const char* name;
  GlesBfVariant variant;
  GlesBfOptions options;
};

void PrintTo(const Variant& v, std::ostream* os) { *os << v.name; }

class GlesBellmanFordTest : public ::testing::TestWithParam<Variant> {
 protected:
  // Solves on the GPU and with Dijkstra; exact equality of every cell.
  GlesBfStats Expect(const Grid<uint8_t>& nav2, int source, const char* what) {
    const EdgeWeights w = MakeEdgeWeights(nav2, 2.0);
    const PathField want = cpu::DijkstraSolver().Solve(w, source);
    auto solver = Make(GetParam().variant, GetParam().options);
    const PathField got = solver->Solve(w, source);
    EXPECT_EQ(got.dist.geometry, nav2.geometry) << what;
    EXPECT_EQ(got.source, source) << what;
    EXPECT_GT(got.iterations, 0) << what;
    int64_t wrong = 0, reached = 0;
    int first = -1;
    for (size_t i = 0; i < want.dist.data.size(); ++i) {
      reached += want.dist.data[i] != kUnreachable;
      if (got.dist.data[i] != want.dist.data[i]) {
        if (first < 0) first = static_cast<int>(i);
        ++wrong;
      }
    }
    EXPECT_EQ(wrong, 0) << what << " (" << nav2.width() << " x " << nav2.height()
                        << "): first wrong cell " << first << " got "
                        << (first >= 0 ? got.dist.data[first] : 0) << " want "
                        << (first >= 0 ? want.dist.data[first] : 0);
    EXPECT_GT(reached, 0) << what;
    const GlesBfStats s = solver->last_stats();
    EXPECT_EQ(s.passes, got.iterations);
    EXPECT_GE(s.passes, s.fixpoint_pass);
    if (GetParam().variant == GlesBfVariant::kFlags) {
      // Jacobi passes: every distance is final after the hop depth, the next pass changes
      // nothing (the pass count of the Bellman-Ford floor in the bench).
      EXPECT_EQ(s.fixpoint_pass, HopDepth(want, w) + 1) << what;
    }
    return s;
  }
};

TEST_P(GlesBellmanFordTest, Maze) {
  Grid<uint8_t> m = Maze(41, 33, 7);
  Expect(m, m.geometry.Index(1, 1), "maze");
}

TEST_P(GlesBellmanFordTest, RoomsWithDoors) {
  Grid<uint8_t> m = Rooms(64, 64, 14, 3);
  Expect(m, m.geometry.Index(5, 5), "rooms");
}

TEST_P(GlesBellmanFordTest, OpenField) {
  Grid<uint8_t> m = Nav2(64, 64, 0);
  Expect(m, m.geometry.Index(20, 31), "open field, uniform cost");
  SoftCosts(m, 11);
  Expect(m, m.geometry.Index(20, 31), "open field, random costs");
}

TEST_P(GlesBellmanFordTest, UnreachablePockets) {
  Grid<uint8_t> m = Nav2(48, 40, 0);
  SoftCosts(m, 5, 100);
  Box(m, 10, 10, 20, 20, kLethalCost);  // a closed ring with a free inside
  Box(m, 11, 11, 19, 19, 0);
  Box(m, 30, 5, 40, 15, kInscribedCost);  // a solid inscribed block
  Box(m, 44, 0, 44, 39, kLethalCost);     // a wall cutting off the right edge
  const EdgeWeights w = MakeEdgeWeights(m, 2.0);
  const GlesBfStats s = Expect(m, m.geometry.Index(2, 30), "pockets");
  (void)s;
  const PathField f =
      Make(GetParam().variant, GetParam().options)->Solve(w, m.geometry.Index(2, 30));
  EXPECT_EQ(f.dist.at(15, 15), kUnreachable);  // inside the ring
  EXPECT_EQ(f.dist.at(46, 20), kUnreachable);  // behind the wall
  EXPECT_EQ(f.dist.at(35, 10), kUnreachable);  // impassable itself
  EXPECT_EQ(f.dist.at(2, 30), 0);
}

TEST_P(GlesBellmanFordTest, SourceAtBorderAndCorner) {
  Grid<uint8_t> m = RandomField(37, 29, 0.15, 9);
  for (auto [x, y] : {std::pair{0, 0}, {36, 28}, {0, 28}, {36, 0}, {18, 0}, {0, 14}, {36, 14}}) {
    m.at(x, y) = 0;
    Expect(m, m.geometry.Index(x, y), "border/corner source");
  }
}

TEST_P(GlesBellmanFordTest, NonPowerOfTwo) {
  Grid<uint8_t> m = RandomField(61, 47, 0.2, 21);
  m.at(30, 23) = 0;
  Expect(m, m.geometry.Index(30, 23), "61 x 47");
  Grid<uint8_t> thin = RandomField(1, 37, 0.0, 2);
  Expect(thin, 0, "1 x 37");
  Grid<uint8_t> one = Nav2(1, 1, 0);
  Expect(one, 0, "1 x 1");
}

TEST_P(GlesBellmanFordTest, RandomField128) {
  Grid<uint8_t> m = RandomField(128, 128, 0.25, 1234);
  m.at(64, 64) = 0;
  Expect(m, m.geometry.Index(64, 64), "128^2 random field");
}

TEST_P(GlesBellmanFordTest, RepeatedSolvesAndSizes) {
  // Resources are cached per grid size: solving again, on another size and back must not leak
  // state (stamps, ping-pong parity, frontier buffers) from one Solve into the next.
  auto solver = Make(GetParam().variant, GetParam().options);
  cpu::DijkstraSolver dijkstra;
  for (auto [w, h, seed] : {std::tuple{40, 30, 1}, {40, 30, 2}, {23, 51, 3}, {40, 30, 4}}) {
    Grid<uint8_t> m = RandomField(w, h, 0.2, seed);
    const EdgeWeights ew = MakeEdgeWeights(m, 1.0);
    const int src = FirstFree(ew);
    EXPECT_EQ(solver->Solve(ew, src).dist.data, dijkstra.Solve(ew, src).dist.data)
        << w << " x " << h << " seed " << seed;
  }
}

TEST_P(GlesBellmanFordTest, BadSourceIsInputError) {
  Grid<uint8_t> m = Nav2(16, 16, 0);
  m.at(3, 3) = kLethalCost;
  m.at(4, 4) = kInscribedCost;
  const EdgeWeights w = MakeEdgeWeights(m, 1.0);
  auto solver = Make(GetParam().variant, GetParam().options);
  EXPECT_THROW(solver->Solve(w, -1), InputError);
  EXPECT_THROW(solver->Solve(w, 16 * 16), InputError);
  EXPECT_THROW(solver->Solve(w, m.geometry.Index(3, 3)), InputError);
  EXPECT_THROW(solver->Solve(w, m.geometry.Index(4, 4)), InputError);
  // Still usable afterwards.
  EXPECT_EQ(solver->Solve(w, 0).dist.at(0, 0), 0);
}

GlesBfOptions Delay(int d) {
  GlesBfOptions o;
  o.readback_delay = d;
  return o;
}
GlesBfOptions SsboCounter() {
  GlesBfOptions o;
  o.flags_ssbo_counter = true;
  return o;
}
GlesBfOptions TinyXfb() {
  GlesBfOptions o;
  o.xfb_initial_capacity = 3;
  return o;
}
GlesBfOptions Tile(int t) {
  GlesBfOptions o;
  o.tile = t;
  return o;
}

INSTANTIATE_TEST_SUITE_P(
    Variants, GlesBellmanFordTest,
    ::testing::Values(Variant{"flags", GlesBfVariant::kFlags, {}},
                      Variant{"flags_sync", GlesBfVariant::kFlags, Delay(0)},
                      Variant{"flags_ssbo_counter", GlesBfVariant::kFlags, SsboCounter()},
                      Variant{"xfb", GlesBfVariant::kXfb, {}},
                      Variant{"xfb_tiny_buffer", GlesBfVariant::kXfb, TinyXfb()},
                      Variant{"tiles", GlesBfVariant::kTiles, {}},
                      Variant{"tiles8_sync", GlesBfVariant::kTiles,
                              [] {
                                GlesBfOptions o = Tile(8);
                                o.readback_delay = 0;
                                return o;
                              }()}),
    [](const ::testing::TestParamInfo<Variant>& i) { return std::string(i.param.name); });

// The frontier of an open field outgrows a 3-cell buffer at once; the overflowed passes must be
// recovered (not dropped), and the buffer must grow.
TEST(GlesBfXfb, FrontierOverflowIsRecoveredNotDropped) {
  Grid<uint8_t> m = Nav2(96, 80, 0);
  const EdgeWeights w = MakeEdgeWeights(m, 1.0);
  const int src = m.geometry.Index(48, 40);
  GlesBfOptions o;
  o.xfb_initial_capacity = 3;
  GlesBellmanFord xfb(Ctx(), GlesBfVariant::kXfb, o);
  const PathField got = xfb.Solve(w, src);
  EXPECT_EQ(got.dist.data, cpu::DijkstraSolver().Solve(w, src).dist.data);
  EXPECT_GT(xfb.last_stats().overflows, 0);
  EXPECT_GT(xfb.last_stats().max_frontier, 3);
  EXPECT_GE(xfb.last_stats().capacity, xfb.last_stats().max_frontier);
  // A second Solve keeps the grown buffer: no more overflows on the same problem.
  EXPECT_EQ(xfb.Solve(w, src).dist.data, got.dist.data);
  EXPECT_EQ(xfb.last_stats().overflows, 0);
}

// The tiles variant needs far fewer global passes than the hop depth; the flag variant needs
// about the hop depth (its fixpoint pass is >= the largest hop count of a shortest path).
TEST(GlesBfTiles, FewerGlobalPassesThanHopDepth) {
  Grid<uint8_t> m = Nav2(128, 128, 0);
  SoftCosts(m, 3, 30);
  const EdgeWeights w = MakeEdgeWeights(m, 1.0);
  const int src = m.geometry.Index(3, 3);
  GlesBellmanFord flags(Ctx(), GlesBfVariant::kFlags);
  GlesBellmanFord tiles(Ctx(), GlesBfVariant::kTiles);
  const PathField a = flags.Solve(w, src);
  const PathField b = tiles.Solve(w, src);
  EXPECT_EQ(a.dist.data, b.dist.data);
  EXPECT_GE(flags.last_stats().fixpoint_pass, 124);  // >= Chebyshev distance to the far corner
  EXPECT_LT(tiles.last_stats().fixpoint_pass * 4, flags.last_stats().fixpoint_pass);
  EXPECT_EQ(b.global_passes, tiles.last_stats().passes);
}

TEST(GlesBf, FactoryNames) {
  for (const char* name : {"gles-bf-flags", "gles-bf-xfb", "gles-bf-tiles"}) {
    auto s = MakeShortestPathSolver(name, Ctx());
    ASSERT_TRUE(s) << name;
    EXPECT_EQ(s->name(), name);
    Grid<uint8_t> m = Maze(21, 21, 1);
    const EdgeWeights w = MakeEdgeWeights(m, 1.0);
    const int src = m.geometry.Index(1, 1);
    EXPECT_EQ(s->Solve(w, src).dist.data, cpu::DijkstraSolver().Solve(w, src).dist.data) << name;
  }
  EXPECT_THROW(MakeShortestPathSolver("gles-bf-flags", nullptr), EnvironmentError);
}

// Without fragment atomic counters Alg. 3 counts with an SSBO atomic instead: same distances.
TEST(GlesBfFlags, WorksWithoutAtomicCounters) {
  Ctx();
  const char* old = std::getenv("ARTICOVER_GL_DISABLE");
  const std::string saved = old ? old : "";
  setenv("ARTICOVER_GL_DISABLE", "atomic_counters", 1);
  std::unique_ptr<GlContext> limited = GlContext::Create();
  if (old) {
    setenv("ARTICOVER_GL_DISABLE", saved.c_str(), 1);
  } else {
    unsetenv("ARTICOVER_GL_DISABLE");
  }
  ASSERT_FALSE(limited->caps().atomic_counters);
  {
    Grid<uint8_t> m = Rooms(45, 38, 10, 4);
    const EdgeWeights w = MakeEdgeWeights(m, 1.0);
    GlesBellmanFord flags(limited.get(), GlesBfVariant::kFlags);
    const PathField f = flags.Solve(w, 0);
    EXPECT_EQ(f.dist.data, cpu::DijkstraSolver().Solve(w, 0).dist.data);
    EXPECT_GT(flags.last_stats().fixpoint_pass, 40);  // the counter really counted
    EXPECT_GT(flags.last_stats().work, 0);
  }
  limited.reset();
  Ctx();
}

// Without image access in geometry shaders Alg. 2 cannot run: a clear EnvironmentError that
// names the fallback, not a crash or wrong distances.
TEST(GlesBfXfb, MissingGeometryImageAccessIsEnvironmentError) {
  Ctx();  // the shared context keeps its capabilities
  const char* old = std::getenv("ARTICOVER_GL_DISABLE");
  const std::string saved = old ? old : "";
  setenv("ARTICOVER_GL_DISABLE", "geometry_image", 1);
  std::unique_ptr<GlContext> limited = GlContext::Create();
  if (old) {
    setenv("ARTICOVER_GL_DISABLE", saved.c_str(), 1);
  } else {
    unsetenv("ARTICOVER_GL_DISABLE");
  }
  ASSERT_FALSE(limited->caps().geometry_image_access);
  try {
    GlesBellmanFord xfb(limited.get(), GlesBfVariant::kXfb);
    ADD_FAILURE() << "no error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("gles-bf-flags"), std::string::npos) << e.what();
  }
  // The flag variant works there.
  Grid<uint8_t> m = Rooms(40, 40, 9, 2);
  const EdgeWeights w = MakeEdgeWeights(m, 1.0);
  {
    GlesBellmanFord flags(limited.get(), GlesBfVariant::kFlags);
    EXPECT_EQ(flags.Solve(w, 0).dist.data, cpu::DijkstraSolver().Solve(w, 0).dist.data);
  }
  limited.reset();
  Ctx();
}

}  // namespace
}  // namespace articover::gpu
