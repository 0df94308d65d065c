#include "compose.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <system_error>

#include "mesh_import.h"
#include "primitives.h"

namespace articover::detail {

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Exported models touch or interpenetrate by a few millimetres where they stand side by side.
constexpr double kOverlapToleranceM = 0.01;

std::string Metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", v);
  return buf;
}

/// One `objects` entry as written.
struct Placement {
  std::string name;
  std::string element;  // objects[i], for messages
  fs::path file;
  bool is_urdf = true;
  Vec3 xyz = Vec3::Zero();  // x, y on the floor; z an offset (above the floor for floor: auto)
  double yaw_rad = 0.0;
  std::optional<double> scale, height_m;
  bool y_up = false;
  bool floor_auto = true;
};

/// A placed object's closed-state bounding box in the floor plane.
struct Placed {
  std::string name, element;
  AlignedBox2 box;
};

Vec3 ReadXyz(StrictYamlMap& m) {
  const std::optional<YAML::Node> v = m.Take("xyz_m");
  if (!v) return Vec3::Zero();
  if (!v->IsSequence() || (v->size() != 2 && v->size() != 3)) {
    m.Fail(m.Key("xyz_m"), "expected a list of 2 or 3 numbers, got " + DescribeYaml(*v), *v);
  }
  const std::vector<double> xyz = m.ToVector(*v, v->size(), m.Key("xyz_m"));
  return Vec3(xyz[0], xyz[1], xyz.size() == 3 ? xyz[2] : 0.0);
}

std::optional<double> PositiveNumber(StrictYamlMap& m, const std::string& key) {
  const std::optional<double> v = m.OptNumber(key);
  if (v && !(*v > 0)) m.FailKey(key, "must be positive");
  return v;
}

Placement ReadPlacement(StrictYamlMap& m, const YAML::Node& node, const fs::path& dir) {
  Placement p;
  p.element = m.path();
  p.name = m.RequiredString("name");
  if (p.name.find('/') != std::string::npos) {
    m.FailKey("name", "must not contain '/' (it prefixes the object's link and joint names)");
  }
  if (m.Has("urdf") == m.Has("mesh")) m.Fail(m.path(), "needs exactly one of urdf, mesh", node);
  p.is_urdf = m.Has("urdf");
  const std::string key = p.is_urdf ? "urdf" : "mesh";
  const std::string ref = m.String(key, "");
  if (ref.empty()) m.FailKey(key, "must not be empty");
  p.file = ref;
  if (p.file.is_relative()) p.file = dir / p.file;
  std::error_code ec;
  if (!fs::is_regular_file(p.file, ec)) m.FailKey(key, "file not found: " + p.file.string());
  p.xyz = ReadXyz(m);
  p.yaw_rad = m.Number("yaw_deg", 0.0) * kDeg;
  if (m.Has("scale") && m.Has("scale_to_height_m")) {
    m.FailKey("scale_to_height_m", "give scale or scale_to_height_m, not both");
  }
  p.scale = PositiveNumber(m, "scale");
  p.height_m = PositiveNumber(m, "scale_to_height_m");
  const std::string up = m.String("up_axis", "z");
  if (up != "z" && up != "y") m.FailKey("up_axis", "unknown up axis '" + up + "' (want z or y)");
  p.y_up = up == "y";
  const std::string floor = m.String("floor", "auto");
  if (floor != "auto" && floor != "keep") {
    m.FailKey("floor", "unknown floor mode '" + floor + "' (want auto or keep)");
  }
  p.floor_auto = floor == "auto";
  m.Finish();
  return p;
}

// A mesh file as a model of one static link (named after the object alone) whose meshes are
// obstacles; its one shape is named "mesh" so that `visual: mesh` can make it an ROI.
UrdfModel MeshModel(const Placement& p, LoadContext& ctx, const std::string& file) {
  AddRoot(ctx.allowed_roots, NormalAbsolute(p.file).parent_path());
  const std::string ext = p.file.extension().string();
  if (ext != Lower(ext)) {
    ctx.Warn(file + ": " + p.element + ".mesh: upper-case mesh extension '" + ext + "' accepted");
  }
  UrdfModel m;
  m.world.links.push_back(NamedLink(""));
  UrdfShape shape;
  shape.name = "mesh";
  for (TriangleMesh& mesh :
       ImportMeshFile(p.file, Eigen::Affine3d::Identity(), ctx, file, p.element + ".mesh")) {
    Geometry g;
    g.mesh = static_cast<int>(m.world.meshes.size());
    shape.meshes.push_back(g.mesh);
    m.world.geometries.push_back(g);
    m.world.meshes.push_back(std::move(mesh));
  }
  m.shapes.push_back(shape);
  return m;
}

UrdfModel LoadModel(const Placement& p, LoadContext& ctx, const std::string& file) {
  const bool keep = ctx.keep_mesh_axes;
  ctx.keep_mesh_axes = p.y_up;
  UrdfModel m = p.is_urdf ? ReadUrdf(p.file, ctx) : MeshModel(p, ctx, file);
  ctx.keep_mesh_axes = keep;
  return m;
}

// Uniform scale about the model's root origin: every mesh vertex, joint origin and prismatic
// travel, and the inertials (mass with volume, inertia with mass times length squared).
void ScaleModel(World& w, double s) {
  for (TriangleMesh& m : w.meshes) {
    for (Vec3f& p : m.positions) p *= static_cast<float>(s);
  }
  for (Joint& j : w.joints) {
    j.X_PJ.translation() *= s;
    for (Keyframe& k : j.keyframes) k.X_JC.translation() *= s;
    if (j.type == JointType::kPrismatic) {
      j.lower *= s, j.upper *= s, j.default_position *= s, j.velocity *= s;
    }
  }
  for (Link& l : w.links) {
    if (l.com_in_link_m) *l.com_in_link_m *= s;
    if (l.mass_kg) *l.mass_kg *= s * s * s;
    if (l.inertia_diag_kgm2) *l.inertia_diag_kgm2 *= s * s * s * s * s;
  }
}

// Bounds of the model's geometry with every articulation closed (p = 0, as the composed world's
// objects define it), with the root at X.
AlignedBox3 ClosedBounds(World& w, const Iso3& X) {
  if (w.objects.empty()) AddObjectsForMovableJoints(w);
  const std::vector<Iso3> X_WL = LinkPoses(w, WorldState::Initial(w));
  AlignedBox3 box;
  for (const Geometry& g : w.geometries) {
    const Iso3 X_L = X * X_WL[g.link];
    for (const Vec3f& p : w.meshes[g.mesh].positions) box.extend(X_L * p.cast<double>());
  }
  return box;
}

// Scales the model as asked and returns the pose of its root in the world; `placed` receives
// its closed-state floor-plane box.
Iso3 PlaceModel(const Placement& p, World& w, double floor_z, const std::string& file,
                AlignedBox2& placed) {
  Iso3 R = Iso3::Identity();
  // Y-up to Z-up by +90 degrees about x at the root: the object's +y becomes the world's +z,
  // and every link frame and mesh below the root follows.
  R.linear() = (Eigen::AngleAxisd(p.yaw_rad, Vec3::UnitZ()) *
                Eigen::AngleAxisd(p.y_up ? std::numbers::pi / 2 : 0.0, Vec3::UnitX()))
                   .toRotationMatrix();
  AlignedBox3 box = ClosedBounds(w, R);
  if (box.isEmpty()) throw InputError(file, p.element, "object '" + p.name + "' has no geometry");
  double s = p.scale.value_or(1.0);
  if (p.height_m) {
    const double h = box.sizes().z();
    if (!(h > 0)) {
      throw InputError(file, p.element + ".scale_to_height_m",
                       "object '" + p.name + "' has no height to scale");
    }
    s = *p.height_m / h;
  }
  if (s != 1.0) {
    ScaleModel(w, s);
    box = ClosedBounds(w, R);
  }
  const double z = p.floor_auto ? floor_z - box.min().z() + p.xyz.z() : p.xyz.z();
  const Vec3 t(p.xyz.x(), p.xyz.y(), z);
  placed = AlignedBox2(box.min().head<2>() + t.head<2>(), box.max().head<2>() + t.head<2>());
  Iso3 X = Iso3::Identity();
  X.translation() = t;
  return X * R;
}

// The names already taken in the world, so that a merge can refuse a clash.
struct Names {
  std::set<std::string> links, joints;

  explicit Names(const World& w) {
    for (const Link& l : w.links) links.insert(l.name);
    for (const Joint& j : w.joints) joints.insert(j.name);
  }
  void Take(std::set<std::string>& set, const std::string& kind, const std::string& name,
            const std::string& file, const std::string& element) {
    if (!set.insert(name).second) {
      throw InputError(file, element,
                       kind + " name '" + name + "' is already used in the world (rename it)");
    }
  }
};

// Appends the model under `name` ("NAME/link"), its root hung from links[0] at X_WR.
void Merge(World& w, std::vector<UrdfShape>& shapes, UrdfModel&& m, const std::string& name,
           const Iso3& X_WR, const std::string& file, const std::string& element) {
  Names names(w);
  auto prefixed = [&](const std::string& n) { return n.empty() ? name : name + "/" + n; };
  const int l0 = static_cast<int>(w.links.size());
  const int m0 = static_cast<int>(w.meshes.size());
  Joint place;
  place.name = name;
  place.parent_link = 0;
  place.child_link = l0;
  place.X_PJ = X_WR;
  names.Take(names.joints, "joint", place.name, file, element);
  const int j0 = static_cast<int>(w.joints.size()) + 1;
  w.joints.push_back(place);
  for (size_t i = 0; i < m.world.links.size(); ++i) {
    Link l = std::move(m.world.links[i]);
    l.name = prefixed(l.name);
    l.parent_joint = i == 0 ? j0 - 1 : l.parent_joint + j0;
    names.Take(names.links, "link", l.name, file, element);
    w.links.push_back(std::move(l));
  }
  for (Joint& j : m.world.joints) {
    j.name = prefixed(j.name);
    j.parent_link += l0, j.child_link += l0;
    names.Take(names.joints, "joint", j.name, file, element);
    w.joints.push_back(std::move(j));
  }
  for (TriangleMesh& mesh : m.world.meshes) {
    mesh.name = prefixed(mesh.name);
    w.meshes.push_back(std::move(mesh));
  }
  for (Geometry g : m.world.geometries) {
    g.link += l0, g.mesh += m0;
    w.geometries.push_back(g);
  }
  for (UrdfShape& s : m.shapes) {
    s.link += l0;
    for (int& i : s.meshes) i += m0;
    shapes.push_back(std::move(s));
  }
}

void CheckOverlaps(const std::vector<Placed>& placed, const std::string& file) {
  for (size_t j = 1; j < placed.size(); ++j) {
    for (size_t i = 0; i < j; ++i) {
      const AlignedBox2& a = placed[i].box;
      const AlignedBox2& b = placed[j].box;
      const Vec2 d = a.max().cwiseMin(b.max()) - a.min().cwiseMax(b.min());
      if (d.x() > kOverlapToleranceM && d.y() > kOverlapToleranceM) {
        throw InputError(file, placed[j].element,
                         "object '" + placed[j].name + "' overlaps object '" + placed[i].name +
                             "' (their closed-state floor-plane boxes intersect by " +
                             Metres(d.x()) + " x " + Metres(d.y()) + "); move one of them");
      }
    }
  }
}

void AddRoomMesh(World& w, int link, TriangleMesh mesh, const char* name, const Vec3& at,
                 GeometryRole role) {
  mesh.name = name;
  TransformMesh(mesh, Eigen::Affine3d(Eigen::Translation3d(at)));
  Geometry g;
  g.link = link;
  g.mesh = static_cast<int>(w.meshes.size());
  g.role = role;
  w.geometries.push_back(g);
  w.meshes.push_back(std::move(mesh));
}

// A floor (size_m, at floor_z) and four walls just outside it, on a link "room" hung from
// links[0] by the fixed joint "room".
void BuildRoom(World& w, const AlignedBox2& in, double height, double thick,
               const std::string& file) {
  Names names(w);
  names.Take(names.links, "link", "room", file, "room");
  names.Take(names.joints, "joint", "room", file, "room");
  const int link = static_cast<int>(w.links.size());
  Joint j;
  j.name = "room";
  j.parent_link = 0;
  j.child_link = link;
  Link l = NamedLink("room");
  l.parent_joint = static_cast<int>(w.joints.size());
  w.joints.push_back(j);
  w.links.push_back(l);
  const Vec2 c = in.center(), size = in.sizes();
  const double z = w.floor_z;
  AddRoomMesh(w, link, MakeBox(Vec3(size.x(), size.y(), 0.0), 1u << 4), "room/floor",
              Vec3(c.x(), c.y(), z), GeometryRole::kFloor);
  const double zc = z + height / 2;
  for (int side : {-1, 1}) {
    AddRoomMesh(w, link, MakeBox(Vec3(thick, size.y() + 2 * thick, height)), "room/wall",
                Vec3(c.x() + side * (size.x() + thick) / 2, c.y(), zc), GeometryRole::kObstacle);
    AddRoomMesh(w, link, MakeBox(Vec3(size.x(), thick, height)), "room/wall",
                Vec3(c.x(), c.y() + side * (size.y() + thick) / 2, zc), GeometryRole::kObstacle);
  }
}

// `room: {size_m, wall_height_m, wall_thickness_m, center_m}`; the centre defaults to that of
// the placed objects' boxes (else of all geometry), so the room is around everything.
std::optional<AlignedBox2> ReadRoom(StrictYamlMap& top, World& w,
                                    const std::vector<Placed>& placed) {
  std::optional<StrictYamlMap> room = top.Child("room");
  if (!room) return std::nullopt;
  if (!room->Has("size_m")) room->Fail(room->Key("size_m"), "missing required key", top.at("room"));
  const std::vector<double> size = room->Vector("size_m", 2, {});
  if (!(size[0] > 0 && size[1] > 0)) room->FailKey("size_m", "sizes must be positive");
  const double height = PositiveNumber(*room, "wall_height_m").value_or(2.5);
  const double thick = PositiveNumber(*room, "wall_thickness_m").value_or(0.1);
  AlignedBox2 all;
  for (const Placed& p : placed) all.extend(p.box);
  if (all.isEmpty()) {
    const AlignedBox3 b = w.Bounds();  // a room around a `urdf:` scene alone
    all = b.isEmpty() ? AlignedBox2(Vec2::Zero(), Vec2::Zero())
                      : AlignedBox2(b.min().head<2>(), b.max().head<2>());
  }
  const std::vector<double> c = room->Vector("center_m", 2, {all.center().x(), all.center().y()});
  room->Finish();
  const Vec2 half(size[0] / 2, size[1] / 2);
  const AlignedBox2 in(Vec2(c[0], c[1]) - half, Vec2(c[0], c[1]) + half);
  const AlignedBox2 slack(in.min() - Vec2::Constant(kOverlapToleranceM),
                          in.max() + Vec2::Constant(kOverlapToleranceM));
  for (const Placed& p : placed) {
    if (!slack.contains(p.box)) {
      throw InputError(top.file(), p.element,
                       "object '" + p.name + "' extends outside the room (room.size_m " +
                           Metres(size[0]) + " x " + Metres(size[1]) + ")");
    }
  }
  BuildRoom(w, in, height, thick, top.file());
  return in;
}

}  // namespace

Composition Compose(StrictYamlMap& top, World& world, std::vector<UrdfShape>& shapes,
                    const fs::path& dir, LoadContext& ctx) {
  Composition c;
  c.first_joint = world.joints.size();
  const std::string& file = top.file();
  const std::vector<YAML::Node> items = top.List("objects");
  std::map<std::string, std::string> element_of;  // object name -> objects[i]
  std::vector<Placed> placed;
  for (size_t i = 0; i < items.size(); ++i) {
    StrictYamlMap m(items[i], "objects[" + std::to_string(i) + "]", file);
    const Placement p = ReadPlacement(m, items[i], dir);
    if (auto [it, fresh] = element_of.emplace(p.name, p.element); !fresh) {
      throw InputError(file, p.element + ".name",
                       "duplicate object name '" + p.name + "' (also " + it->second + ")");
    }
    UrdfModel model = LoadModel(p, ctx, file);
    Placed pl{p.name, p.element, {}};
    const Iso3 X_WR = PlaceModel(p, model.world, world.floor_z, file, pl.box);
    Merge(world, shapes, std::move(model), p.name, X_WR, file, p.element);
    placed.push_back(pl);
  }
  CheckOverlaps(placed, file);
  c.placed_objects = static_cast<int>(placed.size());
  c.room = ReadRoom(top, world, placed);
  return c;
}

ReachableSurface ComposedReachable(const World& world, const Composition& composition) {
  ReachableSurface r = DefaultReachable(world);  // grown by kDefaultFloorMarginM
  if (composition.room) r.region = *composition.room;
  return r;
}

}  // namespace articover::detail
