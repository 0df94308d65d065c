// articover panorama WORLD --at x,y,z [--articulation NAME=P ...] [--size W] [--face N]
//                    [--gpu-device N] --out FILE.png
// Alg. 5: the semantic spherical panorama at a point as an equirectangular picture (W x W/2)
// like the paper's Fig. 2b: ROI red (unobserved; nothing is observed in a fresh state), the
// reachable surface blue with a checkerboard of its grid cells, obstacles dark. Column 0 looks
// towards -X, the centre column towards +X, columns increase turning clockwise seen from above;
// the top row looks up (see articover/gpu/panorama.h).
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/core/world.h"
#include "articover/experiments/auto_world.h"
#include "articover/gpu/context.h"
#include "articover/gpu/occupancy.h"
#include "articover/gpu/panorama.h"
#include "articover/sim/loader.h"
#include "cli_args.h"
#include "command.h"

namespace articover::cli::cmd_panorama {

using articover::InputError;

struct PanoramaArgs {
  std::string world;
  std::string at;
  std::vector<std::string> articulations;
  int size = 512;
  int face = 0;
  int gpu_device = -1;
  std::string out;
};

void Run(const PanoramaArgs& a) {
  const std::vector<double> at =
      articover::cli::ParseNumberList(a.at, "--at", 3, "x,y,z (3 numbers, metres)");
  articover::gpu::PanoramaParams params;
  params.width_px = a.size;
  params.face_px = a.face;
  try {
    params.Validate();
  } catch (const InputError& e) {
    throw InputError("", a.face != 0 && (a.face < 0 || a.face > 8192) ? "--face" : "--size",
                     e.problem());
  }
  articover::gpu::ContextOptions copt;
  copt.device_index = a.gpu_device;
  auto ctx = articover::gpu::GlContext::Create(copt);
  const articover::World world =
      articover::experiments::ResolveWorld(articover::LoadWorld(a.world), ctx.get());
  articover::WorldState state = articover::WorldState::Initial(world);
  articover::cli::ApplyArticulations(world, a.world, a.articulations, state);
  const articover::gpu::GridGeometry grid =
      articover::gpu::MakeGridGeometry(world, world.grid.resolution_m);
  articover::gpu::PanoramaRenderer renderer(*ctx, world, grid, params);
  renderer.SetState(state);
  const articover::gpu::Panorama pano = renderer.Render(Eigen::Vector3d(at[0], at[1], at[2]));
  articover::WritePng(a.out, articover::gpu::PanoramaImage(pano));
  int64_t counts[4] = {0, 0, 0, 0};
  for (uint8_t c : pano.classes) ++counts[c & 3];
  std::printf("renderer: %s\n", ctx->caps().Describe().c_str());
  std::printf(
      "wrote %s (%dx%d): background %ld, roi unobserved %ld, roi observed %ld, "
      "reachable %ld pixels\n",
      a.out.c_str(), pano.width, pano.height, long(counts[0]), long(counts[1]), long(counts[2]),
      long(counts[3]));
}

const articover::cli::Registrar kReg{
    "panorama",
    "Alg. 5: the semantic spherical panorama at a point as an equirectangular PNG (Fig. 2b)",
    [](CLI::App& sub) {
      auto a = std::make_shared<PanoramaArgs>();
      sub.add_option("world", a->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--at", a->at, "panorama centre x,y,z in metres (world frame)")->required();
      sub.add_option("--articulation", a->articulations,
                     "NAME=P, p in [0,1] (0 closed, 1 open); repeatable");
      sub.add_option("--size", a->size, "panorama width W in pixels (height W/2; default 512)");
      sub.add_option("--face", a->face, "cube face side in pixels (default W/2)");
      sub.add_option("--gpu-device", a->gpu_device, "EGL device index (default: first that works)");
      sub.add_option("--out", a->out, "output PNG file")->required();
      sub.callback([a] { Run(*a); });
    }};

}  // namespace articover::cli::cmd_panorama
