// Automatic ROIs and articulations (articover/experiments/auto_world.h, docs/world-format.md).
#include "articover/experiments/auto_world.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/gpu/context.h"
#include "articover/gpu/info_gain.h"
#include "articover/gpu/navigation.h"
#include "articover/sim/roi_atlas.h"
#include "bound_views.h"

namespace articover::experiments {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Masks = std::vector<std::vector<uint8_t>>;

constexpr const char* kFormat = "articover-auto-world/2";
// A part closer than this above a surface rests on it or slides over it (UnderMovingParts).
constexpr double kRestingGapM = 0.05;
// A candidate triangle this close to the floor height is the floor.
constexpr double kFloorToleranceM = 0.01;

std::string ChooseBackend(const std::string& requested, gpu::GlContext* gl) {
  if (requested == "auto") return gl && gl->caps().compute ? "gles" : "cpu-raycast";
  if (requested == "gles" && !gl) {
    throw InputError("", "auto_world.backend", "gles needs a GL context");
  }
  if (requested == "gles" || requested == "cpu-raycast") return requested;
  throw InputError("", "auto_world.backend",
                   "unknown backend '" + requested + "' (want auto, gles or cpu-raycast)");
}

// ---- candidates -------------------------------------------------------------------------

// The candidate triangles of one link (link frame): its visual geometry but the floor's (the
// floor role, or a triangle lying at the floor height: a bare URDF's floor slab has no role),
// with `faces: up` only those whose closed-state world normal points up.
TriangleMesh LinkCandidates(const World& w, int link, const Iso3& X_WL, bool all_faces) {
  auto on_floor = [&](const Vec3f& a, const Vec3f& b, const Vec3f& c) {
    for (const Vec3f& p : {a, b, c}) {
      if (std::abs((X_WL * p.cast<double>()).z() - w.floor_z) > kFloorToleranceM) return false;
    }
    return true;
  };
  TriangleMesh out;
  out.name = "auto/" + w.links[size_t(link)].name;
  for (const Geometry& g : w.geometries) {
    if (g.link != link || !g.visual || g.role == GeometryRole::kFloor) continue;
    const TriangleMesh& m = w.meshes[size_t(g.mesh)];
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      const Vec3f& a = m.positions[m.indices[t]];
      const Vec3f& b = m.positions[m.indices[t + 1]];
      const Vec3f& c = m.positions[m.indices[t + 2]];
      const Vec3 n = X_WL.linear() * (b - a).cross(c - a).cast<double>();
      if (!(n.norm() > 0.0)) continue;
      if (!all_faces && n.z() < kAutoRoiUpCos * n.norm()) continue;
      if (on_floor(a, b, c)) continue;
      for (const Vec3f& p : {a, b, c}) {
        out.indices.push_back(uint32_t(out.positions.size()));
        out.positions.push_back(p);
      }
    }
  }
  return out;
}

// ---- the moving parts -------------------------------------------------------------------

// The middle extent of object k's moving part: the box of its moved links' visual geometry in
// the frame of the joint's child link, closed.
double PartMiddleExtent(const World& w, int k, const std::vector<Iso3>& X_WL) {
  const std::vector<bool> moved = detail::MovedLinks(w, k);
  const int child = w.joints[size_t(w.objects[size_t(k)].joint)].child_link;
  const Iso3 X_CW = X_WL[size_t(child)].inverse(Eigen::Isometry);
  AlignedBox3 box;
  for (const Geometry& g : w.geometries) {
    if (!moved[size_t(g.link)] || !g.visual) continue;
    const Iso3 X = X_CW * X_WL[size_t(g.link)];
    for (const Vec3f& p : w.meshes[size_t(g.mesh)].positions) box.extend(X * p.cast<double>());
  }
  if (box.isEmpty()) return 0.0;
  std::array<double, 3> s = {box.sizes().x(), box.sizes().y(), box.sizes().z()};
  std::sort(s.begin(), s.end());
  return s[1];
}

std::vector<double> PartExtents(const World& w) {
  const std::vector<Iso3> X_WL = LinkPoses(w, detail::ClosedState(w));
  std::vector<double> out;
  for (size_t k = 0; k < w.objects.size(); ++k) out.push_back(PartMiddleExtent(w, int(k), X_WL));
  return out;
}

// ---- masks ------------------------------------------------------------------------------

void OrInto(Masks& a, const Masks& b) {
  for (size_t r = 0; r < a.size(); ++r) {
    for (size_t t = 0; t < a[r].size(); ++t) a[r][t] |= b[r][t];
  }
}

// a and not b.
Masks AndNot(const Masks& a, const Masks& b) {
  Masks out = a;
  for (size_t r = 0; r < a.size(); ++r) {
    for (size_t t = 0; t < a[r].size(); ++t) out[r][t] = a[r][t] && !b[r][t] ? 1 : 0;
  }
  return out;
}

double AreaM2(const World& w, const Masks& m) {
  double area = 0.0;
  for (size_t r = 0; r < m.size(); ++r) {
    int64_t n = 0;
    for (uint8_t v : m[r]) n += v;
    area += double(n) / (w.rois[r].texels_per_m * w.rois[r].texels_per_m);
  }
  return area;
}

// ---- rendering --------------------------------------------------------------------------

// What the bound's views see on world.rois: per configuration from nothing observed (index 0,
// the closed configuration, stays empty), and closed. With `closed_everything` false the closed
// pass tests only the texels some open configuration sees (the others cannot be revealed).
struct Observation {
  std::vector<detail::BoundConfig> configs;
  std::vector<Masks> open;
  Masks closed;
};

void RenderConfig(gpu::InfoGainEvaluator& ig, const World& w, const detail::BoundViews& v, size_t k,
                  const BoundParams& p) {
  WorldState s = WorldState::Initial(w);
  s.articulation = v.configs[k].out.articulation;
  ig.SetState(s);
  int positions = 0;
  for (bool coarse : {true, false}) {
    detail::RenderPass(ig, v.configs[k], v.lattice[k], coarse, v.orientations, p.height_samples,
                       &positions);
  }
}

Observation Observe(const World& w, gpu::GlContext* gl, const std::string& backend,
                    const BoundParams& p, bool closed_everything) {
  gpu::GlContext* ctx = backend == "gles" ? gl : nullptr;  // CPU: the same with or without GL
  gpu::Navigator nav(ctx, w);
  const detail::BoundViews v = detail::MakeBoundViews(w, nav, p);
  std::unique_ptr<gpu::InfoGainEvaluator> ig =
      gpu::MakeInfoGain(backend, ctx, w, v.orientations.camera);
  Observation o;
  o.configs = v.configs;
  const CoverageState empty = CoverageState::Empty(w);
  o.open.assign(v.configs.size(), empty.observed);
  Masks seen = empty.observed;
  // The ray caster skips the texels whose line of sight misses the moved parts: those it would
  // see are seen closed too, so neither the revealed nor the visible texels change. (GLES
  // renders the whole view anyway.)
  auto* cpu = dynamic_cast<gpu::InfoGainRaycast*>(ig.get());
  for (size_t k = 1; k < v.configs.size(); ++k) {
    ig->SetCoverage(empty);
    if (cpu) cpu->SetSightBox(v.configs[k].moved);
    RenderConfig(*ig, w, v, k, p);
    o.open[k] = ig->Coverage().observed;
    OrInto(seen, o.open[k]);
  }
  if (cpu) cpu->SetSightBox(AlignedBox3());
  CoverageState start = empty;
  if (!closed_everything) {
    // Texels no open configuration sees start observed: the closed pass skips them.
    for (size_t r = 0; r < w.rois.size(); ++r) {
      for (size_t t = 0; t < seen[r].size(); ++t) {
        start.observed[r][t] = w.rois[r].texel_mask[t] && !seen[r][t] ? 1 : 0;
      }
    }
  }
  ig->SetCoverage(start);
  RenderConfig(*ig, w, v, 0, p);
  o.closed = AndNot(ig->Coverage().observed, start.observed);
  return o;
}

// ---- choosing objects -------------------------------------------------------------------

struct Choice {
  std::vector<bool> keep;  // per World::objects entry
  std::vector<DroppedJoint> dropped;
};

std::string Fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// Per object, the ROI it reveals: alone, plus what a pair with it reveals beyond both singles.
std::vector<double> RevealCredit(const World& w, const Observation& o,
                                 const std::vector<Masks>& revealed) {
  std::vector<int> single(w.objects.size(), -1);
  for (size_t k = 1; k < o.configs.size(); ++k) {
    if (o.configs[k].objects.size() == 1) single[size_t(o.configs[k].objects[0])] = int(k);
  }
  std::vector<Masks> credit(w.objects.size(), CoverageState::Empty(w).observed);
  for (size_t k = 1; k < o.configs.size(); ++k) {
    Masks r = revealed[k];
    const std::vector<int>& objs = o.configs[k].objects;
    if (objs.size() > 1) {
      for (int j : objs) {
        if (single[size_t(j)] >= 0) r = AndNot(r, revealed[size_t(single[size_t(j)])]);
      }
    }
    for (int j : objs) OrInto(credit[size_t(j)], r);
  }
  std::vector<double> area;
  for (const Masks& m : credit) area.push_back(AreaM2(w, m));
  return area;
}

Choice ChooseObjects(const World& w, const std::vector<double>& extent,
                     const std::vector<double>& revealed_m2) {
  Choice c;
  for (size_t k = 0; k < w.objects.size(); ++k) {
    const bool keep = !w.auto_request.articulations || extent[k] >= kBlockingPartM ||
                      revealed_m2[k] >= kMinRevealAreaM2;
    c.keep.push_back(keep);
    if (keep) continue;
    c.dropped.push_back({w.joints[size_t(w.objects[k].joint)].name,
                         "moves a part of " + Fixed(extent[k], 3) + " m (under " +
                             Fixed(kBlockingPartM, 2) + " m) that reveals " +
                             Fixed(revealed_m2[k], 4) + " m2 of ROI (under " +
                             Fixed(kMinRevealAreaM2, 2) + " m2)"});
  }
  return c;
}

// ---- the automatic ROIs -----------------------------------------------------------------

// The ROI texels of the request from the kept configurations: revealed (seen open, not closed)
// or visible (seen closed or open).
Masks RoiMasks(const World& w, const Observation& o, const std::vector<Masks>& revealed,
               const std::vector<bool>& keep) {
  const bool visible = w.auto_request.rois == AutoRequest::Rois::kVisible;
  Masks out = visible ? o.closed : CoverageState::Empty(w).observed;
  for (size_t k = 1; k < o.configs.size(); ++k) {
    bool kept = true;
    for (int j : o.configs[k].objects) kept = kept && keep[size_t(j)];
    if (kept) OrInto(out, visible ? o.open[k] : revealed[k]);
  }
  return out;
}

// Calls f(texel, p_L) for every texel centre inside triangle t of roi.mesh (the rule of
// RasterizeRoiMask, inclusive edges), p_L the centre mapped onto the triangle (link frame);
// stops when f returns false.
template <class F>
void ForTexelCentres(const RoiSurface& roi, size_t t, F&& f) {
  const TriangleMesh& m = roi.mesh;
  const int W = roi.texture_width, H = roi.texture_height;
  auto edge = [](const Vec2& a, const Vec2& b, const Vec2& p) {
    return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
  };
  Vec2 p[3];
  for (int k = 0; k < 3; ++k)
    p[k] = m.uvs[m.indices[t + k]].cast<double>().cwiseProduct(Vec2(W, H));
  const double area = edge(p[0], p[1], p[2]), s = area > 0 ? 1.0 : -1.0;
  if (area == 0.0) return;
  const double eps = 1e-9 * std::abs(area);
  const int i0 = std::max(0, int(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
  const int i1 = std::min(W - 1, int(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
  const int j0 = std::max(0, int(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
  const int j1 = std::min(H - 1, int(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const Vec2 c(i + 0.5, j + 0.5);
      const double b0 = s * edge(p[1], p[2], c), b1 = s * edge(p[2], p[0], c);
      const double b2 = s * edge(p[0], p[1], c);
      if (b0 < -eps || b1 < -eps || b2 < -eps) continue;
      const double sum = b0 + b1 + b2;
      const Vec3 p_L = (b0 * m.positions[m.indices[t]].cast<double>() +
                        b1 * m.positions[m.indices[t + 1]].cast<double>() +
                        b2 * m.positions[m.indices[t + 2]].cast<double>()) /
                       sum;
      if (!f(int32_t(j) * W + i, p_L)) return;
    }
  }
}

// Keeps the triangles of roi.mesh that hold a texel of the mask (the mask is unchanged: every
// mask texel's centre lies in a kept triangle), so that nothing but the ROI is drawn as ROI.
void PruneMesh(RoiSurface& roi) {
  const TriangleMesh& m = roi.mesh;
  TriangleMesh out;
  out.name = m.name;
  out.material = m.material;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    bool holds = false;
    ForTexelCentres(roi, t, [&](int32_t texel, const Vec3&) {
      holds = roi.texel_mask[size_t(texel)] != 0;
      return !holds;
    });
    if (!holds) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[t + k];
      out.indices.push_back(uint32_t(out.positions.size()));
      out.positions.push_back(m.positions[v]);
      if (!m.normals.empty()) out.normals.push_back(m.normals[v]);
      out.uvs.push_back(m.uvs[v]);
    }
  }
  roi.mesh = std::move(out);
}

// The moving parts' triangles (world frame, closed), bucketed by their x-y boxes, with the
// objects that move them: what lies right above a candidate texel.
struct PartTriangles {
  static constexpr double kCell = 0.1;
  struct Tri {
    Vec3 a, b, c;
    std::vector<bool> by;  // per object: moves this triangle
  };
  std::vector<Tri> tris;
  std::map<std::pair<int, int>, std::vector<size_t>> cells;

  static std::pair<int, int> Cell(double x, double y) {
    return {int(std::floor(x / kCell)), int(std::floor(y / kCell))};
  }
};

PartTriangles MovingPartTriangles(const World& w, const std::vector<Iso3>& X_WL) {
  std::vector<std::vector<bool>> moved_by(w.links.size(), std::vector<bool>(w.objects.size()));
  for (size_t k = 0; k < w.objects.size(); ++k) {
    const std::vector<bool> moved = detail::MovedLinks(w, int(k));
    for (size_t l = 0; l < w.links.size(); ++l) moved_by[l][k] = moved[l];
  }
  PartTriangles out;
  for (const Geometry& g : w.geometries) {
    const std::vector<bool>& by = moved_by[size_t(g.link)];
    if (!g.visual || std::find(by.begin(), by.end(), true) == by.end()) continue;
    const TriangleMesh& m = w.meshes[size_t(g.mesh)];
    const Iso3& X = X_WL[size_t(g.link)];
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
      PartTriangles::Tri tri{X * m.positions[m.indices[t]].cast<double>(),
                             X * m.positions[m.indices[t + 1]].cast<double>(),
                             X * m.positions[m.indices[t + 2]].cast<double>(), by};
      const auto lo = PartTriangles::Cell(std::min({tri.a.x(), tri.b.x(), tri.c.x()}),
                                          std::min({tri.a.y(), tri.b.y(), tri.c.y()}));
      const auto hi = PartTriangles::Cell(std::max({tri.a.x(), tri.b.x(), tri.c.x()}),
                                          std::max({tri.a.y(), tri.b.y(), tri.c.y()}));
      for (int x = lo.first; x <= hi.first; ++x) {
        for (int y = lo.second; y <= hi.second; ++y) out.cells[{x, y}].push_back(out.tris.size());
      }
      out.tris.push_back(std::move(tri));
    }
  }
  return out;
}

// Whether triangle t crosses the vertical segment (p.x, p.y, (p.z, p.z + h]).
bool AboveWithin(const PartTriangles::Tri& t, const Vec3& p, double h) {
  const Vec2 q = p.head<2>();
  auto edge = [](const Vec3& a, const Vec3& b, const Vec2& x) {
    return (b.x() - a.x()) * (x.y() - a.y()) - (b.y() - a.y()) * (x.x() - a.x());
  };
  const double e0 = edge(t.b, t.c, q), e1 = edge(t.c, t.a, q), e2 = edge(t.a, t.b, q);
  const double sum = e0 + e1 + e2;
  if (sum == 0.0) return false;  // vertical in x-y
  if (!((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0))) return false;
  const double z = (e0 * t.a.z() + e1 * t.b.z() + e2 * t.c.z()) / sum;
  return z > p.z() && z <= p.z() + h;
}

// Per candidate texel: a moving part lies right above it with everything closed (within
// kRestingGapM along +z; parts that move the texel's own link do not count). Such a surface is
// revealed only because the part moved off it: the floor of a carcass under its drawer, a
// runner, a box's rim under its lid. What the part holds is on the part itself.
Masks UnderMovingParts(const World& e) {
  const std::vector<Iso3> X_WL = LinkPoses(e, detail::ClosedState(e));
  const PartTriangles parts = MovingPartTriangles(e, X_WL);
  std::vector<std::vector<bool>> moved;  // per object, per link
  for (size_t k = 0; k < e.objects.size(); ++k) moved.push_back(detail::MovedLinks(e, int(k)));
  Masks out = CoverageState::Empty(e).observed;
  for (size_t r = 0; r < e.rois.size(); ++r) {
    const RoiSurface& roi = e.rois[r];
    std::vector<bool> own(e.objects.size());
    for (size_t k = 0; k < e.objects.size(); ++k) own[k] = moved[k][size_t(roi.link)];
    const Iso3& X = X_WL[size_t(roi.link)];
    for (size_t t = 0; t + 2 < roi.mesh.indices.size(); t += 3) {
      ForTexelCentres(roi, t, [&](int32_t texel, const Vec3& p_L) {
        const Vec3 p = X * p_L;
        auto it = parts.cells.find(PartTriangles::Cell(p.x(), p.y()));
        if (it == parts.cells.end()) return true;
        for (size_t i : it->second) {
          const PartTriangles::Tri& tri = parts.tris[i];
          bool other = false;
          for (size_t k = 0; k < own.size(); ++k) other = other || (tri.by[k] && !own[k]);
          if (other && AboveWithin(tri, p, kRestingGapM)) {
            out[r][size_t(texel)] = 1;
            break;
          }
        }
        return true;
      });
    }
  }
  return out;
}

// The longest side of the box of roi's texel centres (link frame).
double LongestSide(const RoiSurface& roi) {
  AlignedBox3 box;
  for (size_t t = 0; t + 2 < roi.mesh.indices.size(); t += 3) {
    ForTexelCentres(roi, t, [&](int32_t texel, const Vec3& p_L) {
      if (roi.texel_mask[size_t(texel)]) box.extend(p_L);
      return true;
    });
  }
  return box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
}

// Candidate restricted to mask; nullopt when less than kMinAutoRoiAreaM2 remains, or when it is
// narrower on average (area over its longest side) than kMinAutoRoiWidthM.
std::optional<RoiSurface> MaskedRoi(const RoiSurface& candidate, const std::vector<uint8_t>& mask) {
  RoiSurface roi = candidate;
  roi.texel_count = 0;
  for (size_t t = 0; t < mask.size(); ++t) {
    roi.texel_mask[t] = candidate.texel_mask[t] && mask[t] ? 1 : 0;
    roi.texel_count += roi.texel_mask[t];
  }
  roi.area_m2 = double(roi.texel_count) / (roi.texels_per_m * roi.texels_per_m);
  if (roi.area_m2 < kMinAutoRoiAreaM2) return std::nullopt;
  PruneMesh(roi);
  if (roi.area_m2 < kMinAutoRoiWidthM * LongestSide(roi)) return std::nullopt;
  return roi;
}

// ---- the result and its cache ----------------------------------------------------------

// What resolving decided: the automatic ROIs as candidates and masks, the objects to keep.
struct Resolution {
  std::vector<int> candidate;  // per automatic ROI: its index in AutoRoiCandidates
  Masks masks;                 // per automatic ROI, candidate layout
  Choice choice;
  std::string backend;
  double wall_s = 0.0;
  bool cached = false;
};

fs::path RoiMaskPath(const fs::path& dir, size_t i) {
  return dir / ("roi_" + std::to_string(i) + ".png");
}

void WriteResolution(const fs::path& dir, const std::string& key, const Resolution& r,
                     const std::vector<RoiSurface>& candidates) {
  fs::create_directories(dir);
  json rois = json::array();
  for (size_t i = 0; i < r.candidate.size(); ++i) {
    const RoiSurface& c = candidates[size_t(r.candidate[i])];
    Image img(c.texture_width, c.texture_height);
    for (size_t t = 0; t < r.masks[i].size(); ++t) {
      uint8_t* px = img.rgba.data() + 4 * t;
      px[0] = px[1] = px[2] = r.masks[i][t] ? 255 : 0;
      px[3] = 255;
    }
    WritePng(RoiMaskPath(dir, i), img);
    rois.push_back({{"candidate", r.candidate[i]},
                    {"name", c.name},
                    {"mask", RoiMaskPath(dir, i).filename().string()}});
  }
  json dropped = json::array();
  for (const DroppedJoint& d : r.choice.dropped) {
    dropped.push_back({{"joint", d.joint}, {"reason", d.reason}});
  }
  const json j = {{"format", kFormat},  {"key", key},   {"backend", r.backend},
                  {"wall_s", r.wall_s}, {"rois", rois}, {"keep", r.choice.keep},
                  {"dropped", dropped}};
  std::ofstream out(dir / "auto_world.json");
  out << j.dump(2) << "\n";
  if (!out) throw InputError((dir / "auto_world.json").string(), "", "cannot write");
}

Resolution ReadResolution(const fs::path& dir, const std::string& key, const World& w,
                          const std::vector<RoiSurface>& candidates) {
  const fs::path file = dir / "auto_world.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot read");
  Resolution r;
  try {
    const json j = json::parse(in);
    if (j.at("format") != kFormat || j.at("key") != key) {
      throw InputError(file.string(), "key", "another format or world");
    }
    r.backend = j.at("backend").get<std::string>();
    r.wall_s = j.at("wall_s").get<double>();
    r.choice.keep = j.at("keep").get<std::vector<bool>>();
    for (const json& d : j.at("dropped")) {
      r.choice.dropped.push_back(
          {d.at("joint").get<std::string>(), d.at("reason").get<std::string>()});
    }
    for (const json& roi : j.at("rois")) {
      const int c = roi.at("candidate").get<int>();
      if (c < 0 || size_t(c) >= candidates.size()) throw InputError(file.string(), "rois", "bad");
      const Image img = ReadPng(dir / roi.at("mask").get<std::string>());
      const RoiSurface& cand = candidates[size_t(c)];
      if (img.width != cand.texture_width || img.height != cand.texture_height) {
        throw InputError(file.string(), "rois", "mask of the wrong size");
      }
      std::vector<uint8_t> m(cand.texel_mask.size());
      for (size_t t = 0; t < m.size(); ++t) m[t] = img.rgba[4 * t] > 128 ? 1 : 0;
      r.candidate.push_back(c);
      r.masks.push_back(std::move(m));
    }
  } catch (const json::exception& e) {
    throw InputError(file.string(), "", std::string("invalid entry: ") + e.what());
  }
  if (r.choice.keep.size() != w.objects.size()) {
    throw InputError(file.string(), "keep", "does not match the world's objects");
  }
  r.cached = true;
  return r;
}

// Computes the resolution of a world that renders: e is the world with the ROIs it is observed
// on (the candidates, or the marked ROIs when only the articulations are automatic).
Resolution Compute(const World& w, const World& e, gpu::GlContext* gl, const std::string& backend,
                   const BoundParams& p) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool visible = w.auto_request.rois == AutoRequest::Rois::kVisible;
  const Observation o = Observe(e, gl, backend, p, visible);
  std::vector<Masks> revealed(o.configs.size());
  for (size_t k = 1; k < o.configs.size(); ++k) revealed[k] = AndNot(o.open[k], o.closed);
  Resolution r;
  r.backend = backend;
  r.choice = ChooseObjects(w, PartExtents(w), RevealCredit(e, o, revealed));
  if (w.auto_request.rois != AutoRequest::Rois::kOff) {
    const Masks masks = RoiMasks(e, o, revealed, r.choice.keep);
    for (size_t c = 0; c < e.rois.size(); ++c) {
      if (!MaskedRoi(e.rois[c], masks[c])) continue;
      r.candidate.push_back(int(c));
      r.masks.push_back(masks[c]);
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Resolution CachedResolution(const World& w, const World& e, gpu::GlContext* gl,
                            const std::string& backend, const AutoWorldParams& p) {
  // GLES results are those of one renderer (occlusion edges): the key names it.
  const std::string key =
      AutoWorldKey(w, p, backend == "gles" ? backend + ":" + gl->caps().renderer : backend);
  const fs::path root = detail::CacheRoot() / "auto_world";
  const fs::path dir = root / key;
  if (p.use_cache && fs::exists(dir / "auto_world.json")) {
    try {
      return ReadResolution(dir, key, w, e.rois);
    } catch (const InputError&) {
      // A damaged or foreign entry is computed again, never used.
    }
  }
  Resolution r = Compute(w, e, gl, backend, p.views);
  if (!p.use_cache) return r;
  // Written beside and renamed into place, so that parallel runs never read half an entry.
  const fs::path tmp = root / (key + ".tmp." + std::to_string(::getpid()));
  try {
    WriteResolution(tmp, key, r, e.rois);
    fs::remove_all(dir);
    fs::rename(tmp, dir);
  } catch (const std::exception&) {
    fs::remove_all(tmp);  // an unwritable cache only costs the next command the computation
  }
  return r;
}

// The resolved world: the automatic ROIs (candidates under their masks), the kept objects (a
// dropped object's joint stays where the object had it, closed).
World Assemble(const World& w, const std::vector<RoiSurface>& candidates, const Resolution& r) {
  World out = w;
  if (w.auto_request.rois != AutoRequest::Rois::kOff) {
    out.rois.clear();
    for (size_t i = 0; i < r.candidate.size(); ++i) {
      std::optional<RoiSurface> roi = MaskedRoi(candidates[size_t(r.candidate[i])], r.masks[i]);
      if (roi) out.rois.push_back(std::move(*roi));
    }
  }
  out.objects.clear();
  for (size_t k = 0; k < w.objects.size(); ++k) {
    const ArticulatedObject& o = w.objects[k];
    if (r.choice.keep[k]) {
      out.objects.push_back(o);
    } else {
      out.joints[size_t(o.joint)].default_position = o.JointPosition(o.p0);
    }
  }
  out.auto_outcome.resolved = true;
  out.auto_outcome.backend = r.backend;
  out.auto_outcome.cached = r.cached;
  out.auto_outcome.wall_s = r.wall_s;
  out.auto_outcome.dropped_joints = r.choice.dropped;
  return out;
}

bool Requests(const World& w) {
  return !w.auto_outcome.resolved &&
         (w.auto_request.rois != AutoRequest::Rois::kOff || w.auto_request.articulations);
}

}  // namespace

std::vector<RoiSurface> AutoRoiCandidates(const World& w) {
  const std::vector<Iso3> X_WL = LinkPoses(w, detail::ClosedState(w));
  std::vector<RoiSurface> out;
  for (size_t l = 0; l < w.links.size(); ++l) {
    const TriangleMesh mesh = LinkCandidates(w, int(l), X_WL[l], w.auto_request.all_faces);
    if (mesh.indices.empty()) continue;
    RoiSurface roi;
    try {
      roi = BuildRoiAtlas(mesh, w.auto_request.texels_per_m);
    } catch (const std::invalid_argument& e) {
      throw InputError(w.source.string(), "roi.auto (link " + w.links[l].name + ")", e.what());
    }
    roi.name = mesh.name;
    roi.link = int(l);
    out.push_back(std::move(roi));
  }
  // A surface that a moving part rests on or slides over is no candidate (UnderMovingParts).
  World e = w;
  e.rois = std::move(out);
  const Masks under = UnderMovingParts(e);
  out.clear();
  for (size_t r = 0; r < e.rois.size(); ++r) {
    RoiSurface& roi = e.rois[r];
    for (size_t t = 0; t < roi.texel_mask.size(); ++t) {
      if (under[r][t]) roi.texel_mask[t] = 0;
    }
    roi.texel_count = std::count(roi.texel_mask.begin(), roi.texel_mask.end(), uint8_t{1});
    if (roi.texel_count > 0) out.push_back(std::move(roi));
  }
  return out;
}

}  // namespace articover::experiments

namespace articover::experiments {

std::string AutoWorldKey(const World& w, const AutoWorldParams& p, const std::string& backend) {
  detail::Fnv f;
  f.Str(kFormat);
  f.Str(BoundKey(w, p.views));  // geometry, joints, objects, marked ROIs, robot, grid, params
  const AutoRequest& rq = w.auto_request;
  f.Pod(rq.rois), f.Pod(rq.all_faces), f.Pod(rq.texels_per_m), f.Pod(rq.articulations);
  for (double v : {kAutoRoiUpCos, kMinAutoRoiAreaM2, kMinAutoRoiWidthM, kMinRevealAreaM2,
                   kBlockingPartM, kRestingGapM, kFloorToleranceM}) {
    f.Pod(v);
  }
  for (const ArticulatedObject& o : w.objects) f.Pod(o.p0);
  f.Str(backend);
  return f.Hex();
}

bool ResolutionRenders(const World& w) {
  if (!Requests(w)) return false;
  // Without an object nothing can be revealed.
  if (w.auto_request.rois == AutoRequest::Rois::kRevealed) return !w.objects.empty();
  if (w.auto_request.rois == AutoRequest::Rois::kVisible) return true;
  if (w.TotalRoiTexels() == 0) return false;
  for (double e : PartExtents(w)) {
    if (e < kBlockingPartM) return true;
  }
  return false;
}

World ResolveWorld(const World& w, gpu::GlContext* gl, const AutoWorldParams& p) {
  if (!Requests(w)) return w;
  p.views.Validate();
  std::unique_ptr<gpu::GlContext> own;  // a command without a context of its own
  if (!gl && p.backend == "auto" && ResolutionRenders(w)) {
    try {
      own = gpu::GlContext::Create();
      gl = own.get();
    } catch (const EnvironmentError&) {
      // No GLES here: the CPU backend.
    }
  }
  const std::string backend = ChooseBackend(p.backend, gl);
  World e = w;
  if (w.auto_request.rois != AutoRequest::Rois::kOff) e.rois = AutoRoiCandidates(w);
  if (!ResolutionRenders(w) || e.TotalRoiTexels() == 0) {
    // Nothing to observe: the large parts stay, the small ones reveal nothing.
    Resolution r;
    r.choice = ChooseObjects(w, PartExtents(w), std::vector<double>(w.objects.size(), 0.0));
    return Assemble(w, e.rois, r);
  }
  return Assemble(w, e.rois, CachedResolution(w, e, gl, backend, p));
}

World ResolveWorld(const World& w, gpu::GlContext* gl) {
  static const AutoWorldParams kDefaults;
  return ResolveWorld(w, gl, kDefaults);
}

std::string AutoWorldLine(const World& w) {
  const AutoRequest& rq = w.auto_request;
  const AutoOutcome& out = w.auto_outcome;
  std::string line;
  if (rq.rois != AutoRequest::Rois::kOff) {
    line = std::string("automatic ROIs (") +
           (rq.rois == AutoRequest::Rois::kRevealed ? "revealed" : "visible") + ", faces " +
           (rq.all_faces ? "all" : "up") + "): " + std::to_string(w.rois.size()) +
           (w.rois.size() == 1 ? " ROI, " : " ROIs, ") + std::to_string(w.TotalRoiTexels()) +
           " texels";
    if (!out.backend.empty()) {
      line += ", by " + out.backend + " in " + Fixed(out.wall_s, 1) + " s" +
              (out.cached ? " (cached)" : "");
    }
  }
  if (!out.dropped_joints.empty()) {
    const size_t n = out.dropped_joints.size();
    line += (line.empty() ? "" : "; ") + std::to_string(n) +
            (n == 1 ? " movable joint" : " movable joints") +
            " left closed (articover info lists them)";
  }
  return line;
}

CoverageState RevealedTexels(const World& w, gpu::GlContext* gl, const AutoWorldParams& p) {
  p.views.Validate();
  const Observation o = Observe(w, gl, ChooseBackend(p.backend, gl), p.views, false);
  CoverageState out = CoverageState::Empty(w);
  for (size_t k = 1; k < o.configs.size(); ++k) OrInto(out.observed, AndNot(o.open[k], o.closed));
  return out;
}

}  // namespace articover::experiments
