#include "urdf.h"

#include <tinyxml2.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "articover/core/numbers.h"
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

  // Leniencies accepted so far, by kind: the first occurrence's message and how many there were.
  // Reported once per kind (a model writes scale="1, 1, 1" on every mesh).
  mutable std::map<std::string, std::pair<std::string, int>> lenient;

  void Lenient(const std::string& kind, const std::string& element, const std::string& what,
               const XMLElement* at) const {
    auto [it, inserted] = lenient.try_emplace(kind);
    if (inserted)
      it->second.first =
          file + ": " + element + ": " + what + LineSuffix(at ? at->GetLineNum() : 0);
    ++it->second.second;
  }

  void ReportLeniencies() const {
    for (const auto& [kind, first] : lenient) {
      const int more = first.second - 1;
      ctx.Warn(first.first + (more > 0 ? " (and " + std::to_string(more) + " more like it)" : ""));
    }
  }

  std::vector<double> Numbers(const XMLElement* e, const char* attr, size_t n,
                              const std::string& element, std::vector<double> fallback) const {
    const char* v = e ? e->Attribute(attr) : nullptr;
    if (!v) return fallback;
    const std::string el = element + "." + attr;
    std::vector<double> out;
    try {
      const std::string text = v;
      if (text.find(',') == std::string::npos) {
        out = ParseBlankSeparated(text, n, file, el);
      } else {
        out = ParseCommaSeparated(text, n, el);
        Lenient("comma", el,
                "comma-separated numbers '" + text + "' accepted (URDF separates by blanks)", e);
      }
    } catch (const InputError& err) {
      Fail(el, err.problem(), e);
    }
    for (double& x : out) {
      if (x == 0.0 && std::signbit(x)) {
        // -0.0 would print and hash differently from 0 downstream.
        x = 0.0;
        Lenient("negative_zero", el, "'-0' read as 0", e);
      }
    }
    return out;
  }

  // "1, 2, 3" (Habitat, SolidWorks exports): every comma separates exactly two numbers, so
  // "1,,2" or a decimal comma ("0,5 0,5 0,5") stays an error.
  std::vector<double> ParseCommaSeparated(const std::string& text, size_t n,
                                          const std::string& el) const {
    std::vector<double> out;
    size_t start = 0;
    while (true) {
      const size_t comma = text.find(',', start);
      std::string piece =
          text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const size_t b = piece.find_first_not_of(" \t\r\n");
      const size_t t = piece.find_last_not_of(" \t\r\n");
      piece = b == std::string::npos ? "" : piece.substr(b, t - b + 1);
      const std::optional<double> d = ParseFinite(piece);
      if (!d) throw InputError(file, el, "not a list of numbers: '" + text + "'");
      out.push_back(*d);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (out.size() != n) {
      throw InputError(file, el,
                       "expected " + std::to_string(n) + " numbers, got " +
                           std::to_string(out.size()) + " in '" + text + "'");
    }
    return out;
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

namespace {

// The URDF folder and up to two of its parents, after the roots already there.
void AddUrdfRoots(const fs::path& dir, LoadContext& ctx) {
  fs::path d = dir;
  for (int up = 0; up <= 2; ++up) {
    AddRoot(ctx.package_roots, d);
    AddRoot(ctx.allowed_roots, d);
    if (!d.has_parent_path() || d.parent_path() == d) break;
    d = d.parent_path();
  }
}

void LoadXml(tinyxml2::XMLDocument& doc, const std::string& file) {
  if (doc.LoadFile(file.c_str()) == tinyxml2::XML_SUCCESS) return;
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

// The <robot> root element, without xacro macros.
const XMLElement* RobotElement(const tinyxml2::XMLDocument& doc, const std::string& file) {
  const XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") {
    throw InputError(file, robot ? robot->Name() : "xml",
                     "the root element must be <robot> (is this a URDF file?)");
  }
  // xacro leaves xacro:* elements; Debian 12 has no xacro, so ask for an expanded file.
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
  return robot;
}

// The model of one <robot>: links and joints first as written, then ordered root-first into
// the World with their inertials and geometry.
class UrdfReader {
 public:
  UrdfReader(const fs::path& path, const fs::path& dir, LoadContext& ctx)
      : path_(path), r_{path.string(), dir, ctx, {}, {}} {}

  UrdfModel Read(const XMLElement* robot) {
    World& w = model_.world;
    w.source = path_;
    w.name = robot->Attribute("name") && *robot->Attribute("name") ? robot->Attribute("name")
                                                                   : path_.stem().string();
    ReadMaterials(robot);
    ReadLinks(robot);
    for (const XMLElement* j = robot->FirstChildElement("joint"); j;
         j = j->NextSiblingElement("joint")) {
      raw_joints_.push_back(ReadJoint(j));
    }
    NoteJointsBeforeLinks(robot);
    OrderLinks(Root());
    ReadInertials();
    for (const std::string& lname : order_) ReadLinkGeometry(lname);
    r_.ReportLeniencies();
    return std::move(model_);
  }

 private:
  struct RawLink {
    std::string name;
    const XMLElement* e;
  };
  struct RawJoint {
    Joint joint;
    std::string parent, child;
    const XMLElement* e;
  };

  void ReadMaterials(const XMLElement* robot) {
    for (const XMLElement* m = robot->FirstChildElement("material"); m;
         m = m->NextSiblingElement("material")) {
      Material mat;
      const std::string name = r_.RequiredAttr(m, "name", "material");
      r_.ParseMaterial(m, Indexed("material", name), mat);
      r_.materials[name] = mat;
    }
  }

  // Links, in document order for now.
  void ReadLinks(const XMLElement* robot) {
    for (const XMLElement* l = robot->FirstChildElement("link"); l;
         l = l->NextSiblingElement("link")) {
      const std::string name = r_.RequiredAttr(l, "name", "link");
      if (link_index_.count(name)) r_.Fail(Indexed("link", name), "duplicate link name", l);
      link_index_[name] = static_cast<int>(raw_links_.size());
      raw_links_.push_back({name, l});
    }
    if (raw_links_.empty()) throw InputError(r_.file, "robot", "the URDF has no <link>");
  }

  RawJoint ReadJoint(const XMLElement* j) {
    RawJoint rj;
    rj.e = j;
    Joint& joint = rj.joint;
    joint.name = r_.RequiredAttr(j, "name", "joint");
    const std::string el = Indexed("joint", joint.name);
    if (!joint_names_.insert(joint.name).second) r_.Fail(el, "duplicate joint name", j);
    const std::string type = r_.RequiredAttr(j, "type", el);
    joint.type = JointTypeOf(type, el, j);
    ReadJointLinks(rj, el);
    joint.X_PJ = r_.Origin(j, el);
    const XMLElement* axis = j->FirstChildElement("axis");
    const std::vector<double> a = r_.Numbers(axis, "xyz", 3, el + ".axis", {1, 0, 0});
    const Vec3 v(a[0], a[1], a[2]);
    if (joint.type != JointType::kFixed) {
      if (v.norm() < 1e-9) r_.Fail(el + ".axis.xyz", "axis must not be zero", axis ? axis : j);
      joint.axis = v.normalized();
    } else if (v.norm() < 1e-9) {
      // A fixed joint never uses its axis; exporters write the zero vector there.
      r_.Lenient("fixed_zero_axis", el + ".axis.xyz", "zero axis on a fixed joint ignored", axis);
    }
    ReadJointLimits(joint, type, el, j);
    if (j->FirstChildElement("mimic")) {
      r_.ctx.Warn(r_.file + ": " + el + ": <mimic> is ignored (the joint moves on its own)");
    }
    return rj;
  }

  JointType JointTypeOf(const std::string& type, const std::string& el, const XMLElement* j) const {
    if (type == "fixed") return JointType::kFixed;
    if (type == "revolute") return JointType::kRevolute;
    if (type == "continuous") return JointType::kContinuous;
    if (type == "prismatic") return JointType::kPrismatic;
    if (type == "floating" || type == "planar") {
      r_.Fail(el + ".type",
              "joint type '" + type +
                  "' is not supported (articover supports fixed, revolute, continuous, prismatic)",
              j);
    }
    r_.Fail(el + ".type",
            "unknown joint type '" + type + "' (want fixed, revolute, continuous or prismatic)", j);
  }

  // <parent link/> and <child link/>: both defined, distinct, and the child's only parent.
  void ReadJointLinks(RawJoint& rj, const std::string& el) {
    const XMLElement* j = rj.e;
    const XMLElement* parent = j->FirstChildElement("parent");
    const XMLElement* child = j->FirstChildElement("child");
    if (!parent) r_.Fail(el, "missing <parent link=...>", j);
    if (!child) r_.Fail(el, "missing <child link=...>", j);
    rj.parent = r_.RequiredAttr(parent, "link", el + ".parent");
    rj.child = r_.RequiredAttr(child, "link", el + ".child");
    if (!link_index_.count(rj.parent)) {
      r_.Fail(el + ".parent", "parent link '" + rj.parent + "' is not defined", parent);
    }
    if (!link_index_.count(rj.child)) {
      r_.Fail(el + ".child", "child link '" + rj.child + "' is not defined", child);
    }
    if (rj.parent == rj.child) r_.Fail(el, "link '" + rj.child + "' is its own parent", j);
    if (auto it = parent_of_.find(rj.child); it != parent_of_.end()) {
      r_.Fail(el + ".child",
              "link '" + rj.child + "' already has parent joint '" + it->second +
                  "' (a link can have only one parent)",
              child);
    }
    parent_of_[rj.child] = rj.joint.name;
  }

  void ReadJointLimits(Joint& joint, const std::string& type, const std::string& el,
                       const XMLElement* j) const {
    const XMLElement* limit = j->FirstChildElement("limit");
    if (limit) {
      joint.effort = r_.Number(limit, "effort", el + ".limit", 0.0);
      joint.velocity = r_.Number(limit, "velocity", el + ".limit", 0.0);
      // The URDF specification requires both; many public models leave them out, and planning
      // never needs them.
      if (!limit->Attribute("effort") || !limit->Attribute("velocity")) {
        r_.Lenient("limit_effort_velocity", el + ".limit",
                   "<limit> without effort or velocity accepted (taken as not given)", limit);
      }
    }
    if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
      if (!limit) r_.Fail(el, "a " + type + " joint needs <limit lower=... upper=...>", j);
      joint.lower = r_.Number(limit, "lower", el + ".limit", 0.0);
      joint.upper = r_.Number(limit, "upper", el + ".limit", 0.0);
      if (joint.lower > joint.upper) {
        r_.Fail(el + ".limit",
                "lower (" + std::to_string(joint.lower) + ") is greater than upper (" +
                    std::to_string(joint.upper) + ")",
                limit);
      }
      joint.default_position = std::clamp(0.0, joint.lower, joint.upper);
    } else if (joint.type == JointType::kContinuous) {
      joint.lower = -std::numeric_limits<double>::infinity();
      joint.upper = std::numeric_limits<double>::infinity();
    }
  }

  // Links are read before joints whatever the order (as urdfdom does); a joint written before
  // a link it names is accepted with a warning, since stricter readers reject it.
  void NoteJointsBeforeLinks(const XMLElement* robot) const {
    std::map<std::string, int> link_pos;
    std::map<const XMLElement*, int> joint_pos;
    int pos = 0;
    for (const XMLElement* c = robot->FirstChildElement(); c; c = c->NextSiblingElement(), ++pos) {
      const std::string tag = c->Name();
      if (tag == "link" && c->Attribute("name")) link_pos.emplace(c->Attribute("name"), pos);
      if (tag == "joint") joint_pos[c] = pos;
    }
    for (const RawJoint& rj : raw_joints_) {
      const int jp = joint_pos[rj.e];
      const std::string& later = link_pos[rj.parent] > jp ? rj.parent : rj.child;
      if (link_pos[later] > jp) {
        r_.Lenient("joint_before_link", Indexed("joint", rj.joint.name),
                   "written before its link '" + later + "'; accepted", rj.e);
      }
    }
  }

  // The root: the one link without a parent.
  std::string Root() const {
    std::vector<std::string> roots;
    for (const RawLink& l : raw_links_) {
      if (!parent_of_.count(l.name)) roots.push_back(l.name);
    }
    if (roots.empty()) {
      const RawJoint& first = raw_joints_.front();
      throw InputError(
          r_.file, Indexed("joint", first.joint.name),
          "the joints form a cycle: every link has a parent" + LineSuffix(first.e->GetLineNum()));
    }
    if (roots.size() > 1) {
      throw InputError(r_.file, Indexed("link", roots[1]),
                       "the URDF has several root links ('" + roots[0] + "', '" + roots[1] +
                           "'); connect them with joints");
    }
    return roots[0];
  }

  // Orders links root-first (breadth first) into the World, with the joints between them;
  // anything unreached sits on a cycle.
  void OrderLinks(const std::string& root) {
    std::map<std::string, std::vector<size_t>> joints_of_parent;
    for (size_t i = 0; i < raw_joints_.size(); ++i)
      joints_of_parent[raw_joints_[i].parent].push_back(i);
    order_ = {root};
    for (size_t k = 0; k < order_.size(); ++k) {
      for (size_t ji : joints_of_parent[order_[k]]) order_.push_back(raw_joints_[ji].child);
    }
    if (order_.size() != raw_links_.size()) {
      std::set<std::string> reached(order_.begin(), order_.end());
      for (const RawJoint& rj : raw_joints_) {
        if (!reached.count(rj.child)) {
          throw InputError(r_.file, Indexed("joint", rj.joint.name),
                           "the joints form a cycle through link '" + rj.child + "'" +
                               LineSuffix(rj.e->GetLineNum()));
        }
      }
    }
    World& w = model_.world;
    for (const std::string& name : order_) {
      final_index_[name] = static_cast<int>(w.links.size());
      w.links.push_back(NamedLink(name));
    }
    for (RawJoint& rj : raw_joints_) {
      rj.joint.parent_link = final_index_[rj.parent];
      rj.joint.child_link = final_index_[rj.child];
      w.links[rj.joint.child_link].parent_joint = static_cast<int>(w.joints.size());
      w.joints.push_back(rj.joint);
    }
  }

  // Inertial properties (optional; the simulation estimates missing ones).
  void ReadInertials() {
    for (const std::string& lname : order_) {
      const XMLElement* in = raw_links_[link_index_[lname]].e->FirstChildElement("inertial");
      if (!in) continue;
      const std::string el = Indexed("link", lname) + ".inertial";
      Link& link = model_.world.links[final_index_[lname]];
      const Iso3 X_LI = r_.Origin(in, el);
      link.com_in_link_m = X_LI.translation();
      if (const XMLElement* m = in->FirstChildElement("mass")) {
        const double mass = r_.Number(m, "value", el + ".mass", 0.0);
        if (mass < 0) r_.Fail(el + ".mass.value", "mass must not be negative", m);
        link.mass_kg = mass;
      }
      if (const XMLElement* i = in->FirstChildElement("inertia")) {
        auto get = [&](const char* a) { return r_.Number(i, a, el + ".inertia", 0.0); };
        // Read every value before building the matrix: a bad number throws, and an exception
        // out of an Eigen comma initializer asserts in its destructor (found by fuzz_urdf).
        const double ixx = get("ixx"), ixy = get("ixy"), ixz = get("ixz"), iyy = get("iyy"),
                     iyz = get("iyz"), izz = get("izz");
        Eigen::Matrix3d I;
        I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
        const Eigen::Matrix3d I_L = X_LI.linear() * I * X_LI.linear().transpose();
        link.inertia_diag_kgm2 = I_L.diagonal();
      }
    }
  }

  void ReadLinkGeometry(const std::string& lname) {
    const XMLElement* le = raw_links_[link_index_[lname]].e;
    for (const char* kind : {"visual", "collision"}) {
      int idx = 0;
      for (const XMLElement* v = le->FirstChildElement(kind); v;
           v = v->NextSiblingElement(kind), ++idx) {
        ReadShape(lname, kind, idx, v);
      }
    }
  }

  // One <visual> or <collision>: its material (visuals), meshes in the link frame, geometries.
  void ReadShape(const std::string& lname, const char* kind, int idx, const XMLElement* v) {
    const bool is_visual = std::string(kind) == "visual";
    UrdfShape shape;
    shape.name = v->Attribute("name") ? v->Attribute("name") : "";
    shape.link = final_index_[lname];
    shape.visual = is_visual;
    const std::string label = shape.name.empty() ? std::to_string(idx) : shape.name;
    const std::string el = Indexed("link", lname) + "." + kind + "[" + label + "]";
    const Iso3 X_LV = r_.Origin(v, el);
    Material material;
    bool has_material = false;
    if (is_visual) {
      if (const XMLElement* m = v->FirstChildElement("material")) {
        has_material = VisualMaterial(m, el, material);
        shape.material_name = material.name;
      }
    }
    shape.mesh_ext = MeshExtension(v);
    std::vector<TriangleMesh> meshes = ShapeMeshes(v, el, X_LV);
    World& w = model_.world;
    for (size_t k = 0; k < meshes.size(); ++k) {
      TriangleMesh& m = meshes[k];
      // A URDF material overrides the mesh file's own (as RViz does).
      if (has_material) m.material = material;
      if (!material.name.empty()) m.material.name = material.name;
      m.name =
          lname + "/" + kind + "/" + label + (meshes.size() > 1 ? "/" + std::to_string(k) : "");
      shape.meshes.push_back(static_cast<int>(w.meshes.size()));
      Geometry geom;
      geom.link = shape.link;
      geom.mesh = static_cast<int>(w.meshes.size());
      geom.visual = is_visual;
      geom.collision = !is_visual;
      w.geometries.push_back(geom);
      w.meshes.push_back(std::move(m));
    }
    model_.shapes.push_back(std::move(shape));
  }

  // A visual's <material>: its own colour or texture, else the named top-level material;
  // returns whether the shape has a material to apply.
  bool VisualMaterial(const XMLElement* m, const std::string& el, Material& material) const {
    bool has_material = r_.ParseMaterial(m, el + ".material", material);
    if (!has_material && !material.name.empty()) {
      auto it = r_.materials.find(material.name);
      if (it != r_.materials.end()) {
        material = it->second;
        has_material = true;
      } else {
        r_.ctx.Warn(r_.file + ": " + el + ".material: material '" + material.name +
                    "' is not defined; using the default colour");
      }
    }
    return has_material;
  }

  static std::string MeshExtension(const XMLElement* v) {
    const XMLElement* g = v->FirstChildElement("geometry");
    const XMLElement* s = g ? g->FirstChildElement() : nullptr;
    if (!s || std::string(s->Name()) != "mesh" || !s->Attribute("filename")) return "";
    return Lower(fs::path(s->Attribute("filename")).extension().string());
  }

  // The meshes of a shape's <geometry>, in the link frame.
  std::vector<TriangleMesh> ShapeMeshes(const XMLElement* v, const std::string& el,
                                        const Iso3& X_LV) const {
    const XMLElement* g = v->FirstChildElement("geometry");
    if (!g || !g->FirstChildElement()) r_.Fail(el, "missing <geometry>", v);
    const XMLElement* s = g->FirstChildElement();
    const std::string gtype = s->Name();
    const std::string gel = el + ".geometry." + gtype;
    if (gtype == "mesh") return MeshFile(s, gel, X_LV);
    std::vector<TriangleMesh> meshes;
    auto positive = [&](const char* attr, size_t n) {
      const char* text = s->Attribute(attr);
      if (!text) r_.Fail(gel, std::string("missing attribute '") + attr + "'", s);
      std::vector<double> vals = r_.Numbers(s, attr, n, gel, {});
      for (double x : vals) {
        if (!(x > 0)) r_.Fail(gel + "." + attr, "must be positive", s);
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
    } else {
      r_.Fail(gel, "unsupported geometry <" + gtype + "> (want box, cylinder, sphere or mesh)", s);
    }
    for (TriangleMesh& m : meshes) {
      TransformMesh(m, Eigen::Affine3d(X_LV.matrix()));
      // Absurd sizes overflow float: the same NaN/Inf check as for mesh files.
      const int64_t dropped = CleanMesh(m, r_.file, gel);
      if (r_.ctx.report) r_.ctx.report->degenerate_triangles_dropped += dropped;
      r_.ctx.AddTriangles(static_cast<int64_t>(m.triangle_count()), r_.file, gel);
    }
    return meshes;
  }

  // <mesh filename scale/>: the file's meshes, scaled and posed in the link frame.
  std::vector<TriangleMesh> MeshFile(const XMLElement* s, const std::string& gel,
                                     const Iso3& X_LV) const {
    const std::string fn = r_.RequiredAttr(s, "filename", gel);
    const fs::path mesh_path =
        ResolveResource(fn, r_.dir, r_.ctx, r_.file, gel + ".filename", s->GetLineNum());
    const std::string ext = fs::path(fn).extension().string();
    if (ext != Lower(ext)) {
      // assimp picks its importer by the lower-cased extension; Windows exporters write .OBJ.
      r_.Lenient("upper_case_extension", gel + ".filename",
                 "upper-case mesh extension '" + ext + "' accepted", s);
    }
    const std::vector<double> scale = r_.Numbers(s, "scale", 3, gel, {1, 1, 1});
    for (double x : scale) {
      if (x == 0.0) r_.Fail(gel + ".scale", "scale must not be zero", s);
    }
    Eigen::Affine3d X = Eigen::Affine3d(X_LV.matrix());
    X = X * Eigen::Scaling(scale[0], scale[1], scale[2]);
    return ImportMeshFile(mesh_path, X, r_.ctx, r_.file, gel);
  }

  const fs::path& path_;
  Reader r_;
  UrdfModel model_;
  std::vector<RawLink> raw_links_;
  std::map<std::string, int> link_index_;  // by name, into raw_links_
  std::vector<RawJoint> raw_joints_;
  std::set<std::string> joint_names_;
  std::map<std::string, std::string> parent_of_;  // child link -> joint name
  std::vector<std::string> order_;                // link names, root first
  std::map<std::string, int> final_index_;        // link name -> World::links index
};

}  // namespace

UrdfModel ReadUrdf(const fs::path& path, LoadContext& ctx) {
  const std::string file = path.string();
  const fs::path dir = NormalAbsolute(path).parent_path();
  AddUrdfRoots(dir, ctx);
  tinyxml2::XMLDocument doc;
  LoadXml(doc, file);
  const XMLElement* robot = RobotElement(doc, file);
  return UrdfReader(path, dir, ctx).Read(robot);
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
  w.robot.initial_pose = DefaultStart(w);
  return w;
}

}  // namespace articover::detail
