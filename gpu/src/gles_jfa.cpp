// GLES jump flood distance transforms (see gles_jfa.h).
#include "gles_jfa.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "gl/gl.h"

namespace articover::gpu {
namespace {

int CeilLog2(int64_t v) {
  int k = 0;
  while ((int64_t{1} << k) < v) ++k;
  return k;
}

}  // namespace

struct GlesJfa::Impl {
  GlContext* ctx = nullptr;
  // The jump pass (jfa_step.frag) and its fusions with Alg. 1's init and final steps:
  // [from occupancy][final].
  gl::Program step[2][2];
  gl::VertexArray empty_vao;
  int width = 0, height = 0;
  gl::Texture occupancy;  // R8
  gl::Texture seeds[2];   // R32I ping-pong
  gl::Texture result;     // RG32I: distance (float bits), nearest cell index
  gl::Framebuffer fbo_seeds[2], fbo_result;
  std::vector<int32_t> readback, scratch;  // reused between calls

  void Allocate(int w, int h) {
    if (w == width && h == height) return;
    occupancy = gl::Texture::Create2D(GL_R8, w, h);
    for (int i = 0; i < 2; ++i) {
      seeds[i] = gl::Texture::Create2D(GL_R32I, w, h);
      fbo_seeds[i] = gl::Framebuffer::Create();
      fbo_seeds[i].AttachColor(seeds[i], 0);
      fbo_seeds[i].CheckComplete("gpu/costmap/jfa seeds");
    }
    result = gl::Texture::Create2D(GL_RG32I, w, h);
    fbo_result = gl::Framebuffer::Create();
    fbo_result.AttachColor(result, 0);
    fbo_result.CheckComplete("gpu/costmap/jfa result");
    width = w;
    height = h;
    gl::Check("gpu/costmap/jfa allocate");
  }
};

GlesJfa::GlesJfa(GlContext* ctx, const JfaOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options) {
  if (ctx == nullptr) throw EnvironmentError("gles-jfa needs a GLES context (none given)");
  ARTICOVER_CHECK(options.refine_passes >= 0 && options.refine_passes <= 2);
  impl_->ctx = ctx;
  ctx->MakeCurrent();
  for (int first = 0; first < 2; ++first) {
    for (int last = 0; last < 2; ++last) {
      gl::ProgramOptions po;
      if (first) po.defines += "#define JFA_FROM_OCCUPANCY 1\n";
      if (last) po.defines += "#define JFA_FINAL 1\n";
      impl_->step[first][last] = gl::Program::Build({"fullscreen.vert", "jfa_step.frag"}, po);
    }
  }
  impl_->empty_vao = gl::VertexArray::Create();
  gl::Check("gpu/costmap/jfa build");
}

GlesJfa::~GlesJfa() = default;

std::string GlesJfa::name() const {
  std::string n = options_.max_distance_m > 0.0 ? "gles-jfa-bounded" : "gles-jfa";
  if (options_.refine_passes > 0) {
    n += '+';  // not "+" + to_string(): GCC 12 reports a false -Wrestrict there
    n += std::to_string(options_.refine_passes);
  }
  return n;
}

int GlesJfa::JumpPasses(const GridGeometry& g) const {
  const int full = CeilLog2(std::max(g.width, g.height));
  if (options_.max_distance_m <= 0.0) return full;
  // r cells cover max_distance_m plus one cell of margin; steps 2^k..1 with 2^k >= r reach
  // every seed within Euclidean distance r (offsets up to 2^(k+1) - 1 per axis).
  const double r_cells = std::ceil(options_.max_distance_m / g.resolution_m) + 1.0;
  const int bounded = CeilLog2(static_cast<int64_t>(r_cells)) + 1;
  return std::min(full, bounded);
}

DistanceField GlesJfa::Compute(const OccupancyGrid& occupancy) {
  const GridGeometry& g = occupancy.geometry;
  const int w = g.width, h = g.height;
  if (w <= 0 || h <= 0) throw InputError("", "grid", "empty grid (0 cells)");
  impl_->ctx->MakeCurrent();
  const Capabilities& caps = impl_->ctx->caps();
  const int limit = std::min(caps.max_texture_size > 0 ? caps.max_texture_size : 32767, 32767);
  if (w > limit || h > limit) {
    throw InputError("", "grid",
                     std::to_string(w) + " x " + std::to_string(h) +
                         " cells exceed GL_MAX_TEXTURE_SIZE " +
                         std::to_string(caps.max_texture_size) + " of " + caps.renderer +
                         " (use a coarser resolution)");
  }
  ARTICOVER_CHECK(static_cast<int64_t>(occupancy.data.size()) == g.size());
  timings_ = {};
  Impl& m = *impl_;
  gl::GpuTimer timer;

  // State for full-screen passes.
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DITHER);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glBindVertexArray(m.empty_vao.id());

  if (timing_) timer.Begin();
  m.Allocate(w, h);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, m.occupancy.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, occupancy.data.data());
  gl::Check("gpu/costmap/jfa upload");
  if (timing_) timings_.upload_ms = timer.EndMs();

  if (timing_) timer.Begin();
  glViewport(0, 0, w, h);
  // Jump steps (+ refinement); the first pass reads the occupancy (init fused in), the last one
  // writes distance and nearest cell (final fused in).
  std::vector<int> steps;
  const int k = JumpPasses(g);
  for (int i = k - 1; i >= 0; --i) steps.push_back(1 << i);
  if (options_.refine_passes == 2) steps.push_back(2);
  if (options_.refine_passes >= 1) steps.push_back(1);
  if (steps.empty()) steps.push_back(1);  // a 1 x 1 grid: one pass that is init and final
  int keep_d2 = -1;
  if (options_.max_distance_m > 0.0) {
    const double keep_cells = options_.max_distance_m / g.resolution_m + 1.0;
    keep_d2 = static_cast<int>(std::min(2.0e9, std::floor(keep_cells * keep_cells + 1e-6)));
  }
  int cur = 0;  // seeds[cur] holds the previous pass's seeds
  for (size_t i = 0; i < steps.size(); ++i) {
    const bool first = i == 0, last = i + 1 == steps.size();
    const gl::Program& p = m.step[first][last];
    p.Use();
    p.Set("u_step", steps[i]);
    if (first) {
      p.Set("u_occupancy", 0);
      glBindTexture(GL_TEXTURE_2D, m.occupancy.id());
    } else {
      p.Set("u_seeds", 0);
      glBindTexture(GL_TEXTURE_2D, m.seeds[cur].id());
    }
    if (last) {
      p.Set("u_resolution_m", static_cast<float>(g.resolution_m));
      p.Set("u_keep_d2", keep_d2);
      glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_result.id());
    } else {
      glBindFramebuffer(GL_FRAMEBUFFER, m.fbo_seeds[1 - cur].id());
    }
    glDrawArrays(GL_TRIANGLES, 0, 3);
    cur = 1 - cur;
  }
  gl::Check("gpu/costmap/jfa passes");
  if (timing_) timings_.flood_ms = timer.EndMs();

  // readback: one glReadPixels of the RG32I result
  if (timing_) timer.Begin();
  DistanceField field;
  field.distance_m = Grid<float>(g);
  field.nearest = Grid<int32_t>(g);
  field.passes = static_cast<int>(steps.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_result.id());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::ReadIntegerPixels(w, h, 2, GL_INT, &m.readback, &m.scratch);
  const size_t n = static_cast<size_t>(w) * h;
  for (size_t i = 0; i < n; ++i) {
    std::memcpy(&field.distance_m.data[i], &m.readback[2 * i], sizeof(float));
    field.nearest.data[i] = m.readback[2 * i + 1];
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  gl::Check("gpu/costmap/jfa readback");
  if (timing_) timings_.readback_ms = timer.EndMs();
  return field;
}

std::unique_ptr<DistanceTransform> MakeGlesJfa(GlContext* ctx, double /*max_distance_m*/,
                                               int refine_passes) {
  return std::make_unique<GlesJfa>(ctx, JfaOptions{0.0, refine_passes});
}

std::unique_ptr<DistanceTransform> MakeGlesJfaBounded(GlContext* ctx, double max_distance_m,
                                                      int refine_passes) {
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    throw InputError("", "backend",
                     "gles-jfa-bounded needs a positive max distance (the inflation radius), got " +
                         std::to_string(max_distance_m));
  }
  return std::make_unique<GlesJfa>(ctx, JfaOptions{max_distance_m, refine_passes});
}

}  // namespace articover::gpu
