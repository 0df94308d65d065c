// The "auto" backend policy: CPU on software renderers and without a context, a measured and
// cached choice on hardware (that branch runs only where a hardware GPU is present).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "articover/gpu/context.h"
#include "articover/gpu/costmap.h"
#include "articover/gpu/shortest_path.h"
#include "auto_backend.h"

namespace articover::gpu {
namespace {

GlContext* Ctx() {
  static std::unique_ptr<GlContext> ctx = GlContext::Create();  // throws -> the test fails
  return ctx.get();
}

const std::vector<std::string> kSolvers = {"cpu-dial", "gles-bf-flags", "gles-bf-xfb",
                                           "gles-bf-tiles"};

TEST(AutoBackend, StaticPolicy) {
  EXPECT_EQ(StaticDistanceChoice(nullptr).name, "cpu-edt");
  Capabilities sw;
  sw.software = true;
  sw.renderer = "llvmpipe (test)";
  EXPECT_EQ(StaticDistanceChoice(&sw).name, "cpu-edt");
  EXPECT_NE(StaticDistanceChoice(&sw).reason.find("llvmpipe"), std::string::npos);
  Capabilities hw;
  hw.software = false;
  hw.renderer = "Some GPU";
  EXPECT_EQ(StaticDistanceChoice(&hw).name, "");  // must measure
  EXPECT_EQ(StaticPathChoice(&sw, kSolvers).name, "cpu-dial");
  EXPECT_EQ(StaticPathChoice(&sw, {"cpu-dijkstra", "gles-bf-flags"}).name, "cpu-dijkstra");
  EXPECT_EQ(StaticPathChoice(&hw, kSolvers).name, "");
  EXPECT_EQ(StaticPathChoice(&hw, {"cpu-dial"}).name, "cpu-dial");  // nothing to compare
}

TEST(AutoBackend, ResolveNames) {
  EXPECT_EQ(ResolveDistanceBackend("cpu", Ctx(), 64, 64, 0.55).name, "cpu-edt");
  EXPECT_EQ(ResolveDistanceBackend("gles", Ctx(), 64, 64, 0.55).name, "gles-jfa-bounded");
  EXPECT_EQ(ResolveDistanceBackend("gles", Ctx(), 64, 64, 0.0).name, "gles-jfa");
  EXPECT_EQ(ResolveDistanceBackend("gles-jfa+1", Ctx(), 64, 64, 0.55).name, "gles-jfa+1");
  EXPECT_EQ(ResolvePathBackend("cpu", Ctx(), 64, 64, kSolvers).name, "cpu-dial");
}

TEST(AutoBackend, ChoiceOnThisContextIsValidAndCached) {
  const BackendChoice a = ChooseDistanceBackend(Ctx(), 128, 96, 0.55);
  const BackendChoice b = ChooseDistanceBackend(Ctx(), 128, 96, 0.55);
  std::printf("[ auto     ] distance: %s (%s)\n", a.name.c_str(), a.reason.c_str());
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.reason, b.reason);  // cached: the measurement is not repeated
  EXPECT_NO_THROW(MakeDistanceTransform(a.name, Ctx(), 0.55));
  if (Ctx()->caps().software) {
    EXPECT_EQ(a.name, "cpu-edt");
  } else {
    EXPECT_NE(a.reason.find("measured"), std::string::npos);
  }
  const BackendChoice p = ChoosePathBackend(Ctx(), 64, 64, kSolvers);
  std::printf("[ auto     ] path: %s (%s)\n", p.name.c_str(), p.reason.c_str());
  EXPECT_NO_THROW(MakeShortestPathSolver(p.name, Ctx()));
  if (Ctx()->caps().software) {
    EXPECT_EQ(p.name, "cpu-dial");
  }
}

}  // namespace
}  // namespace articover::gpu
