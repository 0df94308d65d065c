// articover sweep SPEC.yaml --out DIR [--jobs N] [--resume] [--shard i/N] [--emit slurm]
// Expands an experiment spec into runs and executes them as child processes of this executable
// (docs/experiments.md). The whole spec is validated before anything runs.
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "articover/core/error.h"
#include "articover/experiments/run_log.h"
#include "articover/experiments/sweep.h"
#include "command.h"

namespace articover::cli {
namespace cmd_sweep {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string spec;
  std::string out;
  int jobs = 0;
  bool resume = false;
  std::string shard = "0/1";
  std::string emit;
  int shards = 0;
  bool list = false;
  bool quiet = false;
};

fs::path SelfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw EnvironmentError("cannot resolve /proc/self/exe: " + ec.message());
  return p;
}

int Run(const SweepArgs& a) {
  if (a.jobs < 0) throw InputError("", "--jobs", "must be >= 0 (0 = one per core)");
  const auto [shard_i, shard_n] = experiments::ParseShard(a.shard);
  experiments::SweepOptions o;
  o.out_dir = a.out;
  o.executable = SelfExecutable();
  o.jobs = a.jobs > 0 ? a.jobs : int(std::max(1u, std::thread::hardware_concurrency()));
  o.resume = a.resume;
  o.shard_index = shard_i;
  o.shard_count = shard_n;
  o.progress = !a.quiet;

  const experiments::SweepSpec spec = experiments::LoadSweepSpec(a.spec, a.out);
  const std::vector<experiments::SweepJob> jobs = experiments::ExpandSweep(spec);

  if (a.list) {
    for (const auto& j : jobs) {
      if (j.index % shard_n != shard_i) continue;
      std::printf("%d %s\n", j.index, j.folder.c_str());
    }
    return 0;
  }
  if (!a.emit.empty()) {
    if (a.emit != "slurm") throw InputError("", "--emit", "'" + a.emit + "' is not slurm");
    const int shards = a.shards > 0 ? std::min(a.shards, int(jobs.size())) : int(jobs.size());
    std::error_code ec;
    fs::create_directories(fs::path(a.out) / "slurm", ec);
    if (ec) throw InputError(a.out, "--out", "cannot create: " + ec.message());
    const fs::path script = fs::path(a.out) / "sweep.slurm";
    experiments::WriteFileAtomic(script,
                                 experiments::SlurmScript(spec, o, shards, int(jobs.size())));
    ::chmod(script.c_str(), 0755);
    std::printf("wrote %s: %zu jobs in %d array tasks; submit with `sbatch %s`\n", script.c_str(),
                jobs.size(), shards, script.c_str());
    return 0;
  }

  std::printf("sweep %s: %zu job%s%s, %d in parallel -> %s\n", spec.name.c_str(), jobs.size(),
              jobs.size() == 1 ? "" : "s", shard_n > 1 ? (", shard " + a.shard).c_str() : "",
              std::min(o.jobs, int(jobs.size())), a.out.c_str());
  std::fflush(stdout);
  const experiments::SweepSummary s = experiments::RunSweep(spec, jobs, o);
  std::printf(
      "sweep %s: %d finished, %d skipped (finished before), %d failed%s; index %s/runs.csv\n",
      spec.name.c_str(), s.finished, s.skipped, s.failed, s.interrupted ? ", interrupted" : "",
      a.out.c_str());
  for (const auto& f : s.failed_folders) {
    std::fprintf(stderr, "articover sweep: failed: %s (log: %s/%s/articover.log)\n", f.c_str(),
                 a.out.c_str(), f.c_str());
  }
  if (s.interrupted) return 130;
  return s.failed > 0 ? 1 : 0;
}

const Registrar kReg{
    "sweep", "run an experiment spec: worlds x planners x parameters x seeds (docs/experiments.md)",
    [](CLI::App& sub) {
      auto a = std::make_shared<SweepArgs>();
      sub.add_option("spec", a->spec, "experiment spec (.yaml)")->required();
      sub.add_option("--out", a->out, "sweep directory (one folder per run, runs.csv)")->required();
      sub.add_option("--jobs", a->jobs, "runs in parallel (0 = one per core)")
          ->capture_default_str();
      sub.add_flag("--resume", a->resume,
                   "skip finished runs, delete and redo unfinished ones (killed, failed)");
      sub.add_option("--shard", a->shard,
                     "i/N: run only the jobs whose index % N == i (0 <= i < N)")
          ->capture_default_str();
      sub.add_option("--emit", a->emit,
                     "slurm: write DIR/sweep.slurm (a job array, one shard per task) and exit");
      sub.add_option("--shards", a->shards, "--emit: number of array tasks (default: one per job)");
      sub.add_flag("--list", a->list, "print the jobs (index and folder) of the shard and exit");
      sub.add_flag("--quiet", a->quiet, "no line per finished run");
      sub.callback([a] {
        const int code = Run(*a);
        if (code != 0) std::exit(code);
      });
    }};

}  // namespace cmd_sweep
}  // namespace articover::cli
