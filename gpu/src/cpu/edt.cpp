// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", 2012), in integer arithmetic, keeping the argmin through both passes.
//
// Pass 1 (per column): the 1D EDT of the binary obstacle indicator, i.e. for every cell the
// nearest obstacle row in its column. For a 0/inf input the FH lower envelope degenerates to a
// forward and a backward scan, which we run row-by-row over all columns at once (cache-friendly,
// vectorisable).
// Pass 2 (per row): the FH lower envelope of the parabolas (x - u)^2 + g(u)^2 over the columns u
// with a finite g, with integer separators (floor division, as in Meijster et al.) so that the
// result is exact: squared distances are integers in cell units.
//
// Each column range / row is independent, so threading over them gives identical results for
// any thread count.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

#include "articover/sim/error.h"
#include "cpu/cpu_backends.h"

namespace articover::gpu::cpu {
namespace {

constexpr int32_t kNoRow = -1;
// Grids below this many cells run single-threaded: thread start-up (~20-50 us each) would cost
// more than the split saves (a 128^2 EDT takes ~0.1 ms).
constexpr int64_t kMinCellsForThreads = 128 * 128;

int PickThreads(int requested, int64_t cells) {
  if (requested > 0) return requested;
  if (cells < kMinCellsForThreads) return 1;
  const unsigned hw = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp<unsigned>(hw == 0 ? 2 : hw, 1, 8));
}

/// Runs body(begin, end) over [0, n) split into `threads` contiguous chunks.
template <typename Body>
void ParallelFor(int n, int threads, const Body& body) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    body(0, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) {
    const int b = static_cast<int>(static_cast<int64_t>(n) * t / threads);
    const int e = static_cast<int>(static_cast<int64_t>(n) * (t + 1) / threads);
    pool.emplace_back([&body, b, e] { body(b, e); });
  }
  // Join before leaving even if the calling thread's share throws (bad_alloc), never terminate.
  std::exception_ptr error;
  try {
    body(0, static_cast<int>(static_cast<int64_t>(n) / threads));
  } catch (...) {
    error = std::current_exception();
  }
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

/// floor(a / b) for b > 0.
inline int64_t FloorDiv(int64_t a, int64_t b) {
  const int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

/// The two passes. row_of is scratch (resized here, reused across calls to avoid page faults).
/// emit_row(y, d2, nearest) is called once per row, from the pass-2 threads, with that row's
/// results for x in [0, w): d2[x] (-1: no obstacle anywhere) and the nearest obstacle cell
/// index nearest[x] (-1 likewise).
template <typename EmitRow>
void RunEdt(const OccupancyGrid& occupancy, int num_threads, std::vector<int32_t>& row_of,
            const EmitRow& emit_row) {
  const int w = occupancy.width();
  const int h = occupancy.height();
  const int64_t n = occupancy.geometry.size();
  ARTICOVER_CHECK(w >= 0 && h >= 0);
  ARTICOVER_CHECK(static_cast<int64_t>(occupancy.data.size()) == n);
  ARTICOVER_CHECK(n <= std::numeric_limits<int32_t>::max());
  if (n == 0) return;
  const int threads = PickThreads(num_threads, n);
  const uint8_t* occ = occupancy.data.data();
  row_of.resize(static_cast<size_t>(n));

  // ---- Pass 1: nearest obstacle row per column (ties: the lower row). ----
  ParallelFor(w, threads, [&](int x0, int x1) {
    // Forward: the nearest obstacle at or before y.
    for (int x = x0; x < x1; ++x) row_of[x] = occ[x] ? 0 : kNoRow;
    for (int y = 1; y < h; ++y) {
      const size_t r = static_cast<size_t>(y) * w;
      for (int x = x0; x < x1; ++x) {
        row_of[r + x] = occ[r + x] ? y : row_of[r - w + x];
      }
    }
    // Backward: take the nearest obstacle after y when strictly closer.
    for (int y = h - 2; y >= 0; --y) {
      const size_t r = static_cast<size_t>(y) * w;
      for (int x = x0; x < x1; ++x) {
        const int32_t after = row_of[r + w + x];
        const int32_t cur = row_of[r + x];
        if (after != kNoRow && (cur == kNoRow || after - y < y - cur)) row_of[r + x] = after;
      }
    }
  });

  // ---- Pass 2: FH lower envelope along each row. ----
  ParallelFor(h, threads, [&](int y0, int y1) {
    std::vector<int64_t> g2(w);     // squared vertical distance per column (-1: none)
    std::vector<int32_t> site(w);   // envelope: columns of the parabolas
    std::vector<int32_t> start(w);  // envelope: first x where site[k] is the minimum
    std::vector<int64_t> d2(w);
    std::vector<int32_t> nearest(w);
    for (int y = y0; y < y1; ++y) {
      const int32_t* ro = row_of.data() + static_cast<size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        const int64_t dy = static_cast<int64_t>(y) - ro[x];
        g2[x] = ro[x] == kNoRow ? -1 : dy * dy;
      }
      auto f = [&](int64_t x, int u) {
        const int64_t dx = x - u;
        return dx * dx + g2[u];
      };
      // Build the envelope over the columns with a finite g.
      int k = -1;
      for (int u = 0; u < w; ++u) {
        if (g2[u] < 0) continue;
        // Drop parabolas that u beats (strictly) at the start of their interval.
        while (k >= 0 && f(start[k], site[k]) > f(start[k], u)) --k;
        if (k < 0) {
          k = 0;
          site[0] = u;
          start[0] = 0;
          continue;
        }
        // Separator: site[k] is at most u's value for x <= sep (ties keep the lower column).
        // After the loop above, sep >= start[k] >= 0.
        const int s = site[k];
        const int64_t num =
            static_cast<int64_t>(u) * u - static_cast<int64_t>(s) * s + g2[u] - g2[s];
        const int64_t sep = FloorDiv(num, 2 * static_cast<int64_t>(u - s));
        if (sep + 1 < w) {
          ++k;
          site[k] = u;
          start[k] = static_cast<int32_t>(sep + 1);
        }
      }
      if (k < 0) {
        // No obstacle in this row's columns at all, so none in the grid.
        std::fill(d2.begin(), d2.end(), -1);
        std::fill(nearest.begin(), nearest.end(), -1);
      } else {
        for (int x = w - 1; x >= 0; --x) {
          const int u = site[k];
          d2[x] = f(x, u);
          nearest[x] = ro[u] * w + u;
          if (x == start[k]) --k;
        }
      }
      emit_row(y, d2.data(), nearest.data());
    }
  });
}

}  // namespace

SquaredEdt ComputeSquaredEdt(const OccupancyGrid& occupancy, int num_threads) {
  const int w = occupancy.width();
  SquaredEdt out;
  out.d2.assign(static_cast<size_t>(occupancy.geometry.size()),
                std::numeric_limits<int64_t>::max());
  out.nearest.assign(out.d2.size(), -1);
  std::vector<int32_t> row_of;
  RunEdt(occupancy, num_threads, row_of, [&](int y, const int64_t* d2, const int32_t* nearest) {
    const size_t r = static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      if (d2[x] >= 0) out.d2[r + x] = d2[x];
      out.nearest[r + x] = nearest[x];
    }
  });
  return out;
}

DistanceField EdtDistanceTransform::Compute(const OccupancyGrid& occupancy) {
  DistanceField field;
  ComputeInto(occupancy, field);
  return field;
}

void EdtDistanceTransform::ComputeInto(const OccupancyGrid& occupancy, DistanceField& field) {
  const int w = occupancy.width();
  const double res = occupancy.geometry.resolution_m;
  const size_t n = static_cast<size_t>(occupancy.geometry.size());
  // Reuses field's buffers when they are large enough (assign keeps the capacity).
  field.distance_m.geometry = occupancy.geometry;
  field.distance_m.data.assign(n, std::numeric_limits<float>::infinity());
  field.nearest.geometry = occupancy.geometry;
  field.nearest.data.assign(n, -1);
  field.passes = 2;
  RunEdt(occupancy, num_threads_, row_of_, [&](int y, const int64_t* d2, const int32_t* nearest) {
    const size_t r = static_cast<size_t>(y) * w;
    float* const dist = field.distance_m.data.data() + r;
    int32_t* const near = field.nearest.data.data() + r;
    const double res_m = res;  // a local, so the stores below cannot alias it
    for (int x = 0; x < w; ++x) {
      if (d2[x] >= 0) dist[x] = static_cast<float>(std::sqrt(static_cast<double>(d2[x])) * res_m);
      near[x] = nearest[x];
    }
  });
}

}  // namespace articover::gpu::cpu
