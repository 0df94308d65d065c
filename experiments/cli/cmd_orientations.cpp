// `articover orientations WORLD [--articulation NAME=P ...] [--cells N] [--top-k K ...] [--seed S]
// --out DIR`: how well one id cube per position ranks the camera orientations against brute
// force Alg. 4 (experiments/orientation_agreement.h); writes agreement.json: the fraction of
// positions where the scorer's confirmed top k finds the brute-force best gain, mean and worst
// relative regret, Spearman correlation of the estimates with Alg. 4 over all orientations, and
// the time of each method per position. See docs/orientation-scoring.md.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "articover/experiments/auto_world.h"
#include "articover/experiments/orientation_agreement.h"
#include "articover/sim/loader.h"
#include "cli_args.h"
#include "command.h"

namespace articover::cli {
namespace cmd_orientations {

struct Options {
  std::vector<std::string> articulations;
  experiments::OrientationAgreementOptions agreement;  // world_file: the WORLD argument
  std::string out;
};

void Run(const Options& o) {
  const experiments::OrientationAgreementOptions& a = o.agreement;
  a.Validate();
  const World world = experiments::ResolveWorld(LoadWorld(a.world_file), nullptr);
  WorldState state = WorldState::Initial(world);
  ApplyArticulations(world, a.world_file, o.articulations, state);
  const experiments::OrientationAgreement result =
      experiments::MeasureOrientationAgreement(world, state, a);
  std::fputs(result.summary.c_str(), stdout);
  const std::filesystem::path out = experiments::WriteOrientationAgreement(result.report, o.out);
  std::printf("-> %s\n", out.string().c_str());
}

const Registrar kReg{
    "orientations", "orientation scoring from one id cube per position against brute-force Alg. 4",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      experiments::OrientationAgreementOptions& a = o->agreement;
      sub.add_option("world", a.world_file, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--articulation", o->articulations, "NAME=P (p in [0,1]), repeatable");
      sub.add_option("--cells", a.cells, "reachable cells drawn by seed")->capture_default_str();
      sub.add_option("--top-k", a.top_k, "k values to confirm (repeatable)")->capture_default_str();
      sub.add_option("--seed", a.seed, "cell draw seed")->capture_default_str();
      sub.add_option("--ig-width", a.ig_width, "Alg. 4 width (px)")->capture_default_str();
      sub.add_option("--ig-height", a.ig_height, "Alg. 4 height (px)")->capture_default_str();
      sub.add_option("--face-px", a.face_px, "cube face side (0: DefaultFacePx)")
          ->capture_default_str();
      sub.add_option("--tile-px", a.tile_px, "counting tile side (px)")->capture_default_str();
      sub.add_option("--estimate", a.estimate, "distinct or sampled (see orientation_scorer.h)")
          ->capture_default_str();
      sub.add_option("--yaw-step", a.yaw_step_deg, "deg (the planner's yaw_step_deg)")
          ->capture_default_str();
      sub.add_option("--pitch-step", a.pitch_step_deg, "deg (the planner's pitch_step_deg)")
          ->capture_default_str();
      sub.add_option("--height-samples", a.height_samples, "camera heights (the planner's)")
          ->capture_default_str();
      sub.add_option("--out", o->out, "output directory")->required();
      sub.callback([o] { Run(*o); });
    }};

}  // namespace cmd_orientations
}  // namespace articover::cli
