// The default kitchen run of `make run` (scripts/run_default.sh: greedy-panorama, seed 1,
// snapshots, 12 steps) through the `articover run` CLI against a committed golden: steps.csv
// byte for byte (a mismatch prints the first differing row) and the sha256 of every mask file
// (observed_*.npy, first_seen_*.npy). A refactoring that changes no behaviour keeps it passing.
//
// The golden is of Mesa llvmpipe, the CI renderer: a different renderer may rasterise some
// pixels differently and fail here with articover unchanged. After an intended change of
// behaviour, regenerate the golden with scripts/update_determinism_golden.sh BUILD_DIR and
// commit it with the change.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../common/cli_util.h"
#include "sha256.h"

namespace articover::testing {
namespace {

const std::string kSource = ARTICOVER_SOURCE_DIR;
const fs::path kGolden = fs::path(kSource) / "tests/determinism/golden/kitchen_seed1";

// The options of scripts/run_default.sh (and of scripts/update_determinism_golden.sh).
std::vector<std::string> DefaultRunArgs(const fs::path& out) {
  return {"run",         kSource + "/worlds/kitchen/kitchen.yaml",
          "--planner",   "greedy-panorama",
          "--seed",      "1",
          "--snapshots", "--max-steps",
          "12",          "--out",
          out.string()};
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) lines.push_back(l);
  return lines;
}

// "" when equal, else where the texts first differ, by row (row 0 is the header).
std::string FirstDifference(const std::string& expected, const std::string& actual) {
  if (expected == actual) return "";
  const std::vector<std::string> e = Lines(expected), a = Lines(actual);
  for (size_t i = 0; i < std::max(e.size(), a.size()); ++i) {
    const std::string ei = i < e.size() ? e[i] : "<no row>";
    const std::string ai = i < a.size() ? a[i] : "<no row>";
    if (ei != ai) {
      return "first differing row " + std::to_string(i) + " (line " + std::to_string(i + 1) +
             "):\n  golden: " + ei + "\n  run:    " + ai;
    }
  }
  return "the rows are equal but the bytes differ (line endings or a final newline)";
}

// name -> sha256 of the mask files in dir.
std::map<std::string, std::string> MaskHashes(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool mask = (name.rfind("observed_", 0) == 0 || name.rfind("first_seen_", 0) == 0) &&
                      e.path().extension() == ".npy";
    if (mask) out[name] = Sha256Hex(Slurp(e.path()));
  }
  return out;
}

// The golden's masks.sha256, in sha256sum's format ("HEX  NAME").
std::map<std::string, std::string> GoldenHashes() {
  std::map<std::string, std::string> out;
  for (const std::string& line : Lines(Slurp(kGolden / "masks.sha256"))) {
    const size_t sp = line.find("  ");
    if (sp != std::string::npos) out[line.substr(sp + 2)] = line.substr(0, sp);
  }
  return out;
}

// The run's renderer as manifest.json names it, for the failure messages.
std::string Renderer(const fs::path& manifest) {
  const std::string text = Slurp(manifest);
  const std::string key = "\"renderer\": \"";
  const size_t at = text.find(key);
  if (at == std::string::npos) return "unknown";
  const size_t from = at + key.size();
  return text.substr(from, text.find('"', from) - from);
}

TEST(Determinism, DefaultKitchenRunMatchesTheGolden) {
  ASSERT_TRUE(fs::exists(kGolden / "steps.csv")) << kGolden;
  const fs::path dir = FreshDir("determinism");
  const fs::path out = dir / "kitchen";
  ASSERT_EQ(Cli(DefaultRunArgs(out), dir, "run"), 0) << Slurp(dir / "run.err");

  const std::string note =
      " (the golden is of Mesa llvmpipe; this run's renderer: " + Renderer(out / "manifest.json") +
      ")";
  const std::string diff = FirstDifference(Slurp(kGolden / "steps.csv"), Slurp(out / "steps.csv"));
  if (!diff.empty()) {
    ADD_FAILURE() << "steps.csv of " << out << " differs from " << kGolden / "steps.csv" << note
                  << "\n"
                  << diff;
  }

  const std::map<std::string, std::string> golden = GoldenHashes(), run = MaskHashes(out);
  ASSERT_FALSE(golden.empty()) << kGolden / "masks.sha256";
  for (const auto& [name, hash] : golden) {
    auto it = run.find(name);
    if (it == run.end()) {
      ADD_FAILURE() << "the run wrote no " << name;
    } else {
      EXPECT_EQ(it->second, hash) << name << " of " << out << " differs from the golden" << note;
    }
  }
  for (const auto& [name, hash] : run) {
    EXPECT_TRUE(golden.count(name)) << "the run wrote " << name << ", the golden has none";
  }
}

// The hash itself, on the FIPS 180-4 examples (so a mismatch above is never the hash's).
TEST(Determinism, Sha256OfKnownMessages) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

}  // namespace
}  // namespace articover::testing
