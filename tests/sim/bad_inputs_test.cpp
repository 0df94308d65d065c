// Every file in tests/data/bad/ is a broken world (one case per file, named for the case): each
// must throw InputError naming the file, on one line, and `articover info` must exit 2 with one
// line on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "articover/sim/loader.h"
#include "test_util.h"

namespace articover {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> BadFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(ARTICOVER_SOURCE_DIR) / "tests/data/bad")) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(BadInputsTest, EveryBadFileThrowsInputErrorNamingTheFile) {
  const std::vector<fs::path> files = BadFiles();
  EXPECT_GE(files.size(), 30u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    try {
      LoadWorld(f);
      ADD_FAILURE() << f.filename() << " loaded without error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(f.filename().string()), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_FALSE(e.problem().empty()) << msg;
      std::printf("  %-44s %s\n", f.filename().string().c_str(),
                  msg.substr(msg.find(f.filename().string())).c_str());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f.filename() << ": not an InputError: " << e.what();
    }
  }
}

// Selected cases: the message names the element and the problem too.
TEST(BadInputsTest, MessagesNameElementAndProblem) {
  const fs::path bad = fs::path(ARTICOVER_SOURCE_DIR) / "tests/data/bad";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"yaml_malformed.yaml", {"yaml", "malformed YAML", "line 3"}},
      {"yaml_unknown_key.yaml", {"robot.camera.fov_h_degs", "unknown key", "line 9"}},
      {"yaml_duplicate_key.yaml", {"costs.beta", "duplicate key", "line 9"}},
      {"yaml_wrong_type.yaml", {"robot.camera.fov_h_deg", "expected a number, got 'wide'"}},
      {"yaml_roi_auto_unknown.yaml", {"roi.auto", "unknown automatic ROI kind 'hidden'"}},
      {"yaml_nan_value.yaml", {"floor_z_m", "finite"}},
      {"yaml_roi_mesh_escape.yaml", {"roi.surfaces[0].mesh", "outside the allowed folders"}},
      {"urdf_missing_mesh.urdf", {"link[base].visual[0].geometry.mesh.filename", "file not found"}},
      {"urdf_lower_above_upper.urdf", {"joint[hinge].limit", "greater than upper"}},
      {"urdf_unknown_joint_type.urdf", {"joint[j].type", "unknown joint type 'hinge'"}},
      {"urdf_nan_origin.urdf", {"joint[j].origin.xyz", "NaN"}},
      {"urdf_cycle.urdf", {"cycle"}},
      {"urdf_two_parents.urdf", {"joint[j2].child", "only one parent"}},
      {"urdf_mesh_escape.urdf", {"geometry.mesh.filename", "outside the allowed folders"}},
      {"urdf_missing_child_link.urdf", {"joint[j].child", "not defined"}},
      {"urdf_missing_parent_link.urdf", {"joint[j].parent", "not defined"}},
  };
  for (const auto& [name, parts] : cases) {
    SCOPED_TRACE(name);
    std::vector<std::string> all = parts;
    all.push_back(name);
    const fs::path file = bad / name;  // clang lets no lambda capture a structured binding
    test::ExpectInputError([&] { LoadWorld(file); }, all);
  }
}

TEST(BadInputsTest, CliInfoExitsTwoWithOneLineOnStderr) {
  test::TempDir dir;
  for (const char* name : {"urdf_cycle.urdf", "yaml_unknown_key.yaml", "dae_malformed.dae"}) {
    SCOPED_TRACE(name);
    const fs::path input = fs::path(ARTICOVER_SOURCE_DIR) / "tests/data/bad" / name;
    const fs::path err = dir.path() / "stderr.txt", out = dir.path() / "stdout.txt";
    const std::string cmd = std::string("\"") + ARTICOVER_BIN + "\" info \"" + input.string() +
                            "\" >\"" + out.string() + "\" 2>\"" + err.string() + "\"";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2);
    std::ifstream in(err);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_NE(text.find(name), std::string::npos) << text;
  }
}

TEST(BadInputsTest, CliInfoOnAGoodWorldSucceedsWithJson) {
  test::TempDir dir;
  const fs::path out = dir.path() / "out.json";
  const std::string cmd = std::string("\"") + ARTICOVER_BIN + "\" info --json \"" +
                          ARTICOVER_SOURCE_DIR + "/tests/data/worlds_small/cupboard.yaml\" >\"" +
                          out.string() + "\"";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"texel_count\": 2400"), std::string::npos) << ss.str();
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// No crash on any input: mutants of valid files either load or throw InputError.
TEST(BadInputsTest, MutatedUrdfYamlAndObjNeverCrash) {
  test::TempDir dir;
  const fs::path small = fs::path(ARTICOVER_SOURCE_DIR) / "tests/data/worlds_small";
  fs::copy_file(small / "cupboard.urdf", dir.path() / "cupboard.urdf");
  std::string yaml = ReadFile(small / "cupboard.yaml");
  const int urdf_ok = test::LoadMutants(dir, "m.urdf", ReadFile(small / "cupboard.urdf"), 300, 1);
  const int yaml_ok = test::LoadMutants(dir, "m.yaml", yaml, 300, 2);
  const int obj_ok = test::LoadMutants(
      dir, "m.obj",
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3 4/3\n", 200, 3);
  // The mutations must not all be rejected (the test would then prove nothing).
  EXPECT_GT(urdf_ok, 10);
  EXPECT_GT(yaml_ok, 10);
  EXPECT_GT(obj_ok, 10);
}

}  // namespace
}  // namespace articover
