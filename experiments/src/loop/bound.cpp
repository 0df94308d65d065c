// The coverable bound (articover/experiments/bound.h, docs/observation.md).
#include "articover/experiments/bound.h"
#include "articover/experiments/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>

#include <unistd.h>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/gpu/context.h"
#include "articover/gpu/navigation.h"
#include "bound_views.h"

namespace articover::experiments {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

namespace detail {

std::vector<bool> MovedLinks(const World& w, int object) {
  std::vector<bool> moved(w.links.size(), false);
  moved[size_t(w.joints[size_t(w.objects[size_t(object)].joint)].child_link)] = true;
  for (bool changed = true; changed;) {
    changed = false;
    for (const Joint& j : w.joints) {
      if (moved[size_t(j.parent_link)] && !moved[size_t(j.child_link)]) {
        moved[size_t(j.child_link)] = changed = true;
      }
    }
  }
  return moved;
}

WorldState ClosedState(const World& w) {
  WorldState s = WorldState::Initial(w);
  std::fill(s.articulation.begin(), s.articulation.end(), 0.0);
  return s;
}

std::string Fnv::Hex() const {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

namespace {

AlignedBox3 LinksBox(const World& w, const std::vector<bool>& links, const WorldState& s) {
  const std::vector<Iso3> X_WL = LinkPoses(w, s);
  AlignedBox3 box;
  auto add = [&](const TriangleMesh& m, int link) {
    if (!links[size_t(link)]) return;
    for (const Vec3f& p : m.positions) box.extend(X_WL[size_t(link)] * p.cast<double>());
  };
  for (const Geometry& g : w.geometries) add(w.meshes[size_t(g.mesh)], g.link);
  for (const RoiSurface& r : w.rois) add(r.mesh, r.link);
  return box;
}

std::vector<BoundConfig> Configurations(const World& w, const BoundParams& p) {
  std::vector<BoundConfig> out;
  const WorldState closed = ClosedState(w);
  BoundConfig c0;
  c0.out.label = "closed";
  c0.out.articulation = closed.articulation;
  c0.everything = true;
  out.push_back(c0);
  const double widest = *std::max_element(p.openings.begin(), p.openings.end());
  std::vector<AlignedBox3> swept(w.objects.size());
  for (size_t k = 0; k < w.objects.size(); ++k) {
    const std::vector<bool> links = MovedLinks(w, int(k));
    for (double o : p.openings) {
      WorldState s = closed;
      s.articulation[k] = o;
      BoundConfig c;
      c.objects = {int(k)};
      c.out.label = w.objects[k].name + "=" + Num(o);
      c.out.articulation = s.articulation;
      c.moved = LinksBox(w, links, closed).extend(LinksBox(w, links, s));
      if (o == widest) swept[k] = c.moved;
      out.push_back(c);
    }
  }
  for (size_t a = 0; a < w.objects.size(); ++a) {
    for (size_t b = a + 1; b < w.objects.size(); ++b) {
      AlignedBox3 near = swept[a];
      near.min().array() -= p.pair_gap_m;
      near.max().array() += p.pair_gap_m;
      if (swept[a].isEmpty() || swept[b].isEmpty() || !near.intersects(swept[b])) continue;
      BoundConfig c;
      c.objects = {int(a), int(b)};
      c.out.articulation = closed.articulation;
      c.out.articulation[a] = c.out.articulation[b] = widest;
      c.out.label =
          w.objects[a].name + "=" + Num(widest) + "+" + w.objects[b].name + "=" + Num(widest);
      c.moved = swept[a];
      c.moved.extend(swept[b]);
      out.push_back(c);
    }
  }
  return out;
}

// Lattice positions (x, y) of a configuration: its free cells in a reachable region, on the
// lattice of the spacing, that the robot can reach with every object closed (`reach`, per cell;
// empty: every free cell). Not "reachable in the configuration": an open door can cut the room
// in two, and the robot then stands on the far side by going there first and opening the door
// from there. `coarse` marks every other lattice point in x and y.
using Position = LatticePosition;

// Per cell: reachable from the robot's start in state s (empty when the start is not passable,
// then every free cell counts).
std::vector<bool> Reach(const World& w, gpu::Navigator& nav, const WorldState& s) {
  gpu::NavigationMaps m;
  try {
    m = nav.Compute(s, Vec2(w.robot.initial_pose.x, w.robot.initial_pose.y),
                    gpu::SourceMode::kSnap);
  } catch (const InputError&) {
    return {};
  }
  std::vector<bool> reach(size_t(nav.geometry().width) * size_t(nav.geometry().height));
  for (size_t c = 0; c < reach.size(); ++c) reach[c] = m.Reachable(int(c));
  return reach;
}

std::vector<Position> Lattice(const World& w, gpu::Navigator& nav, const WorldState& s,
                              const std::vector<bool>& reach, double spacing_m) {
  const gpu::GridGeometry& g = nav.geometry();
  const gpu::NavigationMaps m = nav.ComputeCostmap(s);
  const int k = std::max(1, int(std::lround(spacing_m / g.resolution_m)));
  std::vector<Position> out;
  for (int y = 0; y < g.height; y += k) {
    for (int x = 0; x < g.width; x += k) {
      const int cell = g.Index(x, y);
      if (m.costmap.nav2.data[size_t(cell)] > 252) continue;
      if (!reach.empty() && !reach[size_t(cell)]) continue;
      const Vec2 c = g.CellCenter(x, y);
      for (const ReachableSurface& r : w.reachable) {
        if (r.kind != ReachableSurface::Kind::kPlane || !r.region.contains(c)) continue;
        out.push_back({c, r.z_min, r.z_max, (x / k) % 2 == 0 && (y / k) % 2 == 0});
        break;
      }
    }
  }
  return out;
}

std::vector<double> Heights(const Position& p, int n) {
  if (n <= 1 || p.z_max <= p.z_min) return {0.5 * (p.z_min + p.z_max)};
  std::vector<double> z;
  for (int i = 0; i < n; ++i) z.push_back(p.z_min + (p.z_max - p.z_min) * i / (n - 1));
  return z;
}

// Cube faces when the tilt range lets the camera look straight up and down, else the robot
// camera on a half-FOV grid.
Orientations MakeOrientations(const World& w, const BoundParams& p) {
  Orientations o;
  o.camera.mode = p.mode;
  o.camera.max_incidence_deg = p.max_incidence_deg;
  const CameraIntrinsics& c = w.robot.camera;
  const double half_v = 0.5 * c.fov_v_rad();
  if (w.robot.tilt_max_rad + half_v >= 0.5 * std::numbers::pi - 1e-9 &&
      w.robot.tilt_min_rad - half_v <= -0.5 * std::numbers::pi + 1e-9) {
    o.camera.width_px = o.camera.height_px = p.face_px;
    o.camera.fov_h_rad = o.camera.fov_v_rad = 0.5 * std::numbers::pi;
    for (int k = 0; k < 4; ++k) o.yaw_pitch.emplace_back(0.5 * std::numbers::pi * k, 0.0);
    o.yaw_pitch.emplace_back(0.0, 0.5 * std::numbers::pi);
    o.yaw_pitch.emplace_back(0.0, -0.5 * std::numbers::pi);
    return o;
  }
  o.camera.width_px = p.face_px;
  o.camera.height_px = std::max(2, int(std::lround(p.face_px * c.height / double(c.width))));
  const int ny = std::max(1, int(std::ceil(2.0 * std::numbers::pi / (0.5 * c.fov_h_rad))));
  const double span = w.robot.tilt_max_rad - w.robot.tilt_min_rad;
  const int np = std::max(1, int(std::ceil(span / half_v)) + 1);
  for (int i = 0; i < ny; ++i) {
    for (int j = 0; j < np; ++j) {
      const double pitch =
          np == 1 ? w.robot.tilt_min_rad : w.robot.tilt_min_rad + span * j / (np - 1);
      o.yaw_pitch.emplace_back(2.0 * std::numbers::pi * i / ny, pitch);
    }
  }
  return o;
}

// Whether the frustum of X_WC (fov h x v, range far) can see any point of box.
bool SeesBox(const Iso3& X_WC, const gpu::InfoGainParams& cam, const AlignedBox3& box) {
  if (box.isEmpty()) return false;
  const Vec3 eye = X_WC.translation();
  if (box.exteriorDistance(eye) > cam.far_m) return false;
  if (box.contains(eye)) return true;
  const Iso3 X_CW = X_WC.inverse(Eigen::Isometry);
  const double th = std::tan(0.5 * cam.fov_h_rad), tv = std::tan(0.5 * cam.fov_v_rad);
  int out[5] = {0, 0, 0, 0, 0};  // behind, left, right, below, above
  for (int k = 0; k < 8; ++k) {
    const Vec3 q = X_CW * box.corner(AlignedBox3::CornerType(k));
    out[0] += q.x() <= 0.0;
    out[1] += q.y() > q.x() * th;
    out[2] += -q.y() > q.x() * th;
    out[3] += -q.z() > q.x() * tv;
    out[4] += q.z() > q.x() * tv;
  }
  for (int n : out) {
    if (n == 8) return false;
  }
  return true;
}

}  // namespace

BoundViews MakeBoundViews(const World& world, gpu::Navigator& nav, const BoundParams& params) {
  BoundViews v;
  v.configs = Configurations(world, params);
  v.orientations = MakeOrientations(world, params);
  const std::vector<bool> reach = [&] {
    WorldState s = WorldState::Initial(world);
    s.articulation = v.configs.front().out.articulation;  // all closed
    return Reach(world, nav, s);
  }();
  for (const BoundConfig& c : v.configs) {
    WorldState s = WorldState::Initial(world);
    s.articulation = c.out.articulation;
    v.lattice.push_back(Lattice(world, nav, s, reach, params.spacing_m));
  }
  return v;
}

int64_t RenderPass(gpu::InfoGainEvaluator& ig, const BoundConfig& c,
                   const std::vector<LatticePosition>& pos, bool coarse, const Orientations& o,
                   int height_samples, int* positions) {
  int64_t added = 0;
  int views = 0;
  for (const Position& p : pos) {
    if (p.coarse != coarse) continue;
    bool used = false;
    for (double z : Heights(p, height_samples)) {
      for (const auto& [yaw, pitch] : o.yaw_pitch) {
        const Iso3 X = gpu::CameraPoseYawPitch(Vec3(p.xy.x(), p.xy.y(), z), yaw, pitch);
        if (!c.everything && !SeesBox(X, ig.params(), c.moved)) continue;
        added += ig.Commit(X);
        used = true;
        // The evaluator tests only the texels of blocks that had an unobserved texel at its
        // last SetCoverage, and commits do not update that: handing it its own coverage back
        // (an exact round trip) lets the views after skip what the views before observed.
        if (++views % 32 == 0) ig.SetCoverage(ig.Coverage());
      }
    }
    *positions += used ? 1 : 0;
  }
  return added;
}

fs::path CacheRoot() {
  if (const char* d = std::getenv("ARTICOVER_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return fs::path(d) / "articover";
  if (const char* d = std::getenv("HOME"); d && *d) return fs::path(d) / ".cache" / "articover";
  return fs::temp_directory_path() / "articover-cache";
}

}  // namespace detail

void BoundParams::Validate() const {
  auto bad = [](const std::string& f, const std::string& why) {
    throw InputError("", "bound." + f, why);
  };
  if (!(spacing_m > 0.0 && spacing_m <= 10.0)) bad("spacing_m", "must be in (0, 10] m");
  if (height_samples < 1 || height_samples > 20) bad("height_samples", "must be in [1, 20]");
  if (face_px < 8 || face_px > 4096) bad("face_px", "must be in [8, 4096]");
  if (openings.empty()) bad("openings", "needs at least one opening");
  for (double o : openings) {
    if (!(o > 0.0 && o <= 1.0)) bad("openings", "every opening must be in (0, 1], got " + Num(o));
  }
  if (!(pair_gap_m >= 0.0)) bad("pair_gap_m", "must be >= 0");
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0))
    bad("max_incidence_deg", "must be in (0, 90]");
}

json BoundParams::ToJson() const {
  return {{"spacing_m", spacing_m},
          {"height_samples", height_samples},
          {"face_px", face_px},
          {"openings", openings},
          {"pair_gap_m", pair_gap_m},
          {"ig_mode", gpu::IgModeName(mode)},
          {"max_incidence_deg", max_incidence_deg}};
}

double Bound::Fraction() const {
  return total_texels > 0 ? double(coverable_texels) / double(total_texels)
                          : std::numeric_limits<double>::quiet_NaN();
}

Bound ComputeBound(const World& world, gpu::GlContext& gl, const BoundParams& params) {
  params.Validate();
  const auto t0 = std::chrono::steady_clock::now();
  Bound b;
  b.params = params;
  b.key = BoundKey(world, params);
  b.total_texels = world.TotalRoiTexels();
  // The evaluator before the navigator, as always (GL objects in the same order).
  gpu::InfoGain ig(gl, world, detail::MakeOrientations(world, params).camera);
  gpu::Navigator nav(&gl, world);
  detail::BoundViews views = detail::MakeBoundViews(world, nav, params);
  std::vector<detail::BoundConfig>& configs = views.configs;
  // Coarse lattice points of every configuration first: their union is the bound at twice
  // the spacing; then the remaining points complete the bound at the spacing.
  for (bool coarse : {true, false}) {
    for (size_t i = 0; i < configs.size(); ++i) {
      WorldState s = WorldState::Initial(world);
      s.articulation = configs[i].out.articulation;
      ig.SetState(s);
      configs[i].out.new_texels +=
          detail::RenderPass(ig, configs[i], views.lattice[i], coarse, views.orientations,
                             params.height_samples, &configs[i].out.positions);
    }
    if (coarse) b.coverable_texels_coarse = ig.Coverage().ObservedTexels();
  }
  b.mask = ig.Coverage();
  b.coverable_texels = b.mask.ObservedTexels();
  for (size_t r = 0; r < world.rois.size(); ++r) {
    b.roi_total.push_back(world.rois[r].texel_count);
    int64_t n = 0;
    for (uint8_t v : b.mask.observed[r]) n += v;
    b.roi_coverable.push_back(n);
  }
  for (detail::BoundConfig& c : configs) {
    c.out.coverable_texels = c.everything ? c.out.new_texels : -1;
    b.configurations.push_back(c.out);
  }
  b.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

namespace {

using detail::Fnv;

constexpr const char* kFormat = "articover-bound/3";

}  // namespace

std::string BoundKey(const World& w, const BoundParams& p) {
  Fnv f;
  f.Str(kFormat);
  f.Str(p.ToJson().dump());
  for (const TriangleMesh& m : w.meshes) f.Mesh(m);
  for (const Geometry& g : w.geometries)
    f.Pod(g.link), f.Pod(g.mesh), f.Pod(g.role), f.Pod(g.visual);
  for (const Joint& j : w.joints) {
    f.Pod(j.type), f.Pod(j.parent_link), f.Pod(j.child_link), f.Pod(j.axis);
    f.Bytes(j.X_PJ.matrix().data(), 16 * sizeof(double));
    f.Pod(j.default_position);
  }
  for (const ArticulatedObject& o : w.objects) f.Pod(o.joint), f.Pod(o.q_closed), f.Pod(o.q_open);
  for (const RoiSurface& r : w.rois) {
    f.Pod(r.link), f.Mesh(r.mesh), f.Pod(r.texture_width), f.Pod(r.texture_height);
    f.Bytes(r.texel_mask.data(), r.texel_mask.size());
  }
  for (const ReachableSurface& r : w.reachable) {
    f.Pod(r.kind), f.Pod(r.region.min()), f.Pod(r.region.max()), f.Pod(r.z_min), f.Pod(r.z_max);
  }
  const Robot& rb = w.robot;
  f.Pod(rb.footprint_radius_m), f.Pod(rb.camera.fov_h_rad), f.Pod(rb.camera.width);
  f.Pod(rb.camera.height), f.Pod(rb.camera.near_m), f.Pod(rb.camera.far_m);
  f.Pod(rb.tilt_min_rad), f.Pod(rb.tilt_max_rad), f.Pod(rb.height_band_min_m);
  f.Pod(rb.height_band_max_m), f.Pod(rb.initial_pose), f.Pod(w.grid), f.Pod(w.floor_z);
  return f.Hex();
}

namespace {

fs::path MaskPath(const fs::path& dir, size_t r) {
  return dir / ("mask_" + std::to_string(r) + ".png");
}

}  // namespace

void WriteBound(const fs::path& dir, const World& world, const Bound& b) {
  fs::create_directories(dir);
  json rois = json::array();
  for (size_t r = 0; r < world.rois.size(); ++r) {
    const RoiSurface& roi = world.rois[r];
    rois.push_back({{"name", roi.name},
                    {"total_texels", b.roi_total[r]},
                    {"coverable_texels", b.roi_coverable[r]},
                    {"mask", MaskPath(dir, r).filename().string()}});
    Image img(roi.texture_width, roi.texture_height);
    for (int j = 0; j < roi.texture_height; ++j) {
      for (int i = 0; i < roi.texture_width; ++i) {
        const size_t k = size_t(j) * roi.texture_width + i;
        const uint8_t v = !roi.texel_mask[k] ? 0 : (b.mask.observed[r][k] ? 255 : 96);
        uint8_t* px = img.pixel(i, j);
        px[0] = px[1] = px[2] = v;
        px[3] = 255;
      }
    }
    WritePng(MaskPath(dir, r), img);
  }
  json configs = json::array();
  for (const BoundConfiguration& c : b.configurations) {
    configs.push_back(
        {{"label", c.label},
         {"articulation", c.articulation},
         {"positions", c.positions},
         {"new_texels", c.new_texels},
         {"coverable_texels", c.coverable_texels >= 0 ? json(c.coverable_texels) : json(nullptr)}});
  }
  const double coarse_spacing = 2.0 * b.params.spacing_m;
  json j = {
      {"format", kFormat},
      {"key", b.key},
      {"world", world.name},
      {"total_texels", b.total_texels},
      {"coverable_texels", b.coverable_texels},
      {"coverable_fraction", b.total_texels > 0 ? json(b.Fraction()) : json(nullptr)},
      {"params", b.params.ToJson()},
      {"lattice",
       {{"spacing_m", b.params.spacing_m},
        {"coverable_texels", b.coverable_texels},
        {"coarse_spacing_m", coarse_spacing},
        {"coarse_coverable_texels", b.coverable_texels_coarse},
        {"coarse_missing_fraction",
         b.coverable_texels > 0 ? json(double(b.coverable_texels - b.coverable_texels_coarse) /
                                       double(b.coverable_texels))
                                : json(nullptr)}}},
      {"rois", rois},
      {"configurations", configs},
      {"wall_s", b.wall_s}};
  const fs::path tmp = dir / "bound.json.tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw InputError(tmp.string(), "", "cannot write");
  }
  fs::rename(tmp, dir / "bound.json");
}

Bound ReadBound(const fs::path& dir, const World& world) {
  const fs::path file = dir / "bound.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot read");
  Bound b;
  try {
    const json j = json::parse(in);
    if (j.at("format") != kFormat)
      throw InputError(file.string(), "format", "not " + std::string(kFormat));
    b.key = j.at("key").get<std::string>();
    b.total_texels = j.at("total_texels").get<int64_t>();
    b.coverable_texels = j.at("coverable_texels").get<int64_t>();
    b.coverable_texels_coarse = j.at("lattice").at("coarse_coverable_texels").get<int64_t>();
    b.wall_s = j.at("wall_s").get<double>();
    const json& rois = j.at("rois");
    if (rois.size() != world.rois.size() || b.total_texels != world.TotalRoiTexels()) {
      throw InputError(file.string(), "rois", "does not match the world's ROIs");
    }
    b.mask = CoverageState::Empty(world);
    for (size_t r = 0; r < world.rois.size(); ++r) {
      b.roi_total.push_back(rois[r].at("total_texels").get<int64_t>());
      b.roi_coverable.push_back(rois[r].at("coverable_texels").get<int64_t>());
      const Image img = ReadPng(dir / rois[r].at("mask").get<std::string>());
      const RoiSurface& roi = world.rois[r];
      if (img.width != roi.texture_width || img.height != roi.texture_height) {
        throw InputError(file.string(), "rois[" + std::to_string(r) + "].mask", "wrong size");
      }
      for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
          const size_t k = size_t(y) * img.width + x;
          b.mask.observed[r][k] = roi.texel_mask[k] && img.At(x, y)[0] > 128 ? 1 : 0;
        }
      }
    }
    for (const json& c : j.at("configurations")) {
      BoundConfiguration bc;
      bc.label = c.at("label").get<std::string>();
      bc.articulation = c.at("articulation").get<std::vector<double>>();
      bc.positions = c.at("positions").get<int>();
      bc.new_texels = c.at("new_texels").get<int64_t>();
      bc.coverable_texels =
          c.at("coverable_texels").is_null() ? -1 : c.at("coverable_texels").get<int64_t>();
      b.configurations.push_back(bc);
    }
  } catch (const json::exception& e) {
    throw InputError(file.string(), "", std::string("invalid bound file: ") + e.what());
  }
  if (b.mask.ObservedTexels() != b.coverable_texels) {
    throw InputError(file.string(), "coverable_texels", "does not match its masks");
  }
  return b;
}

Bound CachedBound(const World& world, gpu::GlContext& gl, const BoundParams& params, bool* cached) {
  const std::string key = BoundKey(world, params);
  const fs::path dir = detail::CacheRoot() / "bounds" / key;
  if (fs::exists(dir / "bound.json")) {
    try {
      Bound b = ReadBound(dir, world);
      if (b.key == key) {
        b.params = params;
        if (cached) *cached = true;
        return b;
      }
    } catch (const InputError&) {
      // A damaged or foreign entry is recomputed below, never used.
    }
  }
  Bound b = ComputeBound(world, gl, params);
  // Written beside and renamed into place, so that parallel runs never read half a bound.
  const fs::path tmp =
      detail::CacheRoot() / "bounds" / (key + ".tmp." + std::to_string(::getpid()));
  try {
    WriteBound(tmp, world, b);
    fs::remove_all(dir);
    fs::rename(tmp, dir);
  } catch (const std::exception&) {
    fs::remove_all(tmp);  // an unwritable cache only costs the next run the computation
  }
  if (cached) *cached = false;
  return b;
}

void RequireRoiTexels(const World& world) {
  if (world.TotalRoiTexels() > 0) return;
  if (world.auto_request.rois != AutoRequest::Rois::kOff) {
    throw InputError(world.source.string(), "rois",
                     "the world has no ROI texel: it marks none and no reachable camera pose sees "
                     "a surface that opening an object reveals (mark ROIs in a world YAML, "
                     "docs/world-format.md)");
  }
  throw InputError(world.source.string(), "rois",
                   "the world has no ROI texel: there is nothing to cover (ROIs are marked in a "
                   "world YAML, docs/world-format.md)");
}

std::string UncoverableMessage(const World& world) {
  return world.source.string() +
         ": rois: no ROI texel can be observed from any reachable camera "
         "pose in any configuration; coverage_of_coverable is undefined";
}

// The coverable bound of the run's observation model (computed once, then from the cache):
// the denominator of coverage_of_coverable and the base of coverage:F and min_gain_fraction.
void AttachCoverableBound(const World& world, gpu::GlContext& gl, const planner::PlannerParams& pp,
                          bool quiet, ClosedLoopOptions& opt) {
  BoundParams bp;
  bp.mode = gpu::ParseIgMode(pp.ig_mode, "ig_mode");
  bp.max_incidence_deg = pp.max_incidence_deg;
  const std::string key = BoundKey(world, bp);
  if (!quiet) {
    std::fprintf(stderr, "coverable bound %s: from the cache or computed now (--no-bound skips)\n",
                 key.c_str());
  }
  bool cached = false;
  Bound b = CachedBound(world, gl, bp, &cached);
  opt.bound = {{"key", b.key}, {"params", bp.ToJson()}};
  if (b.coverable_texels <= 0) {
    std::fprintf(stderr, "%s\n", UncoverableMessage(world).c_str());
    opt.coverable_texels = 0;
    return;
  }
  opt.coverable_texels = b.coverable_texels;
  opt.coverable_mask = std::move(b.mask);
  if (!quiet) {
    std::fprintf(
        stderr, "coverable bound: %lld of %lld ROI texels (%s)\n",
        static_cast<long long>(b.coverable_texels), static_cast<long long>(b.total_texels),
        cached ? "cached" : ("computed in " + std::to_string(int(b.wall_s + 0.5)) + " s").c_str());
  }
}

}  // namespace articover::experiments
