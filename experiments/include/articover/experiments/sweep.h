#pragma once
// Experiment sweeps (`articover sweep SPEC.yaml --out DIR`, docs/experiments.md): a YAML spec
// (worlds as files or generator seeds, planners, seeds, fixed parameters and a parameter grid,
// limits) is validated completely -- every world loaded, every planner and parameter key checked
// -- before any run starts, then expanded into jobs, each of which is one `articover run` (or
// `articover utility --exhaustive` for kind: utility) executed as a child process of the
// articover executable itself, so that a crashing run cannot take the sweep down and every run
// has its own GL context. Job folders are named deterministically from (world, planner,
// parameter point, seed); runs.csv indexes them.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "articover/experiments/overrides.h"

namespace articover::experiments {

/// One world of a spec: a file or a generated kitchen (written under OUT/worlds/).
struct SweepWorld {
  std::string label;           // names the run folders; unique within a spec
  std::filesystem::path file;  // absolute path of the world file (generated: after writing)
  bool generated = false;
  uint64_t generator_seed = 0;   // generated only
  std::vector<Override> params;  // per-world overrides
  int line = 0;                  // of the entry in the spec
};

/// One axis of the parameter grid: key and its values (the grid is their cartesian product).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  int line = 0;
};

struct SweepSpec {
  std::filesystem::path file;  // as given
  std::string name;
  std::string kind = "run";  // "run" or "utility"
  std::vector<SweepWorld> worlds;
  std::vector<std::string> planners;
  std::vector<uint64_t> seeds;
  std::vector<Override> params;  // fixed overrides for every run
  std::vector<SweepAxis> grid;
  // Run options (passed to `articover run`).
  int max_steps = 20;
  int max_no_gain_steps = 2;
  double max_wall_s = 0.0;
  int obs_width = 0, obs_height = 0;
  bool snapshots = false;
  // kind utility: objects (empty = every articulated object of each world) and the options of
  // `articover utility` (name -> value, passed as --name value; `exhaustive` is always on).
  std::vector<std::string> objects;
  std::vector<std::pair<std::string, std::string>> utility_options;
};

/// One job of an expanded sweep.
struct SweepJob {
  int index = 0;  // position in the expansion (shards are index % N)
  std::string kind;
  std::string folder;  // relative to the sweep's out dir
  std::string world_label;
  std::filesystem::path world_file;
  std::string planner;              // run only
  uint64_t seed = 0;                // run only
  std::string object;               // utility only
  std::vector<Override> point;      // the grid point (the varying parameters)
  std::vector<Override> overrides;  // everything applied: spec params, world params, point
  std::vector<std::string> args;    // the articover arguments, without the executable and --out
};

/// Parses and validates a spec. Generated worlds are written to out_dir/worlds/LABEL/ (atomically,
/// so that shards sharing an out dir may do it concurrently). Every problem is an
/// InputError(spec file, element, problem + " (line N)").
SweepSpec LoadSweepSpec(const std::filesystem::path& file, const std::filesystem::path& out_dir);

/// The jobs in their deterministic order: worlds, then planners, then grid points, then seeds
/// (kind utility: worlds, then objects).
std::vector<SweepJob> ExpandSweep(const SweepSpec& spec);

struct SweepOptions {
  std::filesystem::path out_dir;
  std::filesystem::path executable;  // the articover binary that runs the jobs
  int jobs = 1;                      // parallel child processes
  bool resume = false;
  int shard_index = 0, shard_count = 1;
  bool progress = true;
};

struct SweepSummary {
  int total = 0;     // jobs of this shard
  int skipped = 0;   // finished before (resume)
  int finished = 0;  // finished now
  int failed = 0;
  bool interrupted = false;
  std::vector<std::string> failed_folders;
};

/// Runs the jobs of the shard. Writes OUT/sweep.json (the spec, expanded) and OUT/runs.csv (every
/// job of the spec with its status as found on disk, rewritten atomically after each job).
/// Without resume, an out dir that already holds a folder of this shard is an InputError.
/// SIGINT/SIGTERM: no new jobs, the running ones are asked to stop (they finish their step).
SweepSummary RunSweep(const SweepSpec& spec, const std::vector<SweepJob>& jobs,
                      const SweepOptions& options);

/// "i/N" -> (i, N) with 0 <= i < N. InputError naming --shard otherwise.
std::pair<int, int> ParseShard(const std::string& text);

/// The status of a job folder as found on disk: "finished" (FINISHED marker), "missing",
/// "running" (a process holds its lock), "failed", "interrupted", "planner_failed" (an external
/// planner failed; docs/external-planners.md) or "unfinished".
std::string JobFolderStatus(const std::filesystem::path& folder);

/// A Slurm job-array script: one array task per shard, each `articover sweep SPEC --shard
/// $SLURM_ARRAY_TASK_ID/N --resume --out DIR`.
std::string SlurmScript(const SweepSpec& spec, const SweepOptions& options, int shards,
                        int total_jobs);

}  // namespace articover::experiments
