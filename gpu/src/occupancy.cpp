// Occupancy by rendering (see articover/gpu/occupancy.h for the rule).
#include <Eigen/Geometry>
#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "articover/core/error.h"
#include "articover/gpu/context.h"
#include "articover/gpu/occupancy.h"
#include "gl/gl.h"
#include "occupancy.h"

namespace articover::gpu {

struct OccupancyRenderer::Impl {
  GlContext* ctx = nullptr;
  gl::Program fill, edges;
  struct MeshGpu {
    gl::VertexArray vao;
    gl::Buffer vbo, ibo;
    GLsizei index_count = 0;
  };
  std::vector<MeshGpu> meshes;  // per World::meshes entry (empty if never an obstacle)
  // Obstacle geometries in groups: group 0 holds those of the static links (no movable joint
  // between them and the root: their poses never change), group 1 + k those of the k-th
  // movable link. Occupancy is an OR over draws (no depth test, no blending), so the grid is
  // the OR of the groups' grids, and a group's grid depends only on its links' poses.
  std::vector<std::vector<const Geometry*>> group_draws;
  std::vector<std::vector<int>> group_links;
  // Per (group, poses of its links): the occupied cells of that group alone. A planner step
  // asks for one grid per articulation configuration, which differ in one or two objects:
  // only their links are drawn again (docs/performance-log.md, optimisation log).
  struct Key {
    int group = 0;
    std::vector<double> poses;  // 16 per link of the group (column-major X_WL); empty: static
    bool operator<(const Key& o) const {
      return std::tie(group, poses) < std::tie(o.group, o.poses);
    }
  };
  std::map<Key, std::vector<int32_t>> cache;
  size_t cached_cells = 0;
  static constexpr size_t kMaxCachedCells = size_t(8) << 20;  // 32 MiB of cell indices
  GridGeometry cache_grid;
  double cache_band_min = 0.0, cache_band_max = 0.0;
  int width = 0, height = 0;
  gl::Texture target;  // R8
  gl::Framebuffer fbo;

  // Draws `draws` (both passes) into the cleared target and returns the occupied cells.
  std::vector<int32_t> DrawAndRead(const std::vector<const Geometry*>& draws,
                                   const std::vector<Iso3>& X_WL, const Eigen::Matrix4d& N_W);
};

OccupancyRenderer::OccupancyRenderer(GlContext* ctx, const World& world)
    : world_(&world), impl_(std::make_unique<Impl>()) {
  if (ctx == nullptr) throw EnvironmentError("occupancy rendering needs a GLES context");
  ctx->MakeCurrent();
  if (!ctx->caps().geometry_shader) {
    throw EnvironmentError("occupancy rendering needs geometry shaders (GLES 3.2); " +
                           ctx->caps().Describe());
  }
  Impl& m = *impl_;
  m.ctx = ctx;
  m.fill = gl::Program::Build({"occupancy.vert", "occupancy.frag"});
  m.edges = gl::Program::Build({"occupancy.vert", "occupancy_edges.geom", "occupancy.frag"});
  m.meshes.resize(world.meshes.size());
  // Group of each link: 0 when every joint from the root to it is fixed.
  std::vector<int> link_group(world.links.size(), -1);
  m.group_draws.emplace_back();
  m.group_links.emplace_back();
  std::function<int(int)> group_of = [&](int link) -> int {
    int& gr = link_group[size_t(link)];
    if (gr >= 0) return gr;
    const int j = world.links[size_t(link)].parent_joint;
    if (j < 0) {
      gr = 0;
    } else {
      const Joint& joint = world.joints[size_t(j)];
      const int parent = group_of(joint.parent_link);
      if (joint.type == JointType::kFixed && parent == 0) {
        gr = 0;
      } else {
        gr = int(m.group_draws.size());
        m.group_draws.emplace_back();
        m.group_links.push_back({link});
      }
    }
    return gr;
  };
  for (size_t l = 0; l < world.links.size(); ++l) {
    if (group_of(int(l)) == 0) m.group_links[0].push_back(int(l));
  }
  std::vector<uint8_t> needed(world.meshes.size(), 0);
  for (const Geometry& g : world.geometries) {
    if (g.role != GeometryRole::kObstacle) continue;
    ARTICOVER_CHECK(g.mesh >= 0 && g.mesh < static_cast<int>(world.meshes.size()));
    ARTICOVER_CHECK(g.link >= 0 && g.link < static_cast<int>(world.links.size()));
    needed[g.mesh] = 1;
    m.group_draws[size_t(link_group[size_t(g.link)])].push_back(&g);
  }
  for (size_t i = 0; i < world.meshes.size(); ++i) {
    if (!needed[i] || world.meshes[i].indices.empty()) continue;
    const TriangleMesh& mesh = world.meshes[i];
    Impl::MeshGpu& gm = m.meshes[i];
    gm.vao = gl::VertexArray::Create();
    glBindVertexArray(gm.vao.id());
    gm.vbo = gl::Buffer::Create(GL_ARRAY_BUFFER, mesh.positions.size() * sizeof(Vec3f),
                                mesh.positions.data());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vec3f), nullptr);
    gm.ibo = gl::Buffer::Create(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.size() * sizeof(uint32_t),
                                mesh.indices.data());
    gm.index_count = static_cast<GLsizei>(mesh.indices.size() / 3 * 3);
    glBindVertexArray(0);
  }
  gl::Check("gpu/costmap/occupancy upload");
}

OccupancyRenderer::~OccupancyRenderer() = default;

OccupancyGrid OccupancyRenderer::Render(const WorldState& state, const GridGeometry& g,
                                        const HeightBand& band) {
  Impl& m = *impl_;
  m.ctx->MakeCurrent();
  const Capabilities& caps = m.ctx->caps();
  if (g.width <= 0 || g.height <= 0) throw InputError("", "grid", "empty grid (0 cells)");
  if (g.width > caps.max_texture_size || g.height > caps.max_texture_size) {
    throw InputError("", "grid",
                     std::to_string(g.width) + " x " + std::to_string(g.height) +
                         " cells exceed GL_MAX_TEXTURE_SIZE " +
                         std::to_string(caps.max_texture_size) + " of " + caps.renderer +
                         " (use a coarser resolution)");
  }
  if (!(band.max_m > band.min_m)) {
    throw InputError(world_->source.string(), "robot.height_band",
                     "max (" + std::to_string(band.max_m) + " m) must exceed min (" +
                         std::to_string(band.min_m) + " m)");
  }
  if (m.width != g.width || m.height != g.height) {
    m.target = gl::Texture::Create2D(GL_R8, g.width, g.height);
    m.fbo = gl::Framebuffer::Create();
    m.fbo.AttachColor(m.target, 0);
    m.fbo.CheckComplete("gpu/costmap/occupancy");
    m.width = g.width;
    m.height = g.height;
  }
  // NDC <- world, in double: x, y over the grid (plus the tie-avoiding shift), z over the band.
  Eigen::Matrix4d N_W = Eigen::Matrix4d::Identity();
  const double ex = g.width * g.resolution_m, ey = g.height * g.resolution_m;
  const double z_lo = band.min_m - detail::kBandToleranceM;
  const double ez = band.max_m + detail::kBandToleranceM - z_lo;
  N_W(0, 0) = 2.0 / ex;
  N_W(0, 3) = -2.0 * g.origin_m.x() / ex - 1.0 + 2.0 * detail::kRasterShiftCells / g.width;
  N_W(1, 1) = 2.0 / ey;
  N_W(1, 3) = -2.0 * g.origin_m.y() / ey - 1.0 + 2.0 * detail::kRasterShiftCells / g.height;
  N_W(2, 2) = 2.0 / ez;
  N_W(2, 3) = -2.0 * z_lo / ez - 1.0;
  const std::vector<Iso3> X_WL = LinkPoses(*world_, state);

  if (!(m.cache_grid == g) || m.cache_band_min != band.min_m || m.cache_band_max != band.max_m ||
      m.cached_cells > Impl::kMaxCachedCells) {
    m.cache.clear();
    m.cached_cells = 0;
    m.cache_grid = g;
    m.cache_band_min = band.min_m;
    m.cache_band_max = band.max_m;
  }
  OccupancyGrid grid(g, 0);
  for (size_t gr = 0; gr < m.group_draws.size(); ++gr) {
    if (m.group_draws[gr].empty()) continue;
    Impl::Key key;
    key.group = int(gr);
    if (gr != 0) {
      for (int l : m.group_links[gr]) {
        const Eigen::Matrix4d& M = X_WL[size_t(l)].matrix();
        key.poses.insert(key.poses.end(), M.data(), M.data() + 16);
      }
    }
    auto it = m.cache.find(key);
    if (it == m.cache.end()) {
      std::vector<int32_t> cells = m.DrawAndRead(m.group_draws[gr], X_WL, N_W);
      m.cached_cells += cells.size() + 1;
      it = m.cache.emplace(std::move(key), std::move(cells)).first;
    }
    for (int32_t c : it->second) grid.data[size_t(c)] = 1;
  }
  return grid;
}

std::vector<int32_t> OccupancyRenderer::Impl::DrawAndRead(const std::vector<const Geometry*>& draws,
                                                          const std::vector<Iso3>& X_WL,
                                                          const Eigen::Matrix4d& N_W) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);  // both windings: meshes may face either way
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DITHER);
  glDisable(GL_RASTERIZER_DISCARD);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glLineWidth(1.0f);
  glClearColor(0.f, 0.f, 0.f, 0.f);
  glClear(GL_COLOR_BUFFER_BIT);
  for (gl::Program* prog : {&fill, &edges}) {
    prog->Use();
    for (const Geometry* geo : draws) {
      const MeshGpu& gm = meshes[geo->mesh];
      if (gm.index_count == 0) continue;
      const Eigen::Matrix4f M_NL = (N_W * X_WL[geo->link].matrix()).cast<float>();
      prog->Set("u_M_NL", M_NL);
      glBindVertexArray(gm.vao.id());
      glDrawElements(GL_TRIANGLES, gm.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
  glBindVertexArray(0);
  gl::Check("gpu/costmap/occupancy draw");

  std::vector<uint8_t> rgba(static_cast<size_t>(width) * height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Check("gpu/costmap/occupancy readback");
  std::vector<int32_t> cells;
  for (size_t i = 0; i < rgba.size() / 4; ++i) {
    if (rgba[4 * i] > 0) cells.push_back(int32_t(i));
  }
  return cells;
}

}  // namespace articover::gpu
