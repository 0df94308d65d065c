// articover run WORLD [--planner NAME] [--seed S] [--max-steps N] [--max-wall-s T] [--snapshots]
//                     [--stop RULE] [--min-gain-fraction F] [--variation none|start|noise]
//                     [--no-bound] [--gpu-device N] [--planner-timeout-s T] --out DIR
// The closed loop of Sec. V-C (experiments/closed_loop.h): plan -> execute in Bullet -> observe
// -> log. Files and columns: docs/closed_loop.md. SIGINT/SIGTERM end the run after the current
// step with status "interrupted" (exit code 128 + signal); a second signal kills at once. An
// external planner (exec:, python:; docs/external-planners.md) that fails ends the run with
// status "planner_failed" and exit code 3.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "articover/core/error.h"
#include "articover/experiments/auto_world.h"
#include "articover/experiments/bound.h"
#include "articover/experiments/closed_loop.h"
#include "articover/experiments/external_planner.h"
#include "articover/experiments/overrides.h"
#include "articover/experiments/run_options.h"
#include "articover/gpu/context.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"
#include "command.h"

namespace articover::cli {
namespace cmd_run {

struct RunArgs {
  std::string world;
  std::string planner = "greedy-panorama";
  uint64_t seed = 1;
  int max_steps = 20;
  int max_no_gain_steps = 2;
  double min_gain_fraction = 0.001;
  std::string stop;  // empty: the planner's default rule
  std::string variation = "none";
  double max_wall_s = 0.0;
  bool snapshots = false;
  bool no_initial = false;
  bool quiet = false;
  bool no_bound = false;  // --no-bound: coverable texels unknown, coverage_of_coverable blank
  int gpu_device = -1;
  double planner_timeout_s = 600.0;  // an external planner's time per message
  int obs_width = 0, obs_height = 0;
  int ig_width = 0, ig_height = 0;
  std::string ig_mode;  // empty: PlannerParams' default
  std::vector<double> openings;
  double ompl_time_s = -1.0;
  bool consider_pairs = false;
  std::vector<std::string> set;  // --set KEY=VALUE overrides (experiments/overrides.h)
  std::string out;
  bool resume = false;           // --resume: continue the killed run in --out
  bool resume_verified = false;  // internal: the arguments were rebuilt from the manifest
};

std::vector<std::string> OwnCommandLine() {
  std::vector<std::string> args;
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string arg;
  while (std::getline(in, arg, '\0')) args.push_back(arg);
  return args;
}

std::unique_ptr<gpu::GlContext> RunContext(int gpu_device) {
  gpu::ContextOptions copt;
  copt.device_index = gpu_device;
  try {
    return gpu::GlContext::Create(copt);
  } catch (const EnvironmentError& e) {
    throw EnvironmentError(std::string("articover run needs an OpenGL ES 3.2 context (Mesa "
                                       "llvmpipe works without a GPU): ") +
                           e.what());
  }
}

int Run(const RunArgs& a) {
  if (a.world.empty()) throw InputError("", "world", "a world file is required (or --resume)");
  if (a.max_steps < 0) throw InputError("", "--max-steps", "must be >= 0");
  if (a.max_no_gain_steps < 0) throw InputError("", "--max-no-gain-steps", "must be >= 0");
  if (!(a.max_wall_s >= 0.0) || !std::isfinite(a.max_wall_s)) {
    throw InputError("", "--max-wall-s", "must be a finite number >= 0");
  }
  if (a.obs_width < 0 || a.obs_height < 0 || a.obs_width > 8192 || a.obs_height > 8192) {
    throw InputError("", "--obs-width/--obs-height", "must be between 1 and 8192 pixels");
  }
  experiments::CheckMinGainFraction(a.min_gain_fraction);
  experiments::CheckVariation(a.variation);
  experiments::CheckPlannerTimeout(a.planner_timeout_s);
  const bool external = planner::IsExternalPlannerName(a.planner);
  experiments::ExternalCommand command;
  if (external) {
    command = experiments::ParseExternalPlanner(a.planner);
    // Its memory lives in another process: the replayed steps cannot restore it.
    if (a.resume) throw InputError("", "--resume", "an external planner's run cannot be resumed");
  }
  const experiments::StopRule stop =
      a.stop.empty() ? experiments::DefaultStopRule(a.planner) : experiments::ParseStopRule(a.stop);
  World world = LoadWorld(a.world);
  std::unique_ptr<gpu::GlContext> gl;
  // Automatic ROIs are found by rendering: the run's context first.
  if (experiments::ResolutionRenders(world)) gl = RunContext(a.gpu_device);
  world = experiments::ResolveWorld(world, gl.get());
  experiments::RequireRoiTexels(world);
  if (const std::string line = experiments::AutoWorldLine(world); !line.empty() && !a.quiet) {
    std::fprintf(stderr, "%s\n", line.c_str());
  }

  planner::PlannerParams pp;
  pp.seed = a.seed;
  pp.stop_on_negative_utility = stop.StopsOnNegativeUtility();
  if (a.ig_width > 0) pp.ig_width_px = a.ig_width;
  if (a.ig_height > 0) pp.ig_height_px = a.ig_height;
  if (!a.openings.empty()) pp.openings = a.openings;
  if (!a.ig_mode.empty()) pp.ig_mode = a.ig_mode;
  if (a.ompl_time_s >= 0.0) pp.ompl_time_s = a.ompl_time_s;
  pp.consider_pairs = a.consider_pairs;
  {
    std::vector<experiments::Override> overrides;
    for (const std::string& s : a.set) overrides.push_back(experiments::ParseOverride(s));
    experiments::ApplyOverrides(overrides, world, pp);
  }
  if (pp.stop_on_negative_utility != stop.StopsOnNegativeUtility()) {
    throw InputError("", "--set stop_on_negative_utility",
                     std::string("contradicts the stop rule '") + stop.ToString() +
                         "' (only the rule 'utility' stops on U < 0; choose the rule with --stop)");
  }
  pp.Validate();

  if (!gl) gl = RunContext(a.gpu_device);
  experiments::ExternalPlannerOptions eo;
  eo.out_dir = a.out;
  eo.timeout_s = a.planner_timeout_s;
  eo.world_path = a.world;
  std::unique_ptr<planner::Planner> planner =
      experiments::MakeRunPlanner(a.planner, world, gl.get(), pp, eo);

  experiments::ClosedLoopOptions opt;
  opt.out_dir = a.out;
  opt.max_steps = a.max_steps;
  opt.max_wall_s = a.max_wall_s;
  opt.max_no_gain_steps = a.max_no_gain_steps;
  opt.min_gain_fraction = a.min_gain_fraction;
  opt.stop = stop;
  opt.variation = a.variation;
  opt.observe_initial = !a.no_initial;
  opt.snapshots = a.snapshots;
  opt.observation.width_px = a.obs_width;
  opt.observation.height_px = a.obs_height;
  opt.progress = !a.quiet;
  opt.world_path = a.world;
  opt.planner_name = a.planner;
  if (external) {
    opt.planner_name = planner->name();  // the hello's: the name of reports
    opt.planner_external = {{"spec", a.planner},
                            {"command", command.shell},
                            {"protocol", experiments::kPlannerProtocol},
                            {"timeout_s", a.planner_timeout_s}};
  }
  opt.seed = a.seed;
  opt.planner_params = pp;
  opt.command_line = OwnCommandLine();
  opt.gpu_device = a.gpu_device;
  opt.sim.noise_seed = a.seed;  // noise is off unless --variation noise; it follows the seed
  opt.resume = a.resume;
  if (!a.no_bound) experiments::AttachCoverableBound(world, *gl, pp, a.quiet, opt);

  experiments::InstallStopSignalHandlers();
  const experiments::ClosedLoopResult r = experiments::RunClosedLoop(world, *gl, *planner, opt);
  int planned = 0;
  for (const auto& s : r.steps) planned += s.initial ? 0 : 1;
  std::string of_coverable;
  if (!r.steps.empty() && r.steps.back().coverable_texels > 0) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), " (%.2f of coverable)", r.steps.back().coverage_of_coverable);
    of_coverable = buf;
  }
  const char* prefix = r.status == "interrupted"      ? "interrupted: "
                       : r.status == "planner_failed" ? "planner failed: "
                                                      : "";
  std::printf("%scoverage %.2f%s after %d step%s, %.0f s simulated, results in %s (%s: %s)\n",
              prefix, r.coverage_fraction, of_coverable.c_str(), planned, planned == 1 ? "" : "s",
              r.sim_time_s, a.out.c_str(), r.status.c_str(), r.stop_reason.c_str());
  std::fflush(stdout);
  if (r.status == "planner_failed") {
    std::fprintf(stderr, "articover: planner failed: %s\n", r.stop_reason.c_str());
    return 3;
  }
  if (r.status == "interrupted") {
    const int sig = experiments::StopSignalNumber();
    return 128 + (sig > 0 ? sig : 2);
  }
  return 0;
}

// --resume: the run's parameters are the ones it was started with: the command line recorded
// in its manifest, re-parsed by this subcommand's own options (so every option, --set included,
// is restored), with the world's absolute path. An option given now must equal the recorded
// one. Then the subcommand runs again on the rebuilt arguments; RunClosedLoop compares the
// effective parameters with the manifest's once more and replays the finished steps.
bool g_parse_only = false;  // ResumeRun is re-parsing a recorded command line

void ResumeRun(const RunArgs& a, CLI::App& now) {
  namespace fs = std::filesystem;
  if (a.out.empty()) throw InputError("", "--out", "--resume needs the run's folder");
  const fs::path mpath = fs::path(a.out) / "manifest.json";
  const std::string ms = mpath.string();
  nlohmann::json m;
  {
    std::ifstream in(mpath, std::ios::binary);
    if (!in) throw InputError(ms, "", "cannot be read: --resume needs the folder of a started run");
    try {
      m = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(ms, "", std::string("not valid JSON: ") + e.what());
    }
  }
  std::vector<std::string> cmd;
  std::string world_abs;
  try {
    cmd = m.at("command_line").get<std::vector<std::string>>();
    world_abs = m.at("world").at("path_absolute").get<std::string>();
  } catch (const std::exception& e) {
    throw InputError(ms, "command_line", std::string("missing or malformed: ") + e.what());
  }
  size_t k = 1;
  while (k < cmd.size() && cmd[k] != "run") ++k;
  if (k >= cmd.size()) throw InputError(ms, "command_line", "is not an `articover run` command");
  const Command* run = nullptr;
  for (const Command& c : Registry()) {
    if (c.name == "run") run = &c;
  }
  ARTICOVER_CHECK(run != nullptr);
  CLI::App app0;
  CLI::App* s0 = app0.add_subcommand("run");
  run->setup(*s0);
  // While g_parse_only is set the callback returns at once (replacing the callback instead
  // would free the RunArgs that the options write into: a use-after-free that ASan found).
  std::vector<std::string> rev(cmd.rbegin(), cmd.rend() - std::ptrdiff_t(k));
  try {
    g_parse_only = true;
    app0.parse(rev);
    g_parse_only = false;
  } catch (const CLI::ParseError& e) {
    g_parse_only = false;
    throw InputError(ms, "command_line", std::string("cannot be parsed: ") + e.what());
  }
  auto joined = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
    return s;
  };
  for (const CLI::Option* o : now.get_options()) {
    const std::string name = o->get_name();
    if (o->count() == 0 || name == "--resume" || name == "--resume-verified" ||
        name == "--parse-only" || name == "--out" || name == "--quiet" || name == "--help") {
      continue;
    }
    if (name == "world") {
      std::error_code ec;
      if (fs::weakly_canonical(o->results().at(0), ec) != fs::weakly_canonical(world_abs, ec)) {
        throw InputError(ms, "world",
                         "the run was started on " + world_abs + ", not " + o->results().at(0));
      }
      continue;
    }
    const CLI::Option* o0 = s0->get_option_no_throw(name);
    const std::vector<std::string> was =
        o0 && o0->count() > 0 ? o0->results() : std::vector<std::string>{};
    if (was != o->results()) {
      throw InputError(ms, name,
                       "the run was started with " +
                           (was.empty() ? std::string("the default") : "'" + joined(was) + "'") +
                           ", --resume was given '" + joined(o->results()) + "'");
    }
  }
  std::vector<std::string> args = {"run", world_abs};
  for (const CLI::Option* o : s0->get_options()) {
    const std::string name = o->get_name();
    if (o->count() == 0 || o->get_positional() || name == "--out" || name == "--quiet" ||
        name == "--help" || name == "--resume" || name == "--resume-verified" ||
        name == "--parse-only") {
      continue;
    }
    if (o->get_expected_max() == 0) {  // a flag (CLI11: it expects no value)
      for (size_t i = 0; i < o->count(); ++i) args.push_back(name);
    } else {
      for (const std::string& r : o->results()) {
        args.push_back(name);
        args.push_back(r);
      }
    }
  }
  if (a.quiet) args.push_back("--quiet");
  for (const char* x : {"--out", a.out.c_str(), "--resume", "--resume-verified"}) {
    args.push_back(x);
  }
  CLI::App app;
  CLI::App* s = app.add_subcommand("run");
  run->setup(*s);
  std::vector<std::string> rargs(args.rbegin(), args.rend());
  app.parse(rargs);
}

const Registrar kReg{
    "run", "the closed loop: plan, execute in Bullet, observe, log (docs/closed_loop.md)",
    [](CLI::App& sub) {
      auto a = std::make_shared<RunArgs>();
      sub.add_option("world", a->world, "world file (.yaml, .urdf, .dae); not with --resume");
      std::string names;
      for (const std::string& n : planner::PlannerNames()) names += (names.empty() ? "" : ", ") + n;
      sub.add_option("--planner", a->planner,
                     "planner name (" + names +
                         "), or an external planner: \"exec:COMMAND\" or python:MODULE:CLASS "
                         "(docs/external-planners.md)")
          ->capture_default_str();
      sub.add_option("--planner-timeout-s", a->planner_timeout_s,
                     experiments::RunOptionHelp("planner_timeout_s"))
          ->capture_default_str();
      sub.add_option("--seed", a->seed, "seed of the planner (and of simulation noise)")
          ->capture_default_str();
      sub.add_option("--max-steps", a->max_steps, "planned steps at most (step 0 not counted)")
          ->capture_default_str();
      sub.add_option("--max-no-gain-steps", a->max_no_gain_steps,
                     "stop after this many consecutive steps that observed nothing new (0 = off)")
          ->capture_default_str();
      sub.add_option("--min-gain-fraction", a->min_gain_fraction,
                     experiments::RunOptionHelp("min_gain_fraction"))
          ->capture_default_str();
      sub.add_option("--stop", a->stop, experiments::RunOptionHelp("stop"));
      sub.add_option("--variation", a->variation, experiments::RunOptionHelp("variation"))
          ->capture_default_str();
      sub.add_option("--max-wall-s", a->max_wall_s,
                     "stop before planning once this many wall-clock seconds passed (0 = none)")
          ->capture_default_str();
      sub.add_flag("--snapshots", a->snapshots,
                   "PNGs per step: camera view (ROI red/green) and top view with the path");
      sub.add_flag("--no-initial-observation", a->no_initial,
                   "do not observe from the initial pose before the first plan (step 0)");
      sub.add_option("--obs-width", a->obs_width,
                     "observation (Alg. 4 commit) resolution (default: the robot camera's)");
      sub.add_option("--obs-height", a->obs_height, "see --obs-width");
      sub.add_option("--ig-width", a->ig_width, "planner's Alg. 4 resolution (PlannerParams)");
      sub.add_option("--ig-height", a->ig_height, "see --ig-width");
      sub.add_option("--ig-mode", a->ig_mode,
                     "observation model: texels (default; docs/observation.md) or pixels (the "
                     "paper's pixel counting)");
      sub.add_option("--openings", a->openings, "candidate openings p per object (PlannerParams)")
          ->delimiter(',');
      sub.add_option("--ompl-time-s", a->ompl_time_s, "OMPL budget per candidate (PlannerParams)");
      sub.add_flag("--consider-pairs", a->consider_pairs, "also articulate pairs of objects");
      sub.add_option("--set", a->set,
                     "KEY=VALUE parameter override, repeatable (alpha, beta, "
                     "articulation_cost_scale[.KIND|.NAME], grid_resolution_m, far_m, "
                     "yaw_step_deg, top_cells, openings, ...; docs/experiments.md)")
          ->allow_extra_args(false)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
      sub.add_flag("--quiet", a->quiet, "no progress lines (the summary line is still printed)");
      sub.add_flag("--no-bound", a->no_bound,
                   "do not compute or load the coverable bound (coverage_of_coverable blank)");
      sub.add_option("--gpu-device", a->gpu_device, "EGL device index (default: first that works)");
      sub.add_option("--out", a->out, "output directory (created)")->required();
      sub.add_flag("--resume", a->resume,
                   "continue the killed run in --out DIR with the parameters of its manifest "
                   "(options given must equal them); docs/reliability.md");
      sub.add_flag("--resume-verified", a->resume_verified)->group("");
      sub.callback([a, &sub] {
        if (g_parse_only) return;
        if (a->resume && !a->resume_verified) return ResumeRun(*a, sub);
        const int code = Run(*a);
        if (code != 0) std::exit(code);  // everything of the run is closed by now
      });
    }};

}  // namespace cmd_run
}  // namespace articover::cli
