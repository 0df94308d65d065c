#include "urdf.h"

#include <tinyxml2.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "articover/sim/roi_atlas.h"
#include "mesh_import.h"
#include "primitives.h"

namespace articover::detail {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

namespace {

struct Reader {
  std::string file;  // for messages
  fs::path dir;
  LoadContext& ctx;
  std::map<std::string, Material> materials;  // top-level named materials

  [[noreturn]] void Fail(const std::string& element, const std::string& problem,
                         const XMLElement* at) const {
    throw InputError(file, element, problem + LineSuffix(at ? at->GetLineNum() : 0));
  }

  std::string RequiredAttr(const XMLElement* e, const char* attr,
                           const std::string& element) const {
    const char* v = e->Attribute(attr);
    if (!v || !*v) Fail(element, std::string("missing attribute '") + attr + "'", e);
    return v;
  }

  std::vector<double> Numbers(const XMLElement* e, const char* attr, size_t n,
                              const std::string& element, std::vector<double> fallback) const {
    const char* v = e ? e->Attribute(attr) : nullptr;
    if (!v) return fallback;
    try {
      return ParseDoubles(v, n, file, element + "." + attr);
    } catch (const InputError& err) {
      Fail(element + "." + attr, err.problem(), e);
    }
  }

  double Number(const XMLElement* e, const char* attr, const std::string& element,
                double fallback) const {
    return Numbers(e, attr, 1, element, {fallback})[0];
  }

  Iso3 Origin(const XMLElement* parent, const std::string& element) const {
    const XMLElement* o = parent->FirstChildElement("origin");
    Iso3 X = Iso3::Identity();
    if (!o) return X;
    const std::vector<double> xyz = Numbers(o, "xyz", 3, element + ".origin", {0, 0, 0});
    const std::vector<double> rpy = Numbers(o, "rpy", 3, element + ".origin", {0, 0, 0});
    X.translation() = Vec3(xyz[0], xyz[1], xyz[2]);
    X.linear() =
        (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
            .toRotationMatrix();
    return X;
  }

  // <material name=...><color rgba/><texture filename/></material>; returns whether it had a
  // colour or texture of its own (false: a reference by name only).
  bool ParseMaterial(const XMLElement* m, const std::string& element, Material& out) const {
    out.name = m->Attribute("name") ? m->Attribute("name") : "";
    bool own = false;
    if (const XMLElement* c = m->FirstChildElement("color")) {
      const std::vector<double> rgba =
          Numbers(c, "rgba", 4, element + ".color", {0.7, 0.7, 0.7, 1});
      out.diffuse = Vec3f(float(rgba[0]), float(rgba[1]), float(rgba[2]));
      own = true;
    }
    if (const XMLElement* t = m->FirstChildElement("texture")) {
      if (const char* fn = t->Attribute("filename")) {
        try {
          out.texture =
              ResolveResource(fn, dir, ctx, file, element + ".texture.filename", t->GetLineNum());
        } catch (const InputError& err) {
          // A texture only changes colours, never geometry: warn and draw the colour.
          ctx.Warn(err.what());
        }
      }
      own = true;
    }
    return own;
  }
};

std::string Indexed(const std::string& kind, const std::string& name) {
  return kind + "[" + name + "]";
}

}  // namespace

TriangleMesh MergeMeshes(const World& world, const std::vector<int>& meshes,
                         const std::string& name) {
  TriangleMesh out;
  out.name = name;
  for (int i : meshes) {
    const TriangleMesh& m = world.meshes[i];
    if (out.positions.empty()) out.material = m.material;
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    out.positions.insert(out.positions.end(), m.positions.begin(), m.positions.end());
    for (uint32_t idx : m.indices) out.indices.push_back(base + idx);
  }
  return out;
}

UrdfModel ReadUrdf(const fs::path& path, LoadContext& ctx) {
  const std::string file = path.string();
  const fs::path dir = NormalAbsolute(path).parent_path();
  {
    fs::path d = dir;
    for (int up = 0; up <= 2; ++up) {
      AddRoot(ctx.package_roots, d);
      AddRoot(ctx.allowed_roots, d);
      if (!d.has_parent_path() || d.parent_path() == d) break;
      d = d.parent_path();
    }
  }
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) {
    if (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
        doc.ErrorID() == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
        doc.ErrorID() == tinyxml2::XML_ERROR_FILE_READ_ERROR) {
      throw InputError(file, "", "cannot read the file");
    }
    // "XML_ERROR_MISMATCHED_ELEMENT" -> "mismatched element".
    std::string what = doc.ErrorName();
    if (what.rfind("XML_ERROR_", 0) == 0) what = what.substr(10);
    for (char& c : what)
      c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    throw InputError(file, "xml", "malformed XML: " + what + LineSuffix(doc.ErrorLineNum()));
  }
  const XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") {
    throw InputError(file, robot ? robot->Name() : "xml",
                     "the root element must be <robot> (is this a URDF file?)");
  }
  // xacro leaves xacro:* elements; Debian 12 has no xacro, so ask for an expanded file.
  {
    std::vector<const XMLElement*> stack{robot};
    while (!stack.empty()) {
      const XMLElement* e = stack.back();
      stack.pop_back();
      if (std::string(e->Name()).rfind("xacro:", 0) == 0) {
        throw InputError(file, e->Name(),
                         "xacro macros are not supported: expand the file with xacro first" +
                             LineSuffix(e->GetLineNum()));
      }
      for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
        stack.push_back(c);
      }
    }
  }

  Reader r{file, dir, ctx, {}};
  UrdfModel model;
  World& w = model.world;
  w.source = path;
  w.name = robot->Attribute("name") && *robot->Attribute("name") ? robot->Attribute("name")
                                                                 : path.stem().string();

  for (const XMLElement* m = robot->FirstChildElement("material"); m;
       m = m->NextSiblingElement("material")) {
    Material mat;
    const std::string name = r.RequiredAttr(m, "name", "material");
    r.ParseMaterial(m, Indexed("material", name), mat);
    r.materials[name] = mat;
  }

  // Links, in document order for now.
  struct RawLink {
    std::string name;
    const XMLElement* e;
  };
  std::vector<RawLink> raw_links;
  std::map<std::string, int> link_index;
  for (const XMLElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const std::string name = r.RequiredAttr(l, "name", "link");
    if (link_index.count(name)) r.Fail(Indexed("link", name), "duplicate link name", l);
    link_index[name] = static_cast<int>(raw_links.size());
    raw_links.push_back({name, l});
  }
  if (raw_links.empty()) throw InputError(file, "robot", "the URDF has no <link>");

  struct RawJoint {
    Joint joint;
    std::string parent, child;
    const XMLElement* e;
  };
  std::vector<RawJoint> raw_joints;
  std::set<std::string> joint_names;
  std::map<std::string, std::string> parent_of;  // child link -> joint name
  for (const XMLElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    RawJoint rj;
    rj.e = j;
    Joint& joint = rj.joint;
    joint.name = r.RequiredAttr(j, "name", "joint");
    const std::string el = Indexed("joint", joint.name);
    if (!joint_names.insert(joint.name).second) r.Fail(el, "duplicate joint name", j);
    const std::string type = r.RequiredAttr(j, "type", el);
    if (type == "fixed") {
      joint.type = JointType::kFixed;
    } else if (type == "revolute") {
      joint.type = JointType::kRevolute;
    } else if (type == "continuous") {
      joint.type = JointType::kContinuous;
    } else if (type == "prismatic") {
      joint.type = JointType::kPrismatic;
    } else if (type == "floating" || type == "planar") {
      r.Fail(el + ".type",
             "joint type '" + type +
                 "' is not supported (articover supports fixed, revolute, continuous, prismatic)",
             j);
    } else {
      r.Fail(el + ".type",
             "unknown joint type '" + type + "' (want fixed, revolute, continuous or prismatic)",
             j);
    }
    const XMLElement* parent = j->FirstChildElement("parent");
    const XMLElement* child = j->FirstChildElement("child");
    if (!parent) r.Fail(el, "missing <parent link=...>", j);
    if (!child) r.Fail(el, "missing <child link=...>", j);
    rj.parent = r.RequiredAttr(parent, "link", el + ".parent");
    rj.child = r.RequiredAttr(child, "link", el + ".child");
    if (!link_index.count(rj.parent)) {
      r.Fail(el + ".parent", "parent link '" + rj.parent + "' is not defined", parent);
    }
    if (!link_index.count(rj.child)) {
      r.Fail(el + ".child", "child link '" + rj.child + "' is not defined", child);
    }
    if (rj.parent == rj.child) r.Fail(el, "link '" + rj.child + "' is its own parent", j);
    if (auto it = parent_of.find(rj.child); it != parent_of.end()) {
      r.Fail(el + ".child",
             "link '" + rj.child + "' already has parent joint '" + it->second +
                 "' (a link can have only one parent)",
             child);
    }
    parent_of[rj.child] = joint.name;
    joint.X_PJ = r.Origin(j, el);
    if (joint.type != JointType::kFixed) {
      const XMLElement* axis = j->FirstChildElement("axis");
      const std::vector<double> a = r.Numbers(axis, "xyz", 3, el + ".axis", {1, 0, 0});
      const Vec3 v(a[0], a[1], a[2]);
      if (v.norm() < 1e-9) r.Fail(el + ".axis.xyz", "axis must not be zero", axis ? axis : j);
      joint.axis = v.normalized();
    }
    const XMLElement* limit = j->FirstChildElement("limit");
    if (limit) {
      joint.effort = r.Number(limit, "effort", el + ".limit", 0.0);
      joint.velocity = r.Number(limit, "velocity", el + ".limit", 0.0);
    }
    if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
      if (!limit) r.Fail(el, "a " + type + " joint needs <limit lower=... upper=...>", j);
      joint.lower = r.Number(limit, "lower", el + ".limit", 0.0);
      joint.upper = r.Number(limit, "upper", el + ".limit", 0.0);
      if (joint.lower > joint.upper) {
        r.Fail(el + ".limit",
               "lower (" + std::to_string(joint.lower) + ") is greater than upper (" +
                   std::to_string(joint.upper) + ")",
               limit);
      }
      joint.default_position = std::clamp(0.0, joint.lower, joint.upper);
    } else if (joint.type == JointType::kContinuous) {
      joint.lower = -std::numeric_limits<double>::infinity();
      joint.upper = std::numeric_limits<double>::infinity();
    }
    if (j->FirstChildElement("mimic")) {
      ctx.Warn(file + ": " + el + ": <mimic> is ignored (the joint moves on its own)");
    }
    raw_joints.push_back(std::move(rj));
  }

  // The root: the one link without a parent.
  std::vector<std::string> roots;
  for (const RawLink& l : raw_links) {
    if (!parent_of.count(l.name)) roots.push_back(l.name);
  }
  if (roots.empty()) {
    const RawJoint& first = raw_joints.front();
    throw InputError(
        file, Indexed("joint", first.joint.name),
        "the joints form a cycle: every link has a parent" + LineSuffix(first.e->GetLineNum()));
  }
  if (roots.size() > 1) {
    throw InputError(file, Indexed("link", roots[1]),
                     "the URDF has several root links ('" + roots[0] + "', '" + roots[1] +
                         "'); connect them with joints");
  }
  // Order links root-first (breadth first); anything unreached sits on a cycle.
  std::map<std::string, std::vector<size_t>> joints_of_parent;
  for (size_t i = 0; i < raw_joints.size(); ++i)
    joints_of_parent[raw_joints[i].parent].push_back(i);
  std::vector<std::string> order{roots[0]};
  for (size_t k = 0; k < order.size(); ++k) {
    for (size_t ji : joints_of_parent[order[k]]) order.push_back(raw_joints[ji].child);
  }
  if (order.size() != raw_links.size()) {
    std::set<std::string> reached(order.begin(), order.end());
    for (const RawJoint& rj : raw_joints) {
      if (!reached.count(rj.child)) {
        throw InputError(file, Indexed("joint", rj.joint.name),
                         "the joints form a cycle through link '" + rj.child + "'" +
                             LineSuffix(rj.e->GetLineNum()));
      }
    }
  }
  std::map<std::string, int> final_index;
  for (const std::string& name : order) {
    final_index[name] = static_cast<int>(w.links.size());
    w.links.push_back(NamedLink(name));
  }
  for (RawJoint& rj : raw_joints) {
    rj.joint.parent_link = final_index[rj.parent];
    rj.joint.child_link = final_index[rj.child];
    w.links[rj.joint.child_link].parent_joint = static_cast<int>(w.joints.size());
    w.joints.push_back(rj.joint);
  }

  // Inertial properties (optional; the simulation estimates missing ones).
  for (const std::string& lname : order) {
    const XMLElement* in = raw_links[link_index[lname]].e->FirstChildElement("inertial");
    if (!in) continue;
    const std::string el = Indexed("link", lname) + ".inertial";
    Link& link = w.links[final_index[lname]];
    const Iso3 X_LI = r.Origin(in, el);
    link.com_in_link_m = X_LI.translation();
    if (const XMLElement* m = in->FirstChildElement("mass")) {
      const double mass = r.Number(m, "value", el + ".mass", 0.0);
      if (mass < 0) r.Fail(el + ".mass.value", "mass must not be negative", m);
      link.mass_kg = mass;
    }
    if (const XMLElement* i = in->FirstChildElement("inertia")) {
      auto get = [&](const char* a) { return r.Number(i, a, el + ".inertia", 0.0); };
      // Read every value before building the matrix: a bad number throws, and an exception out
      // of an Eigen comma initializer asserts in its destructor (found by fuzz_urdf).
      const double ixx = get("ixx"), ixy = get("ixy"), ixz = get("ixz"), iyy = get("iyy"),
                   iyz = get("iyz"), izz = get("izz");
      Eigen::Matrix3d I;
      I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      const Eigen::Matrix3d I_L = X_LI.linear() * I * X_LI.linear().transpose();
      link.inertia_diag_kgm2 = I_L.diagonal();
    }
  }

  // Geometry.
  for (const std::string& lname : order) {
    const XMLElement* le = raw_links[link_index[lname]].e;
    const int link = final_index[lname];
    for (const char* kind : {"visual", "collision"}) {
      int idx = 0;
      for (const XMLElement* v = le->FirstChildElement(kind); v;
           v = v->NextSiblingElement(kind), ++idx) {
        const bool is_visual = std::string(kind) == "visual";
        UrdfShape shape;
        shape.name = v->Attribute("name") ? v->Attribute("name") : "";
        shape.link = link;
        shape.visual = is_visual;
        const std::string el = Indexed("link", lname) + "." + kind + "[" +
                               (shape.name.empty() ? std::to_string(idx) : shape.name) + "]";
        const Iso3 X_LV = r.Origin(v, el);
        Material material;
        bool has_material = false;
        if (is_visual) {
          if (const XMLElement* m = v->FirstChildElement("material")) {
            has_material = r.ParseMaterial(m, el + ".material", material);
            if (!has_material && !material.name.empty()) {
              auto it = r.materials.find(material.name);
              if (it != r.materials.end()) {
                material = it->second;
                has_material = true;
              } else {
                ctx.Warn(file + ": " + el + ".material: material '" + material.name +
                         "' is not defined; using the default colour");
              }
            }
            shape.material_name = material.name;
          }
        }
        const XMLElement* g = v->FirstChildElement("geometry");
        if (!g || !g->FirstChildElement()) r.Fail(el, "missing <geometry>", v);
        const XMLElement* s = g->FirstChildElement();
        const std::string gtype = s->Name();
        const std::string gel = el + ".geometry." + gtype;
        std::vector<TriangleMesh> meshes;
        auto positive = [&](const char* attr, size_t n) {
          const char* text = s->Attribute(attr);
          if (!text) r.Fail(gel, std::string("missing attribute '") + attr + "'", s);
          std::vector<double> vals = r.Numbers(s, attr, n, gel, {});
          for (double x : vals) {
            if (!(x > 0)) r.Fail(gel + "." + attr, "must be positive", s);
          }
          return vals;
        };
        if (gtype == "box") {
          const std::vector<double> size = positive("size", 3);
          meshes.push_back(MakeBox(Vec3(size[0], size[1], size[2])));
        } else if (gtype == "cylinder") {
          const double radius = positive("radius", 1)[0], length = positive("length", 1)[0];
          meshes.push_back(MakeCylinder(radius, length));
        } else if (gtype == "sphere") {
          meshes.push_back(MakeSphere(positive("radius", 1)[0]));
        } else if (gtype == "mesh") {
          const std::string fn = r.RequiredAttr(s, "filename", gel);
          const fs::path mesh_path =
              ResolveResource(fn, dir, ctx, file, gel + ".filename", s->GetLineNum());
          const std::vector<double> scale = r.Numbers(s, "scale", 3, gel, {1, 1, 1});
          for (double x : scale) {
            if (x == 0.0) r.Fail(gel + ".scale", "scale must not be zero", s);
          }
          Eigen::Affine3d X = Eigen::Affine3d(X_LV.matrix());
          X = X * Eigen::Scaling(scale[0], scale[1], scale[2]);
          meshes = ImportMeshFile(mesh_path, X, ctx, file, gel);
        } else {
          r.Fail(gel, "unsupported geometry <" + gtype + "> (want box, cylinder, sphere or mesh)",
                 s);
        }
        if (gtype != "mesh") {
          for (TriangleMesh& m : meshes) {
            TransformMesh(m, Eigen::Affine3d(X_LV.matrix()));
            // Absurd sizes overflow float: the same NaN/Inf check as for mesh files.
            const int64_t dropped = CleanMesh(m, file, gel);
            if (ctx.report) ctx.report->degenerate_triangles_dropped += dropped;
            ctx.AddTriangles(static_cast<int64_t>(m.triangle_count()), file, gel);
          }
        }
        for (size_t k = 0; k < meshes.size(); ++k) {
          TriangleMesh& m = meshes[k];
          // A URDF material overrides the mesh file's own (as RViz does).
          if (has_material) m.material = material;
          if (!material.name.empty()) m.material.name = material.name;
          m.name = lname + "/" + kind + "/" +
                   (shape.name.empty() ? std::to_string(idx) : shape.name) +
                   (meshes.size() > 1 ? "/" + std::to_string(k) : "");
          shape.meshes.push_back(static_cast<int>(w.meshes.size()));
          Geometry geom;
          geom.link = link;
          geom.mesh = static_cast<int>(w.meshes.size());
          geom.visual = is_visual;
          geom.collision = !is_visual;
          w.geometries.push_back(geom);
          w.meshes.push_back(std::move(m));
        }
        model.shapes.push_back(std::move(shape));
      }
    }
  }
  return model;
}

void AddMarkedRois(const UrdfModel& model, World& world, double texels_per_m,
                   const std::string& file) {
  for (const UrdfShape& s : model.shapes) {
    if (!s.visual) continue;
    if (!StartsWithNoCase(s.name, "roi") && !StartsWithNoCase(s.material_name, "roi")) continue;
    const std::string name =
        world.links[s.link].name + "/" + (s.name.empty() ? s.material_name : s.name);
    TriangleMesh merged = MergeMeshes(world, s.meshes, name);
    RoiSurface roi;
    try {
      roi = BuildRoiAtlas(merged, texels_per_m);
    } catch (const std::invalid_argument& e) {
      throw InputError(file, Indexed("link", world.links[s.link].name) + ".visual[" + s.name + "]",
                       e.what());
    }
    roi.name = name;
    roi.link = s.link;
    world.rois.push_back(std::move(roi));
  }
}

World BareUrdfWorld(UrdfModel model, LoadContext& ctx) {
  World w = std::move(model.world);
  const double d = ctx.options.texels_per_m > 0 ? ctx.options.texels_per_m : 100.0;
  AddMarkedRois(model, w, d, w.source.string());
  AddObjectsForMovableJoints(w);
  w.reachable.push_back(DefaultReachable(w));
  w.grid.inscribed_radius_m = w.robot.footprint_radius_m;
  return w;
}

}  // namespace articover::detail
