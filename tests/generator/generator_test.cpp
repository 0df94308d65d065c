// The seeded kitchen generator: same seed -> same bytes, different seeds -> different layouts,
// 20 seeds load and pass the checks, the checks catch a bad start pose, and bad options of
// `articover generate` exit 2 (InputError).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "articover/core/error.h"
#include "articover/sim/generator.h"
#include "articover/sim/loader.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("articover_generator_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int RunCli(const std::string& args) {
  const std::string cmd = std::string(ARTICOVER_BIN) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(GeneratorTest, SameSeedGivesIdenticalBytes) {
  const GeneratedWorld a = GenerateKitchen(42), b = GenerateKitchen(42);
  EXPECT_EQ(a.urdf, b.urdf);
  EXPECT_EQ(a.yaml, b.yaml);
  const fs::path d1 = TempDir("same1"), d2 = TempDir("same2");
  WriteGeneratedWorld(a, d1);
  WriteGeneratedWorld(b, d2);
  EXPECT_EQ(ReadFile(d1 / "kitchen.urdf"), ReadFile(d2 / "kitchen.urdf"));
  EXPECT_EQ(ReadFile(d1 / "kitchen.yaml"), ReadFile(d2 / "kitchen.yaml"));
  EXPECT_GT(ReadFile(d1 / "kitchen.urdf").size(), 10000u);
  // the command line writes the same bytes as the library
  const fs::path d3 = TempDir("same3");
  ASSERT_EQ(RunCli("generate kitchen --seed 42 --out " + d3.string()), 0);
  EXPECT_EQ(ReadFile(d3 / "kitchen.urdf"), a.urdf);
  EXPECT_EQ(ReadFile(d3 / "kitchen.yaml"), a.yaml);
  fs::remove_all(d1);
  fs::remove_all(d2);
  fs::remove_all(d3);
}

TEST(GeneratorTest, DifferentSeedsGiveDifferentLayouts) {
  std::set<std::string> urdfs, signatures, layouts;
  for (uint64_t seed = 100; seed < 110; ++seed) {
    const GeneratedWorld g = GenerateKitchen(seed);
    urdfs.insert(g.urdf);
    std::string sig =
        g.layout + " " + std::to_string(g.room_x_m) + "x" + std::to_string(g.room_y_m);
    for (const auto& m : g.modules) sig += " " + m.type + ":" + std::to_string(m.width_m);
    signatures.insert(sig);
    layouts.insert(g.layout);
  }
  EXPECT_EQ(urdfs.size(), 10u);
  EXPECT_EQ(signatures.size(), 10u);
  EXPECT_GE(layouts.size(), 2u);
}

TEST(GeneratorTest, TwentySeedsLoadAndPassTheChecks) {
  std::set<std::string> layouts, all_kinds;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const GeneratedWorld g = GenerateKitchen(seed);
    EXPECT_TRUE(CheckGeneratedKitchen(seed, g.attempt).empty());
    const fs::path d = TempDir("seed" + std::to_string(seed));
    WriteGeneratedWorld(g, d);
    const World w = LoadWorld(d / "kitchen.yaml");
    const std::vector<std::string> problems = ValidateLoadedWorld(g, w);
    for (const auto& p : problems) ADD_FAILURE() << p;
    EXPECT_TRUE(w.load_report.warnings.empty());
    EXPECT_GE(w.objects.size(), 10u);
    std::set<std::string> kinds;
    for (const auto& o : w.objects) kinds.insert(o.kind);
    EXPECT_GE(kinds.size(), 3u);
    all_kinds.insert(kinds.begin(), kinds.end());
    EXPECT_GE(g.container_rois, 1);
    for (const auto& r : w.rois) EXPECT_GT(r.texel_count, 0) << r.name;
    layouts.insert(g.layout);
    fs::remove_all(d);
  }
  EXPECT_EQ(layouts.size(), 3u);    // single, L, galley all occur
  EXPECT_EQ(all_kinds.size(), 5u);  // door, drawer, dishwasher, fridge_door, sliding_door
}

TEST(GeneratorTest, ValidationCatchesABlockedStartPose) {
  GeneratedWorld g = GenerateKitchen(3);
  // move the start into the north counter run (base cabinets fill y in [ry - 0.6, ry])
  const std::string key = "initial_pose: {x_m: ";
  const size_t at = g.yaml.find(key);
  ASSERT_NE(at, std::string::npos);
  const size_t end = g.yaml.find('}', at);
  char buf[128];
  std::snprintf(buf, sizeof(buf), "initial_pose: {x_m: 1.0, y_m: %.3f, yaw_deg: 0.0",
                g.room_y_m - 0.3);
  g.yaml.replace(at, end - at, buf);
  const fs::path d = TempDir("blocked");
  WriteGeneratedWorld(g, d);
  const World w = LoadWorld(d / "kitchen.yaml");
  EXPECT_FALSE(ValidateLoadedWorld(g, w).empty());
  fs::remove_all(d);
}

TEST(GeneratorTest, BadOptionsAreInputErrors) {
  const fs::path d = TempDir("cli");
  EXPECT_EQ(RunCli("generate office2 --seed 1 --out " + d.string()), 2);  // unknown kind
  EXPECT_EQ(RunCli("generate kitchen --seed abc --out " + d.string()), 2);
  EXPECT_EQ(RunCli("generate kitchen --seed 1.5 --out " + d.string()), 2);
  EXPECT_EQ(RunCli("generate kitchen --seed 18446744073709551616 --out " + d.string()), 2);
  EXPECT_EQ(RunCli("generate kitchen --seed 1"), 2);  // no --out
  // a directory below a regular file cannot be created
  fs::create_directories(d);
  std::ofstream(d / "file") << "x";
  EXPECT_EQ(RunCli("generate kitchen --seed 1 --out " + (d / "file" / "sub").string()), 2);
  EXPECT_THROW(WriteGeneratedWorld(GenerateKitchen(1), d / "file" / "sub"), InputError);
  // the full 64-bit range is accepted; negative seeds are taken modulo 2^64
  EXPECT_EQ(RunCli("generate kitchen --seed 18446744073709551615 --out " + (d / "max").string()),
            0);
  EXPECT_EQ(RunCli("generate kitchen --seed -1 --out " + (d / "minus1").string()), 0);
  EXPECT_EQ(ReadFile(d / "max" / "kitchen.urdf"), ReadFile(d / "minus1" / "kitchen.urdf"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace articover
