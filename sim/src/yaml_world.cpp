#include "yaml_world.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "articover/core/fields.h"
#include "articover/core/yaml_reader.h"
#include "articover/sim/roi_atlas.h"
#include "collada_compat.h"
#include "compose.h"
#include "mesh_import.h"
#include "primitives.h"
#include "urdf.h"

namespace articover::detail {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using Map = StrictYamlMap;

Vec3 ToVec3(const std::vector<double>& v) { return Vec3(v[0], v[1], v[2]); }

void RequirePositive(Map& m, const std::string& key, double v) {
  if (!(v > 0)) m.FailKey(key, "must be positive");
}
void RequireNonNegative(Map& m, const std::string& key, double v) {
  if (!(v >= 0)) m.FailKey(key, "must not be negative");
}

int LinkByName(const World& w, Map& m, const std::string& key, const std::string& name) {
  const int link = w.FindLink(name);
  if (link < 0) {
    std::string known;
    for (size_t i = 0; i < w.links.size() && i < 8; ++i) known += (i ? ", " : "") + w.links[i].name;
    m.FailKey(key, "no link named '" + name + "' (links: " + known +
                       (w.links.size() > 8 ? ", ..." : "") + ")");
  }
  return link;
}

// Reads a section (`costs:`, `grid:`) by its struct's field table (core/fields.h): keys,
// defaults and ranges are the ones `--set` and the manifest use.
struct FieldReader {
  Map& m;
  void Real(const char* key, double& f, const char*, const RealRange& r) {
    f = m.Number(key, f);
    const std::string problem = Problem(f, r);
    if (!problem.empty()) m.FailKey(key, problem);
  }
};

// roi: {auto: revealed | visible, faces: up | all}: the request only; the surfaces are found by
// rendering when the world is resolved (experiments/auto_world.h).
void ReadAutoRois(Map& roi, double texels_per_m, AutoRequest& request) {
  if (roi.Has("surfaces")) roi.FailKey("auto", "give surfaces or auto, not both");
  const std::string kind = roi.String("auto", "");
  if (kind == "revealed") {
    request.rois = AutoRequest::Rois::kRevealed;
  } else if (kind == "visible") {
    request.rois = AutoRequest::Rois::kVisible;
  } else {
    roi.FailKey("auto", "unknown automatic ROI kind '" + kind + "' (want revealed or visible)");
  }
  const std::string faces = roi.String("faces", "up");
  if (faces != "up" && faces != "all") {
    roi.FailKey("faces", "unknown faces '" + faces + "' (want up or all)");
  }
  request.all_faces = faces == "all";
  request.texels_per_m = texels_per_m;
}

struct Loader {
  fs::path path;
  std::string file;
  fs::path dir;
  LoadContext& ctx;
  World world;
  std::optional<UrdfModel> urdf;
  bool from_collada = false;
  bool start_given = false;  // robot.initial_pose was in the file

  void ReadRois(Map& roi, double texels_per_m) {
    std::vector<YAML::Node> surfaces = roi.List("surfaces");
    std::set<std::string> names;
    for (size_t i = 0; i < surfaces.size(); ++i) {
      Map s(surfaces[i], roi.Key("surfaces") + "[" + std::to_string(i) + "]", file);
      const std::string name = s.RequiredString("name");
      if (!names.insert(name).second) s.FailKey("name", "duplicate ROI name '" + name + "'");
      const int link = s.Has("link") ? LinkByName(world, s, "link", s.String("link", "")) : 0;
      int sources = 0;
      for (const char* k : {"box", "quad_m", "mesh", "visual"}) sources += s.Has(k) ? 1 : 0;
      if (sources != 1) {
        s.Fail(s.path(), "needs exactly one of box, quad_m, mesh, visual", surfaces[i]);
      }
      if (s.Has("faces") && !s.Has("box")) s.FailKey("faces", "only allowed with box");
      TriangleMesh mesh;
      if (auto box = s.Child("box")) {
        const Vec3 c = ToVec3(box->Vector("center_m", 3, {0, 0, 0}));
        if (!box->Has("size_m")) box->Fail(box->Key("size_m"), "missing required key", surfaces[i]);
        const Vec3 size = ToVec3(box->Vector("size_m", 3, {}));
        box->Finish();
        int zeros = 0;
        for (int k = 0; k < 3; ++k) {
          if (size[k] < 0) box->FailKey("size_m", "sizes must not be negative");
          zeros += size[k] == 0 ? 1 : 0;
        }
        if (zeros > 1) box->FailKey("size_m", "at most one size may be zero (the box has no area)");
        unsigned faces = 0;
        if (s.Has("faces")) {
          static const std::map<std::string, int> kFaces{{"+x", 0}, {"-x", 1}, {"+y", 2},
                                                         {"-y", 3}, {"+z", 4}, {"-z", 5}};
          const std::vector<std::string> list = s.Strings("faces");
          if (list.empty()) s.FailKey("faces", "must name at least one face");
          for (const std::string& f : list) {
            auto it = kFaces.find(f);
            if (it == kFaces.end())
              s.FailKey("faces", "unknown face '" + f + "' (want +x -x +y -y +z -z)");
            faces |= 1u << it->second;
          }
        } else if (zeros == 1) {
          // A flat box is a single quad facing the + side of its zero axis.
          for (int k = 0; k < 3; ++k) {
            if (size[k] == 0) faces = 1u << (2 * k);
          }
        } else {
          faces = 0x3f;
        }
        mesh = MakeBox(size, faces);
        TransformMesh(mesh, Eigen::Affine3d(Eigen::Translation3d(c)));
        if (mesh.indices.empty()) {
          s.FailKey("faces", "the selected faces have zero area for this size");
        }
      } else if (auto q = s.Take("quad_m")) {
        if (!q->IsSequence() || q->size() != 4) {
          s.Fail(s.Key("quad_m"), "expected a list of 4 points [x, y, z]", *q);
        }
        Vec3 p[4];
        for (int k = 0; k < 4; ++k) {
          p[k] = ToVec3(s.ToVector((*q)[k], 3, s.Key("quad_m") + "[" + std::to_string(k) + "]"));
        }
        const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
        if (n.norm() < 1e-12) s.FailKey("quad_m", "the quad has no area");
        const double off_plane = std::abs((p[3] - p[0]).dot(n.normalized()));
        if (off_plane > 1e-4 * (p[2] - p[0]).norm())
          s.FailKey("quad_m", "the four points are not coplanar");
        mesh = MakeQuad(p[0], p[1], p[2], p[3]);
      } else if (s.Has("mesh")) {
        const std::string ref = s.String("mesh", "");
        const fs::path mp = ResolveResource(ref, dir, ctx, file, s.Key("mesh"));
        std::vector<TriangleMesh> parts =
            ImportMeshFile(mp, Eigen::Affine3d::Identity(), ctx, file, s.Key("mesh"));
        World tmp;
        std::vector<int> idx;
        for (TriangleMesh& m : parts) {
          idx.push_back(static_cast<int>(tmp.meshes.size()));
          tmp.meshes.push_back(std::move(m));
        }
        mesh = MergeMeshes(tmp, idx, name);
      } else {
        const std::string vis = s.String("visual", "");
        if (!urdf) s.FailKey("visual", "a visual ROI needs a urdf");
        const UrdfShape* found = nullptr;
        for (bool want_visual : {true, false}) {
          for (const UrdfShape& sh : urdf->shapes) {
            if (!found && sh.link == link && sh.visual == want_visual && sh.name == vis)
              found = &sh;
          }
        }
        if (!found) {
          s.FailKey("visual", "link '" + world.links[link].name +
                                  "' has no visual or collision named '" + vis + "'");
        }
        mesh = MergeMeshes(world, found->meshes, name);
      }
      s.Finish();
      mesh.name = name;
      RoiSurface r;
      try {
        r = BuildRoiAtlas(mesh, texels_per_m);
      } catch (const std::invalid_argument& e) {
        s.Fail(s.path(), e.what(), surfaces[i]);
      }
      if (r.texel_count == 0) {
        s.Fail(s.path(), "the surface is smaller than one texel at this density", surfaces[i]);
      }
      r.name = name;
      r.link = link;
      world.rois.push_back(std::move(r));
    }
  }

  void ReadArticulations(const std::vector<YAML::Node>& items, const std::string& key) {
    std::set<std::string> names, joints;
    for (size_t i = 0; i < items.size(); ++i) {
      Map a(items[i], key + "[" + std::to_string(i) + "]", file);
      ArticulatedObject o;
      o.name = a.RequiredString("name");
      if (!names.insert(o.name).second) a.FailKey("name", "duplicate articulation name");
      const std::string jname = a.RequiredString("joint");
      o.joint = world.FindJoint(jname);
      if (o.joint < 0) a.FailKey("joint", "no joint named '" + jname + "'");
      if (!joints.insert(jname).second) a.FailKey("joint", "joint '" + jname + "' is driven twice");
      const Joint& j = world.joints[o.joint];
      if (j.type == JointType::kFixed) a.FailKey("joint", "joint '" + jname + "' is fixed");
      double lo = j.lower, hi = j.upper;
      if (j.type == JointType::kKeyframed) lo = 0.0, hi = 1.0;
      if (j.type == JointType::kContinuous && (!a.Has("closed") || !a.Has("open"))) {
        a.Fail(a.path(), "continuous joint '" + jname + "' needs closed and open values", items[i]);
      }
      o.q_closed = a.Number("closed", lo);
      o.q_open = a.Number("open", hi);
      if (j.type != JointType::kContinuous) {
        const double tol = 1e-9;
        for (const char* k : {"closed", "open"}) {
          const double v = std::string(k) == "closed" ? o.q_closed : o.q_open;
          if (v < lo - tol || v > hi + tol) {
            a.FailKey(k, "value " + std::to_string(v) + " is outside the joint limits [" +
                             std::to_string(lo) + ", " + std::to_string(hi) + "]");
          }
        }
      }
      o.p0 = a.Number("initial", 0.0);
      if (o.p0 < 0 || o.p0 > 1) a.FailKey("initial", "must be in [0, 1]");
      if (auto c = a.Child("cost")) {
        o.cost.fixed = c->Number("fixed", o.cost.fixed);
        o.cost.per_unit = c->Number("per_unit", o.cost.per_unit);
        RequireNonNegative(*c, "fixed", o.cost.fixed);
        RequireNonNegative(*c, "per_unit", o.cost.per_unit);
        c->Finish();
      }
      if (a.Has("handle_m")) o.handle_in_child = ToVec3(a.Vector("handle_m", 3, {}));
      o.kind = a.String("kind", "");
      a.Finish();
      world.objects.push_back(o);
    }
  }

  void ReadReachable(const std::vector<YAML::Node>& items, const std::string& key) {
    for (size_t i = 0; i < items.size(); ++i) {
      Map m(items[i], key + "[" + std::to_string(i) + "]", file);
      ReachableSurface r;
      r.name = m.String("name", "reachable_" + std::to_string(i));
      const std::string type = m.String("type", "plane");
      if (type == "plane") {
        r.kind = ReachableSurface::Kind::kPlane;
        if (!m.Has("min_m") || !m.Has("max_m"))
          m.Fail(m.path(), "a plane needs min_m and max_m", items[i]);
        const std::vector<double> lo = m.Vector("min_m", 2, {}), hi = m.Vector("max_m", 2, {});
        if (!(lo[0] < hi[0] && lo[1] < hi[1]))
          m.FailKey("max_m", "must be greater than min_m in x and y");
        r.region = AlignedBox2(Vec2(lo[0], lo[1]), Vec2(hi[0], hi[1]));
        if (m.Has("height_m") && m.Has("height_range_m")) {
          m.FailKey("height_range_m", "give height_m or height_range_m, not both");
        }
        if (m.Has("height_range_m")) {
          const std::vector<double> h = m.Vector("height_range_m", 2, {});
          if (h[0] > h[1])
            m.FailKey("height_range_m", "the first height must not exceed the second");
          r.z_min = h[0], r.z_max = h[1];
        } else {
          r.z_min = r.z_max = m.Number("height_m", 1.4);
        }
      } else if (type == "sphere") {
        r.kind = ReachableSurface::Kind::kSphere;
        if (!m.Has("center_m") || !m.Has("radius_m")) {
          m.Fail(m.path(), "a sphere needs center_m and radius_m", items[i]);
        }
        r.center = ToVec3(m.Vector("center_m", 3, {}));
        r.radius = m.Number("radius_m", 0);
        RequirePositive(m, "radius_m", r.radius);
      } else {
        m.FailKey("type", "unknown type '" + type + "' (want plane or sphere)");
      }
      m.Finish();
      world.reachable.push_back(r);
    }
  }

  // roi: surfaces, else the URDF's marked visuals, else (or with `auto`) the automatic ROIs,
  // which the loader only requests (experiments/auto_world.h finds them).
  void ReadRoiSection(Map& top) {
    World& w = world;
    double texels_per_m = 100.0;
    std::optional<Map> roi = top.Child("roi");
    if (roi) texels_per_m = roi->Number("texels_per_m", texels_per_m);
    if (roi) RequirePositive(*roi, "texels_per_m", texels_per_m);
    if (ctx.options.texels_per_m > 0) texels_per_m = ctx.options.texels_per_m;
    const bool auto_rois = roi && roi->Has("auto");
    if (auto_rois) {
      w.rois.clear();  // automatic ROIs replace the ones a Collada scene or the URDF marks
      ReadAutoRois(*roi, texels_per_m, w.auto_request);
    } else if (roi && roi->Has("faces")) {
      roi->FailKey("faces", "only allowed with auto (a surface's faces go under surfaces[])");
    }
    if (roi && roi->Has("surfaces")) {
      w.rois.clear();  // the file's surfaces replace ROIs a Collada scene marked
      ReadRois(*roi, texels_per_m);
    }
    if (roi) roi->Finish();
    if (w.rois.empty() && urdf && !auto_rois) AddMarkedRois(*urdf, w, texels_per_m, file);
    if (w.rois.empty() && !auto_rois) {
      // Nothing marked: the surfaces that opening something reveals.
      w.auto_request.rois = AutoRequest::Rois::kRevealed;
      w.auto_request.texels_per_m = texels_per_m;
    }
  }

  // articulations: a list, or absent / `auto`: every movable joint from first_joint on is a
  // candidate that the resolved world keeps when it is worth moving (a Collada scene brings its
  // own objects; placed objects add one per movable joint).
  void ReadArticulationSection(Map& top, size_t first_joint) {
    const bool auto_objects =
        !top.Has("articulations") ||
        (top.at("articulations").IsScalar() && top.at("articulations").Scalar() == "auto");
    if (auto_objects) {
      top.Take("articulations");
      AddObjectsForMovableJoints(world, first_joint);
      world.auto_request.articulations = true;
      return;
    }
    const YAML::Node a = top.at("articulations");
    if (a.IsScalar()) {
      top.FailKey("articulations",
                  "expected a list of articulations or auto, got '" + a.Scalar() + "'");
    }
    world.objects.clear();
    ReadArticulations(top.List("articulations"), "articulations");
  }

  void ReadRobot(Map& m) {
    Robot& r = world.robot;
    r.footprint_radius_m = m.Number("footprint_radius_m", r.footprint_radius_m);
    RequirePositive(m, "footprint_radius_m", r.footprint_radius_m);
    const std::vector<double> band =
        m.Vector("height_band_m", 2, {r.height_band_min_m, r.height_band_max_m});
    if (band[0] > band[1])
      m.FailKey("height_band_m", "the first height must not exceed the second");
    r.height_band_min_m = band[0], r.height_band_max_m = band[1];
    if (auto p = m.Child("initial_pose")) {
      start_given = true;
      r.initial_pose.x = p->Number("x_m", 0.0);
      r.initial_pose.y = p->Number("y_m", 0.0);
      r.initial_pose.yaw = p->Number("yaw_deg", 0.0) * kDeg;
      p->Finish();
    }
    if (auto c = m.Child("camera")) {
      CameraIntrinsics& cam = r.camera;
      const double fov = c->Number("fov_h_deg", cam.fov_h_rad / kDeg);
      if (!(fov > 0 && fov < 180)) c->FailKey("fov_h_deg", "must be in (0, 180)");
      cam.fov_h_rad = fov * kDeg;
      cam.width = c->Integer("width_px", cam.width);
      cam.height = c->Integer("height_px", cam.height);
      if (cam.width <= 0 || cam.width > 16384) c->FailKey("width_px", "must be in [1, 16384]");
      if (cam.height <= 0 || cam.height > 16384) c->FailKey("height_px", "must be in [1, 16384]");
      cam.near_m = c->Number("near_m", cam.near_m);
      cam.far_m = c->Number("far_m", cam.far_m);
      RequirePositive(*c, "near_m", cam.near_m);
      if (!(cam.far_m > cam.near_m)) c->FailKey("far_m", "must be greater than near_m");
      const std::vector<double> pan =
          c->Vector("pan_deg", 2, {r.pan_min_rad / kDeg, r.pan_max_rad / kDeg});
      const std::vector<double> tilt =
          c->Vector("tilt_deg", 2, {r.tilt_min_rad / kDeg, r.tilt_max_rad / kDeg});
      if (pan[0] > pan[1]) c->FailKey("pan_deg", "the first angle must not exceed the second");
      if (tilt[0] > tilt[1]) c->FailKey("tilt_deg", "the first angle must not exceed the second");
      r.pan_min_rad = pan[0] * kDeg, r.pan_max_rad = pan[1] * kDeg;
      r.tilt_min_rad = tilt[0] * kDeg, r.tilt_max_rad = tilt[1] * kDeg;
      c->Finish();
    }
  }
};

YAML::Node ParseYaml(const fs::path& path) {
  const std::string file = path.string();
  try {
    return YAML::LoadFile(file);
  } catch (const YAML::ParserException& e) {
    throw InputError(file, "yaml",
                     "malformed YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) +
                         ", column " + std::to_string(e.mark.column + 1) + ")");
  } catch (const YAML::BadFile&) {
    throw InputError(file, "", "cannot read the file");
  } catch (const YAML::Exception& e) {
    throw InputError(file, "yaml", std::string("malformed YAML: ") + e.what());
  }
}

}  // namespace

World LoadYamlWorld(const fs::path& path, LoadContext& ctx) {
  Loader L{path, path.string(), NormalAbsolute(path).parent_path(), ctx, {}, {}, false};
  const YAML::Node doc = ParseYaml(path);
  if (!doc.IsMap()) {
    throw InputError(L.file, "yaml", "the world file must be a mapping, got " + DescribeYaml(doc));
  }
  Map top(doc, "", L.file);
  top.RejectUnknown({"name", "urdf", "collada", "objects", "room", "package_paths", "floor_z_m",
                     "floor_links", "roi", "articulations", "reachable", "robot",
                     "panorama_anchors", "costs", "grid"});
  AddRoot(ctx.allowed_roots, L.dir);
  for (const std::string& p : top.Strings("package_paths")) {
    fs::path pp = p;
    if (pp.is_relative()) pp = L.dir / pp;
    AddRoot(ctx.package_roots, pp);
    AddRoot(ctx.allowed_roots, pp);
  }
  if (top.Has("urdf") && top.Has("collada"))
    top.FailKey("collada", "give urdf or collada, not both");
  auto scene_path = [&](const std::string& key) {
    const std::string ref = top.String(key, "");
    if (ref.empty()) top.FailKey(key, "must not be empty");
    fs::path p = ref;
    if (p.is_relative()) p = L.dir / p;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) top.FailKey(key, "file not found: " + p.string());
    return p;
  };
  if (top.Has("urdf")) {
    const fs::path up = scene_path("urdf");
    L.urdf = ReadUrdf(up, ctx);
    L.world = std::move(L.urdf->world);  // the shapes stay, indexed into L.world
  } else if (top.Has("collada")) {
    L.world = LoadColladaCompat(scene_path("collada"), ctx);
    L.from_collada = true;
  } else {
    L.world.links.push_back(NamedLink("world"));
  }
  World& w = L.world;
  w.source = path;
  w.name = top.String("name", path.stem().string());
  w.floor_z = top.Number("floor_z_m", 0.0);
  Composition composition;
  if (top.Has("objects") || top.Has("room")) {
    if (!L.urdf) L.urdf.emplace();
    composition = Compose(top, w, L.urdf->shapes, L.dir, ctx);
  }
  for (const std::string& name : top.Strings("floor_links")) {
    const int link = LinkByName(w, top, "floor_links", name);
    for (Geometry& g : w.geometries) {
      if (g.link == link) g.role = GeometryRole::kFloor;
    }
  }

  L.ReadRoiSection(top);
  L.ReadArticulationSection(top, L.from_collada ? composition.first_joint : 0);

  if (top.Has("reachable")) {
    w.reachable.clear();
    L.ReadReachable(top.List("reachable"), "reachable");
  } else if (w.reachable.empty() && !composition.empty()) {
    w.reachable.push_back(ComposedReachable(w, composition));
  }
  if (w.reachable.empty()) {
    throw InputError(L.file, "reachable", "the world needs at least one reachable surface");
  }

  if (auto robot = top.Child("robot")) {
    L.ReadRobot(*robot);
    robot->Finish();
  }

  for (const YAML::Node& item : top.List("panorama_anchors")) {
    Map a(item, "panorama_anchors[" + std::to_string(w.panorama_anchors.size()) + "]", L.file);
    PanoramaAnchor anchor;
    anchor.name = a.RequiredString("name");
    anchor.link = a.Has("link") ? LinkByName(w, a, "link", a.String("link", "")) : 0;
    anchor.position_in_link = ToVec3(a.Vector("position_m", 3, {0, 0, 0}));
    a.Finish();
    w.panorama_anchors.push_back(anchor);
  }

  if (auto c = top.Child("costs")) {
    VisitFields(w.costs, FieldReader{*c});
    c->Finish();
  }

  w.grid.inscribed_radius_m = w.robot.footprint_radius_m;
  if (auto g = top.Child("grid")) {
    VisitFields(w.grid, FieldReader{*g});
    const GridProblem p = CheckGrid(w.grid);
    if (!p.problem.empty()) g->FailKey(p.key, p.problem);
    g->Finish();
  }
  // A composition places objects anywhere: (0, 0) may well be inside one.
  if (!composition.empty() && !L.start_given) w.robot.initial_pose = DefaultStart(w);
  top.Finish();
  return w;
}

}  // namespace articover::detail
