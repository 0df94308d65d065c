// gl:: utilities (gpu/src/gl/gl.h): error checks, RAII names, shader assembly and program
// building through the real driver, transform-feedback varyings, the GPU timer.
#include "gl/gl.h"

#include <gtest/gtest.h>

#include <cmath>

#include "articover/core/error.h"
#include "articover/gpu/context.h"

namespace articover::gpu {
namespace {

class GlTest : public ::testing::Test {
 protected:
  void SetUp() override { ctx_ = GlContext::Create(); }
  std::unique_ptr<GlContext> ctx_;
};

TEST_F(GlTest, CheckThrowsOnForcedError) {
  gl::Check("clean state");
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glEnable(GLenum(0x7FFF));  // not a capability: GL_INVALID_ENUM
  try {
    gl::Check("my-pass");
    FAIL() << "expected an EnvironmentError";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("GL error GL_INVALID_ENUM"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("after my-pass"), std::string::npos) << e.what();
  }
  gl::Check("drained");  // the flag was consumed
  glUseProgram(12345);   // no such program: GL_INVALID_VALUE
  EXPECT_THROW(gl::Check("x"), EnvironmentError);
}

TEST_F(GlTest, RaiiNamesAreMoveOnly) {
  static_assert(!std::is_copy_constructible_v<gl::Texture>);
  static_assert(std::is_nothrow_move_constructible_v<gl::Buffer>);
  gl::Texture t = gl::Texture::Create2D(GL_R32UI, 8, 4);
  const GLuint id = t.id();
  EXPECT_NE(id, 0u);
  EXPECT_TRUE(glIsTexture(id));
  gl::Texture moved = std::move(t);
  EXPECT_EQ(t.id(), 0u);
  EXPECT_EQ(moved.id(), id);
  moved.reset();
  EXPECT_FALSE(glIsTexture(id));
  auto fb = gl::Framebuffer::Create();
  auto color = gl::Texture::Create2D(GL_RGBA8, 4, 4);
  auto depth = gl::Renderbuffer::Create(GL_DEPTH_COMPONENT24, 4, 4);
  fb.AttachColor(color);
  fb.AttachDepth(depth);
  fb.CheckComplete("test fbo");
  auto q = gl::Query::Create();
  auto xfb = gl::TransformFeedback::Create();
  auto vao = gl::VertexArray::Create();
  float data[4] = {1, 2, 3, 4};
  auto buf = gl::Buffer::Create(GL_ARRAY_BUFFER, sizeof(data), data);
  EXPECT_TRUE(q && xfb && vao && buf);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Check("raii");
}

TEST_F(GlTest, IncompleteFramebufferThrows) {
  auto fb = gl::Framebuffer::Create();
  glBindFramebuffer(GL_FRAMEBUFFER, fb.id());
  EXPECT_THROW(fb.CheckComplete("empty fbo"), EnvironmentError);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

TEST_F(GlTest, AssemblyResolvesIncludesOnceAndInsertsDefines) {
  gl::ShaderTable table = {
      {"a.glsl", "#include \"b.glsl\"\nfloat A() { return B(); }\n"},
      {"b.glsl", "float B() { return 1.0; }\n"},
      {"x.frag", "#version 320 es\n#include \"a.glsl\"\n#include \"b.glsl\"\nvoid main() {}\n"},
  };
  std::string s = gl::AssembleShader("x.frag", "#define FOO 3", table);
  EXPECT_EQ(s.rfind("#version 320 es\n#define FOO 3\n", 0), 0u) << s;
  EXPECT_EQ(s.find("float B()"), s.rfind("float B()")) << "b.glsl must be included once:\n" << s;
  EXPECT_LT(s.find("float B()"), s.find("float A()"));
  EXPECT_EQ(s.find("#include"), std::string::npos);
  EXPECT_THROW(gl::AssembleSource("y.frag", "#version 320 es\n#include \"nope.glsl\"\n", "", table),
               EnvironmentError);
  EXPECT_THROW(gl::AssembleSource("z.frag", "void main() {}\n", "", table), EnvironmentError);
  EXPECT_EQ(gl::StageFromFileName("q.comp"), GLenum(GL_COMPUTE_SHADER));
  EXPECT_THROW(gl::StageFromFileName("q.glsl"), EnvironmentError);
}

TEST_F(GlTest, CompileErrorNamesTheFile) {
  const std::string broken =
      "#version 320 es\nprecision highp float;\nout vec4 o;\nvoid main() { o = 1; }\n";
  try {
    gl::Program::FromSources({{"scene_shaded.vert", gl::AssembleShader("scene_shaded.vert")},
                              {"deliberately_broken.frag", broken}});
    FAIL() << "expected a compile error";
  } catch (const EnvironmentError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("deliberately_broken.frag"), std::string::npos) << what;
    EXPECT_NE(what.find("compile failed"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
}

TEST_F(GlTest, LinkErrorNamesTheProgram) {
  // The fragment shader reads a varying that the vertex shader does not write.
  const std::string vs = "#version 320 es\nvoid main() { gl_Position = vec4(0.0); }\n";
  const std::string fs =
      "#version 320 es\nprecision highp float;\nin vec3 v_missing;\nout vec4 o;\n"
      "void main() { o = vec4(v_missing, 1.0); }\n";
  try {
    gl::Program::FromSources({{"lonely.vert", vs}, {"needy.frag", fs}});
    FAIL() << "expected a link error";
  } catch (const EnvironmentError& e) {
    EXPECT_NE(std::string(e.what()).find("lonely.vert+needy.frag"), std::string::npos) << e.what();
  }
}

TEST_F(GlTest, BuildsEmbeddedProgramAndCachesUniforms) {
  gl::Program p = gl::Program::Build({"scene_shaded.vert", "scene_shaded.frag"});
  ASSERT_TRUE(p);
  EXPECT_EQ(p.name(), "scene_shaded.vert+scene_shaded.frag");
  p.Use();
  const GLint loc = p.Uniform("u_model");
  EXPECT_GE(loc, 0);
  EXPECT_EQ(p.Uniform("u_model"), loc);
  EXPECT_EQ(p.Uniform("u_not_there"), -1);
  p.Set("u_model", Eigen::Matrix4f::Identity().eval());
  p.Set("u_not_there", 1.0f);  // location -1: ignored by GL
  EXPECT_EQ(p.Attribute("a_position"), 0);
  gl::Check("uniforms");
  EXPECT_THROW(gl::Program::Build({"no_such_shader.frag"}), EnvironmentError);
}

TEST_F(GlTest, TransformFeedbackVaryings) {
  const std::string vs =
      "#version 320 es\nlayout(location = 0) in float a;\nout float v_twice;\n"
      "void main() { v_twice = 2.0 * a; gl_Position = vec4(0.0); }\n";
  const std::string fs =
      "#version 320 es\nprecision highp float;\nout vec4 o;\nvoid main() { o = vec4(1.0); }\n";
  gl::ProgramOptions opt;
  opt.xfb_varyings = {"v_twice"};
  gl::Program p = gl::Program::FromSources({{"twice.vert", vs}, {"twice.frag", fs}}, opt);
  const float in[3] = {1.f, 2.f, 5.f};
  auto vao = gl::VertexArray::Create();
  glBindVertexArray(vao.id());
  auto vin = gl::Buffer::Create(GL_ARRAY_BUFFER, sizeof(in), in);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
  auto vout = gl::Buffer::Create(GL_TRANSFORM_FEEDBACK_BUFFER, sizeof(in), nullptr, GL_STREAM_READ);
  auto xfb = gl::TransformFeedback::Create();
  glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, xfb.id());
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, vout.id());
  // Without a surface the default framebuffer is incomplete: every draw, even one with the
  // rasterizer discarded, needs a complete FBO bound.
  auto fb = gl::Framebuffer::Create();
  auto color = gl::Renderbuffer::Create(GL_RGBA8, 1, 1);
  fb.AttachColor(color);
  fb.CheckComplete("xfb test");
  p.Use();
  glEnable(GL_RASTERIZER_DISCARD);
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, 3);
  glEndTransformFeedback();
  glDisable(GL_RASTERIZER_DISCARD);
  const float* out = static_cast<const float*>(
      glMapBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, sizeof(in), GL_MAP_READ_BIT));
  ASSERT_NE(out, nullptr);
  EXPECT_FLOAT_EQ(out[0], 2.f);
  EXPECT_FLOAT_EQ(out[1], 4.f);
  EXPECT_FLOAT_EQ(out[2], 10.f);
  glUnmapBuffer(GL_TRANSFORM_FEEDBACK_BUFFER);
  glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Check("xfb");
}

TEST_F(GlTest, GpuTimerMeasuresSomething) {
  gl::GpuTimer timer;
  EXPECT_EQ(timer.uses_timer_query(), ctx_->caps().timer_query);
  for (bool query : {true, false}) {
    gl::GpuTimer t(query && ctx_->caps().timer_query);
    t.Begin();
    auto tex = gl::Texture::Create2D(GL_RGBA8, 64, 64);
    auto fb = gl::Framebuffer::Create();
    fb.AttachColor(tex);
    glClearColor(0.f, 1.f, 0.f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    const double ms = t.EndMs();
    EXPECT_TRUE(std::isfinite(ms));
    EXPECT_GE(ms, 0.0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  gl::Check("timer");
}

}  // namespace
}  // namespace articover::gpu
