// articover info WORLD: what a world file contains, human-readable or as JSON.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/experiments/auto_world.h"
#include "articover/sim/loader.h"
#include "command.h"

namespace articover::cli::cmd_info {

using articover::World;
using nlohmann::json;

const char* JointTypeName(articover::JointType t) {
  switch (t) {
    case articover::JointType::kFixed:
      return "fixed";
    case articover::JointType::kRevolute:
      return "revolute";
    case articover::JointType::kContinuous:
      return "continuous";
    case articover::JointType::kPrismatic:
      return "prismatic";
    case articover::JointType::kKeyframed:
      return "keyframed";
  }
  return "?";
}

const char* RoleName(articover::GeometryRole r) {
  switch (r) {
    case articover::GeometryRole::kObstacle:
      return "obstacle";
    case articover::GeometryRole::kFloor:
      return "floor";
    case articover::GeometryRole::kVisualOnly:
      return "visual_only";
  }
  return "?";
}

json Vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Limits as JSON numbers, or null when infinite (JSON has no infinity).
json Limit(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

const char* AutoRoisName(articover::AutoRequest::Rois r) {
  switch (r) {
    case articover::AutoRequest::Rois::kOff:
      return "off";
    case articover::AutoRequest::Rois::kRevealed:
      return "revealed";
    case articover::AutoRequest::Rois::kVisible:
      return "visible";
  }
  return "?";
}

// The automatic ROIs and articulations: what the file asked for, how they were found, and the
// joints `articulations: auto` left out.
json AutoJson(const World& w) {
  const articover::AutoRequest& rq = w.auto_request;
  const articover::AutoOutcome& out = w.auto_outcome;
  json dropped = json::array();
  for (const auto& d : out.dropped_joints)
    dropped.push_back({{"joint", d.joint}, {"reason", d.reason}});
  return {{"rois", AutoRoisName(rq.rois)},
          {"faces", rq.all_faces ? "all" : "up"},
          {"articulations", rq.articulations ? "auto" : "listed"},
          {"backend", out.backend.empty() ? json(nullptr) : json(out.backend)},
          {"cached", out.cached},
          {"wall_s", out.wall_s},
          {"dropped_joints", dropped}};
}

json ToJson(const World& w) {
  json j;
  j["name"] = w.name;
  j["source"] = w.source.string();
  j["links"] = json::array();
  j["geometries"] = json::array();
  for (const auto& l : w.links) {
    j["links"].push_back({{"name", l.name},
                          {"parent_joint", l.parent_joint >= 0 ? json(w.joints[l.parent_joint].name)
                                                               : json(nullptr)}});
  }
  j["joints"] = json::array();
  for (const auto& jt : w.joints) {
    json e{{"name", jt.name},
           {"type", JointTypeName(jt.type)},
           {"parent", w.links[jt.parent_link].name},
           {"child", w.links[jt.child_link].name},
           {"axis", Vec(jt.axis)},
           {"lower", Limit(jt.lower)},
           {"upper", Limit(jt.upper)}};
    if (jt.type == articover::JointType::kKeyframed) e["keyframes"] = jt.keyframes.size();
    j["joints"].push_back(e);
  }
  j["objects"] = json::array();
  for (const auto& o : w.objects) {
    j["objects"].push_back({{"name", o.name},
                            {"joint", w.joints[o.joint].name},
                            {"closed", o.q_closed},
                            {"open", o.q_open},
                            {"p0", o.p0},
                            {"cost_fixed", o.cost.fixed},
                            {"cost_per_unit", o.cost.per_unit},
                            {"kind", o.kind}});
  }
  j["auto"] = AutoJson(w);
  const bool automatic = w.auto_request.rois != articover::AutoRequest::Rois::kOff;
  j["rois"] = json::array();
  for (const auto& r : w.rois) {
    j["rois"].push_back({{"name", r.name},
                         {"automatic", automatic},
                         {"link", w.links[r.link].name},
                         {"area_m2", r.area_m2},
                         {"texel_count", r.texel_count},
                         {"texture_width", r.texture_width},
                         {"texture_height", r.texture_height},
                         {"texels_per_m", r.texels_per_m},
                         {"triangles", r.mesh.triangle_count()}});
  }
  j["reachable"] = json::array();
  for (const auto& r : w.reachable) {
    if (r.kind == articover::ReachableSurface::Kind::kPlane) {
      j["reachable"].push_back({{"name", r.name},
                                {"type", "plane"},
                                {"min_m", Vec(r.region.min())},
                                {"max_m", Vec(r.region.max())},
                                {"height_range_m", {r.z_min, r.z_max}}});
    } else {
      j["reachable"].push_back({{"name", r.name},
                                {"type", "sphere"},
                                {"center_m", Vec(r.center)},
                                {"radius_m", r.radius}});
    }
  }
  const auto& cam = w.robot.camera;
  j["robot"] = {{"footprint_radius_m", w.robot.footprint_radius_m},
                {"height_band_m", {w.robot.height_band_min_m, w.robot.height_band_max_m}},
                {"initial_pose",
                 {{"x_m", w.robot.initial_pose.x},
                  {"y_m", w.robot.initial_pose.y},
                  {"yaw_rad", w.robot.initial_pose.yaw}}},
                {"camera",
                 {{"fov_h_rad", cam.fov_h_rad},
                  {"fov_v_rad", cam.fov_v_rad()},
                  {"width_px", cam.width},
                  {"height_px", cam.height},
                  {"near_m", cam.near_m},
                  {"far_m", cam.far_m}}}};
  j["panorama_anchors"] = json::array();
  for (const auto& a : w.panorama_anchors) {
    j["panorama_anchors"].push_back({{"name", a.name},
                                     {"link", w.links[a.link].name},
                                     {"position_m", Vec(a.position_in_link)}});
  }
  size_t tris = 0;
  for (const auto& g : w.geometries) {
    const auto& m = w.meshes[g.mesh];
    tris += m.triangle_count();
    j["geometries"].push_back({{"mesh", m.name},
                               {"link", w.links[g.link].name},
                               {"role", RoleName(g.role)},
                               {"visual", g.visual},
                               {"collision", g.collision},
                               {"triangles", m.triangle_count()}});
  }
  j["mesh_count"] = w.meshes.size();
  j["triangle_count"] = tris;
  const articover::AlignedBox3 b = w.Bounds();
  j["bounds_m"] =
      b.isEmpty() ? json(nullptr) : json({{"min", Vec(b.min())}, {"max", Vec(b.max())}});
  j["total_roi_texels"] = w.TotalRoiTexels();
  j["degenerate_triangles_dropped"] = w.load_report.degenerate_triangles_dropped;
  j["warnings"] = w.load_report.warnings;
  return j;
}

std::string Num(double v, int precision = 3) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

// ", automatic (revealed, faces up; found by gles in 12.3 s)" or "".
std::string AutoRoiLine(const World& w) {
  if (w.auto_request.rois == articover::AutoRequest::Rois::kOff) return "";
  std::string how;
  if (!w.auto_outcome.backend.empty()) {
    how = std::string("; found by ") + w.auto_outcome.backend + " in " +
          Num(w.auto_outcome.wall_s, 1) + " s" + (w.auto_outcome.cached ? ", from the cache" : "");
  }
  return std::string(", automatic (") + AutoRoisName(w.auto_request.rois) + ", faces " +
         (w.auto_request.all_faces ? "all" : "up") + how + ")";
}

void PrintDroppedJoints(const World& w) {
  if (w.auto_outcome.dropped_joints.empty()) return;
  std::printf("\nmovable joints left closed by articulations: auto (%zu)\n",
              w.auto_outcome.dropped_joints.size());
  for (const auto& d : w.auto_outcome.dropped_joints) {
    std::printf("  %-24s %s\n", d.joint.c_str(), d.reason.c_str());
  }
}

void PrintText(const World& w) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::printf("world   %s\nsource  %s\n", w.name.c_str(), w.source.string().c_str());
  std::printf("\nlinks (%zu)\n", w.links.size());
  for (const auto& l : w.links) std::printf("  %s\n", l.name.c_str());
  std::printf("\njoints (%zu)\n", w.joints.size());
  for (const auto& j : w.joints) {
    std::printf("  %-24s %-10s %s -> %s", j.name.c_str(), JointTypeName(j.type),
                w.links[j.parent_link].name.c_str(), w.links[j.child_link].name.c_str());
    if (j.type == articover::JointType::kKeyframed) {
      std::printf("  %zu keyframes", j.keyframes.size());
    } else if (j.type != articover::JointType::kFixed) {
      std::printf("  limits [%s, %s]", Num(j.lower).c_str(), Num(j.upper).c_str());
    }
    std::printf("\n");
  }
  std::printf("\narticulated objects (%zu)\n", w.objects.size());
  for (const auto& o : w.objects) {
    std::printf("  %-24s joint %s  closed %s  open %s  p0 %s  cost %s + %s*|dp|%s%s\n",
                o.name.c_str(), w.joints[o.joint].name.c_str(), Num(o.q_closed).c_str(),
                Num(o.q_open).c_str(), Num(o.p0, 2).c_str(), Num(o.cost.fixed, 2).c_str(),
                Num(o.cost.per_unit, 2).c_str(), o.kind.empty() ? "" : "  kind ", o.kind.c_str());
  }
  std::printf("\nregions of interest (%zu, %lld texels)%s\n", w.rois.size(),
              static_cast<long long>(w.TotalRoiTexels()), AutoRoiLine(w).c_str());
  for (const auto& r : w.rois) {
    std::printf("  %-24s link %s  area %s m2  %lld texels  texture %dx%d  %s texels/m\n",
                r.name.c_str(), w.links[r.link].name.c_str(), Num(r.area_m2, 4).c_str(),
                static_cast<long long>(r.texel_count), r.texture_width, r.texture_height,
                Num(r.texels_per_m, 1).c_str());
  }
  PrintDroppedJoints(w);
  std::printf("\nreachable surfaces (%zu)\n", w.reachable.size());
  for (const auto& r : w.reachable) {
    if (r.kind == articover::ReachableSurface::Kind::kPlane) {
      std::printf("  %-24s plane x [%s, %s] y [%s, %s] height [%s, %s] m\n", r.name.c_str(),
                  Num(r.region.min().x()).c_str(), Num(r.region.max().x()).c_str(),
                  Num(r.region.min().y()).c_str(), Num(r.region.max().y()).c_str(),
                  Num(r.z_min).c_str(), Num(r.z_max).c_str());
    } else {
      std::printf("  %-24s sphere centre (%s, %s, %s) radius %s m\n", r.name.c_str(),
                  Num(r.center.x()).c_str(), Num(r.center.y()).c_str(), Num(r.center.z()).c_str(),
                  Num(r.radius).c_str());
    }
  }
  const auto& cam = w.robot.camera;
  std::printf("\nrobot   footprint radius %s m, obstacle band [%s, %s] m, start (%s, %s, %s deg)\n",
              Num(w.robot.footprint_radius_m).c_str(), Num(w.robot.height_band_min_m).c_str(),
              Num(w.robot.height_band_max_m).c_str(), Num(w.robot.initial_pose.x).c_str(),
              Num(w.robot.initial_pose.y).c_str(), Num(w.robot.initial_pose.yaw * kDeg, 1).c_str());
  std::printf("camera  %dx%d px, fov %s x %s deg (h x v), range [%s, %s] m\n", cam.width,
              cam.height, Num(cam.fov_h_rad * kDeg, 1).c_str(),
              Num(cam.fov_v_rad() * kDeg, 1).c_str(), Num(cam.near_m).c_str(),
              Num(cam.far_m).c_str());
  std::printf("\npanorama anchors (%zu)\n", w.panorama_anchors.size());
  for (const auto& a : w.panorama_anchors) {
    std::printf("  %-24s link %s  (%s, %s, %s) m\n", a.name.c_str(), w.links[a.link].name.c_str(),
                Num(a.position_in_link.x()).c_str(), Num(a.position_in_link.y()).c_str(),
                Num(a.position_in_link.z()).c_str());
  }
  size_t tris = 0;
  for (const auto& g : w.geometries) tris += w.meshes[g.mesh].triangle_count();
  std::printf("\ngeometry: %zu meshes, %zu geometries, %zu triangles", w.meshes.size(),
              w.geometries.size(), tris);
  if (w.load_report.degenerate_triangles_dropped > 0) {
    std::printf(" (%lld zero-area triangles dropped)",
                static_cast<long long>(w.load_report.degenerate_triangles_dropped));
  }
  std::printf("\n");
  const articover::AlignedBox3 b = w.Bounds();
  if (!b.isEmpty()) {
    std::printf("bounds  (%s, %s, %s) .. (%s, %s, %s) m\n", Num(b.min().x()).c_str(),
                Num(b.min().y()).c_str(), Num(b.min().z()).c_str(), Num(b.max().x()).c_str(),
                Num(b.max().y()).c_str(), Num(b.max().z()).c_str());
  }
  for (const auto& warning : w.load_report.warnings) std::printf("warning: %s\n", warning.c_str());
}

struct InfoArgs {
  std::string world;
  bool json = false;
  double texels_per_m = 0.0;
  std::vector<std::string> package_paths;
};

const articover::cli::Registrar kReg{
    "info", "Print what a world file (YAML, URDF, Collada, mesh) contains", [](CLI::App& sub) {
      auto args = std::make_shared<InfoArgs>();
      sub.add_option("world", args->world, "world file (.yaml, .urdf, .dae, .obj, ...)")
          ->required();
      sub.add_flag("--json", args->json, "machine-readable output");
      sub.add_option("--texels-per-m", args->texels_per_m, "ROI texel density override");
      sub.add_option("--package-path", args->package_paths, "extra root for package:// URIs");
      sub.callback([args] {
        articover::LoadOptions options;
        options.texels_per_m = args->texels_per_m;
        for (const auto& p : args->package_paths) options.package_paths.emplace_back(p);
        // Automatic ROIs and articulations as every command sees them (cached; a context of
        // its own, or the CPU, when they have to be found).
        const World world = articover::experiments::ResolveWorld(
            articover::LoadWorld(args->world, options), nullptr);
        if (args->json) {
          std::cout << ToJson(world).dump(2) << "\n";
        } else {
          PrintText(world);
        }
      });
    }};

}  // namespace articover::cli::cmd_info
