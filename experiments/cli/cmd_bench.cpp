// `articover bench [--quick] [--frames N] [--warmup N] [--rounds N] [--sizes paper,default] [--only
// ALG]
//                  [--json FILE] [--markdown FILE] [--from-json FILE]`
// The paper's Table II on this machine (Alg. 1-6, every GLES variant beside its CPU backend),
// the NBV step on the kitchen and the cupboard, a closed-loop kitchen run and peak memory
// (experiments/bench.h, docs/performance.md). --markdown into a file with the articover-bench
// markers replaces only the generated section (docs/performance.md is regenerated that way);
// --from-json re-renders a stored report without measuring.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/experiments/bench.h"
#include "command.h"

namespace articover::cli {
namespace cmd_bench {

struct BenchArgs {
  bool quick = false;
  int frames = -1, warmup = -1;
  double budget_s = -1.0;
  int rounds = -1;
  int nbv_steps = -1;
  std::vector<std::string> sizes;
  std::string only;
  std::string json, markdown;
  std::string source_dir = ".";
  uint64_t seed = 1;
  bool no_closed_loop = false;
  int gpu_device = -1;
  std::string from_json;
};

void Run(const BenchArgs& a) {
  if (!a.from_json.empty()) {
    // Re-render a stored report (no measuring): regenerates a document's tables unchanged.
    std::ifstream in(a.from_json);
    if (!in) throw InputError(a.from_json, "--from-json", "cannot open the file");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(a.from_json, "--from-json", std::string("not valid JSON: ") + e.what());
    }
    if (!j.is_object() || j.value("schema", "") != "articover-bench/1") {
      throw InputError(a.from_json, "schema", "not an articover-bench/1 report");
    }
    const std::string md = experiments::BenchMarkdown(j);
    if (!a.markdown.empty()) experiments::WriteMarkdownSection(a.markdown, md);
    std::fputs(md.c_str(), stdout);
    return;
  }
  experiments::BenchOptions o;
  if (a.quick) o.ApplyQuick();
  if (a.frames >= 0) o.frames = a.frames;
  if (a.warmup >= 0) o.warmup = a.warmup;
  if (a.budget_s >= 0.0) o.budget_s = a.budget_s;
  if (a.rounds != -1) o.rounds = a.rounds;
  if (a.nbv_steps >= 0) o.nbv_steps = a.nbv_steps;
  if (!a.sizes.empty()) o.sizes = a.sizes;
  if (a.no_closed_loop) o.closed_loop = false;
  o.only = a.only;
  o.source_dir = a.source_dir;
  o.seed = a.seed;
  o.gpu_device = a.gpu_device;
  {
    // Section "process" times the `articover` built beside this executable as child processes
    // (this one has only the bench).
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::filesystem::path cli = self.parent_path() / "articover";
    if (!ec && std::filesystem::exists(cli, ec)) o.executable = cli.string();
  }
  o.Validate();
  const experiments::BenchReport r = experiments::RunBench(o);
  const std::string md = experiments::BenchMarkdown(r.json);
  if (!a.json.empty()) {
    std::ofstream f(a.json);
    f << r.json.dump(2) << "\n";
    if (!f) throw InputError(a.json, "--json", "cannot write the file");
  }
  if (!a.markdown.empty()) experiments::WriteMarkdownSection(a.markdown, md);
  std::fputs(md.c_str(), stdout);
}

const Registrar kReg{
    "bench",
    "Table II on this machine (Alg. 1-6), NBV step, closed-loop kitchen run, peak memory "
    "(docs/performance.md)",
    [](CLI::App& sub) {
      auto a = std::make_shared<BenchArgs>();
      sub.add_flag("--quick", a->quick,
                   "3 frames, 1 warm-up, 2 s per case, 2 NBV steps, no closed-loop run (~1 min)");
      sub.add_option("--frames", a->frames, "timed frames per case (default 10)");
      sub.add_option("--warmup", a->warmup, "untimed frames before (default 2)");
      sub.add_option("--budget-s", a->budget_s,
                     "stop timing a case after this many seconds (at least 2 frames; default 8)");
      sub.add_option("--rounds", a->rounds,
                     "measure every case and the NBV steps this many times, one round after "
                     "the other; the report pools them and gives each round's range (default 1)");
      sub.add_option("--sizes", a->sizes, "size sets: paper, default (tiny: smoke tests)")
          ->delimiter(',');
      sub.add_option("--only", a->only,
                     "comma list of alg1..alg6, nbv, run, process (default: all)");
      sub.add_option("--nbv-steps", a->nbv_steps, "planned steps timed per world (default 3)");
      sub.add_flag("--no-closed-loop", a->no_closed_loop, "skip the full kitchen run");
      sub.add_option("--seed", a->seed, "seed of the synthetic maps, planner and simulation")
          ->capture_default_str();
      sub.add_option("--source-dir", a->source_dir,
                     "where worlds/ lives when not in the working directory")
          ->capture_default_str();
      sub.add_option("--gpu-device", a->gpu_device, "EGL device index (default: first that works)");
      sub.add_option("--from-json", a->from_json,
                     "render the markdown of a stored report instead of measuring");
      sub.add_option("--json", a->json, "write the report as JSON");
      sub.add_option("--markdown", a->markdown,
                     "write the markdown (only between the articover-bench markers if the file "
                     "has them)");
      sub.callback([a] { Run(*a); });
    }};

}  // namespace cmd_bench
}  // namespace articover::cli
