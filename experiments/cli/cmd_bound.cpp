// articover bound WORLD [--spacing M] [--heights N] [--face-px N] [--openings P,...]
//                 [--ig-mode texels|pixels] [--max-incidence-deg D] [--no-cache] --out DIR
// The coverable bound (articover/experiments/bound.h, docs/observation.md): bound.json and one
// mask per ROI in DIR. Reuses the cache entry of the same world and parameters (as runs do).
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/bound.h"
#include "articover/gpu/context.h"
#include "articover/sim/loader.h"
#include "cli_args.h"
#include "command.h"

namespace articover::cli::cmd_bound {

using articover::InputError;
namespace ex = articover::experiments;

struct BoundArgs {
  std::string world;
  ex::BoundParams params;
  std::string openings, ig_mode = "texels";
  bool no_cache = false;
  int gpu_device = -1;
  std::string out;
};

void Run(BoundArgs a) {
  if (!a.openings.empty()) {
    a.params.openings.clear();
    std::stringstream ss(a.openings);
    std::string item;
    while (std::getline(ss, item, ',')) {
      a.params.openings.push_back(articover::cli::ParseFinite(item, "--openings"));
    }
  }
  a.params.mode = articover::gpu::ParseIgMode(a.ig_mode, "--ig-mode");
  a.params.Validate();
  articover::World world = articover::LoadWorld(a.world);
  articover::gpu::ContextOptions copt;
  copt.device_index = a.gpu_device;
  std::unique_ptr<articover::gpu::GlContext> ctx;
  if (ex::ResolutionRenders(world)) ctx = articover::gpu::GlContext::Create(copt);
  world = ex::ResolveWorld(world, ctx.get());
  ex::RequireRoiTexels(world);
  if (!ctx) ctx = articover::gpu::GlContext::Create(copt);
  bool cached = false;
  const ex::Bound b = a.no_cache ? ex::ComputeBound(world, *ctx, a.params)
                                 : ex::CachedBound(world, *ctx, a.params, &cached);
  ex::WriteBound(a.out, world, b);
  std::printf(
      "bound %s: %ld of %ld ROI texels coverable (%.4f); at %.2f m spacing %ld (%.2f m "
      "lattice: %ld); %zu configurations; %s %.1f s; %s/bound.json\n",
      a.world.c_str(), long(b.coverable_texels), long(b.total_texels), b.Fraction(),
      b.params.spacing_m, long(b.coverable_texels), 2.0 * b.params.spacing_m,
      long(b.coverable_texels_coarse), b.configurations.size(),
      cached ? "from the cache, computed in" : "computed in", b.wall_s, a.out.c_str());
  if (b.coverable_texels == 0) throw InputError("", "", ex::UncoverableMessage(world));
}

const articover::cli::Registrar kReg{
    "bound", "the coverable bound: ROI texels any reachable camera pose sees in some configuration",
    [](CLI::App& sub) {
      auto a = std::make_shared<BoundArgs>();
      sub.add_option("world", a->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--spacing", a->params.spacing_m, "lattice spacing of camera positions (m)")
          ->capture_default_str();
      sub.add_option("--heights", a->params.height_samples, "camera heights per position")
          ->capture_default_str();
      sub.add_option("--face-px", a->params.face_px, "depth-buffer side per cube face")
          ->capture_default_str();
      sub.add_option("--openings", a->openings, "candidate openings p, e.g. 0.5,1 (default 1)");
      sub.add_option("--ig-mode", a->ig_mode, "observation model: texels or pixels")
          ->capture_default_str();
      sub.add_option("--max-incidence-deg", a->params.max_incidence_deg,
                     "texels mode: steepest incidence that observes")
          ->capture_default_str();
      sub.add_flag("--no-cache", a->no_cache, "compute even if the cache holds this bound");
      sub.add_option("--gpu-device", a->gpu_device, "EGL device index (default: first that works)");
      sub.add_option("--out", a->out, "output folder")->required();
      sub.callback([a] { Run(*a); });
    }};

}  // namespace articover::cli::cmd_bound
