// Forced GL fallbacks (docs/reliability.md): each feature that ARTICOVER_GL_DISABLE can turn
// off is turned off for a whole `articover run` (child process, cupboard, small resolutions);
// the run manifest must say so (gl.forced_off, gl.features, the navigation backends "auto" chose
// instead, with reasons) and the answer must still be right: steps.csv byte-identical to the
// run with every feature on. Without geometry shaders there is no occupancy renderer: a clear
// environment error (exit 3) naming the missing feature. Without any GL context, `costmap`
// falls back to the CPU backends, says so in costmap.json and gives the same integer costmap;
// `run` (which needs a context for the observation) exits 3 with a message.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/cli_util.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kCupboard = std::string(ARTICOVER_SOURCE_DIR) + "/worlds/cupboard/cupboard.yaml";

fs::path TempDir(const std::string& name) {
  return articover::testing::FreshDir("fallback_" + name);
}
using articover::testing::Slurp;

// Runs the CLI with extra environment variables (KEY=VALUE); stdout/stderr to dir/TAG.out, .err.
int RunCli(const std::vector<std::string>& args, const std::vector<std::string>& env,
           const fs::path& dir, const std::string& tag) {
  std::map<std::string, std::string> vars;
  for (const std::string& kv : env) vars[kv.substr(0, kv.find('='))] = kv.substr(kv.find('=') + 1);
  return articover::testing::Cli(args, dir, tag, vars);
}

std::vector<std::string> RunArgs(const fs::path& out) {
  return {"run",         kCupboard, "--planner",    "greedy-panorama",
          "--seed",      "3",       "--max-steps",  "2",
          "--obs-width", "160",     "--obs-height", "120",
          "--quiet",     "--out",   out.string()};
}

// Only ARTICOVER_GL_DISABLE decides; an inherited value would change the baseline.
const std::string kNoDisable = "ARTICOVER_GL_DISABLE=";

TEST(Fallbacks, EachForcedOffFeatureIsLoggedAndTheRunIsUnchanged) {
  const fs::path dir = TempDir("features");
  ASSERT_EQ(RunCli(RunArgs(dir / "baseline"), {kNoDisable}, dir, "baseline"), 0)
      << Slurp(dir / "baseline.err");
  const std::string baseline = Slurp(dir / "baseline" / "steps.csv");
  const json m0 = json::parse(Slurp(dir / "baseline" / "manifest.json"));
  EXPECT_TRUE(m0.at("gl").at("forced_off").empty());
  ASSERT_FALSE(m0.at("gl").at("navigation").contains("error")) << m0["gl"]["navigation"].dump();

  struct Case {
    const char* feature;  // ARTICOVER_GL_DISABLE item
    const char* flag;     // manifest gl.features key that must read false
  };
  for (const Case c :
       {Case{"compute", "compute"}, Case{"xfb", "transform_feedback"},
        Case{"geometry_image", "geometry_image_access"},
        Case{"image_load_store", "image_load_store"}, Case{"atomic_counters", "atomic_counters"}}) {
    SCOPED_TRACE(c.feature);
    const fs::path out = dir / c.feature;
    ASSERT_EQ(
        RunCli(RunArgs(out), {"ARTICOVER_GL_DISABLE=" + std::string(c.feature)}, dir, c.feature), 0)
        << Slurp(dir / (std::string(c.feature) + ".err"));
    const json m = json::parse(Slurp(out / "manifest.json"));
    EXPECT_EQ(m.at("gl").at("forced_off"), json::array({c.feature}));
    EXPECT_EQ(m.at("gl").at("features").at(c.flag), false);
    EXPECT_NE(m.at("gl")
                  .at("describe")
                  .get<std::string>()
                  .find("forced off by "
                        "ARTICOVER_GL_DISABLE"),
              std::string::npos);
    const json& nav = m.at("gl").at("navigation");
    ASSERT_FALSE(nav.contains("error")) << nav.dump();
    EXPECT_FALSE(nav.at("path_backend").get<std::string>().empty());
    EXPECT_FALSE(nav.at("path_reason").get<std::string>().empty());
    if (std::string(c.feature) == "xfb") {
      EXPECT_NE(nav.at("path_backend"), "gles-bf-xfb");
    }
    EXPECT_EQ(Slurp(out / "steps.csv"), baseline) << "a fallback must not change the answer";
  }
}

TEST(Fallbacks, NoGeometryShadersIsAClearEnvironmentError) {
  const fs::path dir = TempDir("geometry");
  EXPECT_EQ(RunCli(RunArgs(dir / "run"), {"ARTICOVER_GL_DISABLE=geometry_shader"}, dir, "run"), 3);
  const std::string err = Slurp(dir / "run.err");
  EXPECT_NE(err.find("geometry shaders"), std::string::npos) << err;
  EXPECT_NE(err.find("forced off by ARTICOVER_GL_DISABLE: geometry_shader"), std::string::npos)
      << err;
  // A typo in the switch is bad input, never a silently different test.
  EXPECT_EQ(RunCli(RunArgs(dir / "typo"), {"ARTICOVER_GL_DISABLE=xbf"}, dir, "typo"), 2);
  EXPECT_NE(Slurp(dir / "typo.err").find("unknown feature"), std::string::npos);
}

// No EGL vendor at all (libglvnd finds no driver): no GL context can be created.
const std::string kNoEgl = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/articover_no_egl.json";

TEST(Fallbacks, WithoutAnyGlContextCostmapUsesTheCpuBackendsAndSaysSo) {
  const fs::path dir = TempDir("nocontext");
  ASSERT_EQ(RunCli({"costmap", kCupboard, "--out", (dir / "cpu").string()}, {kNoEgl, kNoDisable},
                   dir, "cpu"),
            0)
      << Slurp(dir / "cpu.err");
  const json cj = json::parse(Slurp(dir / "cpu" / "costmap.json"));
  EXPECT_EQ(cj.at("backends").at("occupancy"), "cpu-raster");
  EXPECT_EQ(cj.at("backends").at("distance"), "cpu-edt");
  EXPECT_NE(cj.at("backends").at("distance_reason").get<std::string>().find("no GL context"),
            std::string::npos)
      << cj["backends"].dump();
  ASSERT_EQ(RunCli({"costmap", kCupboard, "--backend", "gles", "--out", (dir / "gles").string()},
                   {kNoDisable}, dir, "gles"),
            0)
      << Slurp(dir / "gles.err");
  EXPECT_EQ(json::parse(Slurp(dir / "gles" / "costmap.json")).at("backends").at("occupancy"),
            "gles-raster");
  // Integer outputs are identical; distance_m (float) is the JFA's on GLES and may differ.
  for (const char* f : {"occupancy.npy", "cost.npy"}) {
    EXPECT_EQ(Slurp(dir / "cpu" / f), Slurp(dir / "gles" / f)) << f;
  }
  EXPECT_EQ(RunCli(RunArgs(dir / "run"), {kNoEgl, kNoDisable}, dir, "run"), 3);
  EXPECT_NE(Slurp(dir / "run.err").find("needs an OpenGL ES 3.2 context"), std::string::npos)
      << Slurp(dir / "run.err");
}

}  // namespace
