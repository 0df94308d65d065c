#include "loader_common.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <system_error>

namespace articover::detail {

namespace fs = std::filesystem;

void LoadContext::AddTriangles(int64_t n, const std::string& file, const std::string& element) {
  triangles_total += n;
  if (triangles_total > kMaxTotalTriangles) {
    throw InputError(file, element,
                     "the world exceeds the limit of " + std::to_string(kMaxTotalTriangles) +
                         " triangles in total");
  }
}

void LoadContext::Warn(std::string message) const {
  if (!report) return;
  // A file placed several times in a composition says the same thing each time.
  std::vector<std::string>& w = report->warnings;
  if (std::find(w.begin(), w.end(), message) == w.end()) w.push_back(std::move(message));
}

fs::path NormalAbsolute(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  if (ec) abs = p;
  abs = abs.lexically_normal();
  // "a/b/" normalises to "a/b/" (trailing separator): drop it so comparisons work.
  if (!abs.has_filename() && abs.has_parent_path() && abs != abs.root_path()) {
    abs = abs.parent_path();
  }
  return abs;
}

bool InsideRoots(const fs::path& p, const std::vector<fs::path>& roots) {
  for (const fs::path& root : roots) {
    auto r = root.begin();
    auto q = p.begin();
    bool inside = true;
    for (; r != root.end(); ++r, ++q) {
      if (q == p.end() || *q != *r) {
        inside = false;
        break;
      }
    }
    if (inside) return true;
  }
  return false;
}

void AddRoot(std::vector<fs::path>& roots, const fs::path& root) {
  const fs::path n = NormalAbsolute(root);
  if (std::find(roots.begin(), roots.end(), n) == roots.end()) roots.push_back(n);
}

namespace {

std::string RootsText(const std::vector<fs::path>& roots) {
  std::string s;
  for (const fs::path& r : roots) s += (s.empty() ? "" : ", ") + r.string();
  return s;
}

bool IsRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

fs::path CheckedCandidate(const fs::path& candidate, const std::string& uri, const LoadContext& ctx,
                          const std::string& file, const std::string& element, int line) {
  const fs::path n = NormalAbsolute(candidate);
  if (!InsideRoots(n, ctx.allowed_roots)) {
    throw InputError(file, element,
                     "path '" + uri + "' resolves to '" + n.string() +
                         "', outside the allowed folders (" + RootsText(ctx.allowed_roots) +
                         "); add its folder to the package paths to allow it" + LineSuffix(line));
  }
  if (!IsRegularFile(n)) {
    throw InputError(
        file, element,
        "file not found: '" + uri + "' (looked for " + n.string() + ")" + LineSuffix(line));
  }
  return n;
}

}  // namespace

fs::path ResolveResource(const std::string& uri, const fs::path& base_dir, const LoadContext& ctx,
                         const std::string& file, const std::string& element, int line) {
  if (uri.empty()) throw InputError(file, element, "empty file name" + LineSuffix(line));
  const std::string kPackage = "package://";
  const std::string kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest_all = uri.substr(kPackage.size());
    const size_t slash = rest_all.find('/');
    if (slash == std::string::npos || slash == 0 || slash + 1 >= rest_all.size()) {
      throw InputError(
          file, element,
          "malformed package URI '" + uri + "' (want package://NAME/path)" + LineSuffix(line));
    }
    const std::string name = rest_all.substr(0, slash);
    const fs::path rest = rest_all.substr(slash + 1);
    if (rest.is_absolute()) {
      throw InputError(file, element, "malformed package URI '" + uri + "'" + LineSuffix(line));
    }
    std::vector<fs::path> candidates;
    for (const fs::path& root : ctx.package_roots) candidates.push_back(root / name / rest);
    for (const fs::path& root : ctx.package_roots) {
      if (root.filename() == name) candidates.push_back(root / rest);
    }
    for (const fs::path& c : candidates) {
      const fs::path n = NormalAbsolute(c);
      if (IsRegularFile(n)) return CheckedCandidate(n, uri, ctx, file, element, line);
    }
    throw InputError(file, element,
                     "file not found: '" + uri + "' (looked for " + name + "/" + rest.string() +
                         " under " + RootsText(ctx.package_roots) +
                         "; add the folder that contains '" + name + "' to the package paths)" +
                         LineSuffix(line));
  }
  fs::path p;
  if (uri.rfind(kFile, 0) == 0) {
    p = uri.substr(kFile.size());
    if (!p.is_absolute()) {
      throw InputError(file, element,
                       "file URI '" + uri + "' must hold an absolute path" + LineSuffix(line));
    }
  } else if (uri.find("://") != std::string::npos) {
    throw InputError(file, element,
                     "unsupported URI scheme in '" + uri + "' (use package://, file:// or a path)" +
                         LineSuffix(line));
  } else {
    p = uri;
    if (p.is_relative()) p = base_dir / p;
  }
  return CheckedCandidate(p, uri, ctx, file, element, line);
}

int64_t CleanMesh(TriangleMesh& mesh, const std::string& file, const std::string& element) {
  for (const Vec3f& p : mesh.positions) {
    if (!p.allFinite()) throw InputError(file, element, "mesh has a NaN or infinite vertex");
  }
  for (const Vec3f& n : mesh.normals) {
    if (!n.allFinite()) throw InputError(file, element, "mesh has a NaN or infinite normal");
  }
  for (const Vec2f& t : mesh.uvs) {
    if (!t.allFinite()) throw InputError(file, element, "mesh has a NaN or infinite uv");
  }
  if (mesh.indices.size() % 3 != 0)
    throw InputError(file, element, "index count not a multiple of 3");
  std::vector<uint32_t> kept;
  kept.reserve(mesh.indices.size());
  int64_t dropped = 0;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const uint32_t i0 = mesh.indices[t], i1 = mesh.indices[t + 1], i2 = mesh.indices[t + 2];
    if (i0 >= mesh.positions.size() || i1 >= mesh.positions.size() || i2 >= mesh.positions.size()) {
      throw InputError(file, element, "mesh has a vertex index out of range");
    }
    const Vec3 a = mesh.positions[i0].cast<double>();
    const Vec3 e1 = mesh.positions[i1].cast<double>() - a;
    const Vec3 e2 = mesh.positions[i2].cast<double>() - a;
    const double cross = e1.cross(e2).norm();
    const double scale = e1.squaredNorm() + e2.squaredNorm();
    if (!(cross > 1e-12 * scale) || scale <= 0.0) {
      ++dropped;
      continue;
    }
    kept.insert(kept.end(), {i0, i1, i2});
  }
  mesh.indices = std::move(kept);
  return dropped;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool StartsWithNoCase(const std::string& s, const std::string& prefix) {
  return Lower(s).rfind(Lower(prefix), 0) == 0;
}

ReachableSurface DefaultReachable(const World& world) {
  ReachableSurface r;
  r.name = "default_floor_area";
  r.kind = ReachableSurface::Kind::kPlane;
  AlignedBox3 b = world.Bounds();
  if (b.isEmpty()) b = AlignedBox3(Vec3::Zero(), Vec3::Zero());
  const Vec2 margin(kDefaultFloorMarginM, kDefaultFloorMarginM);
  r.region = AlignedBox2(b.min().head<2>() - margin, b.max().head<2>() + margin);
  r.z_min = r.z_max = 1.4;
  return r;
}

void AddObjectsForMovableJoints(World& world, size_t first_joint) {
  for (size_t j = first_joint; j < world.joints.size(); ++j) {
    const Joint& joint = world.joints[j];
    ArticulatedObject o;
    o.name = joint.name;
    o.joint = static_cast<int>(j);
    switch (joint.type) {
      case JointType::kFixed:
        continue;
      case JointType::kRevolute:
        o.q_closed = joint.lower, o.q_open = joint.upper, o.kind = "revolute";
        break;
      case JointType::kPrismatic:
        o.q_closed = joint.lower, o.q_open = joint.upper, o.kind = "prismatic";
        break;
      case JointType::kContinuous:
        o.q_closed = 0.0, o.q_open = std::numbers::pi, o.kind = "continuous";
        break;
      case JointType::kKeyframed:
        o.q_closed = 0.0, o.q_open = 1.0, o.kind = "keyframed";
        break;
    }
    world.objects.push_back(o);
  }
}

void CheckWorldInvariants(const World& w) {
  ARTICOVER_CHECK(!w.links.empty());
  ARTICOVER_CHECK(w.links[0].parent_joint == -1);
  for (size_t j = 0; j < w.joints.size(); ++j) {
    const Joint& joint = w.joints[j];
    ARTICOVER_CHECK(joint.parent_link >= 0 && joint.parent_link < static_cast<int>(w.links.size()));
    ARTICOVER_CHECK(joint.child_link > 0 && joint.child_link < static_cast<int>(w.links.size()));
    ARTICOVER_CHECK(w.links[joint.child_link].parent_joint == static_cast<int>(j));
  }
  for (size_t l = 1; l < w.links.size(); ++l) {
    // Walking up from every link reaches the root within links.size() steps (a tree).
    int cur = static_cast<int>(l);
    size_t steps = 0;
    while (w.links[cur].parent_joint >= 0) {
      cur = w.joints[w.links[cur].parent_joint].parent_link;
      ARTICOVER_CHECK(++steps <= w.links.size());
    }
    ARTICOVER_CHECK(cur == 0);
  }
  for (const Geometry& g : w.geometries) {
    ARTICOVER_CHECK(g.link >= 0 && g.link < static_cast<int>(w.links.size()));
    ARTICOVER_CHECK(g.mesh >= 0 && g.mesh < static_cast<int>(w.meshes.size()));
  }
  for (const RoiSurface& r : w.rois) {
    ARTICOVER_CHECK(r.link >= 0 && r.link < static_cast<int>(w.links.size()));
    ARTICOVER_CHECK(r.texel_mask.size() ==
                    static_cast<size_t>(r.texture_width) * static_cast<size_t>(r.texture_height));
  }
  for (const ArticulatedObject& o : w.objects) {
    ARTICOVER_CHECK(o.joint >= 0 && o.joint < static_cast<int>(w.joints.size()));
  }
  for (const PanoramaAnchor& a : w.panorama_anchors) {
    ARTICOVER_CHECK(a.link >= 0 && a.link < static_cast<int>(w.links.size()));
  }
}

}  // namespace articover::detail
