// `articover utility WORLD [--object NAME --open P] [--exhaustive] [--stride K] --out DIR`:
// Alg. 6, the utility map estimated from panoramas at the opening edges of the object under
// test, optionally against the exhaustive ground truth, as in the paper's Fig. 4
// (experiments/utility_comparison.h lists the files it writes).
#include <cstdio>
#include <memory>
#include <string>

#include "articover/experiments/utility_comparison.h"
#include "command.h"

namespace articover::cli {
namespace cmd_utility {

struct Options {
  experiments::UtilityComparisonOptions comparison;  // world_file: the WORLD argument
  std::string out;
};

void Run(const Options& o) {
  const std::string line = experiments::WriteUtilityComparison(o.comparison, o.out);
  std::fputs(line.c_str(), stdout);
}

const Registrar kReg{
    "utility",
    "Alg. 6: utility map from panoramas at opening edges (+ exhaustive ground truth, Fig. 4)",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      experiments::UtilityComparisonOptions& c = o->comparison;
      sub.add_option("world", c.world_file, "world file (.yaml, .urdf, .dae)")->required();
      sub.add_option("--object", c.object, "articulated object under test");
      sub.add_option("--open", c.open, "tested p of --object in [0,1]")->capture_default_str();
      sub.add_flag("--exhaustive", c.exhaustive, "also the ground truth by Alg. 4 (slow)");
      sub.add_option("--stride", c.stride, "exhaustive: every K-th cell in x and y")
          ->capture_default_str();
      sub.add_option("--resolution", c.resolution_m, "cell size in m (0: the world's)");
      sub.add_option("--panorama-width", c.panorama_width, "equirectangular width (px)")
          ->capture_default_str();
      sub.add_option("--integrator", c.integrator, "auto, cpu or gles")->capture_default_str();
      sub.add_option("--method", c.method, "scan or propagation")->capture_default_str();
      sub.add_flag("--inside-opening", c.inside, "also a windowed anchor inside the opening");
      sub.add_option("--ig-width", c.ig_width, "exhaustive: IG camera width (px)")
          ->capture_default_str();
      sub.add_option("--ig-height", c.ig_height, "exhaustive: IG camera height (px)")
          ->capture_default_str();
      sub.add_option("--yaw-samples", c.yaw_samples)->capture_default_str();
      sub.add_option("--pitch-samples", c.pitch_samples)->capture_default_str();
      sub.add_option("--roi-scope", c.roi_scope_m,
                     "m: only ROIs with a centroid within this distance of an anchor count, for "
                     "both maps (0: all ROIs)")
          ->capture_default_str();
      sub.add_option("--out", o->out, "output directory")->required();
      sub.callback([o] { Run(*o); });
    }};

}  // namespace cmd_utility
}  // namespace articover::cli
