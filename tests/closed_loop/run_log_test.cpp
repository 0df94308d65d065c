// Crash-safe log primitives: CSV quoting, fixed-precision numbers, durable appends, atomic
// replacement.
#include "articover/experiments/run_log.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "articover/core/error.h"
#include "articover/experiments/build_info.h"

namespace articover::experiments {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("articover_run_log_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(RunLog, CsvFieldQuotesOnlyWhenNeeded) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "two lines");  // a row is always one line
  EXPECT_EQ(CsvRow({"1", "x,y", ""}), "1,\"x,y\",");
}

TEST(RunLog, NumIsFixedPrecisionWithoutNegativeZero) {
  EXPECT_EQ(Num(1.5, 3), "1.500");
  EXPECT_EQ(Num(-1e-9, 4), "0.0000");  // would print "-0.0000" otherwise
  EXPECT_EQ(Num(-0.25, 2), "-0.25");
  EXPECT_EQ(Num(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(Num(std::nan("")), "nan");
}

TEST(RunLog, DurableAppenderWritesWholeLines) {
  const fs::path d = TempDir("append");
  {
    DurableAppender a(d / "x.csv");
    a.AppendLine("a,b");
    // Every appended line is in the file (and synced) before AppendLine returns.
    EXPECT_EQ(Slurp(d / "x.csv"), "a,b\n");
    a.AppendLine("1,2");
  }
  EXPECT_EQ(Slurp(d / "x.csv"), "a,b\n1,2\n");
  EXPECT_THROW(DurableAppender(d / "missing_dir" / "x.csv"), InputError);
  fs::remove_all(d);
}

TEST(RunLog, WriteFileAtomicReplacesAndLeavesNoTemporary) {
  const fs::path d = TempDir("atomic");
  WriteFileAtomic(d / "m.json", "{\"a\": 1}\n");
  WriteFileAtomic(d / "m.json", "{\"a\": 2}\n");
  EXPECT_EQ(Slurp(d / "m.json"), "{\"a\": 2}\n");
  EXPECT_FALSE(fs::exists(d / "m.json.tmp"));
  EXPECT_THROW(WriteFileAtomic(d / "missing_dir" / "m.json", "x"), InputError);
  fs::remove_all(d);
}

TEST(RunLog, SimulationParamsJsonHasEveryDocumentedDefault) {
  const nlohmann::json j = ToJson(SimulationParams{});
  EXPECT_DOUBLE_EQ(j.at("time_step_s").get<double>(), 1.0 / 240.0);
  EXPECT_DOUBLE_EQ(j.at("base_linear_speed_mps").get<double>(), 0.5);
  EXPECT_EQ(j.at("noise_seed").get<uint64_t>(), 0u);
  EXPECT_TRUE(j.at("hold_part_weight").get<bool>());
  EXPECT_EQ(j.size(), 37u);  // one entry per SimulationParams field
}

// Run manifests name the revision the binary was built from, taken at build time (not at
// configure time, which went stale at the next commit): the checkout's HEAD, "-dirty" when
// tracked files differ.
TEST(BuildInfo, GitRevisionIsTheCheckoutsHead) {
  const std::string rev = GetBuildInfo().git_revision;
  FILE* p = ::popen("git -C '" ARTICOVER_SOURCE_DIR "' rev-parse --short=12 HEAD 2>/dev/null", "r");
  ASSERT_NE(p, nullptr);
  char buf[64] = {0};
  const bool got = std::fgets(buf, sizeof(buf), p) != nullptr;
  const int rc = ::pclose(p);
  if (!got || rc != 0) {
    EXPECT_EQ(rev, "unknown");  // not a git checkout
    return;
  }
  std::string head(buf);
  while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
  ASSERT_EQ(head.size(), 12u);
  EXPECT_TRUE(rev == head || rev == head + "-dirty") << rev << " vs HEAD " << head;
}

}  // namespace
}  // namespace articover::experiments
