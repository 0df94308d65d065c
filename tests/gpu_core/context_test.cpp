// GlContext: a GLES 3.2 context through headless EGL, its capabilities and the
// ARTICOVER_GL_DISABLE switch. These tests FAIL (never skip) when no context can be made.
#include "articover/gpu/context.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>

#include "articover/core/error.h"

namespace articover::gpu {
namespace {

TEST(GlContext, CreatesGles32Context) {
  auto ctx = GlContext::Create();
  const Capabilities& c = ctx->caps();
  std::printf("renderer: %s\n", c.Describe().c_str());
  EXPECT_EQ(c.major, 3);
  EXPECT_EQ(c.minor, 2);
  EXPECT_NE(c.version.find("OpenGL ES 3.2"), std::string::npos) << c.version;
  EXPECT_FALSE(c.renderer.empty());
  EXPECT_FALSE(c.platform.empty());
  EXPECT_TRUE(c.forced_off.empty());
}

TEST(GlContext, CapabilitiesArePlausible) {
  auto ctx = GlContext::Create();
  const Capabilities& c = ctx->caps();
  // Mandatory in GLES 3.2 (every conformant implementation, llvmpipe included).
  EXPECT_TRUE(c.compute);
  EXPECT_TRUE(c.geometry_shader);
  EXPECT_TRUE(c.transform_feedback);
  EXPECT_GE(c.max_texture_size, 2048);  // ES 3.2 minimum GL_MAX_TEXTURE_SIZE
  EXPECT_GE(c.max_geometry_image_uniforms, 0);
  EXPECT_EQ(c.geometry_image_access, c.max_geometry_image_uniforms > 0);
  EXPECT_EQ(c.image_load_store, c.max_fragment_image_uniforms > 0);
  if (c.software) {
    // Mesa llvmpipe (22.x) exposes all of these; the paper's algorithms rely on them.
    EXPECT_TRUE(c.image_load_store);
    EXPECT_TRUE(c.atomic_counters);
    EXPECT_TRUE(c.geometry_image_access);
    EXPECT_TRUE(c.timer_query);
  }
}

TEST(GlContext, EachPlatformCanBeForced) {
  // At least one explicit platform works (the one auto picked).
  auto ctx = GlContext::Create();
  std::string picked = ctx->caps().platform.substr(0, ctx->caps().platform.find('['));
  ctx.reset();
  ContextOptions o;
  o.platform = picked;
  auto forced = GlContext::Create(o);
  EXPECT_EQ(forced->caps().platform.substr(0, picked.size()), picked);
}

TEST(GlContext, UnknownPlatformIsInputError) {
  ContextOptions o;
  o.platform = "wayland";
  EXPECT_THROW(GlContext::Create(o), InputError);
}

TEST(GlContext, BadDeviceIndexFailsWithoutFallback) {
  // An explicit device index never falls back to another platform (that could be another GPU).
  for (const char* platform : {"device", "auto"}) {
    ContextOptions o;
    o.platform = platform;
    o.device_index = 999;
    try {
      GlContext::Create(o);
      FAIL() << "device 999 should not exist";
    } catch (const EnvironmentError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("device: device index 999 out of range"), std::string::npos) << what;
      EXPECT_EQ(what.find("surfaceless"), std::string::npos) << what;
    }
  }
}

TEST(GlContext, DeviceIndexZeroWorksWhenThereIsADevice) {
  auto ctx = GlContext::Create();
  if (ctx->caps().platform.rfind("device", 0) != 0) return;  // auto picked another platform
  ctx.reset();
  ContextOptions o;
  o.device_index = 0;
  EXPECT_EQ(GlContext::Create(o)->caps().platform.rfind("device[0/", 0), 0u);
}

TEST(GlContext, DisableEnvForcesFlagsOff) {
  ASSERT_EQ(setenv("ARTICOVER_GL_DISABLE", "compute, xfb,geometry_image,timer", 1), 0);
  auto ctx = GlContext::Create();
  unsetenv("ARTICOVER_GL_DISABLE");
  const Capabilities& c = ctx->caps();
  EXPECT_FALSE(c.compute);
  EXPECT_FALSE(c.transform_feedback);
  EXPECT_FALSE(c.geometry_image_access);
  EXPECT_FALSE(c.timer_query);
  EXPECT_TRUE(c.geometry_shader);  // not listed: untouched
  EXPECT_EQ(c.forced_off.size(), 4u);
  EXPECT_NE(
      c.Describe().find("forced off by ARTICOVER_GL_DISABLE: compute xfb geometry_image timer"),
      std::string::npos)
      << c.Describe();
}

TEST(GlContext, DisableEnvRejectsUnknownFeature) {
  ASSERT_EQ(setenv("ARTICOVER_GL_DISABLE", "compute,geomtry_image", 1), 0);
  EXPECT_THROW(GlContext::Create(), InputError);
  unsetenv("ARTICOVER_GL_DISABLE");
}

TEST(GlContext, DebugOutputContext) {
  ContextOptions o;
  o.debug_output = true;
  auto ctx = GlContext::Create(o);
  EXPECT_EQ(ctx->caps().major, 3);
  ctx->Finish();
}

TEST(GlContext, TwoContextsOnOneThread) {
  auto a = GlContext::Create();
  auto b = GlContext::Create();
  a->MakeCurrent();
  a->Finish();
  b.reset();  // must not terminate the display under a
  a->MakeCurrent();
  a->Finish();
}

}  // namespace
}  // namespace articover::gpu
