// Alg. 6 (utility.h): Eq. 1 pricing, anchors at opening edges, the GLES integrator (compute
// shaders util_*.comp), the utility estimator, the exhaustive ground truth and the comparison.
#include "articover/gpu/utility.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <tuple>

#include "articover/core/error.h"
#include "articover/core/field_visitors.h"
#include "articover/gpu/context.h"
#include "cpu/utility_cpu.h"
#include "gl/gl.h"

namespace articover::gpu {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

// ---- Geometry helpers for the anchors ----

AlignedBox3 LinkBounds(const World& world, const std::vector<Iso3>& X_WL, int link) {
  AlignedBox3 box;
  box.setEmpty();
  for (const Geometry& g : world.geometries) {
    if (g.link != link || !g.collision || g.role == GeometryRole::kFloor) continue;
    for (const Vec3f& p : world.meshes[size_t(g.mesh)].positions) {
      box.extend(X_WL[size_t(link)] * p.cast<double>());
    }
  }
  return box;
}

double Azimuth(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

// An "opening edge": a vertical line segment at an end of an opening, the occluder (inward
// normal) and the direction towards the opening's centre.
struct Edge {
  std::string name;
  Eigen::Vector2d xy;         // anchor x-y (already inset and offset)
  double z_lo, z_hi;          // height range of the anchors
  int points;                 // how many heights (1: at z_lo)
  Eigen::Vector2d inward;     // occluder direction (unit)
  Eigen::Vector2d to_centre;  // unit, along the opening
};

UtilityAnchor AnchorAt(const std::string& name, const std::string& source, const Vec3& p,
                       const Eigen::Vector2d& inward, const Eigen::Vector2d& to_centre) {
  UtilityAnchor a;
  a.name = name;
  a.source = source;
  a.position_W = p;
  a.start_azimuth_rad = Azimuth(inward);
  const double cross = inward.x() * to_centre.y() - inward.y() * to_centre.x();
  // The ROI sector lies on the to_centre side of the occluder: walk away from it first.
  a.direction = cross > 0.0 ? +1 : -1;
  return a;
}

void EmitEdge(const Edge& e, std::vector<UtilityAnchor>* out) {
  const int n = std::max(1, e.points);
  for (int k = 0; k < n; ++k) {
    const double z = n == 1 ? e.z_lo : e.z_lo + (k + 1.0) / (n + 1.0) * (e.z_hi - e.z_lo);
    UtilityAnchor a = AnchorAt(e.name + "/" + std::to_string(k), "object",
                               Vec3(e.xy.x(), e.xy.y(), z), e.inward, e.to_centre);
    a.weight = 1.0 / n;
    out->push_back(a);
  }
}

// The two ends of an opening interval [lo, hi] along axis a at the outer face `outer_h` along
// axis h (outward sign s), as edges.
void OpeningEdges(const std::string& prefix, int axis_a, double lo, double hi, double outer_h,
                  double s, double z_lo, double z_hi, int points, const AnchorOptions& o,
                  const std::string& lo_name, const std::string& hi_name,
                  std::vector<Edge>* edges) {
  const int axis_h = 1 - axis_a;
  Eigen::Vector2d ua = Eigen::Vector2d::Zero(), uh = Eigen::Vector2d::Zero();
  ua[axis_a] = 1.0;
  uh[axis_h] = 1.0;
  const double inset = std::min(o.edge_inset_m, 0.25 * (hi - lo));
  for (int end = 0; end < 2; ++end) {
    const double t = end == 0 ? +1.0 : -1.0;  // towards the centre
    Edge e;
    e.name = prefix + "/" + (end == 0 ? lo_name : hi_name);
    e.xy = ua * ((end == 0 ? lo : hi) + t * inset) + uh * (outer_h + s * o.front_offset_m);
    e.z_lo = z_lo;
    e.z_hi = z_hi;
    e.points = points;
    e.inward = -s * uh;
    e.to_centre = t * ua;
    edges->push_back(e);
  }
}

double Extent(const AlignedBox3& b, int axis) { return b.max()[axis] - b.min()[axis]; }

// Where the robot stands: the reachable plane's centre (outward fallback).
Eigen::Vector2d ReachCentre(const World& world) {
  for (const ReachableSurface& r : world.reachable) {
    if (r.kind == ReachableSurface::Kind::kPlane) return r.region.center();
  }
  return Eigen::Vector2d::Zero();
}

// The object under test closed (b0) and at the tested p (bp), and its opening's axes.
struct ObjectOpening {
  const World& world;
  const ArticulatedObject& obj;
  const Joint& joint;
  const std::vector<Iso3>& X_WL;  // at the tested p
  Eigen::Vector2d reach_centre;
  AlignedBox3 b0, bp, parent;
  int axis_a = 0, axis_h = 1;  // long horizontal axis, the other one
  Eigen::Vector2d move;        // of the moving part's centre, closed to tested
  double rot = 0.0;            // rotation of the moving part, closed to tested

  ObjectOpening(const World& w, const WorldState& state, const std::vector<Iso3>& X_WL_p,
                int object, const Eigen::Vector2d& reach)
      : world(w),
        obj(w.objects[size_t(object)]),
        joint(w.joints[size_t(obj.joint)]),
        X_WL(X_WL_p),
        reach_centre(reach) {
    WorldState closed = state;
    closed.articulation[size_t(object)] = 0.0;
    const std::vector<Iso3> X_WL0 = LinkPoses(world, closed);
    b0 = LinkBounds(world, X_WL0, joint.child_link);
    bp = LinkBounds(world, X_WL, joint.child_link);
    if (b0.isEmpty()) {
      throw InputError(world.source.string(), "object " + obj.name,
                       "its child link '" + world.links[size_t(joint.child_link)].name +
                           "' has no collision geometry: no opening to derive");
    }
    parent = LinkBounds(world, X_WL, joint.parent_link);
    axis_a = Extent(b0, 0) >= Extent(b0, 1) ? 0 : 1;
    axis_h = 1 - axis_a;
    move = (bp.center() - b0.center()).head<2>();
    const Iso3 X_WC0 = X_WL0[size_t(joint.child_link)], X_WCp = X_WL[size_t(joint.child_link)];
    rot = Eigen::AngleAxisd(X_WC0.linear().transpose() * X_WCp.linear()).angle();
  }

  bool Revolute() const {
    return joint.type == JointType::kRevolute || joint.type == JointType::kContinuous ||
           (joint.type == JointType::kKeyframed && rot > 0.05);
  }

  // Outward sign along h: where the moving part went, else away from the parent (unless the
  // parent is the root), else towards the reachable region.
  double OutwardSign(bool use_motion) const {
    if (use_motion && std::abs(move[axis_h]) > 1e-3) return move[axis_h] > 0 ? 1.0 : -1.0;
    if (joint.parent_link != 0 && !parent.isEmpty()) {
      const double d = b0.center()[axis_h] - parent.center()[axis_h];
      if (std::abs(d) > 1e-3) return d > 0 ? 1.0 : -1.0;
    }
    return reach_centre[axis_h] - b0.center()[axis_h] >= 0 ? 1.0 : -1.0;
  }

  [[noreturn]] void TooSmall(const std::string& what) const {
    throw InputError(world.source.string(), "object " + obj.name,
                     what + ": no opening to place anchors at");
  }

  void DoorEdges(const AnchorOptions& o, std::vector<Edge>* edges) const {
    if (rot < 0.05) TooSmall("the tested p opens the door by only " + Num(rot) + " rad");
    const double s = OutwardSign(true);
    const double outer = s > 0 ? b0.max()[axis_h] : b0.min()[axis_h];
    const Vec3 hinge_W = X_WL[size_t(joint.parent_link)] * joint.X_PJ.translation();
    const bool lo_is_hinge =
        std::abs(hinge_W[axis_a] - b0.min()[axis_a]) < std::abs(hinge_W[axis_a] - b0.max()[axis_a]);
    OpeningEdges(obj.name, axis_a, b0.min()[axis_a], b0.max()[axis_a], outer, s, b0.min().z(),
                 b0.max().z(), o.points_per_edge, o, lo_is_hinge ? "hinge_edge" : "free_edge",
                 lo_is_hinge ? "free_edge" : "hinge_edge", edges);
  }

  void DrawerEdges(const AnchorOptions& o, std::vector<Edge>* edges) const {
    if (std::abs(move[axis_h]) < 0.05) {
      TooSmall("the tested p pulls the drawer out by only " + Num(move.norm()) + " m");
    }
    const double s = move[axis_h] > 0 ? 1.0 : -1.0;
    const double outer = s > 0 ? b0.max()[axis_h] : b0.min()[axis_h];
    OpeningEdges(obj.name, axis_a, bp.min()[axis_a], bp.max()[axis_a], outer, s,
                 bp.max().z() + 0.02, bp.max().z() + 0.02, 1, o, "front_edge_lo", "front_edge_hi",
                 edges);
  }

  void SlidingDoorEdges(const AnchorOptions& o, std::vector<Edge>* edges) const {
    const double l0 = b0.min()[axis_a], h0 = b0.max()[axis_a];
    const double lp = bp.min()[axis_a], hp = bp.max()[axis_a];
    const double left = std::min(h0, lp) - l0, right = h0 - std::max(l0, hp);
    double lo = l0, hi = h0;
    if (left >= right) {
      hi = std::min(h0, lp);
    } else {
      lo = std::max(l0, hp);
    }
    if (hi - lo < 0.05) {
      TooSmall("the tested p uncovers only " + Num(std::max(0.0, hi - lo)) + " m of the opening");
    }
    const double s = OutwardSign(false);
    // In front of the outermost of the panel's two positions (it slides in a track in front).
    const double outer = s > 0 ? std::max(b0.max()[axis_h], bp.max()[axis_h])
                               : std::min(b0.min()[axis_h], bp.min()[axis_h]);
    OpeningEdges(obj.name, axis_a, lo, hi, outer, s, b0.min().z(), b0.max().z(), o.points_per_edge,
                 o, "edge_lo", "edge_hi", edges);
  }
};

// The opening edges of the object under test (a door, a drawer or a sliding door by how its
// moving part moved), with a note on how it was treated.
std::vector<Edge> ObjectEdges(const World& world, const WorldState& state,
                              const std::vector<Iso3>& X_WL, int object, const AnchorOptions& o,
                              AnchorSet* set) {
  const ObjectOpening op(world, state, X_WL, object, ReachCentre(world));
  const bool revolute = op.Revolute();
  const std::string kind = revolute ? "door"
                           : std::abs(op.move[op.axis_h]) >= std::abs(op.move[op.axis_a])
                               ? "drawer"
                               : "sliding_door";
  set->notes.push_back("object '" + op.obj.name +
                       "' (p = " + Num(state.articulation[size_t(object)]) + "): treated as " +
                       kind + " (joint " + op.joint.name + ", long axis " +
                       (op.axis_a == 0 ? "x" : "y") + ")");
  std::vector<Edge> edges;
  if (revolute) {
    op.DoorEdges(o, &edges);
  } else if (kind == "drawer") {
    op.DrawerEdges(o, &edges);
  } else {
    op.SlidingDoorEdges(o, &edges);
  }
  return edges;
}

// A windowed anchor inside the opening between the first two edges.
UtilityAnchor InsideAnchor(const std::string& object_name, const std::vector<Edge>& edges,
                           const AnchorOptions& o) {
  const Edge& e0 = edges[0];
  const Edge& e1 = edges[1];
  const Eigen::Vector2d mid = 0.5 * (e0.xy + e1.xy) + e0.inward * (2.0 * o.front_offset_m);
  UtilityAnchor a =
      AnchorAt(object_name + "/inside", "inside", Vec3(mid.x(), mid.y(), 0.5 * (e0.z_lo + e0.z_hi)),
               e0.inward, e0.to_centre);
  a.window_px = -1;  // resolved per panorama width in ScanSpecFor (half the camera FOV)
  return a;
}

// The world's panorama anchors, posed with their link (not yet given a scan).
std::vector<UtilityAnchor> WorldAnchors(const World& world, const std::vector<Iso3>& X_WL) {
  std::vector<UtilityAnchor> out;
  for (const PanoramaAnchor& pa : world.panorama_anchors) {
    UtilityAnchor a;
    a.name = "world/" + pa.name;
    a.source = "world";
    a.position_W = X_WL[size_t(pa.link)] * pa.position_in_link;
    out.push_back(a);
  }
  return out;
}

// Pseudo-openings at the ROIs' footprints (each long side of an ROI's bounding box is treated
// as an opening, its corners as edges).
std::vector<Edge> RoiCornerEdges(const World& world, const std::vector<Iso3>& X_WL,
                                 const AnchorOptions& o) {
  std::vector<Edge> edges;
  for (const RoiSurface& roi : world.rois) {
    AlignedBox3 b;
    b.setEmpty();
    for (const Vec3f& p : roi.mesh.positions) b.extend(X_WL[size_t(roi.link)] * p.cast<double>());
    if (b.isEmpty()) continue;
    const int axis_a = Extent(b, 0) >= Extent(b, 1) ? 0 : 1;
    const int axis_h = 1 - axis_a;
    const double z = Extent(b, 2) < 0.05 ? b.max().z() + 0.05 : b.center().z();
    for (double s : {1.0, -1.0}) {
      const double outer = s > 0 ? b.max()[axis_h] : b.min()[axis_h];
      OpeningEdges("roi/" + roi.name + (s > 0 ? "/pos" : "/neg"), axis_a, b.min()[axis_a],
                   b.max()[axis_a], outer, s, z, z, 1, o, "corner_lo", "corner_hi", &edges);
    }
  }
  return edges;
}

// Gives each world anchor the scan of its nearest edge and shares that edge's unit weight
// among the world anchors on it and the edge's own derived anchors (when those are in the set).
void AttachWorldAnchors(const std::vector<UtilityAnchor>& world_anchors,
                        const std::vector<Edge>& edges, AnchorSet* set) {
  std::vector<int> members(edges.size(), 0);
  std::vector<int> nearest(world_anchors.size(), 0);
  for (size_t i = 0; i < world_anchors.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < edges.size(); ++k) {
      const double d = (edges[k].xy - world_anchors[i].position_W.head<2>()).norm();
      if (d < best) {
        best = d;
        nearest[i] = int(k);
      }
    }
    ++members[size_t(nearest[i])];
  }
  const bool derived = !set->anchors.empty();
  for (size_t i = 0; i < world_anchors.size(); ++i) {
    const Edge& e = edges[size_t(nearest[i])];
    UtilityAnchor a = AnchorAt(world_anchors[i].name, "world", world_anchors[i].position_W,
                               e.inward, e.to_centre);
    const int n = members[size_t(nearest[i])] + (derived ? std::max(1, e.points) : 0);
    a.weight = 1.0 / n;
    set->anchors.push_back(a);
  }
  if (derived) {
    for (auto& a : set->anchors) {
      if (a.source != "object") continue;
      for (size_t k = 0; k < edges.size(); ++k) {
        if (a.name.rfind(edges[k].name + "/", 0) == 0) {
          a.weight = 1.0 / (members[k] + std::max(1, edges[k].points));
        }
      }
    }
  }
  set->notes.push_back(std::to_string(world_anchors.size()) +
                       " world anchors, each scanned like its nearest " +
                       (derived ? "opening edge" : "ROI-corner edge"));
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Eq. 1
// ------------------------------------------------------------------------------------------

// ------------------------------------------------------------------------------------------
// Anchors
// ------------------------------------------------------------------------------------------

void AnchorOptions::Validate() const { VisitFields(*this, FieldValidator{"anchors."}); }

AnchorSet MakeUtilityAnchors(const World& world, const WorldState& state, int object,
                             const AnchorOptions& o) {
  o.Validate();
  AnchorSet set;
  if (object < -1 || object >= int(world.objects.size())) {
    throw InputError(world.source.string(), "object",
                     "index " + std::to_string(object) + " out of range (" +
                         std::to_string(world.objects.size()) + " objects)");
  }
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  std::vector<Edge> edges;
  if (object >= 0) {
    edges = ObjectEdges(world, state, X_WL, object, o, &set);
    for (const Edge& e : edges) EmitEdge(e, &set.anchors);
    if (o.inside_opening && !edges.empty()) {
      set.anchors.push_back(InsideAnchor(world.objects[size_t(object)].name, edges, o));
    }
  }
  // World-named anchors take the scan of the nearest derived edge (or, without one, of the
  // nearest ROI-corner edge below) and share its weight.
  const std::vector<UtilityAnchor> world_anchors =
      o.world_anchors ? WorldAnchors(world, X_WL) : std::vector<UtilityAnchor>{};
  if (edges.empty()) {
    // No object under test: the ROIs' bounding-box corners.
    edges = RoiCornerEdges(world, X_WL, o);
    if (world_anchors.empty()) {
      for (const Edge& e : edges) EmitEdge(e, &set.anchors);
      for (auto& a : set.anchors) a.source = "roi-corner";
      if (!edges.empty()) {
        set.notes.push_back(
            "no object under test and no world anchors: " + std::to_string(set.anchors.size()) +
            " anchors at the ROI bounding-box corners (a weak heuristic: "
            "docs/utility.md)");
      }
    }
  }
  if (!world_anchors.empty() && !edges.empty()) AttachWorldAnchors(world_anchors, edges, &set);
  if (set.anchors.empty()) {
    set.notes.push_back(
        "no anchors: the world has no articulated object under test, no panorama_anchors and "
        "no ROI geometry, so Alg. 6 has nowhere to place a panorama (utility = -cost)");
  }
  return set;
}

ScanSpec ScanSpecFor(const UtilityAnchor& anchor, int width_px) {
  ScanSpec s;
  const Eigen::Vector3d dir(std::cos(anchor.start_azimuth_rad), std::sin(anchor.start_azimuth_rad),
                            0.0);
  const Eigen::Vector2d px = PanoramaPixel(dir, width_px, width_px / 2);
  s.start_col = std::clamp(int(std::floor(px.x())), 0, width_px - 1);
  s.direction = anchor.direction >= 0 ? 1 : -1;
  if (anchor.window_px < 0) {
    // Half of the default robot camera's horizontal FOV (58 deg).
    s.window_px = std::max(1, int(std::lround(0.5 * 1.0122 / (2.0 * std::numbers::pi / width_px))));
  } else {
    s.window_px = anchor.window_px;
  }
  return s;
}

// ------------------------------------------------------------------------------------------
// GLES integrator
// ------------------------------------------------------------------------------------------

namespace {

class GlesIntegrator final : public PanoramaIntegrator {
 public:
  explicit GlesIntegrator(GlContext* ctx) : ctx_(ctx) {
    if (ctx == nullptr) throw EnvironmentError("gles utility integrator needs a GLES context");
    if (!ctx->caps().compute) {
      throw EnvironmentError("gles utility integrator needs compute shaders (GLES 3.1); " +
                             ctx->caps().Describe());
    }
    ctx->MakeCurrent();
    init_ = gl::Program::Build({"util_init.comp"});
    scan_ = gl::Program::Build({"util_rowscan.comp"});
    prop_ = gl::Program::Build({"util_scan.comp"});
    lookup_ = gl::Program::Build({"util_lookup.comp"});
    for (auto* b : {&classes_, &cells_, &a_, &b_, &roi_, &gains_}) *b = gl::Buffer::Create();
  }
  std::string name() const override { return "gles"; }

  std::vector<int32_t> Integral(const Panorama& pano, const ScanSpec& spec, IntegralMethod method,
                                int* passes) override {
    Check(pano, spec);
    ctx_->MakeCurrent();
    Upload(pano, false);
    const GLuint prefix = Run(pano, spec, method, passes);
    const std::vector<int32_t> rot = Read(prefix, size_t(pano.width) * pano.height);
    std::vector<int32_t> out(rot.size());
    const int W = pano.width;
    for (int row = 0; row < pano.height; ++row) {
      for (int col = 0; col < W; ++col) {
        out[size_t(row) * W + col] = rot[size_t(row) * W + cpu::ScanIndex(col, spec, W)];
      }
    }
    return out;
  }

  std::vector<int32_t> CellGains(const Panorama& pano, const ScanSpec& spec, int cell_count,
                                 IntegralMethod method, int* passes) override {
    Check(pano, spec);
    for (int32_t c : pano.cells) {
      if (c >= cell_count) {
        throw InputError("", "panorama",
                         "cell index " + std::to_string(c) + " outside the grid of " +
                             std::to_string(cell_count) + " cells");
      }
    }
    ctx_->MakeCurrent();
    Upload(pano, true);
    const GLuint prefix = Run(pano, spec, method, passes);
    const std::vector<int32_t> init(size_t(std::max(cell_count, 1)), -1);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, gains_.id());
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(init.size() * sizeof(int32_t)), init.data(),
                 GL_DYNAMIC_COPY);
    lookup_.Use();
    SetCommon(lookup_, pano, spec);
    lookup_.Set("u_window", spec.window_px);
    lookup_.Set("u_cell_count", cell_count);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, classes_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, cells_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, prefix);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, gains_.id());
    Dispatch(pano);
    gl::Check("gpu/utility/lookup");
    std::vector<int32_t> g = Read(gains_.id(), size_t(std::max(cell_count, 0)));
    return g;
  }

 private:
  static void Check(const Panorama& pano, const ScanSpec& spec) {
    if (pano.width < 2 || pano.width % 2 != 0 || pano.height < 1 || pano.width > 32767 ||
        pano.classes.size() != size_t(pano.width) * pano.height ||
        pano.cells.size() != pano.classes.size()) {
      throw InputError("", "panorama", "malformed panorama");
    }
    if (spec.start_col < 0 || spec.start_col >= pano.width ||
        (spec.direction != 1 && spec.direction != -1) || spec.window_px < 0) {
      throw InputError("", "scan", "bad scan spec");
    }
  }

  void Upload(const Panorama& pano, bool cells) {
    const size_t n = pano.classes.size();
    classes_tmp_.assign(pano.classes.begin(), pano.classes.end());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, classes_.id());
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(n * 4), classes_tmp_.data(), GL_DYNAMIC_DRAW);
    if (cells) {
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, cells_.id());
      glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(n * 4), pano.cells.data(), GL_DYNAMIC_DRAW);
    }
    if (n != allocated_) {
      for (auto* b : {&a_, &b_, &roi_}) {
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, b->id());
        glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(n * 4), nullptr, GL_DYNAMIC_COPY);
      }
      allocated_ = n;
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    gl::Check("gpu/utility/upload");
  }

  void SetCommon(const gl::Program& p, const Panorama& pano, const ScanSpec& spec) {
    p.Set("u_width", pano.width);
    p.Set("u_height", pano.height);
    p.Set("u_start", spec.start_col);
    p.Set("u_direction", spec.direction);
  }

  void Dispatch(const Panorama& pano) {
    const GLuint groups = GLuint((size_t(pano.width) * pano.height + 255) / 256);
    glDispatchCompute(groups, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  }

  // Runs the integral; returns the buffer holding the rotated prefix.
  GLuint Run(const Panorama& pano, const ScanSpec& spec, IntegralMethod method, int* passes) {
    if (method == IntegralMethod::kScan) {
      // One invocation per row scans it from the classes in one pass (util_rowscan.comp).
      scan_.Use();
      SetCommon(scan_, pano, spec);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, classes_.id());
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, a_.id());
      glDispatchCompute(GLuint((pano.height + 63) / 64), 1, 1);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
      gl::Check("gpu/utility/scan");
      if (passes) *passes = 1;
      return a_.id();
    }
    // The paper's propagation: the indicator in walking order, then one column per pass.
    init_.Use();
    SetCommon(init_, pano, spec);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, classes_.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, roi_.id());
    Dispatch(pano);
    gl::Check("gpu/utility/init");
    GLuint src = roi_.id(), dst = a_.id(), spare = b_.id();
    int n = 0;
    prop_.Use();
    SetCommon(prop_, pano, spec);
    for (int k = 1; k < pano.width; ++k, ++n) {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, src);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, dst);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, roi_.id());
      Dispatch(pano);
      src = dst;
      std::swap(dst, spare);
      if (dst == roi_.id()) std::swap(dst, spare);
    }
    gl::Check("gpu/utility/propagation");
    if (passes) *passes = n;
    return src;
  }

  std::vector<int32_t> Read(GLuint buffer, size_t count) {
    std::vector<int32_t> out(count);
    if (count == 0) return out;
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer);
    const void* p =
        glMapBufferRange(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(count * 4), GL_MAP_READ_BIT);
    if (p == nullptr) {
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
      gl::CheckAlways("gpu/utility/map");
      throw EnvironmentError("glMapBufferRange returned null after gpu/utility/map");
    }
    std::memcpy(out.data(), p, count * 4);
    glUnmapBuffer(GL_SHADER_STORAGE_BUFFER);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    gl::Check("gpu/utility/readback");
    return out;
  }

  GlContext* ctx_;
  gl::Program init_, scan_, prop_, lookup_;
  gl::Buffer classes_, cells_, a_, b_, roi_, gains_;
  std::vector<int32_t> classes_tmp_;
  size_t allocated_ = 0;
};

}  // namespace

std::unique_ptr<PanoramaIntegrator> MakePanoramaIntegrator(const std::string& name,
                                                           GlContext* ctx) {
  std::string n = name;
  if (n == "auto") {
    n = (ctx != nullptr && ctx->caps().compute && !ctx->caps().software) ? "gles" : "cpu";
  }
  if (n == "cpu") return cpu::MakeCpuIntegrator();
  if (n == "gles") return std::make_unique<GlesIntegrator>(ctx);
  throw InputError("", "integrator", "unknown integrator '" + name + "' (known: auto, cpu, gles)");
}

// ------------------------------------------------------------------------------------------
// Combination, estimator
// ------------------------------------------------------------------------------------------

int UtilityMap::BestCell() const {
  int best = -1;
  for (size_t i = 0; i < utility.data.size(); ++i) {
    const float v = utility.data[i];
    if (!std::isfinite(v)) continue;
    if (best < 0 || v > utility.data[size_t(best)]) best = int(i);
  }
  return best;
}

void CombineUtility(const World& world, const NavigationMaps& nav,
                    const std::vector<std::vector<int32_t>>& cell_gains,
                    const std::vector<double>& anchor_scale, double articulation_cost,
                    UtilityMap* map) {
  ARTICOVER_CHECK(cell_gains.size() == anchor_scale.size());
  const GridGeometry& g = nav.geometry;
  map->geometry = g;
  map->ig_texels = Grid<float>(g, 0.0f);
  map->utility = Grid<float>(g, -kInf);
  map->cost = Grid<float>(g, kInf);
  map->articulation_cost = articulation_cost;
  for (int c = 0; c < int(g.size()); ++c) {
    double ig = 0.0;
    for (size_t a = 0; a < cell_gains.size(); ++a) {
      const int32_t v = cell_gains[a][size_t(c)];
      if (v > 0) ig += anchor_scale[a] * double(v) / double(kUtilityGainOne);
    }
    map->ig_texels.data[size_t(c)] = float(ig);
    const uint8_t nav2 = nav.costmap.nav2.data[size_t(c)];
    const double path = nav.PathMetres(c);
    const ViewpointCostTerms t = ViewpointCost(world.costs, nav2, path, articulation_cost);
    if (!std::isfinite(t.total())) continue;
    map->cost.data[size_t(c)] = float(t.total());
    map->utility.data[size_t(c)] = float(ViewpointUtility(world.costs, ig, t));
  }
}

// T_a: the ROI texels a panorama at centre_W shows, from its unobserved ROI pixels: each
// pixel's solid angle times r^2 times the texel density, with r and the density of the ROI
// nearest to the centre, or texels_per_pixel per pixel when that is > 0.
static double ShownTexels(const World& world, const std::vector<Iso3>& X_WL, const Vec3& centre_W,
                          const Panorama& pano, double texels_per_pixel) {
  double r = std::numeric_limits<double>::infinity(), tpm = 100.0;
  for (const RoiSurface& roi : world.rois) {
    if (roi.mesh.positions.empty()) continue;
    Vec3 c = Vec3::Zero();
    for (const Vec3f& p : roi.mesh.positions) c += p.cast<double>();
    c = X_WL[size_t(roi.link)] * (c / double(roi.mesh.positions.size()));
    const double d = (c - centre_W).norm();
    if (d < r) {
      r = d;
      tpm = roi.texels_per_m;
    }
  }
  if (!std::isfinite(r)) r = 1.0;
  const int W = pano.width, H = pano.height;
  double tpp = 0.0;
  for (int row = 0; row < H; ++row) {
    int n = 0;
    for (int col = 0; col < W; ++col) n += pano.ClassAt(col, row) == PanoramaClass::kRoiUnobserved;
    if (n == 0) continue;
    const double lat = std::numbers::pi / 2 - std::numbers::pi * (row + 0.5) / H;
    const double omega = (2.0 * std::numbers::pi / W) * (std::numbers::pi / H) * std::cos(lat);
    tpp += n * (texels_per_pixel > 0.0 ? texels_per_pixel : omega * r * r * tpm * tpm);
  }
  return tpp;
}

struct UtilityEstimator::Impl {
  GlContext* gl = nullptr;
  const World* world = nullptr;
  GridGeometry grid;
  UtilityParams params;
  std::unique_ptr<PanoramaRenderer> renderer;
  std::unique_ptr<PanoramaIntegrator> integrator;
  double camera_height_m = 0.0;
  // Panorama cache (UtilityParams::panorama_cache_entries).
  struct CacheKey {
    std::vector<double> articulation;
    std::array<double, 3> position;
    bool operator<(const CacheKey& o) const {
      return std::tie(position, articulation) < std::tie(o.position, o.articulation);
    }
  };
  struct CacheEntry {
    Panorama pano;
    bool any_reachable = false;
    uint64_t last_use = 0;
    std::vector<Iso3> X_WL;  // the link poses it was rendered at
  };
  // An entry at the same centre that shows no reachable pixel, and none of whose seen links
  // (Panorama::links_seen) is posed differently in X_WL: then a render at X_WL shows no
  // reachable pixel either (the links that moved were not visible, so nothing behind them is
  // revealed; where they now stand they can only hide more), i.e. the anchor's gain is 0 at
  // every cell without rendering. Typical: anchors inside closed furniture while some other
  // object is opened. Returns nullptr when there is none.
  CacheEntry* EnclosedAt(const std::array<double, 3>& position, const std::vector<Iso3>& X_WL) {
    for (auto it = cache.lower_bound(CacheKey{{}, position});
         it != cache.end() && it->first.position == position; ++it) {
      CacheEntry& e = it->second;
      if (e.any_reachable) continue;
      bool same = true;
      for (size_t l = 0; l < X_WL.size() && same; ++l) {
        same = !e.pano.links_seen[l] || e.X_WL[l].matrix() == X_WL[l].matrix();
      }
      if (same) return &e;
    }
    return nullptr;
  }
  // The entry at the same centre from which a render at X_WL redraws the fewest cube faces
  // (PanoramaRenderer::FacesChangedBetween), with those faces in *faces; nullptr when there is
  // none or every face changed. Ties go to the entry met first (the map's order).
  CacheEntry* UpdateBase(const std::array<double, 3>& position, const std::vector<Iso3>& X_WL,
                         uint8_t* faces) {
    CacheEntry* best = nullptr;
    int best_count = 6;
    const Vec3 c(position[0], position[1], position[2]);
    for (auto it = cache.lower_bound(CacheKey{{}, position});
         it != cache.end() && it->first.position == position; ++it) {
      const uint8_t f = renderer->FacesChangedBetween(c, it->second.X_WL, X_WL);
      const int count = std::popcount(unsigned(f));
      if (count < best_count) {
        best = &it->second;
        best_count = count;
        *faces = f;
      }
    }
    return best;
  }
  std::map<CacheKey, CacheEntry> cache;
  uint64_t use_clock = 0;

  // A new entry for `key` (the renderer holds its state and coverage), rendered or updated
  // from UpdateBase's entry; returns the number of cube faces drawn.
  int RenderEntry(const CacheKey& key, const Vec3& centre_W, const std::vector<Iso3>& X_WL,
                  CacheEntry** entry) {
    CacheEntry e;
    uint8_t faces = kAllCubeFaces;
    if (const CacheEntry* base = UpdateBase(key.position, X_WL, &faces)) {
      // Only the faces that the moved links can reach are drawn again: the same panorama
      // (tests: RenderUpdate == Render), from a fraction of the draws.
      renderer->RenderUpdate(centre_W, base->pano, faces, &e.pano);
    } else {
      e.pano = renderer->Render(centre_W);
    }
    e.X_WL = X_WL;
    for (uint8_t c : e.pano.classes) e.any_reachable |= c == uint8_t(PanoramaClass::kReachable);
    *entry = &cache.emplace(key, std::move(e)).first->second;
    return std::popcount(unsigned(faces));
  }

  void Evict() {
    while (int(cache.size()) > params.panorama_cache_entries) {
      auto oldest = cache.begin();
      for (auto it = cache.begin(); it != cache.end(); ++it)
        if (it->second.last_use < oldest->second.last_use) oldest = it;
      cache.erase(oldest);
    }
  }
};

UtilityEstimator::UtilityEstimator(GlContext& gl, const World& world, const GridGeometry& grid,
                                   const UtilityParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.panorama.Validate();
  params.anchors.Validate();
  if (params.panorama_cache_entries < 0) {
    throw InputError("", "panorama_cache_entries",
                     "must be >= 0, got " + std::to_string(params.panorama_cache_entries));
  }
  if (params.texels_per_pixel < 0.0 || !std::isfinite(params.texels_per_pixel)) {
    throw InputError("", "texels_per_pixel", "must be >= 0, got " + Num(params.texels_per_pixel));
  }
  impl_->gl = &gl;
  impl_->world = &world;
  impl_->grid = grid;
  impl_->params = params;
  impl_->renderer = std::make_unique<PanoramaRenderer>(gl, world, grid, params.panorama);
  impl_->integrator = MakePanoramaIntegrator(params.integrator, &gl);
  for (const ReachableSurface& r : world.reachable) {
    if (r.kind == ReachableSurface::Kind::kPlane) {
      impl_->camera_height_m = r.z_min;
      break;
    }
  }
}

UtilityEstimator::~UtilityEstimator() = default;

UtilityMap UtilityEstimator::Estimate(const WorldState& tested, const std::vector<double>& p_prev,
                                      const CoverageState& coverage, const NavigationMaps& nav,
                                      int object) {
  const AnchorSet anchors =
      MakeUtilityAnchors(*impl_->world, tested, object, impl_->params.anchors);
  return EstimateWithAnchors(tested, p_prev, coverage, nav, anchors);
}

UtilityMap UtilityEstimator::EstimateWithAnchors(const WorldState& tested,
                                                 const std::vector<double>& p_prev,
                                                 const CoverageState& coverage,
                                                 const NavigationMaps& nav,
                                                 const AnchorSet& anchors) {
  const World& world = *impl_->world;
  if (!(nav.geometry == impl_->grid)) {
    throw InputError("", "navigation",
                     "the navigation maps use a different grid than the "
                     "utility estimator");
  }
  UtilityMap map;
  map.anchors = anchors.anchors;
  map.notes = anchors.notes;
  map.camera_height_m = impl_->camera_height_m;
  map.integrator = impl_->integrator->name();
  auto t0 = Clock::now();
  coverage.CheckShape(world);
  Impl& m = *impl_;
  bool renderer_ready = false;  // state and coverage uploaded (only when something renders)
  const std::vector<Iso3> X_WL = LinkPoses(world, tested);
  std::vector<std::vector<int32_t>> gains;
  std::vector<double> scale;
  double render_ms = 0.0, integral_ms = 0.0;
  int rendered = 0, cached = 0, skipped = 0, derived = 0, updated = 0, faces_drawn = 0;
  const int W = m.params.panorama.width_px;
  for (const UtilityAnchor& a : anchors.anchors) {
    const auto r0 = Clock::now();
    Panorama local;
    const Panorama* pano_ptr = nullptr;
    bool any_reachable = false;
    Impl::CacheEntry* entry = nullptr;
    if (m.params.panorama_cache_entries > 0) {
      const Impl::CacheKey key{tested.articulation,
                               {a.position_W.x(), a.position_W.y(), a.position_W.z()}};
      auto it = m.cache.find(key);
      Impl::CacheEntry* enclosed = nullptr;
      if (it != m.cache.end()) {
        entry = &it->second;
        ++cached;
      } else if ((enclosed = m.EnclosedAt(key.position, X_WL)) != nullptr) {
        enclosed->last_use = ++m.use_clock;
        ++derived;
        render_ms += Ms(r0, Clock::now());
        continue;  // no reachable pixel: gain 0 at every cell, as for `skipped` below
      } else {
        if (!renderer_ready) {
          m.renderer->SetState(tested);
          m.renderer->SetCoverage(coverage);
          renderer_ready = true;
        }
        const int faces = m.RenderEntry(key, a.position_W, X_WL, &entry);
        updated += faces < 6;
        faces_drawn += faces;
        ++rendered;
      }
      entry->last_use = ++m.use_clock;
      Reclassify(world, coverage, &entry->pano);
      pano_ptr = &entry->pano;
      any_reachable = entry->any_reachable;
    } else {
      if (!renderer_ready) {
        m.renderer->SetState(tested);
        m.renderer->SetCoverage(coverage);
        renderer_ready = true;
      }
      local = m.renderer->Render(a.position_W);
      for (uint8_t c : local.classes) any_reachable |= c == uint8_t(PanoramaClass::kReachable);
      pano_ptr = &local;
      ++rendered;
    }
    const Panorama& pano = *pano_ptr;
    const auto r1 = Clock::now();
    render_ms += Ms(r0, r1);
    bool any_unobserved = false;
    for (uint8_t c : pano.classes) any_unobserved |= c == uint8_t(PanoramaClass::kRoiUnobserved);
    if (!any_reachable || !any_unobserved) {
      // Gain 0 at every cell: no reachable pixel to look up, or nothing unobserved to count
      // (CombineUtility sums max(0, gain)). Exactly what the integral would give, for free.
      ++skipped;
      continue;
    }
    gains.push_back(m.integrator->CellGains(pano, ScanSpecFor(a, W), int(m.grid.size()),
                                            m.params.method, &map.passes));
    const auto r2 = Clock::now();
    integral_ms += Ms(r1, r2);
    scale.push_back(a.weight *
                    ShownTexels(world, X_WL, a.position_W, pano, impl_->params.texels_per_pixel));
  }
  if (m.params.panorama_cache_entries > 0) m.Evict();
  if (!anchors.anchors.empty())
    map.notes.push_back("panoramas: " + std::to_string(rendered) + " rendered, " +
                        std::to_string(cached) + " from the cache, " + std::to_string(derived) +
                        " enclosed as in a cached one (gain 0), " + std::to_string(skipped) +
                        " without a reachable or an unobserved pixel (gain 0); " +
                        std::to_string(updated) + " of the rendered updated from a cached one, " +
                        std::to_string(faces_drawn) + " cube faces drawn");
  const double artic = ArticulationCostBetween(world, p_prev, tested.articulation);
  const auto t1 = Clock::now();
  CombineUtility(world, nav, gains, scale, artic, &map);
  const auto t2 = Clock::now();
  map.timings_ms = {{"panorama", render_ms},
                    {"integral_lookup", integral_ms},
                    {"anchors_total", Ms(t0, t1)},
                    {"combine", Ms(t1, t2)}};
  return map;
}

// ------------------------------------------------------------------------------------------
// Ground truth, scoring, comparison
// ------------------------------------------------------------------------------------------

Grid<float> ExhaustiveUtility(InfoGainEvaluator& ig, const World& world, const NavigationMaps& nav,
                              double camera_height_m, const OrientationSamples& samples, int stride,
                              double articulation_cost, Grid<float>* ig_out) {
  if (stride < 1) throw InputError("", "stride", "must be >= 1, got " + std::to_string(stride));
  const GridGeometry& g = nav.geometry;
  Grid<float> u(g, kNaN);
  if (ig_out) *ig_out = Grid<float>(g, kNaN);
  for (int y = 0; y < g.height; y += stride) {
    for (int x = 0; x < g.width; x += stride) {
      const int c = g.Index(x, y);
      const ViewpointCostTerms t = ViewpointCost(world.costs, nav.costmap.nav2.data[size_t(c)],
                                                 nav.PathMetres(c), articulation_cost);
      if (!std::isfinite(t.total())) {
        u.data[size_t(c)] = -kInf;
        continue;
      }
      const Eigen::Vector2d p = g.CellCenter(x, y);
      const OrientationResult r = BestOrientation(ig, Vec3(p.x(), p.y(), camera_height_m), samples);
      u.data[size_t(c)] = float(ViewpointUtility(world.costs, double(r.gain), t));
      if (ig_out) ig_out->data[size_t(c)] = float(r.gain);
    }
  }
  return u;
}

const char* PoseStatusName(PoseStatus s) {
  switch (s) {
    case PoseStatus::kOk:
      return "ok";
    case PoseStatus::kOffMap:
      return "off the map";
    case PoseStatus::kImpassable:
      return "inside an obstacle or its inscribed radius";
    case PoseStatus::kUnreachable:
      return "not connected to the robot's position";
  }
  return "?";
}

PoseScore ScorePose(const UtilityMap& map, const NavigationMaps& nav, const Eigen::Vector2d& p_m) {
  PoseScore s;
  const Eigen::Vector2i c = map.geometry.CellOf(p_m);
  if (!map.geometry.Contains(c.x(), c.y())) {
    s.status = PoseStatus::kOffMap;
    return s;
  }
  s.cell = map.geometry.Index(c.x(), c.y());
  if (nav.costmap.nav2.data[size_t(s.cell)] > kMaxFreeCost) {
    s.status = PoseStatus::kImpassable;
  } else if (!nav.Reachable(s.cell)) {
    s.status = PoseStatus::kUnreachable;
  } else {
    s.utility = map.utility.data[size_t(s.cell)];
  }
  return s;
}

namespace {

std::vector<double> Ranks(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    const double rank = 0.5 * (double(i) + double(j));
    for (size_t k = i; k <= j; ++k) r[idx[k]] = rank;
    i = j + 1;
  }
  return r;
}

double Pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = double(a.size());
  if (a.size() < 2) return 0.0;
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa <= 0 || sbb <= 0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

std::vector<size_t> TopK(const std::vector<double>& v, int k) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] > v[b]; });
  idx.resize(std::min(idx.size(), size_t(std::max(k, 0))));
  return idx;
}

double Overlap(const std::vector<size_t>& a, const std::vector<size_t>& b) {
  if (a.empty()) return 0.0;
  int n = 0;
  for (size_t x : a) n += std::find(b.begin(), b.end(), x) != b.end();
  return double(n) / double(a.size());
}

}  // namespace

UtilityComparison CompareUtility(const Grid<float>& estimated, const Grid<float>& truth) {
  if (!(estimated.geometry == truth.geometry)) {
    throw InputError("", "compare", "the two utility maps have different grids");
  }
  std::vector<double> e, t;
  std::vector<int> cell;
  for (size_t i = 0; i < truth.data.size(); ++i) {
    if (std::isfinite(truth.data[i]) && std::isfinite(estimated.data[i])) {
      e.push_back(estimated.data[i]);
      t.push_back(truth.data[i]);
      cell.push_back(int(i));
    }
  }
  UtilityComparison c;
  c.cells = int(e.size());
  if (e.empty()) return c;
  c.pearson = Pearson(e, t);
  c.spearman = Pearson(Ranks(e), Ranks(t));
  c.k10 = std::min(10, c.cells);
  c.k1pct = std::max(1, int(std::lround(0.01 * c.cells)));
  c.top10_overlap = Overlap(TopK(e, c.k10), TopK(t, c.k10));
  c.top1pct_overlap = Overlap(TopK(e, c.k1pct), TopK(t, c.k1pct));
  const size_t be = TopK(e, 1)[0], bt = TopK(t, 1)[0];
  c.best_estimated_cell = cell[be];
  c.best_true_cell = cell[bt];
  c.regret = t[bt] - t[be];
  c.regret_relative = t[bt] != 0.0 ? c.regret / std::abs(t[bt]) : 0.0;
  return c;
}

}  // namespace articover::gpu
