// articover render WORLD --pose x,y,z,yaw_deg,pitch_deg [--articulation NAME=P ...]
//                  [--width W --height H] [--roi-only] [--gpu-device N] --out FILE.png
// The robot camera's view: ROI texels red (nothing is observed yet in a fresh state), the rest
// shaded; --roi-only draws the ROIs unoccluded under a faint scene (automatic ROIs included).
// Pitch is positive looking down (world.h CameraPose); yaw is about +Z from +X.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/image.h"
#include "articover/core/world.h"
#include "articover/experiments/auto_world.h"
#include "articover/gpu/context.h"
#include "articover/gpu/scene_renderer.h"
#include "articover/sim/loader.h"
#include "cli_args.h"
#include "command.h"

namespace articover::cli::cmd_render {

using articover::InputError;

struct RenderArgs {
  std::string world;
  std::string pose;
  std::vector<std::string> articulations;
  int width = 0;  // 0 = the world's camera
  int height = 0;
  int gpu_device = -1;
  bool roi_only = false;
  std::string out;
};

void Run(const RenderArgs& a) {
  // Validate everything about the command line before touching the GPU.
  const std::vector<double> pose =
      articover::cli::ParseNumberList(a.pose, "--pose", 5, "x,y,z,yaw_deg,pitch_deg (5 numbers)");
  if (a.width < 0 || a.height < 0 || a.width > 16384 || a.height > 16384) {
    throw InputError("", a.width < 0 || a.width > 16384 ? "--width" : "--height",
                     "must be between 1 and 16384 pixels");
  }
  articover::gpu::ContextOptions copt;
  copt.device_index = a.gpu_device;
  auto ctx = articover::gpu::GlContext::Create(copt);
  const articover::World world =
      articover::experiments::ResolveWorld(articover::LoadWorld(a.world), ctx.get());
  articover::WorldState state = articover::WorldState::Initial(world);
  articover::cli::ApplyArticulations(world, a.world, a.articulations, state);
  constexpr double kDeg = std::numbers::pi / 180.0;
  state.base = articover::Pose2{pose[0], pose[1], pose[3] * kDeg};
  state.camera_height_m = pose[2];
  state.camera_pan_rad = 0.0;
  state.camera_tilt_rad = pose[4] * kDeg;
  articover::CameraIntrinsics intrinsics = world.robot.camera;
  if (a.width > 0) intrinsics.width = a.width;
  if (a.height > 0) intrinsics.height = a.height;

  articover::gpu::SceneRenderer renderer(*ctx, world);
  renderer.SetRoisOnly(a.roi_only);
  const articover::Image image = renderer.Render(state, articover::CoverageState::Empty(world),
                                                 articover::CameraPose(state), intrinsics);
  articover::WritePng(a.out, image);
  std::printf("renderer: %s\n", ctx->caps().Describe().c_str());
  std::printf("wrote %s (%dx%d)\n", a.out.c_str(), image.width, image.height);
}

const articover::cli::Registrar kReg{
    "render", "the robot camera's view of a world state as a PNG (ROI red/green, rest shaded)",
    [](CLI::App& sub) {
      auto a = std::make_shared<RenderArgs>();
      sub.add_option("world", a->world, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--pose", a->pose, "camera x,y,z (m),yaw_deg,pitch_deg (pitch > 0 looks down)")
          ->required();
      sub.add_option("--articulation", a->articulations,
                     "NAME=P, p in [0,1] (0 closed, 1 open); repeatable");
      sub.add_option("--width", a->width, "image width in pixels (default: the world's camera)");
      sub.add_option("--height", a->height, "image height in pixels (default: the world's camera)");
      sub.add_flag("--roi-only", a->roi_only,
                   "only the ROIs, unoccluded, with the scene faint over them (automatic ROIs "
                   "included: docs/world-format.md)");
      sub.add_option("--gpu-device", a->gpu_device, "EGL device index (default: first that works)");
      sub.add_option("--out", a->out, "output PNG file")->required();
      sub.callback([a] { Run(*a); });
    }};

}  // namespace articover::cli::cmd_render
