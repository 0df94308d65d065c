// Alg. 5: semantic spherical panoramas (see articover/gpu/panorama.h).
#include "articover/gpu/panorama.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "cube_faces.h"
#include "gl/gl.h"
#include "scene_gpu.h"

namespace articover::gpu {

namespace {

using detail::FaceBasis;
FaceBasis Basis(int face) { return detail::CubeFaceBasis(face); }

// A pixel of the cube faces and the equirectangular target: class c (PanoramaClass, 0..3) and
// value v (texel id, grid cell, -(link + 2) or -1) in one R32I texel, v * 4 + c; decoded as
// c = p & 3, v = p >> 2 (PackPanoramaPixel in shaders/common.glsl).
constexpr int64_t kMaxPackedValue = (int64_t(1) << 29) - 1;
constexpr int32_t PackPixel(int32_t c, int32_t v) { return v * 4 + c; }
static_assert((PackPixel(0, -1) & 3) == 0 && (PackPixel(0, -1) >> 2) == -1);
static_assert((PackPixel(3, int32_t(kMaxPackedValue)) & 3) == 3 &&
              (PackPixel(3, int32_t(kMaxPackedValue)) >> 2) == kMaxPackedValue);
static_assert((PackPixel(2, -(int32_t(kMaxPackedValue) + 1)) >> 2) == -(kMaxPackedValue + 1));
// The clear value of a cube face not drawn again (RenderUpdate): class 0 with the value
// -(kMaxPackedValue + 1), which no drawn pixel has (links stay below kMaxPackedValue - 2).
constexpr int32_t kStalePixel = PackPixel(0, -int32_t(kMaxPackedValue) - 1);
static_assert(kStalePixel == std::numeric_limits<int32_t>::min());

}  // namespace

void PanoramaParams::Validate() const {
  if (width_px < 2 || width_px % 2 != 0 || width_px > 16384) {
    throw InputError("", "panorama",
                     "width_px must be even and in [2, 16384], got " + std::to_string(width_px));
  }
  if (face_px < 0 || face_px > 8192) {
    throw InputError("", "panorama",
                     "face_px must be in [0, 8192], got " + std::to_string(face_px));
  }
  if (!(near_m > 0.0) || !(far_m > near_m) || !std::isfinite(far_m)) {
    throw InputError("", "panorama", "need 0 < near_m < far_m (finite)");
  }
}

Eigen::Vector3d PanoramaDirection(double col, double row, int width, int height) {
  const double lon = std::numbers::pi - 2.0 * std::numbers::pi * col / width;
  const double lat = 0.5 * std::numbers::pi - std::numbers::pi * row / height;
  return {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
}

Eigen::Vector2d PanoramaPixel(const Eigen::Vector3d& dir, int width, int height) {
  const Eigen::Vector3d d = dir.normalized();
  const double lon = std::atan2(d.y(), d.x());
  const double lat = std::asin(std::clamp(d.z(), -1.0, 1.0));
  double col = (std::numbers::pi - lon) / (2.0 * std::numbers::pi) * width;
  if (col >= width) col -= width;
  return {col, (0.5 * std::numbers::pi - lat) / std::numbers::pi * height};
}

CubeTexel CubeFaceLookup(const Eigen::Vector3d& r) {
  const double ax = std::abs(r.x()), ay = std::abs(r.y()), az = std::abs(r.z());
  int face;
  if (ax >= ay && ax >= az) {
    face = r.x() >= 0 ? 0 : 1;
  } else if (ay >= az) {
    face = r.y() >= 0 ? 2 : 3;
  } else {
    face = r.z() >= 0 ? 4 : 5;
  }
  const FaceBasis b = Basis(face);
  const double ma = b.A.dot(r);
  CubeTexel t;
  t.face = face;
  t.s = 0.5 * (b.S.dot(r) / ma + 1.0);
  t.t = 0.5 * (b.T.dot(r) / ma + 1.0);
  return t;
}

Eigen::Vector3d CubeTexelDirection(int face, int i, int j, int n) {
  const FaceBasis b = Basis(face);
  const double sc = 2.0 * (i + 0.5) / n - 1.0, tc = 2.0 * (j + 0.5) / n - 1.0;
  // S, T, A are orthonormal: r = sc S + tc T + A.
  return (sc * b.S + tc * b.T + b.A).normalized();
}

std::vector<int64_t> RoiTexelOffsets(const World& world) {
  std::vector<int64_t> off = {0};
  for (const RoiSurface& r : world.rois)
    off.push_back(off.back() + int64_t(r.texture_width) * r.texture_height);
  return off;
}

namespace {

// The ROI of a global texel id t: the last ROI whose offset is <= t (RoiTexelOffsets: n + 1
// offsets), or SIZE_MAX below the first. Neighbouring pixels mostly show the same ROI, so the
// previous answer's range is tried before the binary search.
class RoiOfTexel {
 public:
  explicit RoiOfTexel(const std::vector<int64_t>& offsets) : off_(offsets) {}
  size_t operator()(int64_t t) {
    if (last_ < off_.size() - 1 && off_[last_] <= t && t < off_[last_ + 1]) return last_;
    last_ = size_t(std::upper_bound(off_.begin(), off_.end(), t) - off_.begin()) - 1;
    return last_;
  }

 private:
  const std::vector<int64_t>& off_;
  size_t last_ = SIZE_MAX;
};

}  // namespace

void Reclassify(const World& world, const CoverageState& coverage, Panorama* p) {
  coverage.CheckShape(world);
  const std::vector<int64_t> off = RoiTexelOffsets(world);
  RoiOfTexel roi_of(off);
  for (size_t k = 0; k < p->classes.size(); ++k) {
    const int32_t t = p->texels[k];
    if (t < 0) continue;
    const size_t r = roi_of(t);
    ARTICOVER_CHECK(r < world.rois.size());
    p->classes[k] =
        uint8_t(coverage.observed[r][size_t(t - off[r])] ? PanoramaClass::kRoiObserved
                                                         : PanoramaClass::kRoiUnobserved);
  }
}

Image PanoramaImage(const Panorama& p) {
  Image img(p.width, p.height);
  for (int r = 0; r < p.height; ++r) {
    for (int c = 0; c < p.width; ++c) {
      uint8_t* px = img.pixel(c, r);
      px[3] = 255;
      switch (p.ClassAt(c, r)) {
        case PanoramaClass::kRoiUnobserved:
          px[0] = 220, px[1] = 30, px[2] = 30;
          break;
        case PanoramaClass::kRoiObserved:
          px[0] = 40, px[1] = 200, px[2] = 60;
          break;
        case PanoramaClass::kReachable: {
          const int32_t cell = p.CellAt(c, r);
          // A checkerboard of cells (index parity and a coarse hash) keeps the grid visible.
          const bool odd = cell >= 0 && ((cell ^ (cell >> 7)) & 1);
          px[0] = 60, px[1] = odd ? 110 : 140, px[2] = odd ? 200 : 235;
          break;
        }
        default:
          px[0] = 45, px[1] = 45, px[2] = 50;
      }
    }
  }
  return img;
}

struct PanoramaRenderer::Impl {
  const World* world = nullptr;
  GridGeometry grid;
  PanoramaParams params;
  int face_px = 0;
  std::unique_ptr<SceneGpu> scene;
  gl::Program depth_program, scene_program, equirect_program;
  gl::Texture cube;  // R32I cube map of packed pixels (PackPanoramaPixel, shaders/common.glsl)
  gl::Renderbuffer depth;
  gl::Framebuffer face_fbo;
  gl::Texture equirect;  // R32I W x H, packed pixels
  gl::Framebuffer equirect_fbo;
  gl::VertexArray empty_vao;
  // Reachable quads (world frame).
  gl::VertexArray reach_vao;
  gl::Buffer reach_positions, reach_uvs;
  GLsizei reach_vertices = 0;
  std::vector<Iso3> X_WL;
  std::vector<int64_t> texel_offsets;
  std::vector<int32_t> readback, scratch;  // the equirectangular target's packed pixels

  Eigen::Matrix4f FaceClip(int face, const Eigen::Vector3d& c) const {
    return detail::CubeFaceClip(face, c, params.near_m, params.far_m);
  }
  // World boxes of the depth chunks and ROIs at X_WL, for culling draws per face.
  std::vector<AlignedBox3> geometry_box_W, roi_box_W;
  void SetPoses(std::vector<Iso3> poses) {
    X_WL = std::move(poses);
    geometry_box_W = scene->DepthChunkBoxes(X_WL);
    roi_box_W.clear();
    for (const RoiSurface& r : world->rois)
      roi_box_W.push_back(detail::WorldBox(r.mesh.bounds(), X_WL[size_t(r.link)]));
  }
  // Per link: the link-frame boxes of its depth chunks and ROIs (FacesChangedBetween).
  std::vector<std::vector<AlignedBox3>> link_boxes_L;

  void AttachFace(int face) {
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
                           GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face), cube.id(), 0);
  }
  void DrawFace(int face, const Eigen::Vector3d& center_W);
  void Project();
  void Decode(const Panorama* previous, Panorama* out);
};

PanoramaRenderer::PanoramaRenderer(GlContext& ctx, const World& world, const GridGeometry& grid,
                                   const PanoramaParams& params)
    : impl_(std::make_unique<Impl>()) {
  params.Validate();
  Impl& m = *impl_;
  m.world = &world;
  m.grid = grid;
  m.params = params;
  m.face_px = params.face_px > 0 ? params.face_px : params.width_px / 2;
  ctx.MakeCurrent();
  {
    // Before any allocation: the cube faces and the equirectangular target must fit.
    GLint max_cube = 0;
    glGetIntegerv(GL_MAX_CUBE_MAP_TEXTURE_SIZE, &max_cube);
    const int max_tex = ctx.caps().max_texture_size;
    if (m.face_px > max_cube || m.face_px > max_tex || params.width_px > max_tex) {
      throw InputError("", "panorama",
                       "faces of " + std::to_string(m.face_px) + " px and a " +
                           std::to_string(params.width_px) + " x " +
                           std::to_string(params.width_px / 2) +
                           " panorama exceed this context's limits (GL_MAX_CUBE_MAP_TEXTURE_SIZE " +
                           std::to_string(max_cube) + ", GL_MAX_TEXTURE_SIZE " +
                           std::to_string(max_tex) + " on " + ctx.caps().renderer + ")");
    }
  }
  // A pixel packs its texel id or grid cell with the class into one int (v * 4 + class): ids
  // up to kMaxPackedValue fit.
  m.texel_offsets = RoiTexelOffsets(world);
  const int64_t texels = m.texel_offsets.back();
  if (texels > kMaxPackedValue + 1) {
    throw InputError(
        world.source.string(), "rois",
        std::to_string(texels) + " ROI texels in all: panorama texel ids must stay below 2^29");
  }
  if (grid.size() > kMaxPackedValue + 1) {
    throw InputError(world.source.string(), "grid",
                     std::to_string(grid.size()) +
                         " grid cells: panorama cell ids must stay below 2^29 (use a coarser "
                         "resolution)");
  }
  if (int64_t(world.links.size()) + 2 > kMaxPackedValue) {
    throw InputError(world.source.string(), "links", "too many links for panorama link ids");
  }
  m.scene = std::make_unique<SceneGpu>(world);
  m.depth_program = gl::Program::Build({"ig_depth.vert", "pano_obstacle.frag"});
  m.scene_program = gl::Program::Build({"pano_scene.vert", "pano_scene.frag"});
  m.equirect_program = gl::Program::Build({"fullscreen.vert", "pano_equirect.frag"});

  m.cube = gl::Texture::Create();
  glBindTexture(GL_TEXTURE_CUBE_MAP, m.cube.id());
  glTexStorage2D(GL_TEXTURE_CUBE_MAP, 1, GL_R32I, m.face_px, m.face_px);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
  m.depth = gl::Renderbuffer::Create(GL_DEPTH_COMPONENT32F, m.face_px, m.face_px);
  m.face_fbo = gl::Framebuffer::Create();
  glBindFramebuffer(GL_FRAMEBUFFER, m.face_fbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_CUBE_MAP_POSITIVE_X,
                         m.cube.id(), 0);
  m.face_fbo.AttachDepth(m.depth);
  m.face_fbo.CheckComplete("gpu/panorama/face_fbo");

  const int W = params.width_px, H = params.width_px / 2;
  m.equirect = gl::Texture::Create2D(GL_R32I, W, H);
  m.equirect_fbo = gl::Framebuffer::Create();
  m.equirect_fbo.AttachColor(m.equirect);
  m.equirect_fbo.CheckComplete("gpu/panorama/equirect_fbo");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  m.empty_vao = gl::VertexArray::Create();

  // Reachable planes as quads (two triangles each, both sides drawn).
  std::vector<Vec3f> pos;
  for (const ReachableSurface& r : world.reachable) {
    if (r.kind != ReachableSurface::Kind::kPlane || r.region.isEmpty()) continue;
    const float z = float(r.z_min);
    const Vec2 lo = r.region.min(), hi = r.region.max();
    const Vec3f a(float(lo.x()), float(lo.y()), z), b(float(hi.x()), float(lo.y()), z),
        c(float(hi.x()), float(hi.y()), z), d(float(lo.x()), float(hi.y()), z);
    for (const Vec3f& v : {a, b, c, a, c, d}) pos.push_back(v);
  }
  m.reach_vertices = GLsizei(pos.size());
  m.reach_vao = gl::VertexArray::Create();
  glBindVertexArray(m.reach_vao.id());
  if (!pos.empty()) {
    m.reach_positions =
        gl::Buffer::Create(GL_ARRAY_BUFFER, GLsizeiptr(pos.size() * sizeof(Vec3f)), pos.data());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  }
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  m.SetPoses(LinkPoses(world, WorldState::Initial(world)));
  m.link_boxes_L = m.scene->LinkBoxes();
  gl::Check("gpu/panorama/init");
}

PanoramaRenderer::~PanoramaRenderer() = default;

void PanoramaRenderer::SetState(const WorldState& state) {
  impl_->SetPoses(LinkPoses(*impl_->world, state));
}

void PanoramaRenderer::SetCoverage(const CoverageState& coverage) {
  coverage.CheckShape(*impl_->world);
  impl_->scene->UploadCoverage(coverage);
}

Panorama PanoramaRenderer::Render(const Eigen::Vector3d& center_W) {
  Panorama p;
  Render(center_W, &p);
  return p;
}

// One cube face into the cube map (the face framebuffer bound, its viewport set).
void PanoramaRenderer::Impl::DrawFace(int face, const Eigen::Vector3d& center_W) {
  AttachFace(face);
  const Eigen::Matrix4f clip = FaceClip(face, center_W);
  // The face mapping may be a mirror image: keep gl_FrontFacing meaning "front". A usual GL
  // camera (x right, y up, w = -z_eye) has S . (T x A) = -1 with counter-clockwise fronts.
  const FaceBasis b = Basis(face);
  const double det = b.S.dot(b.T.cross(b.A));
  glFrontFace(det < 0 ? GL_CCW : GL_CW);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  const GLint clear_value[4] = {PackPixel(0, -1), 0, 0, 0};  // class 0, no link
  glClearBufferiv(GL_COLOR, 0, clear_value);
  glClear(GL_DEPTH_BUFFER_BIT);
  // Obstacles: class 0, and the link of movable ones (shaders/pano_obstacle.frag).
  // Chunks that cannot land on this face are skipped (identical pixels, fewer draw calls).
  std::vector<bool> keep(geometry_box_W.size());
  for (size_t k = 0; k < keep.size(); ++k)
    keep[k] = detail::CubeFaceMayCover(face, center_W, geometry_box_W[k], params.far_m);
  // Back faces of closed meshes may go (SceneGpu::DepthCulling; a face's points in front
  // of its near plane lie within sqrt(3) near of the centre).
  SceneGpu::DepthCulling culling;
  culling.eye_W = center_W;
  culling.clearance_m = 1.01 * std::sqrt(3.0) * params.near_m;
  // Only the movable links' fragments need their link written (Panorama::links_seen is
  // about links that can move); the static ones keep the clear value, class 0.
  scene->DrawVisualDepth(X_WL, clip, depth_program, keep, &culling, true);
  // ROI surfaces (both sides; the shader gives back faces class 0).
  scene_program.Use();
  scene_program.Set("u_kind", 1);
  DrawOptions rois;
  rois.cull_back_faces = false;
  rois.polygon_offset = true;
  std::vector<bool> roi_only(roi_box_W.size());
  for (size_t r = 0; r < roi_only.size(); ++r)
    roi_only[r] = detail::CubeFaceMayCover(face, center_W, roi_box_W[r], params.far_m);
  scene->DrawRois(
      X_WL, clip, scene_program, rois,
      [&](int roi) { scene_program.Set("u_offset", int(texel_offsets[size_t(roi)])); }, roi_only);
  // Reachable surfaces.
  if (reach_vertices > 0) {
    scene_program.Use();
    scene_program.Set("u_kind", 3);
    scene_program.Set("u_model", Eigen::Matrix4f(Eigen::Matrix4f::Identity()));
    scene_program.Set("u_view_proj", clip);
    scene_program.Set("u_grid_origin_m", Eigen::Vector2f(grid.origin_m.cast<float>()));
    scene_program.Set("u_grid_resolution_m", float(grid.resolution_m));
    scene_program.Set("u_grid_size", Eigen::Vector2i(grid.width, grid.height));
    glBindVertexArray(reach_vao.id());
    glDrawArrays(GL_TRIANGLES, 0, reach_vertices);
    glBindVertexArray(0);
  }
}

// The equirectangular projection of the cube map, read back into `readback`.
void PanoramaRenderer::Impl::Project() {
  const int W = params.width_px, H = W / 2;
  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, equirect_fbo.id());
  glViewport(0, 0, W, H);
  equirect_program.Use();
  equirect_program.Set("u_cube", 0);
  equirect_program.Set("u_size", Eigen::Vector2i(W, H));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_CUBE_MAP, cube.id());
  glBindVertexArray(empty_vao.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
  // Kept buffers: a fresh one costs page faults on every render.
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  gl::ReadIntegerPixels(W, H, 1, GL_INT, &readback, &scratch);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glEnable(GL_DEPTH_TEST);
  gl::Check("gpu/panorama/equirect");
}

// Unpacks `readback` into *out; a kStalePixel pixel takes every field of previous's pixel
// (RenderUpdate). links_seen comes from the unpacked pixels either way.
void PanoramaRenderer::Impl::Decode(const Panorama* previous, Panorama* out) {
  const int W = params.width_px, H = W / 2;
  Panorama& p = *out;
  p.width = W;
  p.height = H;
  const size_t n = size_t(W) * H;
  p.classes.resize(n);
  p.cells.resize(n);
  p.texels.resize(n);
  p.links.resize(n);
  const int nlinks = int(world->links.size());
  for (size_t k = 0; k < n; ++k) {
    const int32_t packed = readback[k];
    if (packed == kStalePixel && previous != nullptr) {
      p.classes[k] = previous->classes[k];
      p.cells[k] = previous->cells[k];
      p.texels[k] = previous->texels[k];
      p.links[k] = previous->links[k];
      continue;
    }
    const uint8_t c = uint8_t(packed & 3);
    const int32_t v = packed >> 2;  // arithmetic: the value's sign comes back
    p.classes[k] = c;
    p.cells[k] = c == uint8_t(PanoramaClass::kReachable) ? v : -1;
    const bool is_roi =
        c == uint8_t(PanoramaClass::kRoiUnobserved) || c == uint8_t(PanoramaClass::kRoiObserved);
    p.texels[k] = is_roi ? v : -1;
    p.links[k] = c == 0 && v <= -2 && -(v + 2) < nlinks ? -(v + 2) : -1;
  }
  p.links_seen.assign(size_t(nlinks), 0);
  std::vector<uint8_t> roi_seen(world->rois.size(), 0);
  RoiOfTexel roi_of(texel_offsets);
  for (size_t k = 0; k < n; ++k) {
    if (p.texels[k] >= 0) {
      const size_t roi = roi_of(p.texels[k]);
      if (roi < roi_seen.size()) roi_seen[roi] = 1;
    }
    if (p.links[k] >= 0) p.links_seen[size_t(p.links[k])] = 1;
  }
  for (size_t r = 0; r < roi_seen.size(); ++r) {
    if (roi_seen[r]) p.links_seen[size_t(world->rois[r].link)] = 1;
  }
}

void PanoramaRenderer::Render(const Eigen::Vector3d& center_W, Panorama* out) {
  ARTICOVER_CHECK(out != nullptr);
  Impl& m = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, m.face_fbo.id());
  glViewport(0, 0, m.face_px, m.face_px);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  for (int face = 0; face < 6; ++face) m.DrawFace(face, center_W);
  glFrontFace(GL_CCW);
  gl::Check("gpu/panorama/cube");
  m.Project();
  m.Decode(nullptr, out);
}

uint8_t PanoramaRenderer::FacesChangedBetween(const Eigen::Vector3d& center_W,
                                              const std::vector<Iso3>& X_a,
                                              const std::vector<Iso3>& X_b) const {
  const Impl& m = *impl_;
  ARTICOVER_CHECK(X_a.size() == m.link_boxes_L.size() && X_b.size() == X_a.size());
  return detail::CubeFacesChanged(center_W, m.link_boxes_L, X_a, X_b, m.params.far_m);
}

void PanoramaRenderer::RenderUpdate(const Eigen::Vector3d& center_W, const Panorama& previous,
                                    uint8_t faces, Panorama* out) {
  ARTICOVER_CHECK(out != nullptr && out != &previous);
  Impl& m = *impl_;
  const int W = m.params.width_px;
  ARTICOVER_CHECK(previous.width == W && previous.height == W / 2);
  ARTICOVER_CHECK(previous.links.size() == size_t(W) * (W / 2));
  glBindFramebuffer(GL_FRAMEBUFFER, m.face_fbo.id());
  glViewport(0, 0, m.face_px, m.face_px);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  for (int face = 0; face < 6; ++face) {
    if (faces & (1u << face)) {
      m.DrawFace(face, center_W);
    } else {
      // A face not drawn again holds kStalePixel: its pixels come from `previous`.
      m.AttachFace(face);
      const GLint stale[4] = {kStalePixel, 0, 0, 0};
      glClearBufferiv(GL_COLOR, 0, stale);
    }
  }
  glFrontFace(GL_CCW);
  gl::Check("gpu/panorama/cube_update");
  m.Project();
  m.Decode(&previous, out);
}

}  // namespace articover::gpu
