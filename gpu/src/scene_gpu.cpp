#include "scene_gpu.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <tuple>

#include "articover/core/error.h"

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

// Whether a link-frame box lies entirely outside the clip volume of view_proj * X_WL.
bool OutsideClipL(const Eigen::Matrix4f& view_proj, const Iso3& X_WL, const AlignedBox3& box_L) {
  if (box_L.isEmpty()) return true;
  const Eigen::Matrix4d M = view_proj.cast<double>() * X_WL.matrix();
  uint32_t all_out = 0x3f;  // bit p: every corner so far violates plane p
  for (int k = 0; k < 8 && all_out != 0; ++k) {
    const Eigen::Vector4d q = M * box_L.corner(AlignedBox3::CornerType(k)).homogeneous();
    uint32_t out = 0;
    for (int a = 0; a < 3; ++a) {
      if (q[a] < -q[3]) out |= 1u << (2 * a);
      if (q[a] > q[3]) out |= 1u << (2 * a + 1);
    }
    all_out &= out;
  }
  return all_out != 0;
}

}  // namespace

bool ClosedSolid(const TriangleMesh& mesh, std::vector<uint32_t>* indices) {
  const size_t nt = mesh.indices.size() / 3;
  if (nt == 0) return false;
  // Weld equal positions (meshes often repeat a corner per face for their normals).
  std::map<std::tuple<float, float, float>, uint32_t> ids;
  std::vector<uint32_t> weld(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3f& p = mesh.positions[v];
    weld[v] = ids.emplace(std::make_tuple(p.x(), p.y(), p.z()), uint32_t(ids.size())).first->second;
  }
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  std::vector<uint32_t> parent(ids.size());
  std::iota(parent.begin(), parent.end(), 0u);
  std::function<uint32_t(uint32_t)> find = [&](uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t w[3] = {weld[mesh.indices[3 * t]], weld[mesh.indices[3 * t + 1]],
                           weld[mesh.indices[3 * t + 2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) return false;
    for (int e = 0; e < 3; ++e) {
      if (++directed[{w[e], w[(e + 1) % 3]}] > 1) return false;
      parent[find(w[e])] = find(w[(e + 1) % 3]);
    }
  }
  for (const auto& [edge, count] : directed) {
    const auto it = directed.find({edge.second, edge.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  // Signed volume per component (about any origin: the surface is closed).
  std::map<uint32_t, double> volume;
  for (size_t t = 0; t < nt; ++t) {
    const Vec3 a = mesh.positions[mesh.indices[3 * t]].cast<double>(),
               b = mesh.positions[mesh.indices[3 * t + 1]].cast<double>(),
               c = mesh.positions[mesh.indices[3 * t + 2]].cast<double>();
    volume[find(weld[mesh.indices[3 * t]])] += a.dot(b.cross(c)) / 6.0;
  }
  for (const auto& [root, v] : volume) {
    if (!(std::abs(v) > 0.0)) return false;  // flat or cancelling: not a solid
  }
  indices->resize(nt * 3);
  for (size_t t = 0; t < nt; ++t) {
    const bool flip = volume[find(weld[mesh.indices[3 * t]])] < 0.0;
    (*indices)[3 * t] = mesh.indices[3 * t];
    (*indices)[3 * t + 1] = mesh.indices[3 * t + (flip ? 2 : 1)];
    (*indices)[3 * t + 2] = mesh.indices[3 * t + (flip ? 1 : 2)];
  }
  return true;
}

bool OutsideClip(const Eigen::Matrix4f& view_proj, const AlignedBox3& box_W) {
  return OutsideClipL(view_proj, Iso3::Identity(), box_W);
}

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
  for (const TriangleMesh& m : world.meshes) {
    meshes_.push_back(Upload(m));
    mesh_box_L_.push_back(m.bounds());
  }
  BuildDepthChunks();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (const RoiSurface& r : world.rois) {
    ARTICOVER_CHECK(r.texture_width > 0 && r.texture_height > 0);
    ARTICOVER_CHECK(r.texel_mask.size() == size_t(r.texture_width) * size_t(r.texture_height));
    Roi roi;
    roi.mesh = Upload(r.mesh);
    roi.width = r.texture_width;
    roi.height = r.texture_height;
    roi.box_L = r.mesh.bounds();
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

void SceneGpu::BuildDepthChunks() {
  // Per link: whether a non-fixed joint lies between it and the root.
  std::vector<int8_t> movable(world_.links.size(), -1);
  std::function<bool(int)> is_movable = [&](int link) -> bool {
    int8_t& v = movable[size_t(link)];
    if (v < 0) {
      const int j = world_.links[size_t(link)].parent_joint;
      v = j >= 0 && (world_.joints[size_t(j)].type != JointType::kFixed ||
                     is_movable(world_.joints[size_t(j)].parent_link));
    }
    return v == 1;
  };
  // Per mesh: its outward-oriented indices when it is a closed surface.
  std::vector<int8_t> closed(world_.meshes.size(), -1);  // -1 unknown, 0 open, 1 closed
  std::vector<std::vector<uint32_t>> solid(world_.meshes.size());
  // (link, closed, cell) -> geometries, in World::geometries order.
  std::map<std::tuple<int, int, int64_t, int64_t, int64_t>, std::vector<size_t>> cells;
  for (size_t k = 0; k < world_.geometries.size(); ++k) {
    const Geometry& g = world_.geometries[k];
    const TriangleMesh& m = world_.meshes[size_t(g.mesh)];
    if (!g.visual || m.indices.size() < 3) continue;
    if (closed[size_t(g.mesh)] < 0)
      closed[size_t(g.mesh)] = ClosedSolid(m, &solid[size_t(g.mesh)]) ? 1 : 0;
    const Vec3 c = m.bounds().center() / kDepthChunkCellM;
    cells[{g.link, closed[size_t(g.mesh)], int64_t(std::floor(c.x())), int64_t(std::floor(c.y())),
           int64_t(std::floor(c.z()))}]
        .push_back(k);
  }
  struct Group {
    int link = 0;
    bool closed = false;
    std::vector<size_t> geometries;
  };
  std::vector<Group> order;
  for (auto& [key, list] : cells)
    order.push_back(Group{std::get<0>(key), std::get<1>(key) == 1, std::move(list)});
  // Chunks in the order of their first geometry (deterministic).
  std::sort(order.begin(), order.end(), [](const Group& a, const Group& b) {
    return a.geometries.front() < b.geometries.front();
  });
  std::vector<Vec3f> positions;
  std::vector<int32_t> links;
  std::vector<uint32_t> indices;
  for (const Group& group : order) {
    DepthChunk chunk;
    chunk.link = group.link;
    chunk.closed = group.closed;
    chunk.movable = is_movable(group.link);
    chunk.first_index = GLsizei(indices.size());
    for (size_t k : group.geometries) {
      const int mesh = world_.geometries[k].mesh;
      const TriangleMesh& m = world_.meshes[size_t(mesh)];
      const uint32_t base = uint32_t(positions.size());
      positions.insert(positions.end(), m.positions.begin(), m.positions.end());
      links.insert(links.end(), m.positions.size(), int32_t(group.link));
      chunk.mesh_boxes_L.push_back(m.bounds());
      chunk.box_L.extend(chunk.mesh_boxes_L.back());
      const std::vector<uint32_t>& src = group.closed ? solid[size_t(mesh)] : m.indices;
      const size_t n = src.size() / 3 * 3;
      for (size_t t = 0; t < n; ++t) indices.push_back(base + src[t]);
    }
    chunk.index_count = GLsizei(indices.size()) - chunk.first_index;
    depth_chunks_.push_back(std::move(chunk));
  }
  if (positions.empty()) {  // buffers of size 0 cannot be created everywhere
    positions.push_back(Vec3f::Zero());
    links.push_back(0);
  }
  if (indices.empty()) indices.push_back(0);
  chunks_vao_ = gl::VertexArray::Create();
  glBindVertexArray(chunks_vao_.id());
  chunk_positions_ = gl::Buffer::Create(
      GL_ARRAY_BUFFER, GLsizeiptr(positions.size() * sizeof(Vec3f)), positions.data());
  Attribute(0, 3, chunk_positions_);
  chunk_links_ =
      gl::Buffer::Create(GL_ARRAY_BUFFER, GLsizeiptr(links.size() * sizeof(int32_t)), links.data());
  glBindBuffer(GL_ARRAY_BUFFER, chunk_links_.id());
  glEnableVertexAttribArray(kAttrLink);
  glVertexAttribIPointer(kAttrLink, 1, GL_INT, 0, nullptr);
  chunk_indices_ = gl::Buffer::Create(
      GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(uint32_t)), indices.data());
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  link_poses_ =
      gl::Texture::Create2D(GL_RGBA32F, 4, GLsizei(std::max<size_t>(1, world_.links.size())));
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::Check("gpu/scene/depth_chunks");
}

void SceneGpu::UploadLinkPoses(const std::vector<Iso3>& X_WL) const {
  std::vector<float> f(X_WL.size() * 16);
  for (size_t l = 0; l < X_WL.size(); ++l) {
    const Eigen::Matrix4f m = ToMatrix4f(X_WL[l]);
    std::copy(m.data(), m.data() + 16, f.begin() + std::ptrdiff_t(16 * l));  // column-major
  }
  if (f == link_poses_floats_ || f.empty()) return;
  glActiveTexture(GL_TEXTURE0 + kLinkPoseUnit);
  glBindTexture(GL_TEXTURE_2D, link_poses_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 4, GLsizei(X_WL.size()), GL_RGBA, GL_FLOAT, f.data());
  glActiveTexture(GL_TEXTURE0);
  link_poses_floats_ = std::move(f);
  gl::Check("gpu/scene/link_poses");
}

std::vector<AlignedBox3> SceneGpu::DepthChunkBoxes(const std::vector<Iso3>& X_WL) const {
  ARTICOVER_CHECK(X_WL.size() == world_.links.size());
  std::vector<AlignedBox3> out;
  out.reserve(depth_chunks_.size());
  for (const DepthChunk& c : depth_chunks_) {
    AlignedBox3 b;
    for (int k = 0; k < 8; ++k)
      b.extend(X_WL[size_t(c.link)] * c.box_L.corner(AlignedBox3::CornerType(k)));
    out.push_back(b);
  }
  return out;
}

std::vector<std::vector<AlignedBox3>> SceneGpu::LinkBoxes() const {
  std::vector<std::vector<AlignedBox3>> out(world_.links.size());
  for (const DepthChunk& c : depth_chunks_) out[size_t(c.link)].push_back(c.box_L);
  for (const RoiSurface& r : world_.rois) out[size_t(r.link)].push_back(r.mesh.bounds());
  return out;
}

void SceneGpu::DrawVisualDepth(const std::vector<Iso3>& X_WL, const Eigen::Matrix4f& view_proj,
                               const gl::Program& program, const std::vector<bool>& keep,
                               const DepthCulling* culling, bool color_movable_only) const {
  ARTICOVER_CHECK(X_WL.size() == world_.links.size());
  ARTICOVER_CHECK(keep.empty() || keep.size() == depth_chunks_.size());
  ARTICOVER_CHECK(program.Uniform("u_link_poses") >= 0);
  UploadLinkPoses(X_WL);
  program.Use();
  program.Set("u_view_proj", view_proj);
  program.Set("u_link_poses", kLinkPoseUnit);
  glActiveTexture(GL_TEXTURE0 + kLinkPoseUnit);
  glBindTexture(GL_TEXTURE_2D, link_poses_.id());
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(chunks_vao_.id());
  const bool culling_before = glIsEnabled(GL_CULL_FACE) == GL_TRUE;
  if (culling_before) glDisable(GL_CULL_FACE);
  bool culling_on = false;
  GLboolean color_mask[4] = {GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE};
  if (color_movable_only) {
    glGetBooleanv(GL_COLOR_WRITEMASK, color_mask);
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  }
  // The pending run of consecutive chunks: indices [run_first, run_first + run_count).
  GLsizei run_first = 0, run_count = 0;
  const auto flush = [&] {
    if (run_count == 0) return;
    glDrawElements(GL_TRIANGLES, run_count, GL_UNSIGNED_INT,
                   reinterpret_cast<const void*>(uintptr_t(run_first) * sizeof(uint32_t)));
    run_count = 0;
  };
  // Pass 0 draws every chunk, or (color_movable_only) the static ones; pass 1 the movable ones.
  for (int pass = 0; pass < (color_movable_only ? 2 : 1); ++pass) {
    if (pass == 1) {
      flush();
      glColorMask(color_mask[0], color_mask[1], color_mask[2], color_mask[3]);
    }
    for (size_t c = 0; c < depth_chunks_.size(); ++c) {
      if (!keep.empty() && !keep[c]) continue;
      const DepthChunk& chunk = depth_chunks_[c];
      if (color_movable_only && chunk.movable != (pass == 1)) continue;
      if (chunk.index_count == 0) continue;
      const Iso3& X = X_WL[size_t(chunk.link)];
      if (OutsideClipL(view_proj, X, chunk.box_L)) continue;
      bool cull = culling != nullptr && chunk.closed;
      if (cull) {
        const Vec3 eye_L = X.inverse() * culling->eye_W;
        const double c2 = culling->clearance_m * culling->clearance_m;
        for (const AlignedBox3& b : chunk.mesh_boxes_L)
          cull = cull && b.squaredExteriorDistance(eye_L) > c2;
      }
      if (cull != culling_on) {
        flush();
        if (cull) {
          glEnable(GL_CULL_FACE);
          glCullFace(GL_BACK);
        } else {
          glDisable(GL_CULL_FACE);
        }
        culling_on = cull;
      }
      if (run_count > 0 && run_first + run_count == chunk.first_index) {
        run_count += chunk.index_count;
      } else {
        flush();
        run_first = chunk.first_index;
        run_count = chunk.index_count;
      }
    }
  }
  flush();
  if (culling_on != culling_before) {
    if (culling_before) {
      glEnable(GL_CULL_FACE);
    } else {
      glDisable(GL_CULL_FACE);
    }
  }
  glBindVertexArray(0);
  gl::Check("gpu/scene/draw_visual_depth");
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
    if (OutsideClipL(view_proj, X_WL[size_t(g.link)], mesh_box_L_[size_t(g.mesh)])) continue;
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
    if (OutsideClipL(view_proj, X_WL[size_t(world_.rois[i].link)], r.box_L)) continue;
    program.Set("u_model", ToMatrix4f(X_WL[size_t(world_.rois[i].link)]));
    SetIfPresent(program, "u_roi", int(i));
    SetIfPresent(program, "u_link", world_.rois[i].link);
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
