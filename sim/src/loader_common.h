#pragma once
// Internal helpers shared by the world loaders (not installed, not part of the public API).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/world.h"
#include "articover/core/yaml_reader.h"
#include "articover/sim/loader.h"

namespace articover::detail {

/// Hard limits on hostile or absurd inputs (each error names the limit).
inline constexpr int64_t kMaxTotalTriangles = 50'000'000;
inline constexpr int kMaxTextureSide = 16384;

/// State carried through one LoadWorld call: budgets, the allowed file roots and the report.
struct LoadContext {
  LoadOptions options;
  /// Folders that meshes and textures may be read from (lexically normalised, absolute).
  std::vector<std::filesystem::path> allowed_roots;
  /// Roots searched for package://NAME/... (NAME/rest is looked up under each, in order).
  std::vector<std::filesystem::path> package_roots;
  int64_t triangles_total = 0;
  LoadReport* report = nullptr;
  /// Set while reading a Y-up composition object: mesh files keep the axes they are written in
  /// (no glTF/Collada Y-up to Z-up turn), as the whole object is turned at its root instead.
  bool keep_mesh_axes = false;

  /// Counts triangles against kMaxTotalTriangles; throws InputError naming file and element.
  void AddTriangles(int64_t n, const std::string& file, const std::string& element);
  /// Records a warning for `articover info` (once: a repeated identical line is dropped).
  void Warn(std::string message) const;
};

/// Absolute, lexically normalised path (symlinks are not resolved: a symlink a user placed
/// inside a root is trusted).
std::filesystem::path NormalAbsolute(const std::filesystem::path& p);
/// True if `p` (normalised absolute) lies inside one of the roots.
bool InsideRoots(const std::filesystem::path& p, const std::vector<std::filesystem::path>& roots);
/// Adds `root` (normalised) to `roots` unless already present.
void AddRoot(std::vector<std::filesystem::path>& roots, const std::filesystem::path& root);

/// Resolves a URDF/YAML file reference: `package://NAME/rest` (NAME/rest under each package
/// root, then an ancestor folder named NAME), `file:///abs`, an absolute path, or a path
/// relative to `base_dir`. The result must exist and lie inside the allowed roots.
std::filesystem::path ResolveResource(const std::string& uri, const std::filesystem::path& base_dir,
                                      const LoadContext& ctx, const std::string& file,
                                      const std::string& element, int line = 0);

/// Removes zero-area triangles (returns how many), throws on NaN/Inf positions.
int64_t CleanMesh(TriangleMesh& mesh, const std::string& file, const std::string& element);

/// Lower-case copy.
std::string Lower(std::string s);
bool StartsWithNoCase(const std::string& s, const std::string& prefix);

/// How far the default reachable floor reaches beyond the geometry: room to drive around an
/// object (footprint diameter plus the inflation radius, with margin) and to stand back far
/// enough to see it whole.
inline constexpr double kDefaultFloorMarginM = 1.5;
/// Defaults shared by bare URDF, bare Collada and bare mesh worlds and by compositions without
/// a room: the reachable plane over the floor-plane bounding box of all geometry grown by
/// kDefaultFloorMarginM, the camera at 1.4 m.
ReachableSurface DefaultReachable(const World& world);
/// The default start of a world that names none (default_start.cpp): in front of the largest
/// articulated object, on the side its moving part opens towards, facing it, far enough back
/// that the camera's horizontal field of view spans the object's width, clamped into the
/// reachable plane. Without articulated objects it faces the whole geometry from -y.
Pose2 DefaultStart(const World& world);
/// One articulated object per non-fixed joint from `first_joint` on (closed = lower, open =
/// upper; continuous joints 0 .. pi), p0 = 0, default cost.
void AddObjectsForMovableJoints(World& world, size_t first_joint = 0);
/// Checks the structural invariants every loader guarantees (indices in range, a tree).
void CheckWorldInvariants(const World& world);

/// A link with only a name (root or not yet attached).
inline Link NamedLink(std::string name) {
  Link l;
  l.name = std::move(name);
  return l;
}

}  // namespace articover::detail
