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
// Speed (docs/performance-log.md, the cpu-edt rows of the optimisation log): grids up to 32767
// cells a side run in 32-bit integers (every squared distance and separator numerator is below
// w^2 + h^2 < 2^31), larger ones in 64-bit; pass 1 and the square roots are branch-free loops
// that vectorise (this file is compiled with -fno-math-errno), and the loops have an AVX2 clone
// chosen at load time (ARTICOVER_EDT_CLONES); both passes share one set of threads, kept for the
// process's life (HelperPool), with a barrier between the passes.
//
// Each column range / row is independent, so threading over them gives identical results for
// any thread count.
#include <algorithm>
#include <barrier>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include <unistd.h>

#include "articover/core/error.h"
#include "cpu/cpu_backends.h"

// The loops below also get an AVX2 clone, picked at load time by the CPU (GCC's function
// multi-versioning through an ifunc: glibc on x86-64): twice the lanes of the SSE2 baseline.
// Integer arithmetic and correctly rounded square roots, so both clones return the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define ARTICOVER_EDT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ARTICOVER_EDT_CLONES
#endif

namespace articover::gpu::cpu {
namespace {

constexpr int32_t kNoRow = -1;
// Grids below this many cells run single-threaded: on small grids, waking a helper (~20-30 us on
// the 2-core VM) costs more than the split saves; 100^2 and 128^2 ran faster on one thread,
// 256^2 on two (docs/performance-log.md, "cpu-edt: one thread or two").
constexpr int64_t kMinCellsForThreads = 128 * 128;
// Up to this many cells a side, squared distances and separator numerators fit in int32.
constexpr int kMaxSide32 = 32767;

int PickThreads(int requested, int64_t cells) {
  if (requested > 0) return requested;
  if (cells < kMinCellsForThreads) return 1;
  const unsigned hw = std::thread::hardware_concurrency();
  return static_cast<int>(std::clamp<unsigned>(hw == 0 ? 2 : hw, 1, 8));
}

/// Runs body(t) for t in [0, threads) at once (t = 0 on the calling thread) on freshly started
/// threads. An exception in any share is rethrown after every thread has joined.
template <typename Body>
void SpawnThreads(int threads, const Body& body) {
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
  pool.reserve(static_cast<size_t>(threads - 1));
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back([&body, &errors, t] {
      try {
        body(t);
      } catch (...) {
        errors[static_cast<size_t>(t)] = std::current_exception();
      }
    });
  }
  try {
    body(0);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

/// Helper threads kept for the life of the process: starting a std::thread per call costs
/// 30-60 us of a 0.3 ms 256^2 transform on the 2-core VM, and varies with the machine's load
/// (docs/performance-log.md, "cpu-edt: one thread or two"). Helpers sleep on a condition
/// variable between jobs (spinning 100 us before sleeping gains nothing there). One
/// job at a time; a caller that finds the pool busy (another thread's transform) starts its own
/// threads instead, so callers never wait for each other.
class HelperPool {
 public:
  // Never destroyed: its threads wait on its condition variable until the process ends (a
  // destructor would have to join them during static destruction, or in a forked child that
  // does not have them).
  static HelperPool& Get() {
    static HelperPool* pool = new HelperPool;
    return *pool;
  }

  template <typename Body>
  void Run(int threads, const Body& body) {
    // A forked child has none of the parent's helpers (and must not touch its locks).
    if (::getpid() != owner_pid_) {
      SpawnThreads(threads, body);
      return;
    }
    std::unique_lock<std::mutex> busy(run_mutex_, std::try_to_lock);
    if (!busy.owns_lock()) {
      SpawnThreads(threads, body);
      return;
    }
    const std::function<void(int)> job = [&body](int t) { body(t); };
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (static_cast<int>(workers_.size()) < threads - 1) {
        const int index = static_cast<int>(workers_.size()) + 1;
        workers_.emplace_back([this, index] { Loop(index); });
      }
      job_ = &job;
      participants_ = threads;
      pending_ = threads - 1;
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    std::exception_ptr mine;
    try {
      body(0);
    } catch (...) {
      mine = std::current_exception();
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
    if (mine) std::rethrow_exception(mine);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  HelperPool() = default;

  void Loop(int index) {
    uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (index >= participants_) continue;  // a smaller job than the pool
      const std::function<void(int)>* job = job_;
      lock.unlock();
      std::exception_ptr error;
      try {
        (*job)(index);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      if (error && !error_) error_ = error;
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex run_mutex_;  // held by the caller of the running job
  std::mutex mutex_;      // guards everything below
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  int participants_ = 0;
  int pending_ = 0;
  uint64_t generation_ = 0;
  std::exception_ptr error_;
  const pid_t owner_pid_ = ::getpid();
};

/// Runs body(t) for t in [0, threads) at once (t = 0 on the calling thread); rethrows the first
/// exception after every share has finished.
template <typename Body>
void RunThreads(int threads, const Body& body) {
  if (threads == 1) {
    body(0);
    return;
  }
  HelperPool::Get().Run(threads, body);
}

/// [begin, end) of share t of n items split into `threads` contiguous chunks.
inline std::pair<int, int> Share(int n, int t, int threads) {
  return {static_cast<int>(static_cast<int64_t>(n) * t / threads),
          static_cast<int>(static_cast<int64_t>(n) * (t + 1) / threads)};
}

/// floor(a / b) for b > 0 (in the row's integer width: 32-bit division is the cheaper).
template <typename I>
inline I FloorDiv(I a, I b) {
  const I q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

/// Per-thread scratch of pass 2.
template <typename I>
struct RowScratch {
  std::vector<I> g2;             // squared vertical distance per column (-1: none)
  std::vector<int32_t> site;     // envelope: columns of the parabolas
  std::vector<int32_t> start;    // envelope: first x where site[k] is the minimum
  std::vector<I> d2;             // the row's squared distances (-1: no obstacle anywhere)
  std::vector<int32_t> nearest;  // the row's nearest obstacle cells (-1 likewise)
  explicit RowScratch(int w)
      : g2(static_cast<size_t>(w)),
        site(static_cast<size_t>(w)),
        start(static_cast<size_t>(w)),
        d2(static_cast<size_t>(w)),
        nearest(static_cast<size_t>(w)) {}
};

/// Pass 2 for row y: fills sc.d2 and sc.nearest (inlined into each clone of EnvelopeRow).
template <typename I>
__attribute__((always_inline)) inline void EnvelopeRowImpl(const int32_t* ro, int y, int w,
                                                           RowScratch<I>& sc) {
  I* const g2 = sc.g2.data();
  int32_t* const site = sc.site.data();
  int32_t* const start = sc.start.data();
  for (int x = 0; x < w; ++x) {
    const I dy = static_cast<I>(y - ro[x]);
    g2[x] = ro[x] == kNoRow ? I(-1) : dy * dy;
  }
  auto f = [g2](I x, int u) {
    const I dx = x - static_cast<I>(u);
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
    const I num = static_cast<I>(u) * u - static_cast<I>(s) * s + g2[u] - g2[s];
    const I sep = FloorDiv<I>(num, 2 * static_cast<I>(u - s));
    if (sep + 1 < w) {
      ++k;
      site[k] = u;
      start[k] = static_cast<int32_t>(sep + 1);
    }
  }
  I* const d2 = sc.d2.data();
  int32_t* const nearest = sc.nearest.data();
  if (k < 0) {
    // No obstacle in this row's columns at all, so none in the grid.
    std::fill(d2, d2 + w, I(-1));
    std::fill(nearest, nearest + w, -1);
    return;
  }
  // Fill segment by segment (start[] strictly increases): one site's values per run of cells.
  for (int j = 0; j <= k; ++j) {
    const int u = site[j];
    const I g = g2[u];
    const int32_t cell = ro[u] * w + u;
    const int x1 = j < k ? start[j + 1] : w;
    for (int x = start[j]; x < x1; ++x) {
      const I dx = static_cast<I>(x - u);
      d2[x] = dx * dx + g;
      nearest[x] = cell;
    }
  }
}

ARTICOVER_EDT_CLONES void EnvelopeRow(const int32_t* ro, int y, int w, RowScratch<int32_t>& sc) {
  EnvelopeRowImpl<int32_t>(ro, y, w, sc);
}
ARTICOVER_EDT_CLONES void EnvelopeRow(const int32_t* ro, int y, int w, RowScratch<int64_t>& sc) {
  EnvelopeRowImpl<int64_t>(ro, y, w, sc);
}

/// Pass 1 over columns [x0, x1): rows[y * w + x] = the nearest obstacle row in column x (ties:
/// the lower row), kNoRow where the column has none.
ARTICOVER_EDT_CLONES void Pass1(const uint8_t* occ, int32_t* rows, int w, int h, int x0, int x1) {
  // Forward: the nearest obstacle at or before y. The loops are branch-free, on row
  // pointers, so that they vectorise (masks select between the candidates).
  for (int x = x0; x < x1; ++x) rows[x] = occ[x] ? 0 : kNoRow;
  for (int y = 1; y < h; ++y) {
    int32_t* const cur = rows + static_cast<size_t>(y) * w;
    const int32_t* const above = cur - w;
    const uint8_t* const o = occ + static_cast<size_t>(y) * w;
    for (int x = x0; x < x1; ++x) {
      const int32_t m = -static_cast<int32_t>(o[x] != 0);  // all ones on an obstacle
      cur[x] = (y & m) | (above[x] & ~m);
    }
  }
  // Backward: take the nearest obstacle after y when strictly closer.
  for (int y = h - 2; y >= 0; --y) {
    int32_t* const cur = rows + static_cast<size_t>(y) * w;
    const int32_t* const below = cur + w;
    for (int x = x0; x < x1; ++x) {
      const int32_t after = below[x];
      const int32_t c = cur[x];
      const int32_t m =
          -static_cast<int32_t>((after != kNoRow) & ((c == kNoRow) | (after - y < y - c)));
      cur[x] = (after & m) | (c & ~m);
    }
  }
}

/// dist[x] = sqrt(d2[x]) * res_m for a row whose every d2 is finite. Branch-free so that it
/// vectorises (its sqrt sets no errno: this file is compiled with -fno-math-errno).
template <typename I>
__attribute__((always_inline)) inline void DistanceRowImpl(const I* d2, int w, double res_m,
                                                           float* dist) {
  for (int x = 0; x < w; ++x) {
    dist[x] = static_cast<float>(std::sqrt(static_cast<double>(d2[x])) * res_m);
  }
}
ARTICOVER_EDT_CLONES void DistanceRow(const int32_t* d2, int w, double res_m, float* dist) {
  DistanceRowImpl(d2, w, res_m, dist);
}
ARTICOVER_EDT_CLONES void DistanceRow(const int64_t* d2, int w, double res_m, float* dist) {
  DistanceRowImpl(d2, w, res_m, dist);
}

/// The two passes on `threads` threads. row_of is scratch (resized here, reused across calls to
/// avoid page faults). emit_row(y, d2, nearest) is called once per row, from the pass-2
/// threads, with that row's results for x in [0, w): d2[x] (-1: no obstacle anywhere) and the
/// nearest obstacle cell index nearest[x] (-1 likewise).
template <typename I, typename EmitRow>
void RunEdtTyped(const OccupancyGrid& occupancy, int threads, std::vector<int32_t>& row_of,
                 const EmitRow& emit_row) {
  const int w = occupancy.width();
  const int h = occupancy.height();
  const uint8_t* occ = occupancy.data.data();
  int32_t* const rows = row_of.data();
  threads = std::max(1, std::min({threads, w, h}));
  std::barrier<> pass_done(threads);
  RunThreads(threads, [&](int t) {
    // ---- Pass 1: nearest obstacle row per column (ties: the lower row). ----
    {
      const auto [x0, x1] = Share(w, t, threads);
      Pass1(occ, rows, w, h, x0, x1);
    }
    // Every share of pass 1 must be done before any row of pass 2 reads across columns. Pass 1
    // allocates nothing and cannot throw, so every share arrives; the scratch below (which can
    // throw bad_alloc) is allocated after the barrier, so no thread waits for one that threw.
    pass_done.arrive_and_wait();
    // ---- Pass 2: FH lower envelope along each row. ----
    const auto [y0, y1] = Share(h, t, threads);
    RowScratch<I> sc(w);
    for (int y = y0; y < y1; ++y) {
      EnvelopeRow(rows + static_cast<size_t>(y) * w, y, w, sc);
      emit_row(y, sc.d2.data(), sc.nearest.data());
    }
  });
}

/// Dispatches on the integer width; emit_row gets (y, const I* d2, const int32_t* nearest).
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
  row_of.resize(static_cast<size_t>(n));
  const int threads = PickThreads(num_threads, n);
  if (w <= kMaxSide32 && h <= kMaxSide32) {
    RunEdtTyped<int32_t>(occupancy, threads, row_of, emit_row);
  } else {
    RunEdtTyped<int64_t>(occupancy, threads, row_of, emit_row);
  }
}

}  // namespace

SquaredEdt ComputeSquaredEdt(const OccupancyGrid& occupancy, int num_threads) {
  const int w = occupancy.width();
  SquaredEdt out;
  out.d2.assign(static_cast<size_t>(occupancy.geometry.size()),
                std::numeric_limits<int64_t>::max());
  out.nearest.assign(out.d2.size(), -1);
  std::vector<int32_t> row_of;
  RunEdt(occupancy, num_threads, row_of, [&](int y, const auto* d2, const int32_t* nearest) {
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
  // Reuses field's buffers when they are large enough (every cell is written below).
  field.distance_m.geometry = occupancy.geometry;
  field.distance_m.data.resize(n);
  field.nearest.geometry = occupancy.geometry;
  field.nearest.data.resize(n);
  field.passes = 2;
  RunEdt(occupancy, num_threads_, row_of_, [&](int y, const auto* d2, const int32_t* nearest) {
    const size_t r = static_cast<size_t>(y) * w;
    float* const dist = field.distance_m.data.data() + r;
    // A row has either no obstacle anywhere (every d2 is -1: the grid has none) or a finite
    // d2 in every cell.
    if (w > 0 && d2[0] < 0) {
      std::fill(dist, dist + w, std::numeric_limits<float>::infinity());
    } else {
      DistanceRow(d2, w, res, dist);
    }
    std::copy(nearest, nearest + w, field.nearest.data.data() + r);
  });
}

}  // namespace articover::gpu::cpu
