// Occupancy by rendering (see articover/gpu/occupancy.h for the rule).
#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <vector>

#include "articover/gpu/context.h"
#include "articover/gpu/occupancy.h"
#include "articover/sim/error.h"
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
  std::vector<MeshGpu> meshes;         // per World::meshes entry (empty if never an obstacle)
  std::vector<const Geometry*> draws;  // obstacle geometries
  int width = 0, height = 0;
  gl::Texture target;  // R8
  gl::Framebuffer fbo;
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
  std::vector<uint8_t> needed(world.meshes.size(), 0);
  for (const Geometry& g : world.geometries) {
    if (g.role != GeometryRole::kObstacle) continue;
    ARTICOVER_CHECK(g.mesh >= 0 && g.mesh < static_cast<int>(world.meshes.size()));
    ARTICOVER_CHECK(g.link >= 0 && g.link < static_cast<int>(world.links.size()));
    needed[g.mesh] = 1;
    m.draws.push_back(&g);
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

  glBindFramebuffer(GL_FRAMEBUFFER, m.fbo.id());
  glViewport(0, 0, g.width, g.height);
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
  for (gl::Program* prog : {&m.fill, &m.edges}) {
    prog->Use();
    for (const Geometry* geo : m.draws) {
      const Impl::MeshGpu& gm = m.meshes[geo->mesh];
      if (gm.index_count == 0) continue;
      const Eigen::Matrix4f M_NL = (N_W * X_WL[geo->link].matrix()).cast<float>();
      prog->Set("u_M_NL", M_NL);
      glBindVertexArray(gm.vao.id());
      glDrawElements(GL_TRIANGLES, gm.index_count, GL_UNSIGNED_INT, nullptr);
    }
  }
  glBindVertexArray(0);
  gl::Check("gpu/costmap/occupancy draw");

  OccupancyGrid grid(g, 0);
  std::vector<uint8_t> rgba(static_cast<size_t>(g.size()) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, g.width, g.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::Check("gpu/costmap/occupancy readback");
  for (size_t i = 0; i < grid.data.size(); ++i) grid.data[i] = rgba[4 * i] > 0 ? 1 : 0;
  return grid;
}

}  // namespace articover::gpu
