// Automatic ROIs and articulations through the CLI (llvmpipe): a bare cabinet URDF that marks
// nothing runs as is (its door is opened, its inside covered); `info` lists the automatic ROIs
// with their texel counts and the joints left out with the reason; `render --roi-only` shows
// the ROIs inside the closed cabinet.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/cli_util.h"
#include "articover/core/image.h"
#include "fixtures.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

using json = nlohmann::json;
using testing::Cli;
using testing::FreshDir;
using testing::Slurp;
using testing::WriteText;

std::map<std::string, std::string> Cache(const fs::path& dir) {
  return {{"ARTICOVER_CACHE_DIR", (dir / "cache").string()}};
}

TEST(AutoWorldCli, BareCabinetRunsAsIsAndCoversItsInside) {
  const fs::path dir = FreshDir("auto_cli_run");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf(false));
  // --stop gain: at the default costs the shelf's gain is below the door's opening cost.
  const std::vector<std::string> args = {"run",          (dir / "cabinet.urdf").string(),
                                         "--seed",       "1",
                                         "--max-steps",  "4",
                                         "--obs-width",  "320",
                                         "--obs-height", "240",
                                         "--stop",       "gain",
                                         "--out",        (dir / "run").string()};
  ASSERT_EQ(Cli(args, dir, "cli", Cache(dir)), 0) << Slurp(dir / "cli.err");
  const json m = json::parse(Slurp(dir / "run" / "manifest.json"));
  EXPECT_GT(m.at("final").at("coverage").get<double>(), 0.0) << Slurp(dir / "cli.err");
  const std::string log = Slurp(dir / "cli.err") + Slurp(dir / "cli.out");
  // Closed, the cabinet shows none of its automatic ROIs: the coverage comes from opening it.
  EXPECT_NE(log.find("opened door_hinge"), std::string::npos) << log;
}

// The shipped apartment's Habitat counter (Y-up link frames and glb meshes, commas), run bare:
// it is read Y-up, its automatic ROIs are inside it, and the run opens more than one object.
TEST(AutoWorldCli, BareHabitatCounterIsReadYUpAndOpened) {
  const fs::path dir = FreshDir("auto_cli_habitat");
  const fs::path urdf =
      fs::path(ARTICOVER_SOURCE_DIR) / "worlds" / "apartment" / "counter" / "kitchen_counter.urdf";
  ASSERT_EQ(Cli({"info", urdf.string()}, dir, "info", Cache(dir)), 0) << Slurp(dir / "info.err");
  EXPECT_NE((Slurp(dir / "info.out") + Slurp(dir / "info.err")).find("read Y-up"),
            std::string::npos);
  const std::vector<std::string> args = {
      "run", urdf.string(),  "--seed", "1",      "--max-steps", "8",     "--obs-width",
      "320", "--obs-height", "240",    "--stop", "gain",        "--out", (dir / "run").string()};
  ASSERT_EQ(Cli(args, dir, "cli", Cache(dir)), 0) << Slurp(dir / "cli.err");
  const std::string log = Slurp(dir / "cli.err") + Slurp(dir / "cli.out");
  size_t opened = 0;
  for (size_t at = 0; (at = log.find(": opened ", at)) != std::string::npos; ++at) ++opened;
  EXPECT_GE(opened, 2u) << log;
  const json m = json::parse(Slurp(dir / "run" / "manifest.json"));
  EXPECT_GT(m.at("final").at("coverage").get<double>(), 0.3) << log;
}

TEST(AutoWorldCli, InfoListsAutomaticRoisAndTheJointsLeftOut) {
  const fs::path dir = FreshDir("auto_cli_info");
  WriteText(dir / "cabinet.urdf", test::CabinetWithKnobsUrdf());
  ASSERT_EQ(Cli({"info", (dir / "cabinet.urdf").string()}, dir, "text", Cache(dir)), 0)
      << Slurp(dir / "text.err");
  const std::string text = Slurp(dir / "text.out");
  EXPECT_NE(text.find("automatic (revealed, faces up; found by gles"), std::string::npos) << text;
  EXPECT_NE(text.find("auto/carcass"), std::string::npos) << text;
  EXPECT_NE(text.find("left closed by articulations: auto (2)"), std::string::npos) << text;
  EXPECT_NE(text.find("knob_spin"), std::string::npos) << text;
  ASSERT_EQ(Cli({"info", (dir / "cabinet.urdf").string(), "--json"}, dir, "json", Cache(dir)), 0);
  const json j = json::parse(Slurp(dir / "json.out"));
  EXPECT_EQ(j.at("auto").at("rois"), "revealed");
  EXPECT_TRUE(j.at("auto").at("cached").get<bool>());  // the text run computed them
  ASSERT_EQ(j.at("rois").size(), 1u);
  EXPECT_TRUE(j["rois"][0].at("automatic").get<bool>());
  EXPECT_GT(j["rois"][0].at("texel_count").get<int64_t>(), 3000);
  ASSERT_EQ(j.at("auto").at("dropped_joints").size(), 2u);
  EXPECT_EQ(j["auto"]["dropped_joints"][1].at("joint"), "button_push");
  ASSERT_EQ(j.at("objects").size(), 1u);
}

// Objects that reveal nothing, no ROI marked: every command that measures coverage exits 2 with
// the one line of RequireRoiTexels (tests/closed_loop/run_options_test: a world without joints).
TEST(AutoWorldCli, NothingRevealedExitsTwoWithOneLine) {
  const fs::path dir = FreshDir("auto_cli_none");
  WriteText(dir / "flapbox.urdf", test::FlapBoxUrdf());
  for (const std::string cmd : {"run", "plan", "bound", "utility"}) {
    SCOPED_TRACE(cmd);
    std::vector<std::string> args = {cmd, (dir / "flapbox.urdf").string(), "--out",
                                     (dir / cmd).string()};
    if (cmd == "utility") args.insert(args.end(), {"--object", "flap_hinge"});
    EXPECT_EQ(Cli(args, dir, cmd, Cache(dir)), 2);
    const std::string err = Slurp(dir / (cmd + ".err"));
    EXPECT_NE(err.find("flapbox.urdf: rois: the world has no ROI texel: it marks none"),
              std::string::npos)
        << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(dir / cmd / "manifest.json"));
  }
}

// Red ROI pixels of a picture (unobserved ROI texels are pure red in the scene's colours).
int RedPixels(const Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto p = img.At(x, y);
      n += p[0] > 150 && p[1] < 60 && p[2] < 60 ? 1 : 0;
    }
  }
  return n;
}

TEST(AutoWorldCli, RenderRoiOnlyShowsTheRoisInsideTheClosedCabinet) {
  const fs::path dir = FreshDir("auto_cli_render");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf(false));
  // From 1.5 m in front of the open side (+x), looking down at the closed door.
  std::vector<std::string> args = {"render",   (dir / "cabinet.urdf").string(),
                                   "--pose",   "1.5,0,1.4,180,30",
                                   "--width",  "160",
                                   "--height", "120"};
  std::vector<std::string> plain = args, only = args;
  plain.insert(plain.end(), {"--out", (dir / "plain.png").string()});
  only.insert(only.end(), {"--roi-only", "--out", (dir / "only.png").string()});
  ASSERT_EQ(Cli(plain, dir, "plain", Cache(dir)), 0) << Slurp(dir / "plain.err");
  ASSERT_EQ(Cli(only, dir, "only", Cache(dir)), 0) << Slurp(dir / "only.err");
  EXPECT_EQ(RedPixels(ReadPng(dir / "plain.png")), 0);
  EXPECT_GT(RedPixels(ReadPng(dir / "only.png")), 500);
}

}  // namespace
}  // namespace articover
