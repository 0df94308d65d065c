// Alg. 4 on OpenGL ES 3.2 (see articover/gpu/info_gain.h) and what both backends share.
#include "articover/gpu/info_gain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/camera.h"
#include "articover/gpu/context.h"
#include "gl/gl.h"
#include "roi_samples.h"
#include "scene_gpu.h"

namespace articover::gpu {

namespace {

constexpr uint32_t kBlocked = 0x80000000u;  // texel state bit 31: not an ROI texel, or observed
constexpr int kSlotsPerSubBatch = 31;       // bits 0..30: seen by slot k of the sub-batch

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// A run of samples of one ROI (link frame): its bounding sphere and the cone of its normals.
struct SampleBlock {
  uint32_t first = 0, count = 0;
  Vec3 centre_L = Vec3::Zero();
  double radius = 0.0;
  Vec3 axis_L = Vec3::UnitX();  // unit mean normal
  double spread_rad = 0.0;      // every normal within this angle of axis_L
  bool live = true;             // some sample's texel was unobserved at the last SetCoverage
};

// One ROI's texel samples in the samples buffer, with its bounding sphere (link frame) and its
// samples in blocks (kBlockTexels^2 texel tiles: neighbours on the surface).
struct RoiRange {
  uint32_t first = 0, count = 0;
  int link = 0;
  Vec3 centre_L = Vec3::Zero();
  double radius = 0.0;
  std::vector<SampleBlock> blocks;
};

constexpr int kBlockTexels = 8;  // side of a block's texel tile

// The texel tile (kBlockTexels^2 texels, row-major tiles) of texel j * W + i of `roi`.
int TileOf(const RoiSurface& roi, int32_t texel) {
  const int w = std::max(1, roi.texture_width);
  return (texel / w / kBlockTexels) * ((w + kBlockTexels - 1) / kBlockTexels) +
         (texel % w) / kBlockTexels;
}

// Samples reordered tile by tile (the order of the samples changes no count: each is tested on
// its own and counted by its texel index).
void OrderByTiles(const RoiSurface& roi, std::vector<detail::TexelSample>* samples) {
  std::stable_sort(samples->begin(), samples->end(),
                   [&](const detail::TexelSample& a, const detail::TexelSample& b) {
                     return TileOf(roi, a.texel) < TileOf(roi, b.texel);
                   });
}

// The bounds of samples [first, first + count) of `all` (tile-ordered, one tile).
SampleBlock BoundBlock(const std::vector<detail::TexelSample>& all, uint32_t first, uint32_t count,
                       uint32_t buffer_first) {
  SampleBlock b;
  b.first = buffer_first;
  b.count = count;
  Vec3 lo = all[first].p_L, hi = lo, n = Vec3::Zero();
  for (uint32_t k = first; k < first + count; ++k) {
    lo = lo.cwiseMin(all[k].p_L);
    hi = hi.cwiseMax(all[k].p_L);
    n += all[k].n_L;
  }
  b.centre_L = 0.5 * (lo + hi);
  double cos_min = 1.0;
  b.axis_L = n.norm() > 1e-9 ? Vec3(n.normalized()) : Vec3::UnitX();
  for (uint32_t k = first; k < first + count; ++k) {
    b.radius = std::max(b.radius, (all[k].p_L - b.centre_L).norm());
    cos_min = std::min(cos_min, all[k].n_L.normalized().dot(b.axis_L));
  }
  b.spread_rad = n.norm() > 1e-9 ? std::acos(std::clamp(cos_min, -1.0, 1.0)) : std::numbers::pi;
  return b;
}

// The std430 layout of shaders/ig_texels.comp's Range.
struct GpuRange {
  float model_view[16];  // column-major
  uint32_t first, count, start, pad;
};

// The std430 layout of shaders/ig_texels.comp's Sample.
struct GpuSample {
  float p[3];
  uint32_t index;
  float n[3];
  uint32_t pad;
};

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
  if (!(p.fov_h_rad > 0.0 && p.fov_h_rad < std::numbers::pi)) {
    throw InputError("", el, "fov_h_rad must be in (0, pi), got " + Num(p.fov_h_rad));
  }
  if (!(p.fov_v_rad > 0.0 && p.fov_v_rad < std::numbers::pi)) {
    throw InputError("", el, "fov_v_rad must be in (0, pi), got " + Num(p.fov_v_rad));
  }
  if (!(p.near_m > 0.0 && std::isfinite(p.near_m))) {
    throw InputError("", el, "near_m must be positive, got " + Num(p.near_m));
  }
  if (!(p.far_m > p.near_m && std::isfinite(p.far_m))) {
    throw InputError("", el, "far_m must be finite and greater than near_m, got " + Num(p.far_m));
  }
  if (!(p.max_incidence_deg > 0.0 && p.max_incidence_deg <= 90.0)) {
    throw InputError("", el,
                     "max_incidence_deg must be in (0, 90], got " + Num(p.max_incidence_deg));
  }
  if (!(p.occlusion_abs_m >= 0.0 && p.occlusion_abs_m < 1.0 && p.occlusion_rel >= 0.0 &&
        p.occlusion_rel < 0.5)) {
    throw InputError("", el,
                     "occlusion tolerances must be in [0, 1) m and [0, 0.5), got " +
                         Num(p.occlusion_abs_m) + " and " + Num(p.occlusion_rel));
  }
  return p;
}

std::string IgModeName(IgMode mode) { return mode == IgMode::kPixels ? "pixels" : "texels"; }

IgMode ParseIgMode(const std::string& name, const std::string& element) {
  if (name == "texels") return IgMode::kTexels;
  if (name == "pixels") return IgMode::kPixels;
  throw InputError("", element, "must be 'texels' or 'pixels', got '" + name + "'");
}

int64_t InfoGainEvaluator::Evaluate(const Iso3& X_WC) { return EvaluateBatch({X_WC}).front(); }

namespace {

void CheckStateBatch(size_t states, const std::vector<int>& state_of, size_t poses) {
  if (state_of.size() != poses) {
    throw InputError(
        "", "EvaluateBatchInStates",
        std::to_string(state_of.size()) + " state indices for " + std::to_string(poses) + " poses");
  }
  for (int s : state_of) {
    if (s < 0 || size_t(s) >= states) {
      throw InputError(
          "", "EvaluateBatchInStates",
          "state index " + std::to_string(s) + " outside [0, " + std::to_string(states) + ")");
    }
  }
}

}  // namespace

std::vector<int64_t> InfoGainEvaluator::EvaluateBatchInStates(
    const std::vector<const WorldState*>& states, const std::vector<int>& state_of,
    const std::vector<Iso3>& X_WC) {
  CheckStateBatch(states.size(), state_of, X_WC.size());
  std::vector<int64_t> out(X_WC.size(), 0);
  for (size_t s = 0; s < states.size(); ++s) {
    std::vector<Iso3> poses;
    std::vector<size_t> at;
    for (size_t k = 0; k < X_WC.size(); ++k) {
      if (size_t(state_of[k]) != s) continue;
      poses.push_back(X_WC[k]);
      at.push_back(k);
    }
    SetState(*states[s]);
    if (poses.empty()) continue;
    const std::vector<int64_t> g = EvaluateBatch(poses);
    for (size_t k = 0; k < at.size(); ++k) out[at[k]] = g[k];
  }
  return out;
}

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
  const double limit = 80.0 * std::numbers::pi / 180.0;
  s.pitch_min_rad = std::max(-limit, robot.tilt_min_rad);
  s.pitch_max_rad = std::min(limit, robot.tilt_max_rad);
  if (s.pitch_max_rad < s.pitch_min_rad) s.pitch_max_rad = s.pitch_min_rad;
  if (s.pitch_max_rad == s.pitch_min_rad) s.pitch_samples = 1;
  return s;
}

std::vector<double> OrientationSamples::Yaws() const {
  std::vector<double> y;
  for (int k = 0; k < yaw_samples; ++k) y.push_back(2.0 * std::numbers::pi * k / yaw_samples);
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
  gl::Program depth_program;   // non-ROI geometry, depth only
  gl::Program roi_program;     // ROI pre-pass and marking/counting pass
  gl::Program clear_program;   // clears the seen bits (compute); empty without compute shaders
  gl::Program texel_program;   // texels mode: tests every texel sample of an ROI
  bool texel_compute = true;   // texels mode: compute pass, else points with rasterising off
  gl::VertexArray points_vao;  // the point pass's (attribute-less) vertex array
  // The point pass draws with rasterisation off, but a draw needs a complete framebuffer (a
  // surfaceless context has no default one), and not the one whose depth it samples.
  gl::Framebuffer points_fbo;
  gl::Renderbuffer points_colour;
  gl::Framebuffer fbo;
  gl::Renderbuffer depth;     // pixels mode
  gl::Texture depth_texture;  // texels mode: read by the texel pass
  gl::Buffer samples;         // texels mode: GpuSample per ROI texel, ROI after ROI
  std::vector<RoiRange> ranges;
  gl::Buffer range_buffer;  // texels mode, compute: GpuRange per ROI in the view
  size_t range_capacity = 0;
  std::vector<GpuRange> range_scratch;
  std::vector<uint32_t> sample_texel;  // texels mode: the global texel of each buffer sample
  double tan_half_h = 0.0, tan_half_v = 0.0;
  double max_incidence_rad = 0.0;  // texels mode: the incidence limit
  gl::Buffer state;                // uint per global texel (see ig_roi.frag)
  gl::Buffer counters;             // uint per batch slot
  size_t counter_capacity = 0;
  std::vector<uint32_t> roi_offset;  // first global texel of each ROI
  size_t total_texels = 0;
  std::vector<Iso3> X_WL;
  bool seen_dirty = false;  // some seen bits may be set

  Eigen::Matrix4d Proj() const {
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
    return P;
  }

  Eigen::Matrix4f ViewProj(const Iso3& X_WC) const {
    return (Proj() * ViewMatrix(X_WC)).cast<float>();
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
    // A block whose texels are all blocked cannot count; commits after this only block more,
    // so the flags stay on the safe side until the next upload.
    for (RoiRange& range : ranges) {
      for (SampleBlock& b : range.blocks) {
        b.live = false;
        for (uint32_t k = b.first; k < b.first + b.count && !b.live; ++k) {
          b.live = s[sample_texel[k]] == 0;
        }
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
    const bool texels = params.mode == IgMode::kTexels;
    DepthPrePass(X_WC, view_proj, /*roi_offset=*/!texels);
    if (texels) {
      CountTexels(X_WC, bit, slot);
    } else {
      CountPixels(X_WC, view_proj, bit, slot);
    }
    gl::Check("gpu/info_gain/render");
  }

  // Depth of everything that blocks sight (both sides of ROIs too). In pixels mode the ROIs get
  // the counting pass's polygon offset so that both passes produce equal depths; the texels
  // mode compares with planes and a stated tolerance instead (no offset).
  void DepthPrePass(const Iso3& X_WC, const Eigen::Matrix4f& view_proj, bool roi_offset) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glViewport(0, 0, params.width_px, params.height_px);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glClear(GL_DEPTH_BUFFER_BIT);
    // Back faces of closed meshes may go (SceneGpu::DepthCulling): the frustum's points in
    // front of the near plane lie within near * sqrt(1 + tan^2(h/2) + tan^2(v/2)) of the eye.
    SceneGpu::DepthCulling culling;
    culling.eye_W = X_WC.translation();
    culling.clearance_m =
        1.01 * params.near_m * std::sqrt(1.0 + tan_half_h * tan_half_h + tan_half_v * tan_half_v);
    glFrontFace(GL_CCW);
    scene->DrawVisualDepth(X_WL, view_proj, depth_program, {}, &culling);
    roi_program.Use();
    roi_program.Set("u_count", 0);
    DrawOptions roi_depth;
    roi_depth.cull_back_faces = false;  // an ROI's back side still hides what is behind it
    roi_depth.polygon_offset = roi_offset;
    scene->DrawRois(X_WL, view_proj, roi_program, roi_depth);
  }

  // Pixels mode: front-facing visible ROI fragments mark and count.
  void CountPixels(const Iso3& X_WC, const Eigen::Matrix4f& view_proj, uint32_t bit,
                   uint32_t slot) {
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
  }

  // Whether a sphere (camera frame C: +X forward) can meet the frustum and the sensing range.
  bool SphereInView(const Vec3& c_C, double r) const {
    if (c_C.norm() > params.far_m + r || c_C.x() < params.near_m - r) return false;
    const double ch = 1.0 / std::sqrt(1.0 + tan_half_h * tan_half_h);
    const double cv = 1.0 / std::sqrt(1.0 + tan_half_v * tan_half_v);
    // Distance beyond each side plane |y| = x tan_h (|z| = x tan_v), positive outside.
    if ((std::abs(c_C.y()) - c_C.x() * tan_half_h) * ch > r) return false;
    if ((std::abs(c_C.z()) - c_C.x() * tan_half_v) * cv > r) return false;
    return true;
  }

  // False only when no sample of block b can pass the texel test (ig_texels.glsl) in the view
  // X_CL (link -> camera frame, +X forward): its sphere beyond the range, behind the near plane
  // or outside a side plane, or every normal turned too far from every direction to the eye
  // for the incidence limit. Margins keep float rounding in the shader from passing a sample
  // this rejects.
  bool BlockMayBeSeen(const Iso3& X_CL, const SampleBlock& b) const {
    constexpr double kMarginM = 1e-3, kMarginRad = 1e-3;
    const Vec3 c = X_CL * b.centre_L;
    const double r = b.radius + kMarginM;
    if (!SphereInView(c, r)) return false;
    const double d = c.norm();
    if (d <= r) return true;  // the eye inside the sphere: every direction possible
    // Angle between the normal axis and the direction to the eye, less what the normals and
    // the directions from the sphere's points can deviate from those axes.
    const Vec3 axis = X_CL.linear() * b.axis_L;
    const double to_eye = std::acos(std::clamp(axis.dot(-c) / d, -1.0, 1.0));
    const double best = to_eye - b.spread_rad - std::asin(std::min(1.0, r / d)) - kMarginRad;
    return best <= max_incidence_rad;
  }

  // Texels mode with compute shaders: the sample blocks that may be seen (BlockMayBeSeen) of
  // every ROI whose bounding sphere meets the view, consecutive blocks merged into ranges, all
  // in one dispatch (several only past 65535 work groups).
  void CountTexelsCompute(const Iso3& X_WC, uint32_t bit, uint32_t slot) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);  // the depth texture is read, not rendered to
    const Iso3 X_CW = X_WC.inverse(Eigen::Isometry);
    const Eigen::Matrix4d view = ViewMatrix(X_WC);
    std::vector<GpuRange>& in_view = range_scratch;
    in_view.clear();
    uint32_t total = 0;
    for (const RoiRange& r : ranges) {
      const Iso3& X = X_WL[size_t(r.link)];
      if (r.count == 0 || !SphereInView(X_CW * (X * r.centre_L), r.radius)) continue;
      GpuRange g{};
      const Eigen::Matrix4f mv = (view * X.matrix()).cast<float>();
      std::memcpy(g.model_view, mv.data(), sizeof(g.model_view));
      const Iso3 X_CL = X_CW * X;
      // Consecutive blocks that may hold a visible sample make one range.
      g.count = 0;
      for (const SampleBlock& b : r.blocks) {
        if (params.cull_sample_blocks && (!b.live || !BlockMayBeSeen(X_CL, b))) continue;
        if (g.count > 0 && g.first + g.count == b.first) {
          g.count += b.count;
          continue;
        }
        if (g.count > 0) {
          g.start = total;
          total += g.count;
          in_view.push_back(g);
        }
        g.first = b.first;
        g.count = b.count;
      }
      if (g.count > 0) {
        g.start = total;
        total += g.count;
        in_view.push_back(g);
      }
    }
    if (in_view.empty()) return;
    const size_t bytes = in_view.size() * sizeof(GpuRange);
    if (bytes > range_capacity) {
      range_capacity = std::max<size_t>(bytes, 64 * sizeof(GpuRange));
      range_buffer = gl::Buffer::Create(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(range_capacity),
                                        nullptr, GL_DYNAMIC_DRAW);
    }
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, range_buffer.id());
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(bytes), in_view.data());
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    texel_program.Use();
    texel_program.Set("u_bit", unsigned(bit));
    texel_program.Set("u_slot", unsigned(slot));
    texel_program.Set("u_ranges", unsigned(in_view.size()));
    texel_program.Set("u_total", unsigned(total));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, depth_texture.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, samples.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, range_buffer.id());
    const uint32_t per_dispatch = 65535u * 64u;
    for (uint32_t base = 0; base < total; base += per_dispatch) {
      const uint32_t n = std::min(per_dispatch, total - base);
      texel_program.Set("u_base", unsigned(base));
      glDispatchCompute(GLuint((n + 63) / 64), 1, 1);
    }
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
  }

  // Texels mode without compute shaders: one point pass per ROI whose bounding sphere meets
  // the view.
  void CountTexels(const Iso3& X_WC, uint32_t bit, uint32_t slot) {
    if (texel_compute) {
      CountTexelsCompute(X_WC, bit, slot);
      return;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);  // the depth texture is read, not rendered to
    const Iso3 X_CW = X_WC.inverse(Eigen::Isometry);
    const Eigen::Matrix4d view = ViewMatrix(X_WC);
    texel_program.Use();
    texel_program.Set("u_bit", unsigned(bit));
    texel_program.Set("u_slot", unsigned(slot));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, depth_texture.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, samples.id());
    for (const RoiRange& r : ranges) {
      const Iso3& X = X_WL[size_t(r.link)];
      if (r.count == 0 || !SphereInView(X_CW * (X * r.centre_L), r.radius)) continue;
      texel_program.Set("u_model_view", Eigen::Matrix4f((view * X.matrix()).cast<float>()));
      texel_program.Set("u_first", unsigned(r.first));
      texel_program.Set("u_count", unsigned(r.count));
      glBindFramebuffer(GL_FRAMEBUFFER, points_fbo.id());
      glEnable(GL_RASTERIZER_DISCARD);
      glBindVertexArray(points_vao.id());
      glDrawArrays(GL_POINTS, 0, GLsizei(r.count));
      glBindVertexArray(0);
      glDisable(GL_RASTERIZER_DISCARD);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
  }

  // Texels mode set-up: the samples buffer, the ROI ranges and the pass's fixed uniforms.
  void InitTexels() {
    std::vector<GpuSample> all;
    for (size_t r = 0; r < world->rois.size(); ++r) {
      const RoiSurface& roi = world->rois[r];
      RoiRange range;
      range.first = uint32_t(all.size());
      range.link = roi.link;
      const AlignedBox3 box = roi.mesh.bounds();
      if (!box.isEmpty()) {
        range.centre_L = box.center();
        range.radius = 0.5 * box.diagonal().norm() + 1e-6;
      }
      std::vector<detail::TexelSample> roi_samples = detail::SampleRoi(roi);
      OrderByTiles(roi, &roi_samples);
      for (uint32_t k = 0; k < uint32_t(roi_samples.size());) {
        const int tile = TileOf(roi, roi_samples[k].texel);
        uint32_t e = k + 1;
        while (e < roi_samples.size() && TileOf(roi, roi_samples[e].texel) == tile) ++e;
        range.blocks.push_back(BoundBlock(roi_samples, k, e - k, uint32_t(all.size()) + k));
        k = e;
      }
      for (const detail::TexelSample& t : roi_samples) {
        GpuSample g{};
        for (int k = 0; k < 3; ++k) g.p[k] = float(t.p_L[k]), g.n[k] = float(t.n_L[k]);
        g.index = roi_offset[r] + uint32_t(t.texel);
        all.push_back(g);
        sample_texel.push_back(g.index);
      }
      range.count = uint32_t(all.size()) - range.first;
      ranges.push_back(range);
    }
    if (all.empty()) all.push_back(GpuSample{});  // a buffer of size 0 cannot be bound
    samples =
        gl::Buffer::Create(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(all.size() * sizeof(GpuSample)),
                           all.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, 0);
    texel_compute = ctx->caps().compute;
    if (texel_compute) {
      texel_program = gl::Program::Build({"ig_texels.comp"});
    } else {
      texel_program = gl::Program::Build({"ig_texels.vert", "ig_texels.frag"});
      points_vao = gl::VertexArray::Create();
      points_fbo = gl::Framebuffer::Create();
      points_colour = gl::Renderbuffer::Create(GL_R8, 1, 1);
      points_fbo.AttachColor(points_colour);
      points_fbo.CheckComplete("gpu/info_gain/points_fbo");
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    texel_program.Use();
    texel_program.Set("u_depth", 0);
    texel_program.Set("u_inv_proj", Eigen::Matrix4f(Proj().inverse().cast<float>()));
    texel_program.Set("u_tan_half_fov", Eigen::Vector2f(float(tan_half_h), float(tan_half_v)));
    texel_program.Set("u_size", Eigen::Vector2i(params.width_px, params.height_px));
    texel_program.Set("u_near_m", float(params.near_m));
    texel_program.Set("u_far_m", float(params.far_m));
    texel_program.Set("u_cos_max_incidence",
                      float(std::cos(params.max_incidence_deg * std::numbers::pi / 180.0)));
    texel_program.Set("u_occlusion",
                      Eigen::Vector2f(float(params.occlusion_abs_m), float(params.occlusion_rel)));
    gl::Check("gpu/info_gain/init_texels");
  }

  // `links`, when given: pose k is rendered with link poses (*links)[(*link_of)[k]], and X_WL
  // is left at the last of them.
  std::vector<int64_t> Run(const std::vector<Iso3>& poses, bool commit,
                           const std::vector<std::vector<Iso3>>* links = nullptr,
                           const std::vector<int>* link_of = nullptr) {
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
      if (links && (k == 0 || (*link_of)[k] != (*link_of)[k - 1])) {
        X_WL = (*links)[size_t((*link_of)[k])];
      }
      Render(poses[k], bit, uint32_t(k));
    }
    if (commit) glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    // ONE readback for the whole batch.
    const std::vector<uint32_t> counts = ReadBuffer(counters, poses.size());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, 0);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, 0);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, 0);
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
  const bool texels = m.params.mode == IgMode::kTexels;
  GLint max_vertex_blocks = 0;
  glGetIntegerv(GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS, &max_vertex_blocks);
  if (texels && !ctx.caps().compute && max_vertex_blocks < 3) {
    throw EnvironmentError(
        "information gain (Alg. 4) in texels mode needs compute shaders or 3 shader storage "
        "blocks in vertex shaders, but " +
        ctx.caps().renderer + " has neither (GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS = " +
        std::to_string(max_vertex_blocks) + "; ig_mode pixels needs neither)");
  }
  if (!texels && max_fragment_blocks < 2) {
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
  m.tan_half_h = std::tan(0.5 * m.params.fov_h_rad);
  m.tan_half_v = std::tan(0.5 * m.params.fov_v_rad);
  m.max_incidence_rad = m.params.max_incidence_deg * std::numbers::pi / 180.0;
  m.fbo = gl::Framebuffer::Create();
  if (texels) {
    m.depth_texture =
        gl::Texture::Create2D(GL_DEPTH_COMPONENT32F, m.params.width_px, m.params.height_px);
    m.fbo.AttachDepth(m.depth_texture);
  } else {
    m.depth =
        gl::Renderbuffer::Create(GL_DEPTH_COMPONENT32F, m.params.width_px, m.params.height_px);
    m.fbo.AttachDepth(m.depth);
  }
  m.fbo.CheckComplete("gpu/info_gain/fbo");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (ctx.caps().compute) m.clear_program = gl::Program::Build({"ig_clear.comp"});
  if (texels) m.InitTexels();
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

std::vector<int64_t> InfoGain::EvaluateBatchInStates(const std::vector<const WorldState*>& states,
                                                     const std::vector<int>& state_of,
                                                     const std::vector<Iso3>& X_WC) {
  CheckStateBatch(states.size(), state_of, X_WC.size());
  std::vector<std::vector<Iso3>> links;
  for (const WorldState* s : states) links.push_back(LinkPoses(*impl_->world, *s));
  std::vector<int64_t> out = impl_->Run(X_WC, false, &links, &state_of);
  if (!links.empty()) impl_->X_WL = links.back();
  return out;
}

int64_t InfoGain::Commit(const Iso3& X_WC) { return impl_->Run({X_WC}, true).front(); }

}  // namespace articover::gpu
