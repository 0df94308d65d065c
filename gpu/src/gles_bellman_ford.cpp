// GLES Bellman-Ford solvers (Alg. 2, Alg. 3, compute tiles). See gles_bellman_ford.h.
#include "gles_bellman_ford.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "cpu/cpu_backends.h"
#include "gl/gl.h"

namespace articover::gpu {
namespace {

const char* VariantName(GlesBfVariant v) {
  switch (v) {
    case GlesBfVariant::kFlags:
      return "gles-bf-flags";
    case GlesBfVariant::kXfb:
      return "gles-bf-xfb";
    case GlesBfVariant::kTiles:
      return "gles-bf-tiles";
  }
  return "?";
}

// Upper bound on passes: Bellman-Ford reaches its fixpoint within (cells + 1) passes; more means
// the driver misbehaves.
int64_t PassLimit(const GridGeometry& g, int delay) { return g.size() + 2 + delay; }

int32_t FlagsEncodeChanged(int32_t dist) { return ~dist; }
int32_t FlagsDecode(int32_t v) { return v < 0 ? ~v : v; }

// Reads an R32I texture through a framebuffer (gl::ReadIntegerPixels).
std::vector<int32_t> ReadR32I(GLuint texture, int width, int height) {
  gl::Framebuffer fbo = gl::Framebuffer::Create();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, texture, 0);
  fbo.CheckComplete("gles-bf readback");
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  std::vector<int32_t> out, scratch;
  gl::ReadIntegerPixels(width, height, 1, GL_INT, &out, &scratch);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Check("gles-bf readback");
  return out;
}

void UploadR32I(GLuint texture, int width, int height, const int32_t* data) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RED_INTEGER, GL_INT, data);
}

// A GPU counter copied every pass into a ring of small buffers and read back `delay` passes
// later (paper Sec. IV-A): the CPU waits on a fence that is long signalled by then, so the GPU
// never drains. delay 0 reads synchronously.
class DelayedCounter {
 public:
  explicit DelayedCounter(int delay) : delay_(std::max(0, delay)) {
    const int slots = delay_ + 1;
    for (int i = 0; i < slots; ++i) {
      ring_.push_back(gl::Buffer::Create(GL_COPY_WRITE_BUFFER, 4, nullptr, GL_STREAM_READ));
    }
    fences_.assign(slots, nullptr);
    const uint32_t zero = 0;
    zero_ = gl::Buffer::Create(GL_COPY_READ_BUFFER, 4, &zero, GL_STATIC_DRAW);
  }
  ~DelayedCounter() {
    for (GLsync& f : fences_) {
      if (f) glDeleteSync(f);
    }
  }
  DelayedCounter(const DelayedCounter&) = delete;
  DelayedCounter& operator=(const DelayedCounter&) = delete;
  int delay() const { return delay_; }

  /// counter := 0 (before a pass).
  void Reset(GLuint counter) {
    glBindBuffer(GL_COPY_READ_BUFFER, zero_.id());
    glBindBuffer(GL_COPY_WRITE_BUFFER, counter);
    glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0, 4);
  }
  /// After pass `pass`: copy the counter into its ring slot and fence it.
  void Capture(GLuint counter, int pass) {
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_ATOMIC_COUNTER_BARRIER_BIT |
                    GL_SHADER_STORAGE_BARRIER_BIT);
    const int slot = pass % static_cast<int>(ring_.size());
    glBindBuffer(GL_COPY_READ_BUFFER, counter);
    glBindBuffer(GL_COPY_WRITE_BUFFER, ring_[slot].id());
    glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0, 4);
    if (fences_[slot]) glDeleteSync(fences_[slot]);
    fences_[slot] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    glFlush();  // make sure the fence is submitted, so waiting on it later terminates
  }
  /// The value captured after `pass` (which must be the newest or one of the `delay` before).
  uint32_t Read(int pass) {
    const int slot = pass % static_cast<int>(ring_.size());
    ARTICOVER_CHECK(fences_[slot] != nullptr);
    for (;;) {
      const GLenum r = glClientWaitSync(fences_[slot], GL_SYNC_FLUSH_COMMANDS_BIT, 1000000000ull);
      if (r == GL_ALREADY_SIGNALED || r == GL_CONDITION_SATISFIED) break;
      if (r == GL_WAIT_FAILED) throw EnvironmentError("gles-bf: glClientWaitSync failed");
    }
    glDeleteSync(fences_[slot]);
    fences_[slot] = nullptr;
    glBindBuffer(GL_COPY_READ_BUFFER, ring_[slot].id());
    const void* p = glMapBufferRange(GL_COPY_READ_BUFFER, 0, 4, GL_MAP_READ_BIT);
    if (!p) throw EnvironmentError("gles-bf: glMapBufferRange of the counter ring failed");
    uint32_t v = 0;
    std::memcpy(&v, p, 4);
    glUnmapBuffer(GL_COPY_READ_BUFFER);
    return v;
  }

 private:
  int delay_;
  std::vector<gl::Buffer> ring_;
  std::vector<GLsync> fences_;
  gl::Buffer zero_;
};

GLuint64 QueryResult(const gl::Query& q) {
  GLuint v = 0;
  glGetQueryObjectuiv(q.id(), GL_QUERY_RESULT, &v);
  return v;
}

}  // namespace

struct GlesBellmanFord::Impl {
  GlContext* ctx = nullptr;
  GlesBfVariant variant;
  GlesBfOptions options;
  int max_texture_size = 0;

  // Programs.
  gl::Program flags_program;    // bf_fullscreen.vert + bf_flags.frag
  gl::Program xfb_program;      // bf_xfb.vert + bf_xfb.geom + bf_xfb.frag
  gl::Program collect_program;  // the same with BF_ALL_CELLS / BF_COLLECT
  gl::Program tiles_program;    // bf_tiles.comp
  int tile = 16;
  bool counter_ssbo = false;  // flags: SSBO counter instead of a fragment atomic counter

  // Resources, sized for `allocated` (re-created when the grid size changes).
  GridGeometry allocated;
  gl::Texture cost;
  std::array<gl::Texture, 2> dist;  // flags, tiles: ping-pong; xfb: dist[0] only
  gl::Texture stamp;                // xfb
  std::array<gl::Framebuffer, 2> fbo;
  gl::Buffer counter;                  // flags: atomic counter, tiles: SSBO counter
  gl::Buffer tile_stamps;              // tiles
  std::array<gl::Buffer, 2> frontier;  // xfb ping-pong frontier lists
  std::array<int64_t, 2> frontier_capacity{0, 0};
  std::array<gl::VertexArray, 2> frontier_vao;
  gl::VertexArray empty_vao;
  gl::TransformFeedback tfo;
  gl::Framebuffer no_attachment_fbo;  // xfb draws need a complete framebuffer (rasterizer off)
  gl::Query generated_query, written_query;

  void Allocate(const GridGeometry& g);
  void EnsureFrontierCapacity(int which, int64_t cells);
  std::vector<int32_t> SolveFlags(const EdgeWeights& w, int source, GlesBfStats& stats);
  std::vector<int32_t> SolveXfb(const EdgeWeights& w, int source, GlesBfStats& stats);
  std::vector<int32_t> SolveTiles(const EdgeWeights& w, int source, GlesBfStats& stats);
  int XfbPass(const gl::Program& program, int which_in, GLsizei vertices, int which_out,
              int pass_id, GLuint64* generated);
};

GlesBellmanFord::GlesBellmanFord(GlContext* ctx, GlesBfVariant variant,
                                 const GlesBfOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const std::string name = VariantName(variant);
  if (!ctx) throw EnvironmentError(name + " needs a GLES 3.2 context (none given)");
  ctx->MakeCurrent();
  const Capabilities& caps = ctx->caps();
  Impl& m = *impl_;
  m.ctx = ctx;
  m.variant = variant;
  m.options = options;
  m.max_texture_size = caps.max_texture_size;
  m.empty_vao = gl::VertexArray::Create();
  switch (variant) {
    case GlesBfVariant::kFlags: {
      // The changed-cell counter: a fragment atomic counter (the paper's choice), else an SSBO
      // atomicAdd; either lives in `counter` and goes through the same readback ring.
      GLint fragment_ssbos = 0;
      glGetIntegerv(GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS, &fragment_ssbos);
      m.counter_ssbo = !caps.atomic_counters || options.flags_ssbo_counter;
      if (m.counter_ssbo && fragment_ssbos < 1) {
        throw EnvironmentError(name + " needs atomic counters or storage buffers in fragment " +
                               "shaders; " + caps.renderer + " offers neither");
      }
      m.flags_program = gl::Program::Build({"bf_fullscreen.vert", "bf_flags.frag"},
                                           m.counter_ssbo ? "#define BF_COUNTER_SSBO 1\n" : "");
      break;
    }
    case GlesBfVariant::kXfb:
      if (!caps.transform_feedback || !caps.geometry_shader || !caps.geometry_image_access ||
          caps.max_geometry_image_uniforms < 2) {
        throw EnvironmentError(
            name +
            " (Alg. 2) needs transform feedback, geometry shaders and 2 image uniforms "
            "in geometry shaders; " +
            caps.renderer + " has xfb=" + std::to_string(caps.transform_feedback) +
            " geometry=" + std::to_string(caps.geometry_shader) +
            " geometry_images=" + std::to_string(caps.max_geometry_image_uniforms) +
            " (geometry_image_access=" + std::to_string(caps.geometry_image_access) +
            "); use gles-bf-flags (Alg. 3) instead");
      }
      {
        gl::ProgramOptions po;
        po.xfb_varyings = {"g_cell"};
        m.xfb_program = gl::Program::Build({"bf_xfb.vert", "bf_xfb.geom", "bf_xfb.frag"}, po);
        po.defines = "#define BF_ALL_CELLS 1\n#define BF_COLLECT 1\n";
        m.collect_program = gl::Program::Build({"bf_xfb.vert", "bf_xfb.geom", "bf_xfb.frag"}, po);
      }
      m.tfo = gl::TransformFeedback::Create();
      m.no_attachment_fbo = gl::Framebuffer::Create();
      glBindFramebuffer(GL_FRAMEBUFFER, m.no_attachment_fbo.id());
      glFramebufferParameteri(GL_FRAMEBUFFER, GL_FRAMEBUFFER_DEFAULT_WIDTH, 1);
      glFramebufferParameteri(GL_FRAMEBUFFER, GL_FRAMEBUFFER_DEFAULT_HEIGHT, 1);
      m.no_attachment_fbo.CheckComplete("gles-bf-xfb framebuffer");
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      m.generated_query = gl::Query::Create();
      m.written_query = gl::Query::Create();
      break;
    case GlesBfVariant::kTiles: {
      if (!caps.compute) {
        throw EnvironmentError(name + " needs GLES 3.1 compute shaders, which " + caps.renderer +
                               " does not offer (or ARTICOVER_GL_DISABLE=compute)");
      }
      m.tile = std::clamp(options.tile, 4, 32);
      GLint max_invocations = 0, max_size_y = 0;
      glGetIntegerv(GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS, &max_invocations);
      glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_SIZE, 1, &max_size_y);
      int threads_y = m.tile;
      while (threads_y > 1 && (m.tile * threads_y > max_invocations || threads_y > max_size_y ||
                               (m.tile * m.tile) % (m.tile * threads_y) != 0)) {
        threads_y /= 2;
      }
      m.tiles_program = gl::Program::Build(
          {"bf_tiles.comp"}, "#define BF_TILE " + std::to_string(m.tile) +
                                 "\n#define BF_THREADS_Y " + std::to_string(threads_y) + "\n");
      break;
    }
  }
  gl::Check("gles-bf init");
}

GlesBellmanFord::~GlesBellmanFord() {
  if (impl_ && impl_->ctx) impl_->ctx->MakeCurrent();
}

std::string GlesBellmanFord::name() const { return VariantName(impl_->variant); }

void GlesBellmanFord::Impl::Allocate(const GridGeometry& g) {
  if (g.width == allocated.width && g.height == allocated.height && cost) return;
  cost = gl::Texture::Create2D(GL_R32I, g.width, g.height);
  const int n_dist = variant == GlesBfVariant::kXfb ? 1 : 2;
  for (int i = 0; i < 2; ++i) {
    dist[i] = i < n_dist ? gl::Texture::Create2D(GL_R32I, g.width, g.height) : gl::Texture();
    fbo[i] = gl::Framebuffer();
  }
  if (variant == GlesBfVariant::kFlags) {
    for (int i = 0; i < 2; ++i) {
      fbo[i] = gl::Framebuffer::Create();
      fbo[i].AttachColor(dist[i]);
      fbo[i].CheckComplete("gles-bf-flags target");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    counter = gl::Buffer::Create(counter_ssbo ? GL_SHADER_STORAGE_BUFFER : GL_ATOMIC_COUNTER_BUFFER,
                                 4, nullptr, GL_DYNAMIC_COPY);
  } else if (variant == GlesBfVariant::kXfb) {
    stamp = gl::Texture::Create2D(GL_R32I, g.width, g.height);
    if (!frontier[0]) {
      const int64_t cap = std::max(1, options.xfb_initial_capacity);
      for (int i = 0; i < 2; ++i) {
        frontier[i] = gl::Buffer::Create();
        frontier_vao[i] = gl::VertexArray::Create();
        glBindVertexArray(frontier_vao[i].id());
        glBindBuffer(GL_ARRAY_BUFFER, frontier[i].id());
        glEnableVertexAttribArray(0);
        glVertexAttribIPointer(0, 1, GL_INT, sizeof(int32_t), nullptr);
        glBindVertexArray(0);
        EnsureFrontierCapacity(i, cap);
      }
    }
  } else {
    counter = gl::Buffer::Create(GL_SHADER_STORAGE_BUFFER, 4, nullptr, GL_DYNAMIC_COPY);
    const int64_t tiles =
        static_cast<int64_t>((g.width + tile - 1) / tile) * ((g.height + tile - 1) / tile);
    tile_stamps = gl::Buffer::Create(GL_SHADER_STORAGE_BUFFER, tiles * 4, nullptr, GL_DYNAMIC_COPY);
  }
  allocated = g;
  gl::Check("gles-bf allocate");
}

void GlesBellmanFord::Impl::EnsureFrontierCapacity(int which, int64_t cells) {
  if (frontier_capacity[which] >= cells) return;
  glBindBuffer(GL_ARRAY_BUFFER, frontier[which].id());
  glBufferData(GL_ARRAY_BUFFER, cells * static_cast<GLsizeiptr>(sizeof(int32_t)), nullptr,
               GL_DYNAMIC_COPY);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  frontier_capacity[which] = cells;
  gl::Check("gles-bf-xfb frontier buffer");
}

PathField GlesBellmanFord::Solve(const EdgeWeights& weights, int source_cell) {
  cpu::ValidateSolveInput(weights, source_cell);
  const GridGeometry& g = weights.geometry;
  Impl& m = *impl_;
  if (g.width > m.max_texture_size || g.height > m.max_texture_size) {
    throw InputError("", "weights",
                     "grid " + std::to_string(g.width) + " x " + std::to_string(g.height) +
                         " exceeds GL_MAX_TEXTURE_SIZE " + std::to_string(m.max_texture_size) +
                         " of this device (" + name() + ")");
  }
  m.ctx->MakeCurrent();
  m.Allocate(g);
  UploadR32I(m.cost.id(), g.width, g.height, weights.cell_cost.data());

  // State other passes may have left behind.
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_RASTERIZER_DISCARD);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);

  stats_ = GlesBfStats{};
  std::vector<int32_t> raw;
  switch (m.variant) {
    case GlesBfVariant::kFlags:
      raw = m.SolveFlags(weights, source_cell, stats_);
      break;
    case GlesBfVariant::kXfb:
      raw = m.SolveXfb(weights, source_cell, stats_);
      break;
    case GlesBfVariant::kTiles:
      raw = m.SolveTiles(weights, source_cell, stats_);
      break;
  }
  glMemoryBarrier(GL_ALL_BARRIER_BITS);
  gl::Check("gles-bf solve");

  PathField field;
  field.source = source_cell;
  field.iterations = stats_.passes;
  field.global_passes = stats_.passes;
  field.dist = Grid<int32_t>(g, kUnreachable);
  for (size_t i = 0; i < raw.size(); ++i) {
    // Impassable cells are never written; all others hold a real path length or kUnreachable.
    field.dist.data[i] = weights.cell_cost[i] < 0 ? kUnreachable : FlagsDecode(raw[i]);
  }
  return field;
}

// ---- Alg. 3 ----------------------------------------------------------------------------------

std::vector<int32_t> GlesBellmanFord::Impl::SolveFlags(const EdgeWeights& w, int source,
                                                       GlesBfStats& stats) {
  const GridGeometry& g = w.geometry;
  {
    std::vector<int32_t> init(static_cast<size_t>(g.size()), kUnreachable);
    init[source] = FlagsEncodeChanged(0);
    UploadR32I(dist[0].id(), g.width, g.height, init.data());
  }
  DelayedCounter ring(options.readback_delay);
  const gl::Program& p = flags_program;
  p.Use();
  p.Set("u_prev", 0);
  p.Set("u_cost", 1);
  p.Set("u_size", Eigen::Vector2i(g.width, g.height));
  p.Set("u_straight", static_cast<int>(w.straight));
  p.Set("u_diagonal", static_cast<int>(w.diagonal));
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, cost.id());
  glBindBufferBase(counter_ssbo ? GL_SHADER_STORAGE_BUFFER : GL_ATOMIC_COUNTER_BUFFER, 0,
                   counter.id());
  glBindVertexArray(empty_vao.id());
  glViewport(0, 0, g.width, g.height);

  const int64_t limit = PassLimit(g, ring.delay());
  int pass = 0;  // 0-based index of the pass being issued
  for (;;) {
    if (pass >= limit) {
      throw EnvironmentError("gles-bf-flags: no fixpoint after " + std::to_string(pass) +
                             " passes (driver fault?)");
    }
    const int src = pass & 1;
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[src ^ 1].id());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, dist[src].id());
    ring.Reset(counter.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    ring.Capture(counter.id(), pass);
    gl::Check("gles-bf-flags pass");
    ++pass;
    const int readable = pass - 1 - ring.delay();  // the pass whose count is due now
    if (readable >= 0) {
      const uint32_t changed = ring.Read(readable);
      stats.work += changed;
      if (changed == 0) {
        stats.fixpoint_pass = readable + 1;
        break;
      }
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  stats.passes = pass;
  // After pass i (0-based) the result is in dist[(i + 1) & 1].
  return ReadR32I(dist[pass & 1].id(), g.width, g.height);
}

// ---- Alg. 2 ----------------------------------------------------------------------------------

int GlesBellmanFord::Impl::XfbPass(const gl::Program& program, int which_in, GLsizei vertices,
                                   int which_out, int pass_id, GLuint64* generated) {
  program.Use();
  program.Set("u_pass", pass_id);
  glBindVertexArray(which_in >= 0 ? frontier_vao[which_in].id() : empty_vao.id());
  glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, tfo.id());
  glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, frontier[which_out].id(), 0,
                    frontier_capacity[which_out] * static_cast<GLsizeiptr>(sizeof(int32_t)));
  glBeginQuery(GL_PRIMITIVES_GENERATED, generated_query.id());
  glBeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, written_query.id());
  glBeginTransformFeedback(GL_POINTS);
  glDrawArrays(GL_POINTS, 0, vertices);
  glEndTransformFeedback();
  glEndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
  glEndQuery(GL_PRIMITIVES_GENERATED);
  glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
  glBindTransformFeedback(GL_TRANSFORM_FEEDBACK, 0);
  // dist/stamp images are read by the next pass; the list is read as vertices.
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_VERTEX_ATTRIB_ARRAY_BARRIER_BIT);
  gl::Check("gles-bf-xfb pass");
  *generated = QueryResult(generated_query);
  const GLuint64 written = QueryResult(written_query);
  ARTICOVER_CHECK(written <= *generated);
  return static_cast<int>(written);
}

std::vector<int32_t> GlesBellmanFord::Impl::SolveXfb(const EdgeWeights& w, int source,
                                                     GlesBfStats& stats) {
  const GridGeometry& g = w.geometry;
  {
    std::vector<int32_t> init(static_cast<size_t>(g.size()), kUnreachable);
    init[source] = 0;
    UploadR32I(dist[0].id(), g.width, g.height, init.data());
    std::fill(init.begin(), init.end(), 0);
    UploadR32I(stamp.id(), g.width, g.height, init.data());
  }
  glBindBuffer(GL_ARRAY_BUFFER, frontier[0].id());
  const int32_t src = source;
  glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof(src), &src);
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  for (const gl::Program* p : {&xfb_program, &collect_program}) {
    p->Use();
    p->Set("u_cost", 0);
    p->Set("u_size", Eigen::Vector2i(g.width, g.height));
    p->Set("u_straight", static_cast<int>(w.straight));
    p->Set("u_diagonal", static_cast<int>(w.diagonal));
  }
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, cost.id());
  glBindImageTexture(0, dist[0].id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32I);
  glBindImageTexture(1, stamp.id(), 0, GL_FALSE, 0, GL_READ_WRITE, GL_R32I);
  glBindFramebuffer(GL_FRAMEBUFFER, no_attachment_fbo.id());
  glEnable(GL_RASTERIZER_DISCARD);

  const int64_t limit = PassLimit(g, 0);
  int in = 0;
  int64_t frontier_cells = 1;
  int pass = 0;
  while (frontier_cells > 0) {
    if (pass >= limit) {
      glDisable(GL_RASTERIZER_DISCARD);
      throw EnvironmentError("gles-bf-xfb: frontier not empty after " + std::to_string(pass) +
                             " passes (driver fault?)");
    }
    ++pass;
    stats.work += frontier_cells;
    stats.max_frontier = std::max<int>(stats.max_frontier, static_cast<int>(frontier_cells));
    const int out = in ^ 1;
    GLuint64 generated = 0;
    const int written =
        XfbPass(xfb_program, in, static_cast<GLsizei>(frontier_cells), out, pass, &generated);
    if (generated > static_cast<GLuint64>(written)) {
      // Overflow: every improvement of this pass is in dist and stamp, only the list is cut.
      // Rebuild it from the stamps (stamp == pass) into a buffer that fits.
      ++stats.overflows;
      int64_t cap = frontier_capacity[out];
      while (cap < static_cast<int64_t>(generated)) cap *= 2;
      cap = std::min<int64_t>(cap, g.size());
      ARTICOVER_CHECK(static_cast<int64_t>(generated) <= cap);
      EnsureFrontierCapacity(out, cap);
      GLuint64 collected = 0;
      const int rewritten =
          XfbPass(collect_program, -1, static_cast<GLsizei>(g.size()), out, pass, &collected);
      ARTICOVER_CHECK(collected == generated && rewritten == static_cast<int>(generated));
    }
    frontier_cells = static_cast<int64_t>(generated);
    // No pre-sizing of the next output buffer: an overflow is detected and recovered exactly
    // (above), and a buffer only ever grows, so repeated solves stop overflowing.
    in = out;
  }
  glDisable(GL_RASTERIZER_DISCARD);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  stats.passes = pass;
  stats.fixpoint_pass = pass;
  stats.capacity = static_cast<int>(std::max(frontier_capacity[0], frontier_capacity[1]));
  glMemoryBarrier(GL_FRAMEBUFFER_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT);
  return ReadR32I(dist[0].id(), g.width, g.height);
}

// ---- Compute tiles ---------------------------------------------------------------------------

std::vector<int32_t> GlesBellmanFord::Impl::SolveTiles(const EdgeWeights& w, int source,
                                                       GlesBfStats& stats) {
  const GridGeometry& g = w.geometry;
  const int tiles_x = (g.width + tile - 1) / tile;
  const int tiles_y = (g.height + tile - 1) / tile;
  {
    std::vector<int32_t> init(static_cast<size_t>(g.size()), kUnreachable);
    init[source] = 0;
    UploadR32I(dist[0].id(), g.width, g.height, init.data());
    // Stamp = the last pass a tile changed in; the source's tile "changed" in pass 0.
    std::vector<int32_t> stamps(static_cast<size_t>(tiles_x) * tiles_y, -1);
    const int sx = source % g.width, sy = source / g.width;
    stamps[static_cast<size_t>(sy / tile) * tiles_x + sx / tile] = 0;
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, tile_stamps.id());
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, static_cast<GLsizeiptr>(stamps.size() * 4),
                    stamps.data());
  }
  DelayedCounter ring(options.readback_delay);
  const gl::Program& p = tiles_program;
  p.Use();
  p.Set("u_cost", 0);
  p.Set("u_size", Eigen::Vector2i(g.width, g.height));
  p.Set("u_tiles", Eigen::Vector2i(tiles_x, tiles_y));
  p.Set("u_straight", static_cast<int>(w.straight));
  p.Set("u_diagonal", static_cast<int>(w.diagonal));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, cost.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, tile_stamps.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, counter.id());
  glMemoryBarrier(GL_ALL_BARRIER_BITS);

  // Every cell's tile is relaxed at least once per change around it; a tile changes at most
  // once per distinct set of halo values, so the pass count is bounded by the cell count.
  const int64_t limit = PassLimit(g, ring.delay());
  int pass = 0;  // passes issued; pass i (1-based) reads dist[(i - 1) & 1], writes dist[i & 1]
  for (;;) {
    if (pass >= limit) {
      throw EnvironmentError("gles-bf-tiles: no fixpoint after " + std::to_string(pass) +
                             " passes (driver fault?)");
    }
    const int src = pass & 1;
    ++pass;
    p.Set("u_pass", pass);
    glBindImageTexture(0, dist[src].id(), 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32I);
    glBindImageTexture(1, dist[src ^ 1].id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R32I);
    ring.Reset(counter.id());
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glDispatchCompute(static_cast<GLuint>(tiles_x), static_cast<GLuint>(tiles_y), 1);
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    ring.Capture(counter.id(), pass - 1);
    gl::Check("gles-bf-tiles pass");
    const int readable = pass - 1 - ring.delay();
    if (readable >= 0) {
      const uint32_t changed = ring.Read(readable);
      stats.work += changed;
      if (changed == 0) {
        stats.fixpoint_pass = readable + 1;
        break;
      }
    }
  }
  stats.passes = pass;
  glMemoryBarrier(GL_FRAMEBUFFER_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT);
  return ReadR32I(dist[pass & 1].id(), g.width, g.height);
}

std::unique_ptr<ShortestPathSolver> MakeGlesBfFlags(GlContext* ctx) {
  return std::make_unique<GlesBellmanFord>(ctx, GlesBfVariant::kFlags);
}
std::unique_ptr<ShortestPathSolver> MakeGlesBfXfb(GlContext* ctx) {
  return std::make_unique<GlesBellmanFord>(ctx, GlesBfVariant::kXfb);
}
std::unique_ptr<ShortestPathSolver> MakeGlesBfTiles(GlContext* ctx) {
  return std::make_unique<GlesBellmanFord>(ctx, GlesBfVariant::kTiles);
}

}  // namespace articover::gpu
