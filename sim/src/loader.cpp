// LoadWorld: dispatch on the file extension, shared set-up and the final checks.
#include "articover/sim/loader.h"

#include <yaml-cpp/exceptions.h>

#include <new>
#include <system_error>

#include "collada_compat.h"
#include "loader_common.h"
#include "up_axis.h"
#include "urdf.h"
#include "yaml_world.h"

namespace articover {

namespace fs = std::filesystem;

World LoadWorld(const fs::path& path, const LoadOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(file, "", "file not found");
  if (!fs::is_regular_file(path, ec)) throw InputError(file, "", "not a regular file");
  if (!(options.texels_per_m >= 0.0)) {
    throw InputError("", "texels_per_m", "must not be negative");
  }

  LoadReport report;
  detail::LoadContext ctx;
  ctx.options = options;
  ctx.report = &report;
  for (const fs::path& p : options.package_paths) {
    detail::AddRoot(ctx.package_roots, p);
    detail::AddRoot(ctx.allowed_roots, p);
  }

  const std::string ext = detail::Lower(path.extension().string());
  World world;
  try {
    if (ext == ".yaml" || ext == ".yml") {
      world = detail::LoadYamlWorld(path, ctx);
    } else if (ext == ".urdf") {
      world = detail::BareUrdfWorld(detail::ReadBareUrdf(path, ctx), ctx);
    } else if (ext == ".dae") {
      world = detail::LoadColladaCompat(path, ctx);
    } else if (ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".gltf" || ext == ".glb") {
      world = detail::LoadBareMesh(path, ctx);
    } else if (ext == ".xacro") {
      throw InputError(file, "", "xacro files are not supported: expand it with xacro to a .urdf");
    } else {
      throw InputError(file, "",
                       "unknown world file type '" + ext +
                           "' (want .yaml, .yml, .urdf, .dae, .obj, .stl, .ply, .gltf or .glb)");
    }
  } catch (const YAML::Exception& e) {
    // Defensive: every yaml-cpp error should already be an InputError.
    throw InputError(file, "yaml", e.what());
  } catch (const std::bad_alloc&) {
    throw InputError(file, "", "out of memory while loading (the input is too large)");
  }
  if (ext != ".yaml" && ext != ".yml") {
    // A bare file marks nothing to choose from: its movable joints are candidates, and without
    // marked ROIs the surfaces that opening something reveals are its ROIs (both resolved later,
    // experiments/auto_world.h).
    world.auto_request.articulations = true;
    if (world.rois.empty()) {
      world.auto_request.rois = AutoRequest::Rois::kRevealed;
      world.auto_request.texels_per_m = options.texels_per_m > 0 ? options.texels_per_m : 100.0;
    }
  }
  world.source = path;
  if (world.name.empty()) world.name = path.stem().string();
  report.warnings.insert(report.warnings.begin(), world.load_report.warnings.begin(),
                         world.load_report.warnings.end());
  report.degenerate_triangles_dropped += world.load_report.degenerate_triangles_dropped;
  world.load_report = std::move(report);
  detail::CheckWorldInvariants(world);
  return world;
}

}  // namespace articover
