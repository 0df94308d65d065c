#pragma once
// SceneGpu: a World uploaded to GL once, and the draw calls every pass reuses (the camera
// view, the occupancy pass, the information-gain pass, panoramas). Internal to articover_gpu.
//
// What is uploaded (once, in the constructor; needs a current GlContext):
//  - every World::meshes entry: positions (attribute location 0, vec3), normals (location 1,
//    vec3; area-weighted vertex normals are computed when the mesh has none), uvs (location 2,
//    vec2; zeros when the mesh has none), uint32 indices; one VAO per mesh.
//  - every RoiSurface mesh the same way, its uvs being the atlas coordinates.
//  - per ROI: an R32UI "observed" texture (1 = observed, 0 = not; R32UI so that passes can
//    bind it as a read-write r32ui image and use imageStore/imageAtomic*) and an R8UI texel
//    mask (1 = ROI texel). Both texture_width x texture_height, GL_NEAREST.
// Atlas convention: texel (i, j) = (floor(u * W), floor(v * H)) is element j * W + i of
//    RoiSurface::texel_mask and CoverageState::observed[roi]; GL texture row j = atlas row j
//    (texelFetch(tex, ivec2(i, j), 0)). So uv (0,0) is the first element of the mask.
//
// Program layout contract for DrawGeometry/DrawRois (see shaders/scene_*.vert for examples):
//    layout(location = 0) in vec3 a_position;   // link frame, metres
//    layout(location = 1) in vec3 a_normal;     // link frame
//    layout(location = 2) in vec2 a_uv;         // mesh uvs / ROI atlas uvs
//    uniform mat4 u_model;      // X_WL of the geometry's link (link -> world), set per draw
//    uniform mat4 u_view_proj;  // what the caller passes (e.g. Projection * View)
//    uniform vec3 u_color;      // optional: material diffuse (DrawGeometry), if declared
//    uniform int u_role;        // optional: GeometryRole as int (DrawGeometry), if declared
//    uniform int u_roi;         // optional: ROI index (DrawRois), if declared
//    uniform int u_link;        // optional: World::links index of the drawn ROI or chunk
//    uniform usampler2D u_observed;  // optional (DrawRois): bound to texture unit 0
//    uniform usampler2D u_mask;      // optional (DrawRois): bound to texture unit 1
// The draws call program.Use() themselves, leave the caller's framebuffer, viewport, depth
// and blend state alone, except what DrawOptions documents. Optional uniforms that a program
// does not declare are skipped.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "articover/core/world.h"
#include "gl/gl.h"

namespace articover::gpu {

/// Vertex attribute of the link index in the depth chunks' vertex array (ATTR_LINK in
/// shaders/common.glsl).
constexpr GLuint kAttrLink = 3;

/// Bit set of GeometryRole values.
using RoleMask = uint32_t;
constexpr RoleMask RoleBit(GeometryRole r) { return RoleMask(1) << uint32_t(r); }
constexpr RoleMask kRoleObstacle = RoleBit(GeometryRole::kObstacle);
constexpr RoleMask kRoleFloor = RoleBit(GeometryRole::kFloor);
constexpr RoleMask kRoleVisualOnly = RoleBit(GeometryRole::kVisualOnly);
constexpr RoleMask kRoleAll = kRoleObstacle | kRoleFloor | kRoleVisualOnly;

struct DrawOptions {
  bool require_visual = false;     // skip geometries with Geometry::visual == false
  bool require_collision = false;  // skip geometries with Geometry::collision == false
  // DrawGeometry only: when not empty, World::geometries entry k is drawn only if only[k]
  // (callers cull draws that cannot reach their view).
  std::vector<bool> only;
  // DrawRois only: enable GL_CULL_FACE (back faces; ROIs are one-sided, counter-clockwise
  // front) and a polygon offset of (-1, -1) so an ROI wins the depth test over the surface it
  // lies on. Both are restored to disabled afterwards.
  bool cull_back_faces = true;
  bool polygon_offset = true;
};

class SceneGpu {
 public:
  /// Uploads `world` (which must outlive this object) into the current context.
  explicit SceneGpu(const World& world);
  SceneGpu(const SceneGpu&) = delete;
  SceneGpu& operator=(const SceneGpu&) = delete;

  const World& world() const { return world_; }

  /// Draws every Geometry whose role is in `roles` at the link poses X_WL (LinkPoses(world,
  /// state)) as indexed triangles, with the layout contract above. Geometries entirely outside
  /// the clip volume are skipped (OutsideClip), as in every draw below.
  void DrawGeometry(const std::vector<Iso3>& X_WL, const Eigen::Matrix4f& view_proj, RoleMask roles,
                    const gl::Program& program, const DrawOptions& options = {}) const;

  /// Draws the ROI surfaces (all, or those with only[roi] true when `only` is not empty).
  /// Binds observed to unit 0 and the mask to unit 1 (as samplers). `before_draw(roi)` runs
  /// after the uniforms are set and before each ROI's draw call (bind an image, set a uniform).
  void DrawRois(const std::vector<Iso3>& X_WL, const Eigen::Matrix4f& view_proj,
                const gl::Program& program, const DrawOptions& options = {},
                const std::function<void(int roi)>& before_draw = {},
                const std::vector<bool>& only = {}) const;

  /// Uploads coverage.observed (one mask per ROI, layout of RoiSurface::texel_mask) into the
  /// observed textures. ARTICOVER_CHECKs the sizes.
  void UploadCoverage(const CoverageState& coverage);
  /// Reads the observed textures back (values != 0 become 1).
  CoverageState DownloadCoverage() const;
  /// Clears every observed texture to 0.
  void ClearCoverage();

  int roi_count() const { return int(rois_.size()); }
  const gl::Texture& observed_texture(int roi) const { return rois_[size_t(roi)].observed; }
  const gl::Texture& mask_texture(int roi) const { return rois_[size_t(roi)].mask; }
  /// glBindImageTexture(unit, observed(roi), 0, GL_FALSE, 0, access, GL_R32UI).
  void BindObservedImage(int roi, GLuint unit, GLenum access = GL_READ_WRITE) const;

  /// Uploaded mesh of World::meshes[i] (for passes with their own draw loop).
  struct Mesh {
    gl::VertexArray vao;
    gl::Buffer positions, normals, uvs, indices;
    GLsizei index_count = 0;
  };
  const Mesh& mesh(int i) const { return meshes_[size_t(i)]; }
  const Mesh& roi_mesh(int roi) const { return rois_[size_t(roi)].mesh; }

  /// Depth chunks: every visual Geometry's triangles merged per link and per cell of a
  /// kDepthChunkCellM grid (by the centre of the geometry's link-frame box), positions only.
  /// Depth-only passes draw these instead of one call per geometry: on the kitchen 458
  /// geometries become 103 chunks; llvmpipe's cost per draw call dominated those passes
  /// (docs/performance-log.md, optimisation log). The cell keeps per-face culling effective.
  /// All chunks share one vertex array (positions, the link index per vertex) and one index
  /// buffer, chunk c's indices being [first_index, first_index + index_count): a run of
  /// consecutive chunks that are all drawn is ONE draw call, with no uniform change, because
  /// the vertex shader takes each vertex's link pose from a texture (kLinkPoseUnit).
  static constexpr double kDepthChunkCellM = 1.0;
  struct DepthChunk {
    int link = 0;
    bool closed = false;   // only closed meshes, each component oriented outwards (ClosedSolid)
    bool movable = false;  // its link has a non-fixed joint between it and the root
    AlignedBox3 box_L;     // of the chunk's vertices, link frame
    std::vector<AlignedBox3> mesh_boxes_L;  // of each of its meshes, link frame
    GLsizei first_index = 0;                // in the shared index buffer
    GLsizei index_count = 0;
  };
  /// Texture unit of the link-pose texture that DrawVisualDepth binds (sampler u_link_poses):
  /// RGBA32F, 4 x links texels, texel (c, l) = column c of X_WL[l] as floats (the same values a
  /// u_model uniform would get). Fragment programs drawn with it must leave this unit alone.
  static constexpr int kLinkPoseUnit = 15;
  int depth_chunk_count() const { return int(depth_chunks_.size()); }
  const DepthChunk& depth_chunk(int c) const { return depth_chunks_[size_t(c)]; }
  /// World boxes of the depth chunks at X_WL (for culling).
  std::vector<AlignedBox3> DepthChunkBoxes(const std::vector<Iso3>& X_WL) const;
  /// Per World::links entry: the link-frame boxes of its depth chunks and of its ROIs, i.e.
  /// every box whose world pose the per-face culling of the cube renders tests.
  std::vector<std::vector<AlignedBox3>> LinkBoxes() const;
  /// Draws the depth of all visual geometry (what DrawGeometry draws for kRoleAll with
  /// require_visual, the same triangles at the same transforms, in chunk order) in runs of
  /// consecutive drawn chunks, with a program whose vertex shader is shaders/ig_depth.vert
  /// (attribute location 0 = position, ATTR_LINK = link index, u_view_proj, u_link_poses; it
  /// passes the link index on as `flat out int v_link`). Chunk c is skipped when `keep` is not
  /// empty and keep[c] is false.
  ///
  /// With `culling`, back faces of closed chunks are culled where that cannot change a depth:
  /// every mesh of a closed chunk is a closed surface with outward-facing fronts, so the first
  /// surface a ray from an eye outside it meets is a front face; the chunk is drawn with
  /// GL_CULL_FACE only when the eye lies farther than clearance_m from each of its meshes' boxes
  /// (outside every mesh of it, and no point of it so near that the near plane could clip its front
  /// away: clearance_m = the largest distance of a frustum point in front of the near plane). On
  /// llvmpipe this saves the setup and rasterisation of about half of the triangles. The
  /// caller's glFrontFace decides what "back" is (mirrored cube faces set it).
  struct DepthCulling {
    Vec3 eye_W = Vec3::Zero();
    double clearance_m = 0.0;
  };
  ///
  /// With `color_movable_only`, the static chunks are drawn first with colour writes off and
  /// the movable ones after them with the caller's colour mask: the colour buffer then shows a
  /// movable link's fragments wherever it is strictly nearest (a panorama's link channel) at the
  /// cost of colour writes for the few movable parts only. The depth is the same either way.
  void DrawVisualDepth(const std::vector<Iso3>& X_WL, const Eigen::Matrix4f& view_proj,
                       const gl::Program& program, const std::vector<bool>& keep = {},
                       const DepthCulling* culling = nullptr,
                       bool color_movable_only = false) const;

 private:
  struct Roi {
    Mesh mesh;
    gl::Texture observed;  // R32UI
    gl::Texture mask;      // R8UI
    int width = 0, height = 0;
    AlignedBox3 box_L;  // of the ROI mesh, link frame
  };
  static Mesh Upload(const TriangleMesh& m);
  void BuildDepthChunks();
  // Uploads X_WL into link_poses_ unless it holds exactly these poses already.
  void UploadLinkPoses(const std::vector<Iso3>& X_WL) const;

  const World& world_;
  std::vector<Mesh> meshes_;
  std::vector<AlignedBox3> mesh_box_L_;  // per World::meshes entry
  std::vector<Roi> rois_;
  std::vector<DepthChunk> depth_chunks_;
  gl::VertexArray chunks_vao_;
  gl::Buffer chunk_positions_, chunk_links_, chunk_indices_;
  gl::Texture link_poses_;                        // RGBA32F, 4 x max(1, links)
  mutable std::vector<float> link_poses_floats_;  // what link_poses_ holds (empty: nothing yet)
};

/// True when no point of `box_W` can be inside the clip volume of view_proj: all eight
/// corners violate the same one of -w <= x, y, z <= w (exact for the convex hull, whatever the
/// sign of w). Draws of such boxes produce no fragment; the draws below skip them, because on
/// llvmpipe every submitted triangle costs vertex shading, clipping and setup on the CPU.
bool OutsideClip(const Eigen::Matrix4f& view_proj, const AlignedBox3& box_W);

/// The triangle indices of `mesh` with every connected component oriented outwards (positive
/// signed volume; components of negative volume get their triangles reversed), if the mesh is
/// a closed surface: after welding equal positions, every directed edge of a triangle occurs
/// exactly once and its reverse exactly once, and no triangle is degenerate. Returns false
/// (and leaves `indices` alone) otherwise, e.g. for single planes or open boxes. A hollow
/// shell's cavity (a component of negative volume inside another) is reversed too; culling
/// stays exact because DrawVisualDepth culls only when the eye is outside every mesh's box, and
/// from there the outer surface is always met first.
bool ClosedSolid(const TriangleMesh& mesh, std::vector<uint32_t>* indices);

/// Eigen float matrix of an isometry (for u_model).
inline Eigen::Matrix4f ToMatrix4f(const Iso3& X) { return X.matrix().cast<float>(); }

}  // namespace articover::gpu
