// Sweep specs and parameter overrides, CPU only: everything here fails (or is checked) before a
// run would start, so no GL context is needed.
//  - --set / params overrides: values land in World / PlannerParams, cost scales multiply,
//    unknown keys name the nearest known key and list them all;
//  - every tests/data/bad/spec_*.yaml is rejected by `articover sweep` with exit 2, the spec
//    file and the line of the bad element named, and no run folder created;
//  - expansion: deterministic folder names and order, shipped specs validate, shards, Slurm.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "../common/cli_util.h"
#include "articover/core/error.h"
#include "articover/experiments/overrides.h"
#include "articover/experiments/sweep.h"
#include "articover/planner/planner.h"
#include "articover/sim/loader.h"

namespace {

using namespace articover;
using namespace articover::experiments;
using namespace articover::testing;

const fs::path kSource = ARTICOVER_SOURCE_DIR;
const fs::path kCupboard = kSource / "worlds/cupboard/cupboard.yaml";

TEST(Overrides, ApplyToWorldAndPlannerParams) {
  World w = LoadWorld(kCupboard);
  planner::PlannerParams pp;
  ApplyOverrides({{"alpha", "2.5"},
                  {"beta", "0.5"},
                  {"articulation_cost_scale", "2"},
                  {"articulation_cost_scale.sliding_door", "0.25"},  // kind
                  {"grid_resolution_m", "0.1"},
                  {"far_m", "3"},
                  {"openings", "0.5,1"},
                  {"top_cells", "3"},
                  {"yaw_step_deg", "30"},
                  {"consider_pairs", "true"}},
                 w, pp);
  EXPECT_DOUBLE_EQ(w.costs.alpha, 2.5);
  EXPECT_DOUBLE_EQ(w.costs.beta, 0.5);
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(w.objects[0].cost.fixed, 0.5 * 2 * 0.25);
  EXPECT_DOUBLE_EQ(w.objects[0].cost.per_unit, 1.0 * 2 * 0.25);
  EXPECT_DOUBLE_EQ(w.grid.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(w.robot.camera.far_m, 3.0);
  EXPECT_EQ(pp.openings, (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(pp.top_cells, 3);
  EXPECT_DOUBLE_EQ(pp.yaw_step_deg, 30.0);
  EXPECT_TRUE(pp.consider_pairs);
  // By object name as well.
  World w2 = LoadWorld(kCupboard);
  ApplyOverrides({{"articulation_cost_scale.sliding_door", "0"}}, w2, pp);
  EXPECT_DOUBLE_EQ(w2.objects[0].cost.fixed, 0.0);
}

TEST(Overrides, UnknownKeysAndBadValuesAreInputErrors) {
  World w = LoadWorld(kCupboard);
  planner::PlannerParams pp;
  const std::string typo = ErrorOf([&] { ApplyOverrides({{"alpah", "1"}}, w, pp); });
  EXPECT_NE(typo.find("unknown parameter 'alpah'"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean alpha?"), std::string::npos) << typo;
  EXPECT_NE(typo.find("known: alpha, beta"), std::string::npos) << typo;
  EXPECT_NE(typo.find("far_m"), std::string::npos) << typo;
  const std::string bad = ErrorOf([&] { ApplyOverrides({{"beta", "abc"}}, w, pp); });
  EXPECT_NE(bad.find("'abc' is not a number"), std::string::npos) << bad;
  const std::string neg = ErrorOf([&] { ApplyOverrides({{"top_cells", "0"}}, w, pp); });
  EXPECT_NE(neg.find("top_cells"), std::string::npos) << neg;
  const std::string kind = ErrorOf([&] {
    ApplyOverrides({{"articulation_cost_scale.drawer", "2"}}, w, pp);
  });
  EXPECT_NE(kind.find("'drawer' is neither an object kind nor an object name"), std::string::npos)
      << kind;
  EXPECT_NE(kind.find("sliding_door"), std::string::npos) << kind;
  EXPECT_NE(ErrorOf([] { ParseOverride("alpha"); }).find("not KEY=VALUE"), std::string::npos);
}

TEST(Overrides, RunRejectsAnUnknownSetKeyBeforeRunning) {
  const fs::path dir = FreshDir("set_key");
  const int code = Cli({"run", kCupboard.string(), "--set", "alpha=2", "--set",
                        "articulation_cost_scael=1", "--out", (dir / "run").string()},
                       dir, "run");
  EXPECT_EQ(code, 2);
  const std::string err = Slurp(dir / "run.err");
  EXPECT_NE(err.find("unknown parameter 'articulation_cost_scael'"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean articulation_cost_scale?"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "run" / "manifest.json"));
  fs::remove_all(dir);
}

struct BadSpec {
  std::string file;
  int line;
  std::vector<std::string> expect;
};

TEST(BadSpecs, RejectedBeforeAnyRunWithTheLineNamed) {
  const std::vector<BadSpec> cases = {
      {"spec_unknown_planner.yaml",
       7,
       {"planners[1]", "unknown planner 'greedy-panoramaa'", "did you mean greedy-panorama?"}},
      {"spec_param_typo.yaml",
       7,
       {"grid.articulation_cost_scal", "unknown parameter",
        "did you mean articulation_cost_scale?"}},
      {"spec_empty_grid.yaml", 8, {"grid.articulation_cost_scale", "empty grid"}},
      {"spec_world_fails.yaml", 5, {"worlds[1]", "fails to load", "no_such_world.yaml"}},
      {"spec_object_kind.yaml", 7, {"'drawer' is neither an object kind nor an object name"}},
      {"spec_generator_seed.yaml", 5, {"worlds[1].seed", "'-3' is not a non-negative integer"}},
      {"spec_top_key.yaml", 5, {"unknown key 'planers'", "did you mean planners?"}},
      {"spec_stop_rule.yaml", 7, {"grid.stop[1]", "'coverage:1.5'", "(0, 1]"}},
  };
  // Every bad spec in the data folder has a case here.
  std::set<std::string> listed, present;
  for (const auto& c : cases) listed.insert(c.file);
  for (const auto& e : fs::directory_iterator(kSource / "tests/data/bad")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("spec_", 0) == 0) present.insert(n);
  }
  EXPECT_EQ(listed, present);

  const fs::path dir = FreshDir("bad_specs");
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path spec = kSource / "tests/data/bad" / c.file;
    const fs::path out = dir / c.file;
    const int code = Cli({"sweep", spec.string(), "--out", out.string()}, dir, c.file);
    EXPECT_EQ(code, 2);
    const std::string err = Slurp(dir / (c.file + ".err"));
    EXPECT_NE(err.find(spec.string() + ": "), std::string::npos) << err;
    EXPECT_NE(err.find("(line " + std::to_string(c.line) + ")"), std::string::npos) << err;
    for (const auto& e : c.expect) EXPECT_NE(err.find(e), std::string::npos) << e << "\n" << err;
    // Nothing ran: no index, no run folder.
    EXPECT_FALSE(fs::exists(out / "runs.csv"));
    if (fs::exists(out)) {
      for (const auto& e : fs::directory_iterator(out)) {
        EXPECT_EQ(e.path().filename(), "worlds") << e.path();
      }
    }
    // The same error in process, as an InputError naming the spec.
    const std::string what = ErrorOf([&] { LoadSweepSpec(spec, out); });
    EXPECT_EQ(what.rfind(spec.string() + ": ", 0), 0u) << what;
  }
  fs::remove_all(dir);
}

TEST(Expansion, FoldersAreDeterministicAndOrdered) {
  const fs::path dir = FreshDir("expand");
  const fs::path spec = dir / "s.yaml";
  WriteText(spec, "name: t\nworlds:\n  - " + kCupboard.string() +
                      "\n  - {file: " + kCupboard.string() +
                      ", name: near, params: {far_m: 2}}\n"
                      "planners: [static, random]\nseeds: {first: 5, count: 2}\n"
                      "params: {top_cells: 4}\n"
                      "grid:\n  articulation_cost_scale: [0, 1.5]\n  openings: [[0.5, 1], 1]\n");
  const SweepSpec s = LoadSweepSpec(spec, dir / "out");
  const std::vector<SweepJob> jobs = ExpandSweep(s);
  ASSERT_EQ(jobs.size(), 2u * 2u * 4u * 2u);
  EXPECT_EQ(jobs[0].folder, "cupboard__static__articulation_cost_scale=0+openings=0.5_1__s5");
  EXPECT_EQ(jobs[1].folder, "cupboard__static__articulation_cost_scale=0+openings=0.5_1__s6");
  EXPECT_EQ(jobs[2].folder, "cupboard__static__articulation_cost_scale=0+openings=1__s5");
  EXPECT_EQ(jobs.back().folder, "near__random__articulation_cost_scale=1.5+openings=1__s6");
  std::set<std::string> names;
  for (size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(jobs[i].index, int(i));
    names.insert(jobs[i].folder);
  }
  EXPECT_EQ(names.size(), jobs.size());
  // The overrides reach the run's command line in order: spec params, world params, point.
  const auto& a = jobs.back().args;
  auto pos = [&](const std::string& v) { return std::find(a.begin(), a.end(), v) - a.begin(); };
  EXPECT_LT(pos("top_cells=4"), pos("far_m=2"));
  EXPECT_LT(pos("far_m=2"), pos("articulation_cost_scale=1.5"));
  EXPECT_LT(pos("articulation_cost_scale=1.5"), pos("openings=1"));
  EXPECT_LT(pos("openings=1"), int64_t(a.size()));
  // Same spec, same expansion.
  const std::vector<SweepJob> again = ExpandSweep(LoadSweepSpec(spec, dir / "out"));
  ASSERT_EQ(again.size(), jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) EXPECT_EQ(again[i].args, jobs[i].args);
  fs::remove_all(dir);
}

TEST(Expansion, RunOptionsBecomeOptionsOfTheRun) {
  const fs::path dir = FreshDir("run_options");
  const fs::path spec = dir / "s.yaml";
  WriteText(spec, "name: t\nworlds: [" + kCupboard.string() +
                      "]\nplanners: [greedy-panorama, random]\n"
                      "params: {variation: start, min_gain_fraction: 0.01}\n"
                      "grid:\n  stop: [utility, \"coverage:0.6\"]\n");
  const std::vector<SweepJob> jobs = ExpandSweep(LoadSweepSpec(spec, dir / "out"));
  ASSERT_EQ(jobs.size(), 4u);
  EXPECT_EQ(jobs[0].folder, "cupboard__greedy-panorama__stop=utility__s1");
  EXPECT_EQ(jobs[1].folder, "cupboard__greedy-panorama__stop=coverage_0.6__s1");
  const auto& a = jobs[1].args;
  auto after = [&](const std::string& flag) {
    const auto it = std::find(a.begin(), a.end(), flag);
    return it == a.end() || it + 1 == a.end() ? std::string() : *(it + 1);
  };
  EXPECT_EQ(after("--variation"), "start");
  EXPECT_EQ(after("--min-gain-fraction"), "0.01");
  EXPECT_EQ(after("--stop"), "coverage:0.6");
  for (const auto& arg : a) EXPECT_EQ(arg.find("stop="), std::string::npos) << "not a --set";
  // stop_on_negative_utility may repeat the rule but not contradict it, for every planner.
  WriteText(spec, "name: t\nworlds: [" + kCupboard.string() +
                      "]\nplanners: [greedy-panorama, random]\n"
                      "params: {stop_on_negative_utility: true}\n");
  const std::string e = ErrorOf([&] { LoadSweepSpec(spec, dir / "out"); });
  EXPECT_NE(e.find("contradicts the stop rule 'gain' of planner random"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(Expansion, ExternalPlannersGetSafeUniqueFolders) {
  const fs::path dir = FreshDir("external_names");
  const fs::path spec = dir / "s.yaml";
  const std::string longer = "exec:python3 /some/where/far/away/" + std::string(80, 'p') + ".py";
  WriteText(spec, "name: t\nworlds: [" + kCupboard.string() +
                      "]\nplanners: [static, \"exec:python3 'my planner.py' --x=1\",\n"
                      "  \"exec:python3 'my planner.py' --x_1\", \"" +
                      longer + "\", \"python:pkg.mod:Cls\"]\n");
  const SweepSpec s = LoadSweepSpec(spec, dir / "out");
  const std::vector<SweepJob> jobs = ExpandSweep(s);
  ASSERT_EQ(jobs.size(), 5u);
  EXPECT_EQ(jobs[0].folder, "cupboard__static__default__s1");
  EXPECT_EQ(jobs[1].folder, "cupboard__exec_python3__my_planner.py__--x_1__default__s1");
  EXPECT_EQ(jobs[4].folder, "cupboard__python_pkg.mod_Cls__default__s1");
  std::set<std::string> folders;
  for (const SweepJob& j : jobs) {
    folders.insert(j.folder);
    for (char ch : j.folder) {
      EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' ||
                  ch == '_' || ch == '=' || ch == '+')
          << j.folder;
    }
    EXPECT_LE(j.folder.size(), std::string("cupboard____default__s1").size() + 48) << j.folder;
  }
  EXPECT_EQ(folders.size(), jobs.size()) << "two planners share a folder";
  // The planner's text is passed as one argument, as written.
  EXPECT_EQ(jobs[3].planner, longer);
  EXPECT_NE(std::find(jobs[3].args.begin(), jobs[3].args.end(), longer), jobs[3].args.end());
  EXPECT_EQ(ExpandSweep(LoadSweepSpec(spec, dir / "out"))[3].folder, jobs[3].folder);
  // Malformed external names are spec errors with their line.
  WriteText(spec, "name: t\nworlds: [" + kCupboard.string() + "]\nplanners:\n  - static\n" +
                      "  - \"python:no_class\"\n");
  const std::string e = ErrorOf([&] { LoadSweepSpec(spec, dir / "out"); });
  EXPECT_NE(e.find("planners[1]: 'python:no_class' is not python:MODULE:CLASS"), std::string::npos)
      << e;
  EXPECT_NE(e.find("(line 5)"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(Expansion, ShippedSpecsValidate) {
  const fs::path dir = FreshDir("shipped");
  struct Shipped {
    const char* file;
    const char* kind;
  };
  for (const Shipped& sh :
       {Shipped{"smoke.yaml", "run"}, Shipped{"kitchen_coverage.yaml", "run"},
        Shipped{"kitchen_coverage_exhaustive.yaml", "run"},
        Shipped{"articulation_cost_ablation.yaml", "run"},
        Shipped{"heuristic_quality.yaml", "utility"}, Shipped{"lookahead_horizon.yaml", "run"},
        Shipped{"lookahead_vs_greedy.yaml", "run"}}) {
    SCOPED_TRACE(sh.file);
    const SweepSpec s = LoadSweepSpec(kSource / "experiments" / sh.file, dir / sh.file);
    EXPECT_EQ(s.kind, sh.kind);
    const auto jobs = ExpandSweep(s);
    EXPECT_FALSE(jobs.empty());
    for (const auto& j : jobs) EXPECT_TRUE(fs::exists(j.world_file)) << j.world_file;
  }
  // The paper's five planners are in kitchen_coverage and its exhaustive companion, on the
  // kitchen and five generated kitchens.
  const SweepSpec kc = LoadSweepSpec(kSource / "experiments/kitchen_coverage.yaml", dir / "kc");
  const SweepSpec ke =
      LoadSweepSpec(kSource / "experiments/kitchen_coverage_exhaustive.yaml", dir / "ke");
  std::vector<std::string> planners = kc.planners;
  planners.insert(planners.end(), ke.planners.begin(), ke.planners.end());
  for (const char* p :
       {"greedy-panorama", "random", "static", "open-all-first", "greedy-exhaustive"}) {
    EXPECT_NE(std::find(planners.begin(), planners.end(), p), planners.end()) << p;
  }
  EXPECT_GE(kc.seeds.size(), 5u);
  std::set<std::string> worlds;
  for (const auto& j : ExpandSweep(kc)) worlds.insert(j.world_label);
  EXPECT_EQ(worlds.size(), 6u);
  fs::remove_all(dir);
}

TEST(Shards, ParseAndSlurmScript) {
  EXPECT_EQ(ParseShard("1/3"), (std::pair<int, int>{1, 3}));
  EXPECT_EQ(ParseShard("0/1"), (std::pair<int, int>{0, 1}));
  for (const char* bad : {"3/3", "-1/3", "a/b", "1", "1/0", "1/3x"}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
  const fs::path dir = FreshDir("slurm_text");
  SweepSpec spec;
  spec.file = kSource / "experiments/smoke.yaml";
  spec.name = "smoke";
  SweepOptions o;
  o.out_dir = dir / "out";
  o.executable = ARTICOVER_CLI;
  o.jobs = 2;
  const std::string s = SlurmScript(spec, o, 3, 4);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("#SBATCH --array=0-2\n"), std::string::npos) << s;
  EXPECT_NE(s.find("--shard \"${SLURM_ARRAY_TASK_ID}/3\" --jobs 2 --resume --out"),
            std::string::npos)
      << s;
  fs::remove_all(dir);
}

}  // namespace
