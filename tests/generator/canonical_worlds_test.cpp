// The shipped worlds are the C++ world builder's output: regenerating every one of them gives the
// files under worlds/ byte for byte (library and command line), their models pass the geometric
// checks, and bad `generate --canonical` options are InputErrors (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../common/cli_util.h"
#include "articover/core/error.h"
#include "articover/sim/generator.h"
#include "generator/canonical.h"
#include "generator/checks.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

const fs::path kWorlds = fs::path(ARTICOVER_SOURCE_DIR) / "worlds";

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("articover_canonical_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

int RunCli(const std::string& args) {
  const std::string cmd = std::string(ARTICOVER_BIN) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string Shown(const std::string& line) {
  std::string s;
  for (char c : line.substr(0, 160)) {
    const auto u = static_cast<unsigned char>(c);
    s += (u >= 0x20 && u < 0x7f) ? std::string(1, c) : "?";
  }
  return line.size() > 160 ? s + "..." : s;
}

// Empty when equal; else which file and its first differing line, shipped and generated.
std::string FirstDifference(const fs::path& shipped, const std::string& got) {
  if (!fs::exists(shipped)) return shipped.string() + " is generated but not shipped";
  const std::string want = testing::Slurp(shipped);
  if (want == got) return "";
  std::istringstream a(want), b(got);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ha = bool(std::getline(a, la)), hb = bool(std::getline(b, lb));
    if (!ha && !hb) break;
    if (ha != hb || la != lb) {
      return shipped.string() + " differs from the generated file at line " + std::to_string(line) +
             ":\n  shipped:   " + (ha ? Shown(la) : "(end of file)") +
             "\n  generated: " + (hb ? Shown(lb) : "(end of file)");
    }
  }
  return shipped.string() + " differs from the generated file (line endings)";
}

TEST(CanonicalWorldsTest, RegeneratedFilesEqualTheShippedOnes) {
  const fs::path d = TempDir("lib");
  for (const auto& kind : CanonicalWorlds()) {
    SCOPED_TRACE(kind);
    const std::vector<WorldFile> files = GenerateCanonicalWorld(kind);
    WriteWorldFiles(files, d / kind);
    std::set<std::string> generated;
    for (const auto& f : files) {
      generated.insert(f.name);
      const std::string diff =
          FirstDifference(kWorlds / kind / f.name, testing::Slurp(d / kind / f.name));
      EXPECT_EQ(diff, "") << diff;
    }
    // every shipped file but the hand-written README.md comes from the generator (the
    // apartment's objects sit in folders of their own)
    for (const auto& e : fs::recursive_directory_iterator(kWorlds / kind)) {
      if (!e.is_regular_file()) continue;
      const std::string name = fs::relative(e.path(), kWorlds / kind).generic_string();
      if (name != "README.md") {
        EXPECT_EQ(generated.count(name), 1u) << name << " is not generated";
      }
    }
  }
  fs::remove_all(d);
}

TEST(CanonicalWorldsTest, CommandLineWritesTheShippedFiles) {
  const fs::path d = TempDir("cli");
  for (const auto& kind : CanonicalWorlds()) {
    SCOPED_TRACE(kind);
    ASSERT_EQ(RunCli("generate " + kind + " --canonical --out " + (d / kind).string()), 0);
    for (const auto& f : GenerateCanonicalWorld(kind)) {
      const std::string diff =
          FirstDifference(kWorlds / kind / f.name, testing::Slurp(d / kind / f.name));
      EXPECT_EQ(diff, "") << diff;
    }
  }
  fs::remove_all(d);
}

TEST(CanonicalWorldsTest, ModelsPassTheGeometricChecks) {
  for (const auto& kind : CanonicalWorlds()) {
    for (const auto& p : CheckCanonicalWorld(kind)) ADD_FAILURE() << kind << ": " << p;
  }
}

// Without a stop strip (or the sliding door's cleat) rays leave through the gaps.
TEST(CanonicalWorldsTest, VisibilityCheckCatchesAMissingStopStripOrCleat) {
  auto drop = [](gen::Model& m, const std::string& link, const std::string& shape) {
    auto& shapes = m.L(link).shapes;
    shapes.erase(std::remove_if(shapes.begin(), shapes.end(),
                                [&](const gen::Shape& s) { return s.name == shape; }),
                 shapes.end());
  };
  gen::Model kitchen = gen::BuildCanonicalKitchen();
  drop(kitchen, "base_a", "s0_stop_l");
  EXPECT_FALSE(gen::CheckVisibility(kitchen).empty());
  gen::Model cupboard = gen::BuildCanonicalCupboard();
  drop(cupboard, "sliding_door", "cleat");
  EXPECT_FALSE(gen::CheckVisibility(cupboard).empty());
}

TEST(CanonicalWorldsTest, FirstDifferenceNamesTheFileAndLine) {
  const fs::path d = TempDir("diff");
  fs::create_directories(d);
  std::ofstream(d / "a.txt") << "one\ntwo\nthree\n";
  EXPECT_EQ(FirstDifference(d / "a.txt", "one\ntwo\nthree\n"), "");
  const std::string diff = FirstDifference(d / "a.txt", "one\nTWO\nthree\n");
  EXPECT_NE(diff.find((d / "a.txt").string()), std::string::npos) << diff;
  EXPECT_NE(diff.find("line 2"), std::string::npos) << diff;
  EXPECT_NE(diff.find("TWO"), std::string::npos) << diff;
  fs::remove_all(d);
}

TEST(CanonicalWorldsTest, BadOptionsAreInputErrors) {
  const fs::path d = TempDir("bad");
  EXPECT_EQ(RunCli("generate kitchen --canonical --seed 1 --out " + d.string()), 2);
  EXPECT_EQ(RunCli("generate garage --canonical --out " + d.string()), 2);
  EXPECT_EQ(RunCli("generate office --seed 1 --out " + d.string()), 2);  // not seeded
  EXPECT_EQ(RunCli("generate kitchen --out " + d.string()), 2);          // neither
  EXPECT_EQ(RunCli("generate cupboard --canonical"), 2);                 // no --out
  EXPECT_THROW(GenerateCanonicalWorld("garage"), InputError);
  EXPECT_THROW(CheckCanonicalWorld("garage"), InputError);
  EXPECT_FALSE(fs::exists(d));
}

}  // namespace
}  // namespace articover
