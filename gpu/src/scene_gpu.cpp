#include "scene_gpu.h"

#include <algorithm>

#include "articover/sim/error.h"

namespace articover::gpu {

namespace {

std::vector<Vec3f> VertexNormals(const TriangleMesh& m) {
  std::vector<Vec3f> n(m.positions.size(), Vec3f::Zero());
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    // Unnormalised cross product: area-weighted.
    const Vec3f f = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    n[a] += f;
    n[b] += f;
    n[c] += f;
  }
  for (Vec3f& v : n) {
    const float len = v.norm();
    v = len > 0.f ? Vec3f(v / len) : Vec3f(0.f, 0.f, 1.f);
  }
  return n;
}

void Attribute(GLuint location, int components, const gl::Buffer& buffer) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
}

void SetIfPresent(const gl::Program& p, const char* name, int v) {
  if (p.Uniform(name) >= 0) p.Set(name, v);
}

}  // namespace

SceneGpu::Mesh SceneGpu::Upload(const TriangleMesh& m) {
  Mesh out;
  const size_t n = m.positions.size();
  for (uint32_t i : m.indices) ARTICOVER_CHECK(i < n);
  ARTICOVER_CHECK(m.normals.empty() || m.normals.size() == n);
  ARTICOVER_CHECK(m.uvs.empty() || m.uvs.size() == n);
  out.vao = gl::VertexArray::Create();
  glBindVertexArray(out.vao.id());
  // Eigen's Vector3f/Vector2f are tightly packed floats (no alignment padding), so the
  // std::vectors are directly the vertex arrays.
  static_assert(sizeof(Vec3f) == 3 * sizeof(float) && sizeof(Vec2f) == 2 * sizeof(float));
  out.positions =
      gl::Buffer::Create(GL_ARRAY_BUFFER, GLsizeiptr(n * sizeof(Vec3f)), m.positions.data());
  Attribute(0, 3, out.positions);
  const std::vector<Vec3f> normals = m.normals.empty() ? VertexNormals(m) : m.normals;
  out.normals = gl::Buffer::Create(GL_ARRAY_BUFFER, GLsizeiptr(n * sizeof(Vec3f)), normals.data());
  Attribute(1, 3, out.normals);
  const std::vector<Vec2f> uvs = m.uvs.empty() ? std::vector<Vec2f>(n, Vec2f::Zero()) : m.uvs;
  out.uvs = gl::Buffer::Create(GL_ARRAY_BUFFER, GLsizeiptr(n * sizeof(Vec2f)), uvs.data());
  Attribute(2, 2, out.uvs);
  // The element buffer binding is VAO state: bind it while the VAO is bound.
  out.indices = gl::Buffer::Create(
      GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(uint32_t)), m.indices.data());
  out.index_count = GLsizei(m.indices.size() / 3 * 3);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  gl::Check("gpu/scene/upload_mesh");
  return out;
}

SceneGpu::SceneGpu(const World& world) : world_(world) {
  meshes_.reserve(world.meshes.size());
  for (const TriangleMesh& m : world.meshes) meshes_.push_back(Upload(m));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (const RoiSurface& r : world.rois) {
    ARTICOVER_CHECK(r.texture_width > 0 && r.texture_height > 0);
    ARTICOVER_CHECK(r.texel_mask.size() == size_t(r.texture_width) * size_t(r.texture_height));
    Roi roi;
    roi.mesh = Upload(r.mesh);
    roi.width = r.texture_width;
    roi.height = r.texture_height;
    roi.mask = gl::Texture::Create2D(GL_R8UI, r.texture_width, r.texture_height);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, r.texture_width, r.texture_height, GL_RED_INTEGER,
                    GL_UNSIGNED_BYTE, r.texel_mask.data());
    roi.observed = gl::Texture::Create2D(GL_R32UI, r.texture_width, r.texture_height);
    rois_.push_back(std::move(roi));
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glBindTexture(GL_TEXTURE_2D, 0);
  ClearCoverage();
  gl::Check("gpu/scene/upload");
}

void SceneGpu::DrawGeometry(const std::vector<Iso3>& X_WL, const Eigen::Matrix4f& view_proj,
                            RoleMask roles, const gl::Program& program,
                            const DrawOptions& options) const {
  ARTICOVER_CHECK(X_WL.size() == world_.links.size());
  program.Use();
  program.Set("u_view_proj", view_proj);
  const bool has_color = program.Uniform("u_color") >= 0;
  for (size_t k = 0; k < world_.geometries.size(); ++k) {
    const Geometry& g = world_.geometries[k];
    if (!options.only.empty() && (k >= options.only.size() || !options.only[k])) continue;
    if (!(roles & RoleBit(g.role))) continue;
    if (options.require_visual && !g.visual) continue;
    if (options.require_collision && !g.collision) continue;
    const Mesh& m = meshes_[size_t(g.mesh)];
    if (m.index_count == 0) continue;
    program.Set("u_model", ToMatrix4f(X_WL[size_t(g.link)]));
    if (has_color) program.Set("u_color", world_.meshes[size_t(g.mesh)].material.diffuse);
    SetIfPresent(program, "u_role", int(g.role));
    glBindVertexArray(m.vao.id());
    glDrawElements(GL_TRIANGLES, m.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  gl::Check("gpu/scene/draw_geometry");
}

void SceneGpu::DrawRois(const std::vector<Iso3>& X_WL, const Eigen::Matrix4f& view_proj,
                        const gl::Program& program, const DrawOptions& options,
                        const std::function<void(int roi)>& before_draw,
                        const std::vector<bool>& only) const {
  ARTICOVER_CHECK(X_WL.size() == world_.links.size());
  program.Use();
  program.Set("u_view_proj", view_proj);
  SetIfPresent(program, "u_observed", 0);
  SetIfPresent(program, "u_mask", 1);
  if (options.cull_back_faces) {
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
  }
  if (options.polygon_offset) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    // Units only, no slope factor: a slope factor pulls ROI quads seen nearly edge-on several
    // centimetres towards the camera, so that closed ROIs showed through 18 mm fronts (and the
    // IG pass, which uses the same offset, over-counted them). ROIs are lifted a few mm above
    // the surface they lie on; one depth unit breaks the exact coplanar ties that remain.
    glPolygonOffset(0.f, -1.f);
  }
  for (size_t i = 0; i < rois_.size(); ++i) {
    if (!only.empty() && (i >= only.size() || !only[i])) continue;
    const Roi& r = rois_[i];
    if (r.mesh.index_count == 0) continue;
    program.Set("u_model", ToMatrix4f(X_WL[size_t(world_.rois[i].link)]));
    SetIfPresent(program, "u_roi", int(i));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, r.observed.id());
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, r.mask.id());
    glActiveTexture(GL_TEXTURE0);
    if (before_draw) before_draw(int(i));
    glBindVertexArray(r.mesh.vao.id());
    glDrawElements(GL_TRIANGLES, r.mesh.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, 0);
  if (options.cull_back_faces) glDisable(GL_CULL_FACE);
  if (options.polygon_offset) glDisable(GL_POLYGON_OFFSET_FILL);
  gl::Check("gpu/scene/draw_rois");
}

void SceneGpu::UploadCoverage(const CoverageState& coverage) {
  ARTICOVER_CHECK(coverage.observed.size() == rois_.size());
  std::vector<uint32_t> buf;
  for (size_t i = 0; i < rois_.size(); ++i) {
    const Roi& r = rois_[i];
    const auto& obs = coverage.observed[i];
    ARTICOVER_CHECK(obs.size() == size_t(r.width) * size_t(r.height));
    buf.assign(obs.begin(), obs.end());
    glBindTexture(GL_TEXTURE_2D, r.observed.id());
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, r.width, r.height, GL_RED_INTEGER, GL_UNSIGNED_INT,
                    buf.data());
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::Check("gpu/scene/upload_coverage");
}

void SceneGpu::ClearCoverage() {
  std::vector<uint32_t> zeros;
  for (const Roi& r : rois_) {
    zeros.assign(size_t(r.width) * size_t(r.height), 0u);
    glBindTexture(GL_TEXTURE_2D, r.observed.id());
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, r.width, r.height, GL_RED_INTEGER, GL_UNSIGNED_INT,
                    zeros.data());
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::Check("gpu/scene/clear_coverage");
}

CoverageState SceneGpu::DownloadCoverage() const {
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  CoverageState c;
  gl::Framebuffer fb = gl::Framebuffer::Create();
  std::vector<uint32_t> rgba;
  for (const Roi& r : rois_) {
    fb.AttachColor(r.observed);
    fb.CheckComplete("gpu/scene/download_coverage");
    rgba.resize(size_t(r.width) * size_t(r.height) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    // GL_RGBA_INTEGER + GL_UNSIGNED_INT is the one combination every ES 3 driver must accept for
    // unsigned integer colour buffers.
    glReadPixels(0, 0, r.width, r.height, GL_RGBA_INTEGER, GL_UNSIGNED_INT, rgba.data());
    std::vector<uint8_t> obs(size_t(r.width) * size_t(r.height));
    for (size_t k = 0; k < obs.size(); ++k) obs[k] = rgba[4 * k] != 0 ? 1 : 0;
    c.observed.push_back(std::move(obs));
  }
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previous));
  gl::Check("gpu/scene/download_coverage");
  return c;
}

void SceneGpu::BindObservedImage(int roi, GLuint unit, GLenum access) const {
  glBindImageTexture(unit, rois_[size_t(roi)].observed.id(), 0, GL_FALSE, 0, access, GL_R32UI);
}

}  // namespace articover::gpu
