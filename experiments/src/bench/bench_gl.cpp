// GL timer queries and calibration passes of `articover bench` (bench_internal.h). Raw GLES 3.2
// calls on the caller's current context: articover_gpu's GL utilities are internal to it.
#include <EGL/egl.h>
#include <GLES3/gl32.h>
// clang-format off
#include <GLES2/gl2ext.h>
// clang-format on

#include <algorithm>
#include <chrono>
#include <memory>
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

// The full-screen triangle of the fragment passes.
const char* kFullScreenVs =
    "#version 320 es\n"
    "void main() {\n"
    "  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));\n"
    "  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);\n"
    "}\n";
// The triangle pass: a lattice of (kLatticeW + 1) x (kLatticeH + 1) vertices 0.002 px apart
// inside pixel (0, 0), drawn as 2 kLatticeW kLatticeH indexed triangles (vertices shared as in
// a mesh): each is shaded, clipped, set up and binned into one tile; none covers a pixel centre.
constexpr int kLatticeW = 256, kLatticeH = 128;
const char* kTinyTrianglesVs =
    "#version 320 es\n"
    "uniform int n_side;\n"
    "void main() {\n"
    "  int i = gl_VertexID % 257, j = gl_VertexID / 257;\n"
    "  vec2 p = vec2(0.05) + 0.002 * vec2(float(i), float(j));\n"
    "  gl_Position = vec4(p / float(n_side) * 2.0 - 1.0, 0.0, 1.0);\n"
    "}\n";

// Compiles and links a vertex and a fragment shader; 0 with the log in *err on failure.
GLuint Link(const std::string& vs, const std::string& fs, std::string* err) {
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

GLuint Program(int taps, std::string* err, const char* vs = kFullScreenVs) {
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
  return Link(vs, fs, err);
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

double Calibration::TrianglesMs(double triangles) const {
  return triangles * ns_per_triangle * 1e-6;
}

double Calibration::WorkMs(double pixels, int taps) const {
  // Linear in the fetches between the two measured kernels (1 and 9 taps).
  const double ns = taps <= 0 ? ns_per_frag_0
                              : ns_per_frag_1 + (ns_per_frag_9 - ns_per_frag_1) * (taps - 1) / 8.0;
  return pixels * std::max(0.0, ns) * 1e-6;
}

struct Calibrator::Gl {
  GLuint p0 = 0, p1 = 0, p9 = 0, pt = 0;  // 0, 1, 9 taps; the tiny-triangle lattice
  GLuint src = 0, dst = 0, fbo = 0, vao = 0, ibo = 0;
  int lattice_indices = 0;
};

Calibrator::Calibrator(int size) : size_(size), gl_(std::make_unique<Gl>()) {
  Gl& g = *gl_;
  std::string err;
  g.p0 = Program(0, &err);
  g.p1 = g.p0 ? Program(1, &err) : 0;
  g.p9 = g.p1 ? Program(9, &err) : 0;
  g.pt = g.p9 ? Program(0, &err, kTinyTrianglesVs) : 0;
  if (!g.p0 || !g.p1 || !g.p9 || !g.pt) {
    note_ = "calibration shader failed: " + err;
    return;
  }
  g.src = IntTexture(size);
  g.dst = IntTexture(size);
  {
    std::vector<int32_t> ones(size_t(size) * size, 1);
    glBindTexture(GL_TEXTURE_2D, g.src);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, size, size, GL_RED_INTEGER, GL_INT, ones.data());
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  glGenFramebuffers(1, &g.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, g.dst, 0);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete) {
    note_ = "calibration framebuffer incomplete";
    return;
  }
  std::vector<uint32_t> lattice;
  for (int j = 0; j < kLatticeH; ++j) {
    for (int i = 0; i < kLatticeW; ++i) {
      const uint32_t v = uint32_t(j * (kLatticeW + 1) + i), r = uint32_t(kLatticeW + 1);
      for (uint32_t k : {v, v + 1, v + r + 1, v, v + r + 1, v + r}) lattice.push_back(k);
    }
  }
  g.lattice_indices = int(lattice.size());
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);  // VAO state
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(lattice.size() * sizeof(uint32_t)),
               lattice.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  if (glGetError() != GL_NO_ERROR) {
    note_ = "GL error while setting up the calibration";
    return;
  }
  ok_ = true;
}

Calibrator::~Calibrator() {
  const Gl& g = *gl_;
  if (g.ibo) glDeleteBuffers(1, &g.ibo);
  if (g.vao) glDeleteVertexArrays(1, &g.vao);
  if (g.fbo) glDeleteFramebuffers(1, &g.fbo);
  if (g.src) glDeleteTextures(1, &g.src);
  if (g.dst) glDeleteTextures(1, &g.dst);
  for (GLuint p : {g.p0, g.p1, g.p9, g.pt})
    if (p) glDeleteProgram(p);
}

Calibration Calibrator::Measure(int reps) {
  Calibration c;
  c.size = size_;
  c.reps = reps;
  if (!ok_) {
    c.note = note_;
    return c;
  }
  const Gl& g = *gl_;
  const int size = size_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glBindVertexArray(g.vao);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.src);
  // The fastest of `reps` synchronised passes: a floor is the best case, and the minimum is
  // the statistic least disturbed by other processes on a shared machine.
  auto time = [&](GLuint prog, int w, int indices = 0) {
    glUseProgram(prog);
    glUniform1i(glGetUniformLocation(prog, "src"), 0);
    glUniform1i(glGetUniformLocation(prog, "n_side"), w);
    glViewport(0, 0, w, w);
    std::vector<double> ms;
    for (int i = 0; i < reps + 1; ++i) {
      glFinish();
      const auto t0 = std::chrono::steady_clock::now();
      if (indices > 0) {
        glDrawElements(GL_TRIANGLES, indices, GL_UNSIGNED_INT, nullptr);
      } else {
        glDrawArrays(GL_TRIANGLES, 0, 3);
      }
      glFinish();
      const double d =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i > 0) ms.push_back(d);  // the first pass compiles / allocates
    }
    return *std::min_element(ms.begin(), ms.end());
  };
  c.sync_ms = time(g.p1, 1);
  c.pass0_ms = time(g.p0, size);
  c.pass1_ms = time(g.p1, size);
  c.pass9_ms = time(g.p9, size);
  c.triangles = g.lattice_indices / 3;
  c.triangles_ms = time(g.pt, size, g.lattice_indices);
  // Draw calls: kDraws draws of 2 of those triangles, a uniform changed before each (as a
  // per-object u_model is), one glFinish for all.
  {
    constexpr int kDraws = 2000;
    glUseProgram(g.pt);
    const GLint loc = glGetUniformLocation(g.pt, "n_side");
    std::vector<double> ms;
    for (int i = 0; i < reps + 1; ++i) {
      glFinish();
      const auto t0 = std::chrono::steady_clock::now();
      for (int d = 0; d < kDraws; ++d) {
        glUniform1i(loc, size + (d & 1));
        glDrawElements(GL_TRIANGLES, 6, GL_UNSIGNED_INT, nullptr);
      }
      glFinish();
      const double t =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i > 0) ms.push_back(t);
    }
    c.us_per_draw =
        std::max(0.0, *std::min_element(ms.begin(), ms.end()) - c.sync_ms) / kDraws * 1e3;
  }
  c.ns_per_triangle = std::max(0.0, c.triangles_ms - c.sync_ms) / c.triangles * 1e6;
  const double px = double(size) * size;
  c.ns_per_frag_0 = std::max(0.0, c.pass0_ms - c.sync_ms) / px * 1e6;
  c.ns_per_frag_1 = std::max(0.0, c.pass1_ms - c.sync_ms) / px * 1e6;
  c.ns_per_frag_9 = std::max(0.0, c.pass9_ms - c.sync_ms) / px * 1e6;
  c.ok = glGetError() == GL_NO_ERROR;
  if (!c.ok) c.note = "GL error during calibration";
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
  return c;
}

struct RasterBound::Gl {
  GLuint prog = 0, vao = 0, vbo = 0, depth = 0, fbo = 0;
};

RasterBound::RasterBound(int width, int height, const std::vector<std::vector<float>>& views)
    : width_(width), height_(height), gl_(std::make_unique<Gl>()) {
  Gl& g = *gl_;
  std::string err;
  g.prog = Link(
      "#version 320 es\n"
      "layout(location = 0) in vec4 a_clip;\n"
      "void main() { gl_Position = a_clip; }\n",
      "#version 320 es\nvoid main() {}\n", &err);
  if (!g.prog) {
    note_ = "rasterisation-bound shader failed: " + err;
    return;
  }
  std::vector<float> all;
  for (const std::vector<float>& view : views) {
    first_.push_back(int(all.size() / 4));
    count_.push_back(int(view.size() / 4));
    all.insert(all.end(), view.begin(), view.end());
  }
  if (all.empty()) all.assign(4, 0.0f);  // a buffer of size 0 cannot be bound
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(all.size() * sizeof(float)), all.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glGenRenderbuffers(1, &g.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, g.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glGenFramebuffers(1, &g.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.depth);
  const GLenum none = GL_NONE;
  glDrawBuffers(1, &none);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (!complete) {
    note_ = "rasterisation-bound framebuffer incomplete";
    return;
  }
  if (glGetError() != GL_NO_ERROR) {
    note_ = "GL error while setting up the rasterisation bound";
    return;
  }
  ok_ = true;
}

RasterBound::~RasterBound() {
  const Gl& g = *gl_;
  if (g.fbo) glDeleteFramebuffers(1, &g.fbo);
  if (g.depth) glDeleteRenderbuffers(1, &g.depth);
  if (g.vbo) glDeleteBuffers(1, &g.vbo);
  if (g.vao) glDeleteVertexArrays(1, &g.vao);
  if (g.prog) glDeleteProgram(g.prog);
}

RasterBound::Result RasterBound::Measure(int min_runs, int max_runs, double budget_ms) {
  Result r;
  if (!ok_) {
    r.note = note_;
    return r;
  }
  const Gl& g = *gl_;
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glViewport(0, 0, width_, height_);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glClearDepthf(1.0f);
  glUseProgram(g.prog);
  glBindVertexArray(g.vao);
  std::vector<double> ms;
  double spent_ms = 0.0;
  for (int i = 0; i < max_runs + 1; ++i) {
    if (i > min_runs && spent_ms > budget_ms) break;
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t k = 0; k < first_.size(); ++k) {
      glClear(GL_DEPTH_BUFFER_BIT);
      if (count_[k] > 0) glDrawArrays(GL_TRIANGLES, first_[k], count_[k]);
    }
    glFinish();
    const double d =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i > 0) {  // the first run allocates the scene's bins
      ms.push_back(d);
      spent_ms += d;
    }
  }
  r.ms = *std::min_element(ms.begin(), ms.end());
  r.runs = int(ms.size());
  r.ok = glGetError() == GL_NO_ERROR;
  if (!r.ok) r.note = "GL error while measuring the rasterisation bound";
  glBindVertexArray(0);
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return r;
}

Calibration Calibrate(int size, int reps) { return Calibrator(size).Measure(reps); }

Calibration CheapestPrices(const Calibration& a, const Calibration& b) {
  if (!a.ok) return b;
  if (!b.ok) return a;
  Calibration c = a;
  c.reps = a.reps + b.reps;
  c.sync_ms = std::min(a.sync_ms, b.sync_ms);
  c.pass0_ms = std::min(a.pass0_ms, b.pass0_ms);
  c.pass1_ms = std::min(a.pass1_ms, b.pass1_ms);
  c.pass9_ms = std::min(a.pass9_ms, b.pass9_ms);
  c.triangles_ms = std::min(a.triangles_ms, b.triangles_ms);
  c.ns_per_frag_0 = std::min(a.ns_per_frag_0, b.ns_per_frag_0);
  c.ns_per_frag_1 = std::min(a.ns_per_frag_1, b.ns_per_frag_1);
  c.ns_per_frag_9 = std::min(a.ns_per_frag_9, b.ns_per_frag_9);
  c.ns_per_triangle = std::min(a.ns_per_triangle, b.ns_per_triangle);
  c.us_per_draw = std::min(a.us_per_draw, b.us_per_draw);
  return c;
}

}  // namespace articover::experiments::bench
