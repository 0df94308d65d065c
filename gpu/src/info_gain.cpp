// Alg. 4 on OpenGL ES 3.2 (see articover/gpu/info_gain.h) and what both backends share.
#include "articover/gpu/info_gain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "articover/gpu/camera.h"
#include "articover/gpu/context.h"
#include "articover/sim/error.h"
#include "gl/gl.h"
#include "scene_gpu.h"

namespace articover::gpu {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr uint32_t kBlocked = 0x80000000u;  // texel state bit 31: not an ROI texel, or observed
constexpr int kSlotsPerSubBatch = 31;       // bits 0..30: seen by slot k of the sub-batch

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace

// ---- Shared ------------------------------------------------------------------------------

InfoGainParams InfoGainParams::Resolve(const World& world) const {
  InfoGainParams p = *this;
  const CameraIntrinsics& c = world.robot.camera;
  if (p.fov_h_rad == 0.0) p.fov_h_rad = c.fov_h_rad;
  if (p.fov_v_rad == 0.0) p.fov_v_rad = c.fov_v_rad();
  if (p.near_m == 0.0) p.near_m = c.near_m;
  if (p.far_m == 0.0) p.far_m = c.far_m;
  const char* el = "info_gain";
  if (p.width_px < 1 || p.width_px > 16384) {
    throw InputError("", el, "width_px must be in [1, 16384], got " + std::to_string(p.width_px));
  }
  if (p.height_px < 1 || p.height_px > 16384) {
    throw InputError("", el, "height_px must be in [1, 16384], got " + std::to_string(p.height_px));
  }
  if (!(p.fov_h_rad > 0.0 && p.fov_h_rad < kPi)) {
    throw InputError("", el, "fov_h_rad must be in (0, pi), got " + Num(p.fov_h_rad));
  }
  if (!(p.fov_v_rad > 0.0 && p.fov_v_rad < kPi)) {
    throw InputError("", el, "fov_v_rad must be in (0, pi), got " + Num(p.fov_v_rad));
  }
  if (!(p.near_m > 0.0 && std::isfinite(p.near_m))) {
    throw InputError("", el, "near_m must be positive, got " + Num(p.near_m));
  }
  if (!(p.far_m > p.near_m && std::isfinite(p.far_m))) {
    throw InputError("", el, "far_m must be finite and greater than near_m, got " + Num(p.far_m));
  }
  return p;
}

int64_t InfoGainEvaluator::Evaluate(const Iso3& X_WC) { return EvaluateBatch({X_WC}).front(); }

std::unique_ptr<InfoGainEvaluator> MakeInfoGain(const std::string& backend, GlContext* ctx,
                                                const World& world, const InfoGainParams& params) {
  if (backend == "gles") {
    if (ctx == nullptr) throw EnvironmentError("info gain backend 'gles' needs a GL context");
    return std::make_unique<InfoGain>(*ctx, world, params);
  }
  if (backend == "cpu-raycast") return std::make_unique<InfoGainRaycast>(world, params);
  throw InputError("", "info_gain backend",
                   "unknown backend '" + backend + "' (expected gles or cpu-raycast)");
}

Iso3 CameraPoseYawPitch(const Vec3& position_W, double yaw_rad, double pitch_rad) {
  Iso3 X_WC = Iso3::Identity();
  X_WC.translation() = position_W;
  X_WC.linear() =
      (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()))
          .toRotationMatrix();
  return X_WC;
}

OrientationSamples OrientationSamples::ForRobot(const Robot& robot) {
  OrientationSamples s;
  const double limit = 80.0 * kPi / 180.0;
  s.pitch_min_rad = std::max(-limit, robot.tilt_min_rad);
  s.pitch_max_rad = std::min(limit, robot.tilt_max_rad);
  if (s.pitch_max_rad < s.pitch_min_rad) s.pitch_max_rad = s.pitch_min_rad;
  if (s.pitch_max_rad == s.pitch_min_rad) s.pitch_samples = 1;
  return s;
}

std::vector<double> OrientationSamples::Yaws() const {
  std::vector<double> y;
  for (int k = 0; k < yaw_samples; ++k) y.push_back(2.0 * kPi * k / yaw_samples);
  return y;
}

std::vector<double> OrientationSamples::Pitches() const {
  std::vector<double> p;
  for (int k = 0; k < pitch_samples; ++k) {
    p.push_back(pitch_min_rad + (k + 0.5) * (pitch_max_rad - pitch_min_rad) / pitch_samples);
  }
  return p;
}

OrientationResult BestOrientation(InfoGainEvaluator& ig, const Vec3& position_W,
                                  const OrientationSamples& samples) {
  if (samples.yaw_samples < 1 || samples.pitch_samples < 1) {
    throw InputError("", "orientation samples",
                     "yaw_samples and pitch_samples must be >= 1, got " +
                         std::to_string(samples.yaw_samples) + " and " +
                         std::to_string(samples.pitch_samples));
  }
  const std::vector<double> yaws = samples.Yaws(), pitches = samples.Pitches();
  std::vector<Iso3> poses;
  poses.reserve(yaws.size() * pitches.size());
  for (double y : yaws) {
    for (double p : pitches) poses.push_back(CameraPoseYawPitch(position_W, y, p));
  }
  OrientationResult r;
  r.gains = ig.EvaluateBatch(poses);
  size_t best = 0;
  for (size_t k = 1; k < r.gains.size(); ++k) {
    if (r.gains[k] > r.gains[best]) best = k;
  }
  r.gain = r.gains[best];
  r.X_WC = poses[best];
  r.yaw_rad = yaws[best / pitches.size()];
  r.pitch_rad = pitches[best % pitches.size()];
  return r;
}

// ---- GLES backend --------------------------------------------------------------------------

struct InfoGain::Impl {
  GlContext* ctx = nullptr;
  const World* world = nullptr;
  InfoGainParams params;
  std::unique_ptr<SceneGpu> scene;
  gl::Program depth_program;  // non-ROI geometry, depth only
  gl::Program roi_program;    // ROI pre-pass and marking/counting pass
  gl::Program clear_program;  // clears the seen bits (compute); empty without compute shaders
  gl::Framebuffer fbo;
  gl::Renderbuffer depth;
  gl::Buffer state;     // uint per global texel (see ig_roi.frag)
  gl::Buffer counters;  // uint per batch slot
  size_t counter_capacity = 0;
  std::vector<uint32_t> roi_offset;  // first global texel of each ROI
  size_t total_texels = 0;
  std::vector<Iso3> X_WL;
  bool seen_dirty = false;  // some seen bits may be set

  Eigen::Matrix4f ViewProj(const Iso3& X_WC) const {
    CameraIntrinsics c;
    c.fov_h_rad = params.fov_h_rad;
    c.width = params.width_px;
    c.height = params.height_px;
    c.near_m = params.near_m;
    // A little beyond the sensing range: the range itself is tested per fragment (Euclidean);
    // anything whose depth exceeds far_m is out of range anyway.
    c.far_m = params.far_m * 1.01;
    Eigen::Matrix4d P = Projection(c);
    P(1, 1) = 1.0 / std::tan(0.5 * params.fov_v_rad);  // the camera's own vertical FOV
    return (P * ViewMatrix(X_WC)).cast<float>();
  }

  void EnsureCounters(size_t n) {
    if (n <= counter_capacity) return;
    counter_capacity = std::max<size_t>(n, 256);
    counters = gl::Buffer::Create(GL_SHADER_STORAGE_BUFFER,
                                  GLsizeiptr(counter_capacity * sizeof(uint32_t)), nullptr,
                                  GL_DYNAMIC_READ);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
  }

  void UploadState(const CoverageState& coverage) {
    std::vector<uint32_t> s(total_texels, kBlocked);
    for (size_t r = 0; r < world->rois.size(); ++r) {
      const RoiSurface& roi = world->rois[r];
      for (size_t k = 0; k < roi.texel_mask.size(); ++k) {
        if (roi.texel_mask[k] && !coverage.observed[r][k]) s[roi_offset[r] + k] = 0;
      }
    }
    if (s.empty()) s.push_back(kBlocked);  // a buffer of size 0 cannot be bound
    state = gl::Buffer::Create(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(s.size() * sizeof(uint32_t)),
                               s.data(), GL_DYNAMIC_COPY);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    seen_dirty = false;
    gl::Check("gpu/info_gain/upload_state");
  }

  // Clears bits 0..30 of every texel state (after the draws that set them).
  void ClearSeen() {
    if (!seen_dirty) return;
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    if (clear_program) {
      clear_program.Use();
      clear_program.Set("u_texels", unsigned(total_texels));
      const size_t groups = (total_texels + 255) / 256;
      const size_t gx = std::min<size_t>(groups, 65535), gy = (groups + gx - 1) / gx;
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, state.id());
      glDispatchCompute(GLuint(gx), GLuint(gy), 1);
      glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
      gl::Check("gpu/info_gain/clear_seen");
    } else {
      UploadState(Coverage());  // no compute shaders: rebuild from the blocked bits
    }
    seen_dirty = false;
  }

  std::vector<uint32_t> ReadBuffer(const gl::Buffer& buffer, size_t count) const {
    std::vector<uint32_t> out(count);
    if (count == 0) return out;
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffer.id());
    const void* p = glMapBufferRange(GL_SHADER_STORAGE_BUFFER, 0,
                                     GLsizeiptr(count * sizeof(uint32_t)), GL_MAP_READ_BIT);
    if (p == nullptr) {
      glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
      gl::CheckAlways("gpu/info_gain/map");
      throw EnvironmentError("glMapBufferRange returned null after gpu/info_gain/map");
    }
    std::memcpy(out.data(), p, count * sizeof(uint32_t));
    glUnmapBuffer(GL_SHADER_STORAGE_BUFFER);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    gl::Check("gpu/info_gain/readback");
    return out;
  }

  CoverageState Coverage() const {
    const std::vector<uint32_t> s = ReadBuffer(state, total_texels);
    CoverageState c = CoverageState::Empty(*world);
    for (size_t r = 0; r < world->rois.size(); ++r) {
      const RoiSurface& roi = world->rois[r];
      for (size_t k = 0; k < roi.texel_mask.size(); ++k) {
        c.observed[r][k] = (roi.texel_mask[k] && (s[roi_offset[r] + k] & kBlocked)) ? 1 : 0;
      }
    }
    return c;
  }

  // Renders one evaluation: pre-pass + marking/counting into counters[slot].
  void Render(const Iso3& X_WC, uint32_t bit, uint32_t slot) {
    const Eigen::Matrix4f view_proj = ViewProj(X_WC);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glViewport(0, 0, params.width_px, params.height_px);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glClear(GL_DEPTH_BUFFER_BIT);
    // 1. Depth of everything that blocks sight (both sides).
    // Back faces of closed meshes may go (SceneGpu::DepthCulling): the frustum's points in
    // front of the near plane lie within near * sqrt(1 + tan^2(h/2) + tan^2(v/2)) of the eye.
    SceneGpu::DepthCulling culling;
    culling.eye_W = X_WC.translation();
    const double th = std::tan(0.5 * params.fov_h_rad), tv = std::tan(0.5 * params.fov_v_rad);
    culling.clearance_m = 1.01 * params.near_m * std::sqrt(1.0 + th * th + tv * tv);
    glFrontFace(GL_CCW);
    scene->DrawVisualDepth(X_WL, view_proj, depth_program, {}, &culling);
    roi_program.Use();
    roi_program.Set("u_count", 0);
    DrawOptions roi_depth;
    roi_depth.cull_back_faces = false;  // an ROI's back side still hides what is behind it
    roi_depth.polygon_offset = true;    // the same offset as the counting pass: equal depths
    scene->DrawRois(X_WL, view_proj, roi_program, roi_depth);
    // 2. Front-facing visible ROI fragments mark and count.
    glDepthMask(GL_FALSE);
    glDepthFunc(GL_LEQUAL);
    roi_program.Use();
    roi_program.Set("u_count", 1);
    roi_program.Set("u_bit", unsigned(bit));
    roi_program.Set("u_slot", unsigned(slot));
    roi_program.Set("u_camera_W", Eigen::Vector3f(X_WC.translation().cast<float>()));
    roi_program.Set("u_far_m", float(params.far_m));
    DrawOptions roi_count;
    roi_count.cull_back_faces = true;
    roi_count.polygon_offset = true;
    scene->DrawRois(X_WL, view_proj, roi_program, roi_count, [&](int r) {
      const RoiSurface& roi = world->rois[size_t(r)];
      roi_program.Set("u_offset", unsigned(roi_offset[size_t(r)]));
      roi_program.Set("u_size", Eigen::Vector2i(roi.texture_width, roi.texture_height));
    });
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    gl::Check("gpu/info_gain/render");
  }

  std::vector<int64_t> Run(const std::vector<Iso3>& poses, bool commit) {
    std::vector<int64_t> out(poses.size(), 0);
    if (poses.empty()) return out;
    EnsureCounters(poses.size());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, counters.id());
    const std::vector<uint32_t> zeros(poses.size(), 0u);
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(zeros.size() * sizeof(uint32_t)),
                    zeros.data());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    // A commit must see every earlier evaluation's bits settled (and vice versa).
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    for (size_t k = 0; k < poses.size(); ++k) {
      uint32_t bit = kBlocked;
      if (!commit) {
        const int b = int(k % kSlotsPerSubBatch);
        if (b == 0) ClearSeen();  // every sub-batch starts with clear seen bits
        bit = 1u << b;
        seen_dirty = true;
      }
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, state.id());
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, counters.id());
      Render(poses[k], bit, uint32_t(k));
    }
    if (commit) glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    // ONE readback for the whole batch.
    const std::vector<uint32_t> counts = ReadBuffer(counters, poses.size());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, 0);
    for (size_t k = 0; k < poses.size(); ++k) out[k] = counts[k];
    return out;
  }
};

InfoGain::InfoGain(GlContext& ctx, const World& world, const InfoGainParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.ctx = &ctx;
  m.world = &world;
  m.params = params.Resolve(world);
  ctx.MakeCurrent();
  GLint max_fragment_blocks = 0, max_block_size = 0, max_rb = 0;
  glGetIntegerv(GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS, &max_fragment_blocks);
  glGetIntegerv(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_block_size);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  if (max_fragment_blocks < 2) {
    throw EnvironmentError(
        "information gain (Alg. 4) needs 2 shader storage blocks in fragment shaders, but "
        "GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS = " +
        std::to_string(max_fragment_blocks) + " on " + ctx.caps().renderer);
  }
  if (m.params.width_px > max_rb || m.params.height_px > max_rb) {
    throw EnvironmentError("information gain resolution " + std::to_string(m.params.width_px) +
                           "x" + std::to_string(m.params.height_px) +
                           " exceeds GL_MAX_RENDERBUFFER_SIZE = " + std::to_string(max_rb));
  }
  for (const RoiSurface& r : world.rois) {
    m.roi_offset.push_back(uint32_t(m.total_texels));
    m.total_texels += r.texel_mask.size();
  }
  if (m.total_texels * sizeof(uint32_t) > size_t(uint32_t(max_block_size)) ||
      m.total_texels >= size_t(0xFFFFFFFFu)) {
    throw EnvironmentError("information gain: " + std::to_string(m.total_texels) +
                           " ROI texels need " + std::to_string(m.total_texels * 4) +
                           " bytes of shader storage, GL_MAX_SHADER_STORAGE_BLOCK_SIZE = " +
                           std::to_string(max_block_size));
  }
  m.scene = std::make_unique<SceneGpu>(world);
  m.depth_program = gl::Program::Build({"ig_depth.vert", "ig_depth.frag"});
  m.roi_program = gl::Program::Build({"ig_roi.vert", "ig_roi.frag"});
  m.fbo = gl::Framebuffer::Create();
  m.depth = gl::Renderbuffer::Create(GL_DEPTH_COMPONENT32F, m.params.width_px, m.params.height_px);
  m.fbo.AttachDepth(m.depth);
  m.fbo.CheckComplete("gpu/info_gain/fbo");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (ctx.caps().compute) m.clear_program = gl::Program::Build({"ig_clear.comp"});
  m.UploadState(CoverageState::Empty(world));
  m.X_WL = LinkPoses(world, WorldState::Initial(world));
  gl::Check("gpu/info_gain/init");
}

InfoGain::~InfoGain() = default;

const InfoGainParams& InfoGain::params() const { return impl_->params; }

void InfoGain::SetState(const WorldState& state) { impl_->X_WL = LinkPoses(*impl_->world, state); }

void InfoGain::SetCoverage(const CoverageState& coverage) {
  coverage.CheckShape(*impl_->world);
  impl_->UploadState(coverage);
}

CoverageState InfoGain::Coverage() const { return impl_->Coverage(); }

std::vector<int64_t> InfoGain::EvaluateBatch(const std::vector<Iso3>& X_WC) {
  return impl_->Run(X_WC, false);
}

int64_t InfoGain::Commit(const Iso3& X_WC) { return impl_->Run({X_WC}, true).front(); }

}  // namespace articover::gpu
