#include "articover/gpu/scene_renderer.h"

#include <cstring>

#include "articover/core/error.h"
#include "articover/gpu/camera.h"
#include "gl/gl.h"
#include "scene_gpu.h"

namespace articover::gpu {

namespace {
// Colours of the picture (linear 0..1; written as 8-bit without gamma).
const Eigen::Vector4f kBackground(0.08f, 0.08f, 0.10f, 1.0f);
constexpr float kAmbient = 0.3f;
// The scene's weight over the ROIs in the ROI-only picture.
constexpr float kFaintScene = 0.2f;
// The floor is drawn lighter than its material: halfway to white.
Vec3f FloorColor(const Vec3f& diffuse) { return 0.5f * (diffuse + Vec3f::Ones()); }
}  // namespace

struct SceneRenderer::Impl {
  GlContext& context;
  SceneGpu scene;
  gl::Program shaded = gl::Program::Build({"scene_shaded.vert", "scene_shaded.frag"});
  gl::Program roi = gl::Program::Build({"scene_roi.vert", "scene_roi.frag"});
  gl::Framebuffer fbo;
  gl::Renderbuffer color, depth;
  int width = 0, height = 0;
  bool rois_only = false;

  Impl(GlContext& c, const World& w) : context((c.MakeCurrent(), c)), scene(w) {}

  void Resize(int w, int h) {
    if (w == width && h == height && fbo) return;
    color = gl::Renderbuffer::Create(GL_RGBA8, w, h);
    depth = gl::Renderbuffer::Create(GL_DEPTH_COMPONENT24, w, h);
    fbo = gl::Framebuffer::Create();
    fbo.AttachColor(color);
    fbo.AttachDepth(depth);
    fbo.CheckComplete("gpu/render");
    width = w;
    height = h;
  }
};

SceneRenderer::SceneRenderer(GlContext& context, const World& world)
    : impl_(std::make_unique<Impl>(context, world)) {}

SceneRenderer::~SceneRenderer() = default;

const std::string& SceneRenderer::renderer() const { return impl_->context.caps().renderer; }

void SceneRenderer::SetRoisOnly(bool rois_only) { impl_->rois_only = rois_only; }

Image SceneRenderer::Render(const WorldState& state, const CoverageState& coverage) {
  return Render(state, coverage, CameraPose(state), impl_->scene.world().robot.camera);
}

Image SceneRenderer::Render(const WorldState& state, const CoverageState& coverage,
                            const Iso3& X_WC, const CameraIntrinsics& intrinsics) {
  ARTICOVER_CHECK(intrinsics.width > 0 && intrinsics.height > 0);
  ARTICOVER_CHECK(intrinsics.near_m > 0 && intrinsics.far_m > intrinsics.near_m);
  Impl& m = *impl_;
  m.context.MakeCurrent();
  m.Resize(intrinsics.width, intrinsics.height);
  m.scene.UploadCoverage(coverage);
  const World& world = m.scene.world();
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  const Eigen::Matrix4f view_proj = ViewProjection(X_WC, intrinsics).cast<float>();

  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo.id());
  glViewport(0, 0, m.width, m.height);
  glClearColor(kBackground.x(), kBackground.y(), kBackground.z(), kBackground.w());
  glClearDepthf(1.f);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  if (m.rois_only) {
    // ROIs first: their depth keeps the scene behind them out, the scene in front of them is
    // blended over them faintly (without depth writes, so that it hides nothing).
    m.scene.DrawRois(X_WL, view_proj, m.roi);
    glEnable(GL_BLEND);
    glBlendColor(0.f, 0.f, 0.f, kFaintScene);
    glBlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
    glDepthMask(GL_FALSE);
  }
  // Scene geometry: obstacles and visual-only parts in their material colour, the floor
  // lighter (DrawGeometry sets u_color from the material; the floor pass overrides it).
  m.shaded.Use();
  m.shaded.Set("u_camera_W", Vec3f(X_WC.translation().cast<float>()));
  m.shaded.Set("u_ambient", kAmbient);
  DrawOptions opt;
  opt.require_visual = true;
  m.scene.DrawGeometry(X_WL, view_proj, kRoleObstacle | kRoleVisualOnly, m.shaded, opt);
  for (const Geometry& g : world.geometries) {
    if (g.role != GeometryRole::kFloor || !g.visual) continue;
    // One floor draw per floor geometry with its lightened colour (usually a single quad).
    const SceneGpu::Mesh& mesh = m.scene.mesh(g.mesh);
    m.shaded.Set("u_model", ToMatrix4f(X_WL[size_t(g.link)]));
    m.shaded.Set("u_color", FloorColor(world.meshes[size_t(g.mesh)].material.diffuse));
    glBindVertexArray(mesh.vao.id());
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  gl::Check("gpu/render/geometry");

  // ROI surfaces last, one-sided, with a polygon offset over the surface they lie on.
  if (!m.rois_only) m.scene.DrawRois(X_WL, view_proj, m.roi);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);

  Image image(m.width, m.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<uint8_t> bottom_up(image.rgba.size());
  glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDisable(GL_DEPTH_TEST);
  gl::Check("gpu/render/readback");
  const size_t row = size_t(m.width) * 4;
  for (int y = 0; y < m.height; ++y) {
    std::memcpy(image.pixel(0, y), bottom_up.data() + size_t(m.height - 1 - y) * row, row);
  }
  return image;
}

}  // namespace articover::gpu
