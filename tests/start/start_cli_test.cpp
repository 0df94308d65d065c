// `articover run` from a start that works: a bare generated cabinet URDF (default start in front
// of its door) opens the door and covers part of its shelf; a configured start inside the
// cabinet is repaired and the manifest and the first progress line say so; a world with no free
// cell exits 2 with one line. Needs a GLES context (llvmpipe).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../common/cli_util.h"
#include "cabinet.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

using json = nlohmann::json;
using testing::Cli;
using testing::FreshDir;
using testing::Slurp;
using testing::WriteText;

std::vector<std::string> RunArgs(const fs::path& world, const fs::path& out, int steps) {
  return {"run",          world.string(),
          "--planner",    "greedy-panorama",
          "--seed",       "1",
          "--max-steps",  std::to_string(steps),
          "--obs-width",  "320",
          "--obs-height", "240",
          "--no-bound",   "--out",
          out.string()};
}

TEST(StartCli, BareCabinetRunOpensTheDoorAndCoversSomething) {
  const fs::path dir = FreshDir("start_cli_bare");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf());
  // --stop gain: at the default costs the small shelf's gain is below the door's opening cost,
  // so the default utility rule would stop before the first step.
  std::vector<std::string> args = RunArgs(dir / "cabinet.urdf", dir / "run", 4);
  args.insert(args.end() - 2, {"--stop", "gain"});
  ASSERT_EQ(Cli(args, dir, "cli"), 0) << Slurp(dir / "cli.err");
  const json m = json::parse(Slurp(dir / "run" / "manifest.json"));
  EXPECT_FALSE(m.contains("start_repair")) << m.dump(2);
  EXPECT_GT(m.at("final").at("coverage").get<double>(), 0.0) << Slurp(dir / "cli.err");
  // The door was opened on the way (the shelf is invisible behind the closed door).
  const std::string log = Slurp(dir / "cli.err") + Slurp(dir / "cli.out");
  EXPECT_NE(log.find("opened door_hinge"), std::string::npos) << log;
}

TEST(StartCli, StartInsideTheCabinetIsRepairedAndSaidSo) {
  const fs::path dir = FreshDir("start_cli_repair");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf());
  WriteText(dir / "scene.yaml",
            "objects:\n  - {name: cab, urdf: cabinet.urdf, xyz_m: [0.0, 0.0]}\n"
            "robot:\n  initial_pose: {x_m: 0.0, y_m: 0.0, yaw_deg: 0}\n");
  ASSERT_EQ(Cli(RunArgs(dir / "scene.yaml", dir / "run", 1), dir, "cli"), 0)
      << Slurp(dir / "cli.err");
  const json m = json::parse(Slurp(dir / "run" / "manifest.json"));
  ASSERT_TRUE(m.contains("start_repair")) << m.dump(2);
  EXPECT_EQ(m["start_repair"].at("reason"), "inside an obstacle");
  EXPECT_EQ(m["start_repair"].at("from"), json::array({0.0, 0.0}));
  const std::string err = Slurp(dir / "cli.err") + Slurp(dir / "cli.out");
  const std::string first = err.substr(0, err.find('\n'));
  EXPECT_NE(first.find("is inside an obstacle; starting from the nearest free reachable cell"),
            std::string::npos)
      << err;
}

TEST(StartCli, WorldWithoutAFreeCellExits2) {
  const fs::path dir = FreshDir("start_cli_none");
  WriteText(dir / "cabinet.urdf", test::CabinetUrdf());
  WriteText(dir / "boxed.yaml",
            "urdf: cabinet.urdf\n"
            "reachable:\n  - {name: inside, type: plane, min_m: [-0.1, -0.1], max_m: [0.1, 0.1], "
            "height_m: 1.4}\n");
  EXPECT_EQ(Cli(RunArgs(dir / "boxed.yaml", dir / "run", 1), dir, "cli"), 2);
  const std::string err = Slurp(dir / "cli.err");
  EXPECT_NE(err.find("no free reachable cell"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << err;  // one line
}

}  // namespace
}  // namespace articover
