#pragma once
// A GoogleTest fixture whose suite shares one GL context: created before the suite's first test
// (GlContext::Create throws EnvironmentError without one, so a GL test fails, never skips) and
// destroyed after its last. Derive a suite from it: class MySuite : public GlSuite {};
#include <gtest/gtest.h>

#include "articover/gpu/context.h"

namespace articover::testing {

class GlSuite : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = gpu::GlContext::Create().release(); }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  static inline gpu::GlContext* ctx_ = nullptr;
};

}  // namespace articover::testing
