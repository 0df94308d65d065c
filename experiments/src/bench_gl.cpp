// GL timer queries and calibration passes of `articover bench` (bench_internal.h). Raw GLES 3.2
// calls on the caller's current context: articover_gpu's GL utilities are internal to it.
#include <EGL/egl.h>
#include <GLES3/gl32.h>
// clang-format off
#include <GLES2/gl2ext.h>
// clang-format on

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "bench_internal.h"

namespace articover::experiments::bench {
namespace {

struct TimerFns {
  PFNGLGETQUERYOBJECTUI64VEXTPROC get_u64 = nullptr;
};
const TimerFns& Fns() {
  static const TimerFns f = [] {
    TimerFns t;
    t.get_u64 = reinterpret_cast<PFNGLGETQUERYOBJECTUI64VEXTPROC>(
        eglGetProcAddress("glGetQueryObjectui64vEXT"));
    return t;
  }();
  return f;
}

GLuint Compile(GLenum type, const std::string& src, std::string* err) {
  GLuint s = glCreateShader(type);
  const char* p = src.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof(log), nullptr, log);
    *err = log;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

GLuint Program(int taps, std::string* err) {
  const std::string vs =
      "#version 320 es\n"
      "void main() {\n"
      "  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
      "  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n"
      "}\n";
  // taps = 0: a constant (every pixel touched once); 1: the centre; 9: the 3x3 neighbourhood
  // (a JFA or Bellman-Ford pass's fetches).
  const std::string fs =
      "#version 320 es\nprecision highp float;\nprecision highp int;\n"
      "#define TAPS " +
      std::to_string(taps) +
      "\n"
      "uniform highp isampler2D src;\n"
      "layout(location = 0) out int o;\n"
      "void main() {\n"
      "  ivec2 p = ivec2(gl_FragCoord.xy);\n"
      "  ivec2 hi = textureSize(src, 0) - 1;\n"
      "  int a = 1;\n"
      "  for (int k = 0; k < TAPS; ++k) {\n"
      "    ivec2 d = TAPS == 1 ? ivec2(0) : ivec2(k % 3 - 1, k / 3 - 1);\n"
      "    a += texelFetch(src, clamp(p + d, ivec2(0), hi), 0).x;\n"
      "  }\n"
      "  o = a;\n"
      "}\n";
  GLuint v = Compile(GL_VERTEX_SHADER, vs, err);
  if (!v) return 0;
  GLuint f = Compile(GL_FRAGMENT_SHADER, fs, err);
  if (!f) {
    glDeleteShader(v);
    return 0;
  }
  GLuint prog = glCreateProgram();
  glAttachShader(prog, v);
  glAttachShader(prog, f);
  glLinkProgram(prog);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetProgramInfoLog(prog, sizeof(log), nullptr, log);
    *err = log;
    glDeleteProgram(prog);
    return 0;
  }
  return prog;
}

GLuint IntTexture(int n) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32I, n, n);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

}  // namespace

GlTimeQuery::GlTimeQuery(bool available) {
  if (available && Fns().get_u64) glGenQueries(1, &query_);
}

GlTimeQuery::~GlTimeQuery() {
  if (query_) glDeleteQueries(1, &query_);
}

void GlTimeQuery::Begin() {
  if (!query_) return;
  GLint disjoint = 0;
  glGetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);  // reading resets the flag
  glBeginQuery(GL_TIME_ELAPSED_EXT, query_);
  active_ = true;
}

void GlTimeQuery::End() {
  if (!query_ || !active_) return;
  glEndQuery(GL_TIME_ELAPSED_EXT);
}

std::optional<double> GlTimeQuery::ResultMs() {
  if (!query_ || !active_) return std::nullopt;
  active_ = false;
  GLuint64 ns = 0;
  Fns().get_u64(query_, GL_QUERY_RESULT, &ns);
  GLint disjoint = 0;
  glGetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);
  if (disjoint) return std::nullopt;
  return double(ns) * 1e-6;
}

double Calibration::PassesMs(double passes, double pixels, int taps) const {
  return passes * sync_ms + WorkMs(passes * pixels, taps);
}

double Calibration::WorkMs(double pixels, int taps) const {
  // Linear in the fetches between the two measured kernels (1 and 9 taps).
  const double ns = taps <= 0 ? ns_per_frag_0
                              : ns_per_frag_1 + (ns_per_frag_9 - ns_per_frag_1) * (taps - 1) / 8.0;
  return pixels * std::max(0.0, ns) * 1e-6;
}

Calibration Calibrate(int size, int reps) {
  Calibration c;
  c.size = size;
  c.reps = reps;
  std::string err;
  GLuint p0 = Program(0, &err), p1 = p0 ? Program(1, &err) : 0, p9 = p1 ? Program(9, &err) : 0;
  if (!p0 || !p1 || !p9) {
    c.note = "calibration shader failed: " + err;
    if (p0) glDeleteProgram(p0);
    if (p1) glDeleteProgram(p1);
    return c;
  }
  GLuint src = IntTexture(size), dst = IntTexture(size);
  {
    std::vector<int32_t> zeros(size_t(size) * size, 1);
    glBindTexture(GL_TEXTURE_2D, src);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, size, size, GL_RED_INTEGER, GL_INT, zeros.data());
  }
  GLuint fbo = 0, vao = 0;
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, dst, 0);
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    c.note = "calibration framebuffer incomplete";
  } else {
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, src);
    // The fastest of `reps` synchronised passes: a floor is the best case, and the minimum is
    // the statistic least disturbed by other processes on a shared machine.
    auto time = [&](GLuint prog, int w) {
      glUseProgram(prog);
      glUniform1i(glGetUniformLocation(prog, "src"), 0);
      glViewport(0, 0, w, w);
      std::vector<double> ms;
      for (int i = 0; i < reps + 1; ++i) {
        glFinish();
        const auto t0 = std::chrono::steady_clock::now();
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glFinish();
        const double d =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        if (i > 0) ms.push_back(d);  // the first pass compiles / allocates
      }
      return *std::min_element(ms.begin(), ms.end());
    };
    c.sync_ms = time(p1, 1);
    c.pass0_ms = time(p0, size);
    c.pass1_ms = time(p1, size);
    c.pass9_ms = time(p9, size);
    const double px = double(size) * size;
    c.ns_per_frag_0 = std::max(0.0, c.pass0_ms - c.sync_ms) / px * 1e6;
    c.ns_per_frag_1 = std::max(0.0, c.pass1_ms - c.sync_ms) / px * 1e6;
    c.ns_per_frag_9 = std::max(0.0, c.pass9_ms - c.sync_ms) / px * 1e6;
    c.ok = glGetError() == GL_NO_ERROR;
    if (!c.ok) c.note = "GL error during calibration";
  }
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glUseProgram(0);
  glDeleteVertexArrays(1, &vao);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &src);
  glDeleteTextures(1, &dst);
  glDeleteProgram(p0);
  glDeleteProgram(p1);
  glDeleteProgram(p9);
  return c;
}

}  // namespace articover::experiments::bench
