// Orientation scoring from one id cube per position (see articover/gpu/orientation_scorer.h and
// docs/orientation-scoring.md): the shared counting step, the GLES id cube and the CPU
// ray-casting id cube.
#include "articover/gpu/orientation_scorer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <map>
#include <numeric>
#include <string>
#include <tuple>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/panorama.h"
#include "cube_faces.h"
#include "gl/gl.h"
#include "raycast_bvh.h"
#include "scene_gpu.h"

namespace articover::gpu {

namespace {

using detail::FaceBasis;
FaceBasis Basis(int face) { return detail::CubeFaceBasis(face); }

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void CheckSamples(const OrientationSamples& s) {
  if (s.yaw_samples < 1 || s.pitch_samples < 1) {
    throw InputError("", "orientation samples",
                     "yaw_samples and pitch_samples must be >= 1, got " +
                         std::to_string(s.yaw_samples) + " and " + std::to_string(s.pitch_samples));
  }
}

}  // namespace

// ---- Parameters ----------------------------------------------------------------------------

int64_t IdCube::Valid() const {
  return std::count_if(ids.begin(), ids.end(), [](uint32_t v) { return v != kNone; });
}

void OrientationScorerParams::Validate() const {
  if (face_px < 0 || face_px > 4096) {
    throw InputError("", "orientation_scorer",
                     "face_px must be in [0, 4096], got " + std::to_string(face_px));
  }
  if (cache_entries < 0) {
    throw InputError("", "orientation_scorer",
                     "cache_entries must be >= 0, got " + std::to_string(cache_entries));
  }
  if (tile_px < 1) {
    throw InputError("", "orientation_scorer",
                     "tile_px must be >= 1, got " + std::to_string(tile_px));
  }
}

const char* OrientationEstimateName(OrientationEstimate e) {
  return e == OrientationEstimate::kDistinct ? "distinct" : "sampled";
}

OrientationEstimate ParseOrientationEstimate(const std::string& name) {
  if (name == "distinct") return OrientationEstimate::kDistinct;
  if (name == "sampled") return OrientationEstimate::kSampled;
  throw InputError("", "orientation estimate",
                   "unknown estimate '" + name + "' (expected distinct or sampled)");
}

int DefaultFacePx(const InfoGainParams& p) {
  const double n = std::ceil(double(p.width_px) / std::tan(0.5 * p.fov_h_rad) - 1e-9);
  const int k = int(std::min(4096.0, n));
  return std::max(16, (k + 15) / 16 * 16);
}

// ---- Counting --------------------------------------------------------------------------------

struct OrientationCounter::Impl {
  int n = 0, tile = 16, tiles_per_side = 0;
  float tan_h = 0.f, tan_v = 0.f;
  size_t total_texels = 0;
  OrientationEstimate estimate = OrientationEstimate::kSampled;
  float camera_density = 0.f;         // Alg. 4 pixels per steradian on the optical axis
  std::vector<Eigen::Vector3f> dirs;  // per cube pixel: unit direction of its centre
  std::vector<float> omega;           // per cube pixel: its solid angle (sr)
  std::vector<float> acc;             // kSampled: per global id, the summed sampling chance
  std::vector<uint32_t> touched;      // kSampled: ids with acc set in this orientation
  struct TileCone {
    Eigen::Vector3f centre;  // unit
    float sin_radius = 0.f;  // sine of the cone's half-angle (it holds every pixel centre)
  };
  std::vector<TileCone> cones;  // per tile: face * tiles_per_side^2 + ty * tiles_per_side + tx
  std::vector<uint32_t> stamp;  // per global id: the generation that last counted it
  uint32_t generation = 0;

  // Per-cube scratch: the valid pixels and distinct ids of every non-empty tile.
  struct TileList {
    int tile = 0;
    uint32_t pix_begin = 0, pix_end = 0;    // into pix / pix_id
    uint32_t uniq_begin = 0, uniq_end = 0;  // into uniq
  };
  std::vector<TileList> lists;
  std::vector<uint32_t> pix, pix_id, uniq;

  uint32_t NextGeneration() {
    if (generation == 0xFFFFFFFFu) {
      std::fill(stamp.begin(), stamp.end(), 0u);
      generation = 0;
    }
    return ++generation;
  }

  void Prepare(const IdCube& cube) {
    if (cube.face_px != n || cube.ids.size() != size_t(6) * n * n) {
      throw InputError("", "orientation scorer",
                       "id cube of face " + std::to_string(cube.face_px) +
                           " does not match the counter's face " + std::to_string(n));
    }
    lists.clear();
    pix.clear();
    pix_id.clear();
    uniq.clear();
    for (int face = 0; face < 6; ++face) {
      for (int ty = 0; ty < tiles_per_side; ++ty) {
        for (int tx = 0; tx < tiles_per_side; ++tx) {
          TileList l;
          l.tile = (face * tiles_per_side + ty) * tiles_per_side + tx;
          l.pix_begin = uint32_t(pix.size());
          l.uniq_begin = uint32_t(uniq.size());
          const uint32_t g = NextGeneration();
          const int j1 = std::min(n, (ty + 1) * tile), i1 = std::min(n, (tx + 1) * tile);
          for (int j = ty * tile; j < j1; ++j) {
            const size_t row = (size_t(face) * n + j) * n;
            for (int i = tx * tile; i < i1; ++i) {
              const uint32_t id = cube.ids[row + i];
              if (id == IdCube::kNone) continue;
              ARTICOVER_CHECK(id < total_texels);
              pix.push_back(uint32_t(row + i));
              pix_id.push_back(id);
              if (stamp[id] != g) {
                stamp[id] = g;
                uniq.push_back(id);
              }
            }
          }
          l.pix_end = uint32_t(pix.size());
          l.uniq_end = uint32_t(uniq.size());
          if (l.pix_end > l.pix_begin) lists.push_back(l);
        }
      }
    }
  }

  // The estimate for R_WC over the prepared lists.
  int64_t CountPrepared(const Eigen::Matrix3d& R_WC) {
    const Eigen::Vector3f f = R_WC.col(0).cast<float>(), l = R_WC.col(1).cast<float>(),
                          u = R_WC.col(2).cast<float>();
    // Inside <=> |y_C| <= x_C tan_h and |z_C| <= x_C tan_v (InfoGainRaycast's frustum test):
    // four half-spaces through the camera centre.
    const Eigen::Vector3f planes[4] = {f * tan_h - l, f * tan_h + l, f * tan_v - u, f * tan_v + u};
    Eigen::Vector3f unit[4];
    for (int k = 0; k < 4; ++k) unit[k] = planes[k].normalized();
    const bool sampled = estimate == OrientationEstimate::kSampled;
    const uint32_t g = NextGeneration();
    int64_t count = 0;
    touched.clear();
    // kSampled: adds pixel k's chance of being hit by an Alg. 4 pixel centre to its id.
    auto add_sample = [&](uint32_t k) {
      const uint32_t id = pix_id[k];
      const Eigen::Vector3f& d = dirs[pix[k]];
      const float c = f.dot(d);  // > 0 inside the frustum
      const float w = omega[pix[k]] * camera_density / (c * c * c);
      if (stamp[id] != g) {
        stamp[id] = g;
        acc[id] = 0.f;
        touched.push_back(id);
      }
      acc[id] += w;
    };
    for (const TileList& tl : lists) {
      const TileCone& c = cones[size_t(tl.tile)];
      bool outside = false, inside = true;
      for (int k = 0; k < 4; ++k) {
        const float d = unit[k].dot(c.centre);
        if (d < -c.sin_radius) {
          outside = true;
          break;
        }
        if (d < c.sin_radius) inside = false;
      }
      if (outside) continue;
      if (inside && sampled) {
        for (uint32_t k = tl.pix_begin; k < tl.pix_end; ++k) add_sample(k);
        continue;
      }
      if (inside) {
        for (uint32_t k = tl.uniq_begin; k < tl.uniq_end; ++k) {
          const uint32_t id = uniq[k];
          if (stamp[id] != g) {
            stamp[id] = g;
            ++count;
          }
        }
        continue;
      }
      for (uint32_t k = tl.pix_begin; k < tl.pix_end; ++k) {
        const uint32_t id = pix_id[k];
        if (!sampled && stamp[id] == g) continue;
        const Eigen::Vector3f& d = dirs[pix[k]];
        if (planes[0].dot(d) >= 0.f && planes[1].dot(d) >= 0.f && planes[2].dot(d) >= 0.f &&
            planes[3].dot(d) >= 0.f) {
          if (sampled) {
            add_sample(k);
          } else {
            stamp[id] = g;
            ++count;
          }
        }
      }
    }
    if (!sampled) return count;
    double expected = 0.0;
    for (uint32_t id : touched) expected += std::min(1.0, double(acc[id]));
    return int64_t(std::llround(expected));
  }
};

OrientationCounter::OrientationCounter(int face_px, int tile_px, const InfoGainParams& resolved,
                                       size_t total_texels, OrientationEstimate estimate)
    : impl_(std::make_unique<Impl>()) {
  ARTICOVER_CHECK(face_px >= 1 && tile_px >= 1);
  Impl& m = *impl_;
  m.n = face_px;
  m.tile = std::min(tile_px, face_px);
  m.tiles_per_side = (face_px + m.tile - 1) / m.tile;
  const double tan_h = std::tan(0.5 * resolved.fov_h_rad),
               tan_v = std::tan(0.5 * resolved.fov_v_rad);
  m.tan_h = float(tan_h);
  m.tan_v = float(tan_v);
  m.total_texels = total_texels;
  m.estimate = estimate;
  // An Alg. 4 pixel covers (2 tan_h / W) (2 tan_v / H) of the image plane at distance 1, i.e.
  // that many steradians times cos^3 of its angle to the optical axis.
  m.camera_density = float(double(resolved.width_px) * resolved.height_px / (4.0 * tan_h * tan_v));
  m.stamp.assign(std::max<size_t>(total_texels, 1), 0u);
  m.acc.assign(std::max<size_t>(total_texels, 1), 0.f);
  const int n = face_px;
  m.dirs.resize(size_t(6) * n * n);
  m.omega.resize(m.dirs.size());
  const double face_pixel = (2.0 / n) * (2.0 / n);  // tangent-plane area at distance 1
  for (int face = 0; face < 6; ++face) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const Vec3 d = CubeTexelDirection(face, i, j, n);
        const double c = d.cwiseAbs().maxCoeff();  // cosine to the face axis
        m.dirs[(size_t(face) * n + j) * n + i] = d.cast<float>();
        m.omega[(size_t(face) * n + j) * n + i] = float(face_pixel * c * c * c);
      }
    }
  }
  m.cones.resize(size_t(6) * m.tiles_per_side * m.tiles_per_side);
  for (int face = 0; face < 6; ++face) {
    const FaceBasis b = Basis(face);
    for (int ty = 0; ty < m.tiles_per_side; ++ty) {
      for (int tx = 0; tx < m.tiles_per_side; ++tx) {
        const int i0 = tx * m.tile, j0 = ty * m.tile;
        const int i1 = std::min(n, i0 + m.tile) - 1, j1 = std::min(n, j0 + m.tile) - 1;
        // Centre of the tile's pixel centres on the face plane; the cone through the four corner
        // pixel centres holds every pixel centre of the tile (a cone is convex).
        const double sc = (i0 + i1 + 1.0) / n - 1.0, tc = (j0 + j1 + 1.0) / n - 1.0;
        const Vec3 c = (sc * b.S + tc * b.T + b.A).normalized();
        double max_angle = 0.0;
        for (int ci : {i0, i1}) {
          for (int cj : {j0, j1}) {
            const Vec3 d = CubeTexelDirection(face, ci, cj, n);
            max_angle = std::max(max_angle, std::acos(std::clamp(c.dot(d), -1.0, 1.0)));
          }
        }
        // A margin for the float dot products of the tile test.
        Impl::TileCone& cone =
            m.cones[size_t((face * m.tiles_per_side + ty) * m.tiles_per_side + tx)];
        cone.centre = c.cast<float>();
        cone.sin_radius = float(std::sin(std::min(max_angle + 1e-4, 0.5 * M_PI)));
      }
    }
  }
}

OrientationCounter::~OrientationCounter() = default;

int OrientationCounter::face_px() const { return impl_->n; }

std::vector<int64_t> OrientationCounter::Count(const IdCube& cube,
                                               const OrientationSamples& samples) {
  CheckSamples(samples);
  impl_->Prepare(cube);
  std::vector<int64_t> out;
  const std::vector<double> yaws = samples.Yaws(), pitches = samples.Pitches();
  out.reserve(yaws.size() * pitches.size());
  for (double y : yaws) {
    for (double p : pitches) {
      out.push_back(impl_->CountPrepared(CameraPoseYawPitch(Vec3::Zero(), y, p).linear()));
    }
  }
  return out;
}

int64_t OrientationCounter::CountOne(const IdCube& cube, const Eigen::Matrix3d& R_WC) {
  impl_->Prepare(cube);
  return impl_->CountPrepared(R_WC);
}

// ---- Shared scorer ---------------------------------------------------------------------------

OrientationScorer::OrientationScorer(const World& world, const InfoGainParams& params,
                                     const OrientationScorerParams& scorer)
    : world_(world), params_(params.Resolve(world)) {
  scorer.Validate();
  for (const RoiSurface& r : world.rois) {
    roi_offset_.push_back(uint32_t(total_texels_));
    total_texels_ += r.texel_mask.size();
  }
  if (total_texels_ >= size_t(IdCube::kNone)) {
    throw InputError("", "orientation scorer",
                     std::to_string(total_texels_) + " ROI texels exceed the 32-bit id space");
  }
  const int n = scorer.face_px > 0 ? scorer.face_px : DefaultFacePx(params_);
  counter_ = std::make_unique<OrientationCounter>(n, scorer.tile_px, params_, total_texels_,
                                                  scorer.estimate);
}

OrientationScorer::~OrientationScorer() = default;

std::vector<int64_t> OrientationScorer::Score(const Vec3& position_W,
                                              const OrientationSamples& samples) {
  CheckSamples(samples);
  return Count(RenderIds(position_W), samples);
}

std::vector<std::vector<int64_t>> OrientationScorer::ScoreBatch(
    const std::vector<Vec3>& positions_W, const OrientationSamples& samples,
    ConfirmTimings* timings) {
  CheckSamples(samples);
  std::vector<std::vector<int64_t>> out(positions_W.size());
  // Cube k is counted on a worker thread while cube k + 1 renders: a software renderer's own
  // threads rasterise while this one sets up the next face, so a core is free for counting.
  // One count at a time, in order, each into its own slot: the same numbers as one thread.
  std::future<void> counting;
  for (size_t k = 0; k < positions_W.size(); ++k) {
    const auto t0 = Clock::now();
    RenderIdsInto(positions_W[k], &scratch_[k % 2]);
    const auto t1 = Clock::now();
    if (counting.valid()) counting.get();  // cube k - 1 counted: its buffer is free next
    counting = std::async(std::launch::async,
                          [this, k, &samples, &out] { out[k] = Count(scratch_[k % 2], samples); });
    if (timings) {
      timings->id_cubes_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
      timings->count_ms += MsSince(t1);
    }
  }
  if (counting.valid()) {
    const auto t0 = Clock::now();
    counting.get();
    if (timings) timings->count_ms += MsSince(t0);
  }
  return out;
}

void OrientationScorer::RenderIdsInto(const Vec3& position_W, IdCube* cube) {
  *cube = RenderIds(std::vector<Vec3>{position_W}).front();
}

std::unique_ptr<OrientationScorer> MakeOrientationScorer(const std::string& backend, GlContext* ctx,
                                                         const World& world,
                                                         const InfoGainParams& params,
                                                         const OrientationScorerParams& scorer) {
  if (backend == "gles") {
    if (ctx == nullptr) throw EnvironmentError("orientation scorer 'gles' needs a GL context");
    return std::make_unique<PanoramaOrientationScorer>(*ctx, world, params, scorer);
  }
  if (backend == "cpu-raycast") {
    return std::make_unique<PanoramaOrientationScorerRaycast>(world, params, scorer);
  }
  throw InputError("", "orientation scorer backend",
                   "unknown backend '" + backend + "' (expected gles or cpu-raycast)");
}

std::vector<int> TopOrientations(const std::vector<int64_t>& estimates, int k) {
  std::vector<int> idx(estimates.size());
  std::iota(idx.begin(), idx.end(), 0);
  if (idx.empty()) return idx;
  k = std::clamp(k, 1, int(idx.size()));
  std::partial_sort(idx.begin(), idx.begin() + k, idx.end(), [&](int a, int b) {
    return estimates[size_t(a)] != estimates[size_t(b)]
               ? estimates[size_t(a)] > estimates[size_t(b)]
               : a < b;
  });
  idx.resize(size_t(k));
  return idx;
}

namespace {

// The top k of every position's estimates, as camera poses appended to *poses.
void AppendTopPoses(const Vec3& position_W, const std::vector<int64_t>& estimates,
                    const OrientationSamples& samples, int k, ConfirmedOrientation* c,
                    std::vector<Iso3>* poses) {
  const std::vector<double> yaws = samples.Yaws(), pitches = samples.Pitches();
  c->estimates = estimates;
  c->confirmed = TopOrientations(c->estimates, k);
  for (int s : c->confirmed) {
    poses->push_back(CameraPoseYawPitch(position_W, yaws[size_t(s) / pitches.size()],
                                        pitches[size_t(s) % pitches.size()]));
  }
}

// Each position's confirmed gains and best sample, from the gains of the poses AppendTopPoses
// made, in the same order.
void TakeConfirmedGains(const std::vector<Iso3>& poses, const std::vector<int64_t>& gains,
                        const OrientationSamples& samples, std::vector<ConfirmedOrientation>* out) {
  const std::vector<double> yaws = samples.Yaws(), pitches = samples.Pitches();
  size_t g = 0;
  for (ConfirmedOrientation& c : *out) {
    int64_t best = -1;
    for (int s : c.confirmed) {
      const int64_t v = gains[g];
      c.confirmed_gains.push_back(v);
      if (v > best) {
        best = v;
        c.best.X_WC = poses[g];
        c.best.gain = v;
        c.best.yaw_rad = yaws[size_t(s) / pitches.size()];
        c.best.pitch_rad = pitches[size_t(s) % pitches.size()];
      }
      ++g;
    }
  }
}

void CheckTopK(int k) {
  if (k < 1) throw InputError("", "top-k", "k must be >= 1, got " + std::to_string(k));
}

}  // namespace

std::vector<ConfirmedOrientation> ConfirmTopOrientations(OrientationScorer& scorer,
                                                         InfoGainEvaluator& ig,
                                                         const std::vector<Vec3>& positions_W,
                                                         const OrientationSamples& samples, int k,
                                                         ConfirmTimings* timings) {
  CheckSamples(samples);
  CheckTopK(k);
  std::vector<ConfirmedOrientation> out(positions_W.size());
  if (positions_W.empty()) return out;
  ConfirmTimings local;
  ConfirmTimings& t = timings ? *timings : local;
  const std::vector<std::vector<int64_t>> est = scorer.ScoreBatch(positions_W, samples, &t);
  std::vector<Iso3> poses;
  for (size_t p = 0; p < positions_W.size(); ++p) {
    AppendTopPoses(positions_W[p], est[p], samples, k, &out[p], &poses);
  }
  const auto t0 = Clock::now();
  const std::vector<int64_t> gains = ig.EvaluateBatch(poses);
  t.confirm_ms += MsSince(t0);
  TakeConfirmedGains(poses, gains, samples, &out);
  return out;
}

std::vector<ConfirmedOrientation> ConfirmTopOrientationsInStates(
    OrientationScorer& scorer, InfoGainEvaluator& ig, const std::vector<StatePositions>& groups,
    const OrientationSamples& samples, int k, ConfirmTimings* timings) {
  CheckSamples(samples);
  CheckTopK(k);
  ConfirmTimings local;
  ConfirmTimings& t = timings ? *timings : local;
  std::vector<ConfirmedOrientation> out;
  std::vector<const WorldState*> states;
  std::vector<int> state_of;
  std::vector<Iso3> poses;
  for (const StatePositions& group : groups) {
    ARTICOVER_CHECK(group.state != nullptr);
    scorer.SetState(*group.state);
    const std::vector<std::vector<int64_t>> est = scorer.ScoreBatch(group.positions_W, samples, &t);
    for (size_t p = 0; p < group.positions_W.size(); ++p) {
      out.emplace_back();
      AppendTopPoses(group.positions_W[p], est[p], samples, k, &out.back(), &poses);
    }
    state_of.resize(poses.size(), int(states.size()));
    states.push_back(group.state);
  }
  const auto t0 = Clock::now();
  const std::vector<int64_t> gains = ig.EvaluateBatchInStates(states, state_of, poses);
  t.confirm_ms += MsSince(t0);
  TakeConfirmedGains(poses, gains, samples, &out);
  return out;
}

// ---- GLES id cube ----------------------------------------------------------------------------

namespace {

// Per ROI: some texel in its mask is not observed.
std::vector<bool> LiveRois(const World& world, const CoverageState& coverage) {
  std::vector<bool> live(world.rois.size(), false);
  for (size_t r = 0; r < world.rois.size(); ++r) {
    const RoiSurface& roi = world.rois[r];
    for (size_t k = 0; k < roi.texel_mask.size() && !live[r]; ++k) {
      live[r] = roi.texel_mask[k] && !coverage.observed[r][k];
    }
  }
  return live;
}

}  // namespace

struct PanoramaOrientationScorer::Impl {
  const World* world = nullptr;
  InfoGainParams params;
  int n = 0;
  std::unique_ptr<SceneGpu> scene;
  gl::Program depth_program, id_program;
  // An n x n R32UI target per face: the six faces are drawn first and read back after, so a
  // renderer that queues its work (llvmpipe rasterises one framebuffer while the next is
  // set up) is not made to wait after every face. (Measured on llvmpipe: six faces side by
  // side in one 6n x n target, or several positions stacked in one target, took 1.5-5x longer
  // than face by face; the software rasteriser's cost grows with the framebuffer it bins
  // into.)
  std::array<gl::Texture, 6> target;
  std::array<gl::Renderbuffer, 6> depth;
  std::array<gl::Framebuffer, 6> fbo;
  GLenum read_format = GL_RGBA_INTEGER;
  int read_channels = 4;
  std::vector<Iso3> X_WL;
  std::vector<uint32_t> roi_offset;
  std::vector<uint32_t> readback;
  // World-frame bounding boxes at X_WL, for culling draws per face: per depth chunk of the
  // scene (SceneGpu::DepthChunkBoxes) and per ROI.
  std::vector<AlignedBox3> geometry_box_W, roi_box_W;
  // Per ROI: whether it has a texel that is in its mask and not observed (one that can hold an
  // id). A face that no such ROI may cover holds no id at all.
  std::vector<bool> roi_live;
  // Id cubes kept between calls (OrientationScorerParams::cache_entries), keyed by (position,
  // articulation vector). Apart from those, a cube depends only on the coverage, and more
  // coverage only turns ids into kNone (observed texels write kNone), so a cube drawn at an
  // earlier coverage gives the current one with the now-observed ids dropped. SetCoverage
  // empties the cache when the coverage is not a superset of the last one.
  struct CubeKey {
    std::array<double, 3> position;
    std::vector<double> articulation;
    bool operator<(const CubeKey& o) const {
      return std::tie(position, articulation) < std::tie(o.position, o.articulation);
    }
  };
  struct CachedCube {
    // Per face: the pixels that hold an id (index within the face) and their ids.
    std::array<std::vector<uint32_t>, 6> pixels, ids;
    std::vector<Iso3> X_WL;  // the link poses it was drawn at
    uint64_t last_use = 0;
  };
  std::map<CubeKey, CachedCube> cubes;
  int cache_entries = 0;
  uint64_t use_clock = 0;
  std::vector<double> articulation;                    // of the last SetState
  std::vector<uint8_t> observed;                       // per global id, at the last SetCoverage
  std::vector<std::vector<AlignedBox3>> link_boxes_L;  // SceneGpu::LinkBoxes

  // The entry at `position` from which the current poses redraw the fewest faces, with those
  // faces in *faces; nullptr when there is none that spares a face.
  const CachedCube* UpdateBase(const std::array<double, 3>& position, uint8_t* faces) const {
    const CachedCube* best = nullptr;
    int best_count = 6;
    const Vec3 c(position[0], position[1], position[2]);
    for (auto it = cubes.lower_bound(CubeKey{position, {}});
         it != cubes.end() && it->first.position == position; ++it) {
      const uint8_t f =
          detail::CubeFacesChanged(c, link_boxes_L, it->second.X_WL, X_WL, params.far_m * 1.01);
      if (std::popcount(unsigned(f)) < best_count) {
        best = &it->second;
        best_count = std::popcount(unsigned(f));
        *faces = f;
      }
    }
    return best;
  }
  void Evict() {
    while (int(cubes.size()) > cache_entries) {
      auto oldest = cubes.begin();
      for (auto it = cubes.begin(); it != cubes.end(); ++it)
        if (it->second.last_use < oldest->second.last_use) oldest = it;
      cubes.erase(oldest);
    }
  }
  // Draws and reads back the faces in `faces` into cube->ids (sized); a face with nothing to
  // draw (DrawFace false) is filled with kNone. Returns the faces that were drawn.
  uint8_t RenderFaces(const Vec3& c, uint8_t faces, IdCube* cube) {
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    uint8_t drawn = 0;
    for (int face = 0; face < 6; ++face) {
      if ((faces & (1u << face)) && DrawFace(face, c)) drawn |= uint8_t(1u << face);
    }
    const size_t face_size = size_t(n) * n;
    for (int face = 0; face < 6; ++face) {
      if (!(faces & (1u << face))) continue;
      uint32_t* out = cube->ids.data() + size_t(face) * face_size;
      if (drawn & (1u << face)) {
        ReadFace(face, out);
      } else {
        std::fill(out, out + face_size, IdCube::kNone);
      }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return drawn;
  }

  void SetPoses(std::vector<Iso3> poses) {
    X_WL = std::move(poses);
    const auto world_box = detail::WorldBox;
    geometry_box_W = scene->DepthChunkBoxes(X_WL);
    roi_box_W.clear();
    for (const RoiSurface& r : world->rois) {
      roi_box_W.push_back(world_box(r.mesh.bounds(), X_WL[size_t(r.link)]));
    }
  }

  // False when nothing of `box` can land on face `face` around c within the range: the box
  // is farther than the far plane, or entirely behind one of the face's four side planes
  // (the planes through c and the face's edges). Conservative: a kept box may still miss.
  bool MayCover(int face, const Vec3& c, const AlignedBox3& box) const {
    return detail::CubeFaceMayCover(face, c, box, params.far_m * 1.01);
  }

  Eigen::Matrix4f FaceClip(int face, const Vec3& c) const {
    // Near plane along the face axis; far a little beyond the range (the range itself is a
    // per-fragment Euclidean test; an axis depth beyond far_m is out of range anyway).
    return detail::CubeFaceClip(face, c, params.near_m, params.far_m * 1.01);
  }

  void CreateTarget() {
    for (int face = 0; face < 6; ++face) {
      target[face] = gl::Texture::Create2D(GL_R32UI, n, n);
      depth[face] = gl::Renderbuffer::Create(GL_DEPTH_COMPONENT32F, n, n);
      fbo[face] = gl::Framebuffer::Create();
      fbo[face].AttachColor(target[face]);
      fbo[face].AttachDepth(depth[face]);
      fbo[face].CheckComplete("gpu/orientation_scorer/fbo");
    }
    // GL_RGBA_INTEGER + GL_UNSIGNED_INT is always readable; the implementation's own format
    // (GL_RED_INTEGER on Mesa) reads a quarter of the bytes.
    GLint format = 0, type = 0;
    glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &format);
    glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
    if (format == GL_RED_INTEGER && type == GL_UNSIGNED_INT) {
      read_format = GL_RED_INTEGER;
      read_channels = 1;
    } else {
      read_format = GL_RGBA_INTEGER;
      read_channels = 4;
    }
    readback.resize(size_t(n) * n * size_t(read_channels));
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::Check("gpu/orientation_scorer/target");
  }

  // Draws face `face` around c into fbo[face]; false (nothing drawn) when every pixel would be
  // kNone: no ROI with an id to write reaches this face.
  bool DrawFace(int face, const Vec3& c) {
    bool any_live = false;
    for (size_t r = 0; r < roi_box_W.size() && !any_live; ++r) {
      any_live = roi_live[r] && MayCover(face, c, roi_box_W[r]);
    }
    if (!any_live) return false;
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[face].id());
    glViewport(0, 0, n, n);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    const GLuint none[4] = {IdCube::kNone, IdCube::kNone, IdCube::kNone, IdCube::kNone};
    glClearBufferuiv(GL_COLOR, 0, none);
    const GLfloat far_depth = 1.f;
    glClearBufferfv(GL_DEPTH, 0, &far_depth);
    const Eigen::Matrix4f clip = FaceClip(face, c);
    // Keep gl_FrontFacing meaning "front" on mirrored faces (as in gpu/src/panorama.cpp).
    const FaceBasis b = Basis(face);
    glFrontFace(b.S.dot(b.T.cross(b.A)) < 0 ? GL_CCW : GL_CW);
    // Depth of the visual geometry's chunks that may cover this face (per-face culling: most
    // of a room lies outside any one 90 degree face).
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    std::vector<bool> keep(geometry_box_W.size());
    for (size_t k = 0; k < keep.size(); ++k) keep[k] = MayCover(face, c, geometry_box_W[k]);
    SceneGpu::DepthCulling culling;  // as in gpu/src/panorama.cpp
    culling.eye_W = c;
    culling.clearance_m = 1.01 * std::sqrt(3.0) * params.near_m;
    scene->DrawVisualDepth(X_WL, clip, depth_program, keep, &culling);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    std::vector<bool> only(world->rois.size());
    bool any_roi = false;
    for (size_t r = 0; r < only.size(); ++r) {
      only[r] = MayCover(face, c, roi_box_W[r]);
      any_roi = any_roi || only[r];
    }
    id_program.Use();
    id_program.Set("u_center_W", Eigen::Vector3f(c.cast<float>()));
    id_program.Set("u_far_m", float(params.far_m));
    DrawOptions rois;
    rois.cull_back_faces = false;  // an ROI's back side occludes (and writes "none")
    rois.polygon_offset = true;    // Alg. 4's offset: an ROI wins over the surface it lies on
    if (any_roi) {
      scene->DrawRois(
          X_WL, clip, id_program, rois,
          [&](int r) { id_program.Set("u_offset", unsigned(roi_offset[size_t(r)])); }, only);
    }
    glFrontFace(GL_CCW);
    gl::Check("gpu/orientation_scorer/face");
    return true;
  }

  // Reads the face DrawFace drew into out (n * n ids, row j = t).
  void ReadFace(int face, uint32_t* out) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[face].id());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, n, n, read_format, GL_UNSIGNED_INT, readback.data());
    if (read_channels == 1) {
      std::memcpy(out, readback.data(), size_t(n) * n * sizeof(uint32_t));
    } else {
      for (size_t k = 0; k < size_t(n) * n; ++k) out[k] = readback[k * 4];
    }
    gl::Check("gpu/orientation_scorer/read");
  }
};

PanoramaOrientationScorer::PanoramaOrientationScorer(GlContext& ctx, const World& world,
                                                     const InfoGainParams& params,
                                                     const OrientationScorerParams& scorer)
    : OrientationScorer(world, params, scorer), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world = &world;
  m.params = params_;
  m.n = face_px();
  m.roi_offset = roi_offset_;
  ctx.MakeCurrent();
  GLint max_tex = 0, max_rb = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_tex);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  if (m.n > std::min(max_tex, max_rb)) {
    throw EnvironmentError("orientation scorer: a cube face of " + std::to_string(m.n) +
                           " px exceeds the texture/renderbuffer limit " +
                           std::to_string(std::min(max_tex, max_rb)) + " on " +
                           ctx.caps().renderer);
  }
  m.scene = std::make_unique<SceneGpu>(world);
  m.depth_program = gl::Program::Build({"ig_depth.vert", "ig_depth.frag"});
  m.id_program = gl::Program::Build({"pano_scene.vert", "oscore_ids.frag"});
  m.SetPoses(LinkPoses(world, WorldState::Initial(world)));
  m.roi_live = LiveRois(world, CoverageState::Empty(world));
  m.articulation = WorldState::Initial(world).articulation;
  m.observed.assign(total_texels_, 0);
  m.cache_entries = scorer.cache_entries;
  m.link_boxes_L = m.scene->LinkBoxes();
  m.CreateTarget();
  gl::Check("gpu/orientation_scorer/init");
}

PanoramaOrientationScorer::~PanoramaOrientationScorer() = default;

void PanoramaOrientationScorer::SetState(const WorldState& state) {
  impl_->SetPoses(LinkPoses(world_, state));
  impl_->articulation = state.articulation;
}

void PanoramaOrientationScorer::SetCoverage(const CoverageState& coverage) {
  coverage.CheckShape(world_);
  Impl& m = *impl_;
  m.scene->UploadCoverage(coverage);
  m.roi_live = LiveRois(world_, coverage);
  // The cached cubes stay valid only for a coverage that observes at least what theirs did.
  std::vector<uint8_t> observed(total_texels_, 0);
  bool superset = true;
  for (size_t r = 0; r < world_.rois.size(); ++r) {
    const size_t offset = roi_offset_[r];
    for (size_t k = 0; k < coverage.observed[r].size(); ++k) {
      observed[offset + k] = coverage.observed[r][k] ? 1 : 0;
      superset = superset && (observed[offset + k] || !m.observed[offset + k]);
    }
  }
  if (!superset) m.cubes.clear();
  m.observed = std::move(observed);
}

std::vector<IdCube> PanoramaOrientationScorer::RenderIds(const std::vector<Vec3>& positions_W) {
  std::vector<IdCube> out(positions_W.size());
  for (size_t k = 0; k < positions_W.size(); ++k) RenderIdsInto(positions_W[k], &out[k]);
  return out;
}

void PanoramaOrientationScorer::RenderIdsInto(const Vec3& c, IdCube* cube) {
  Impl& m = *impl_;
  const size_t face_size = size_t(m.n) * m.n;
  cube->face_px = m.n;
  cube->position_W = c;
  cube->ids.resize(6 * face_size);
  if (m.cache_entries == 0) {
    m.RenderFaces(c, kAllCubeFaces, cube);
    return;
  }
  const Impl::CubeKey key{{c.x(), c.y(), c.z()}, m.articulation};
  auto it = m.cubes.find(key);
  uint8_t fresh = 0;  // faces drawn for this call: already in *cube
  if (it == m.cubes.end()) {
    // Only the faces that a moved link can reach are drawn again (as in the panorama cache).
    uint8_t faces = kAllCubeFaces;
    const Impl::CachedCube* base = m.UpdateBase(key.position, &faces);
    fresh = faces;
    const uint8_t drawn = m.RenderFaces(c, faces, cube);
    Impl::CachedCube e;
    e.X_WL = m.X_WL;
    for (int face = 0; face < 6; ++face) {
      if (!(faces & (1u << face))) {
        e.pixels[face] = base->pixels[face];
        e.ids[face] = base->ids[face];
        continue;
      }
      if (!(drawn & (1u << face))) continue;
      const uint32_t* ids = cube->ids.data() + size_t(face) * face_size;
      for (uint32_t k = 0; k < uint32_t(face_size); ++k) {
        if (ids[k] == IdCube::kNone) continue;
        e.pixels[face].push_back(k);
        e.ids[face].push_back(ids[k]);
      }
    }
    it = m.cubes.emplace(key, std::move(e)).first;
  }
  it->second.last_use = ++m.use_clock;
  for (int face = 0; face < 6; ++face) {
    if (fresh & (1u << face)) continue;
    uint32_t* out = cube->ids.data() + size_t(face) * face_size;
    std::fill(out, out + face_size, IdCube::kNone);
    const std::vector<uint32_t>& pixels = it->second.pixels[face];
    const std::vector<uint32_t>& ids = it->second.ids[face];
    for (size_t k = 0; k < ids.size(); ++k) {
      if (!m.observed[ids[k]]) out[pixels[k]] = ids[k];
    }
  }
  m.Evict();
}

// ---- CPU id cube -----------------------------------------------------------------------------

struct PanoramaOrientationScorerRaycast::Impl {
  const World* world = nullptr;
  InfoGainParams params;
  double eps_m = 1e-4;
  int n = 0;
  std::vector<Vec3> dirs;  // per cube pixel
  struct RoiTriangle {
    int roi = -1;  // -1: not an ROI triangle
    Eigen::Vector2d uv0, uv1, uv2;
  };
  std::vector<detail::Triangle> tris;  // world frame, in Build's input order
  std::vector<RoiTriangle> info;       // same order
  detail::Bvh bvh;
  std::vector<Iso3> X_WL;
  CoverageState coverage;
  std::vector<uint32_t> roi_offset;

  void Append(const TriangleMesh& mesh, const Iso3& X, int roi) {
    const bool has_uv = roi >= 0 && mesh.uvs.size() == mesh.positions.size();
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
      const Vec3 a = X * mesh.positions[i0].cast<double>();
      const Vec3 b = X * mesh.positions[i1].cast<double>();
      const Vec3 c = X * mesh.positions[i2].cast<double>();
      if ((b - a).cross(c - a).squaredNorm() == 0.0) continue;
      tris.push_back({a, b - a, c - a});
      RoiTriangle r;
      if (has_uv) {
        r.roi = roi;
        r.uv0 = mesh.uvs[i0].cast<double>();
        r.uv1 = mesh.uvs[i1].cast<double>();
        r.uv2 = mesh.uvs[i2].cast<double>();
      }
      info.push_back(r);
    }
  }

  void Rebuild() {
    tris.clear();
    info.clear();
    for (const Geometry& g : world->geometries) {
      if (!g.visual) continue;
      Append(world->meshes[size_t(g.mesh)], X_WL[size_t(g.link)], -1);
    }
    for (size_t r = 0; r < world->rois.size(); ++r) {
      Append(world->rois[r].mesh, X_WL[size_t(world->rois[r].link)], int(r));
    }
    bvh.Build(tris);  // a copy: tris keeps Build's input order for the hit index
    bvh.SetMaxBias(eps_m);
  }

  uint32_t Trace(const Vec3& c, const Vec3& d) const {
    // The GL near plane clips along the face axis: ignore what is nearer than near_m there.
    const double axis = d.cwiseAbs().maxCoeff();
    const double s_min = params.near_m / axis;
    const double s_max = params.far_m - s_min;
    if (s_max <= 0.0) return IdCube::kNone;
    const Vec3 o = c + s_min * d;
    int hit = -1;
    double s = 0.0;
    const auto bias = [&](int i) { return info[size_t(i)].roi >= 0 ? eps_m : 0.0; };
    if (!bvh.ClosestHit(o, d, s_max, bias, &hit, &s)) return IdCube::kNone;
    const RoiTriangle& r = info[size_t(hit)];
    if (r.roi < 0) return IdCube::kNone;
    const detail::Triangle& t = tris[size_t(hit)];
    if (t.e1.cross(t.e2).dot(d) >= 0.0) return IdCube::kNone;  // back face (or edge-on)
    // Barycentrics of the hit point: p - a = beta e1 + gamma e2.
    const Vec3 w = o + s * d - t.a;
    const double d00 = t.e1.dot(t.e1), d01 = t.e1.dot(t.e2), d11 = t.e2.dot(t.e2);
    const double d20 = w.dot(t.e1), d21 = w.dot(t.e2);
    const double den = d00 * d11 - d01 * d01;
    const double beta = (d11 * d20 - d01 * d21) / den, gamma = (d00 * d21 - d01 * d20) / den;
    const Eigen::Vector2d uv = r.uv0 + beta * (r.uv1 - r.uv0) + gamma * (r.uv2 - r.uv0);
    const RoiSurface& roi = world->rois[size_t(r.roi)];
    const int W = roi.texture_width, H = roi.texture_height;
    const int i = std::clamp(int(std::floor(uv.x() * W)), 0, W - 1);
    const int j = std::clamp(int(std::floor(uv.y() * H)), 0, H - 1);
    const size_t k = size_t(j) * W + i;
    if (!roi.texel_mask[k] || coverage.observed[size_t(r.roi)][k]) return IdCube::kNone;
    return roi_offset[size_t(r.roi)] + uint32_t(k);
  }
};

PanoramaOrientationScorerRaycast::PanoramaOrientationScorerRaycast(
    const World& world, const InfoGainParams& params, const OrientationScorerParams& scorer,
    double occlusion_epsilon_m)
    : OrientationScorer(world, params, scorer), impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world = &world;
  m.params = params_;
  m.eps_m = occlusion_epsilon_m;
  m.n = face_px();
  m.roi_offset = roi_offset_;
  m.dirs.resize(size_t(6) * m.n * m.n);
  for (int face = 0; face < 6; ++face) {
    for (int j = 0; j < m.n; ++j) {
      for (int i = 0; i < m.n; ++i) {
        m.dirs[(size_t(face) * m.n + j) * m.n + i] = CubeTexelDirection(face, i, j, m.n);
      }
    }
  }
  m.coverage = CoverageState::Empty(world);
  SetState(WorldState::Initial(world));
}

PanoramaOrientationScorerRaycast::~PanoramaOrientationScorerRaycast() = default;

void PanoramaOrientationScorerRaycast::SetState(const WorldState& state) {
  impl_->X_WL = LinkPoses(world_, state);
  impl_->Rebuild();
}

void PanoramaOrientationScorerRaycast::SetCoverage(const CoverageState& coverage) {
  coverage.CheckShape(world_);
  impl_->coverage = coverage;
}

std::vector<IdCube> PanoramaOrientationScorerRaycast::RenderIds(
    const std::vector<Vec3>& positions_W) {
  const Impl& m = *impl_;
  std::vector<IdCube> out;
  for (const Vec3& c : positions_W) {
    IdCube cube;
    cube.face_px = m.n;
    cube.position_W = c;
    cube.ids.resize(m.dirs.size());
    for (size_t k = 0; k < m.dirs.size(); ++k) cube.ids[k] = m.Trace(c, m.dirs[k]);
    out.push_back(std::move(cube));
  }
  return out;
}

}  // namespace articover::gpu
