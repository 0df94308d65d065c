#pragma once
// Alg. 5: a spherical panorama with semantic information at a point, rendered into a cube map
// (six passes) and projected to an equirectangular image.
//
// Per cube face, one depth-tested pass: obstacles, floor and visual-only geometry write depth
// only (their pixels keep the clear value: class 0), ROI surfaces write class 1 (unobserved) or
// 2 (observed) from the coverage state (their back faces: class 0; ROIs are one-sided), and the
// reachable surfaces (each kPlane World::reachable entry as a quad over its region at height
// z_min, both sides) write class 3 plus the index of the grid cell under the fragment
// (GridGeometry::Index; -1 outside the grid). Class and cell (or texel, or link) go packed into
// one R32I texel (value * 4 + class, so values stay below 2^29: the constructor checks the
// world's texels and the grid's cells) that is never filtered (the original sampled encoded
// indices linearly, so they blended at edges).
//
// Equirectangular convention (W x H pixels, W = 2H; row 0 is the TOP row; pixel (c, r) has its
// centre at (c + 0.5, r + 0.5)):
//   longitude lon = pi - 2 pi (c + 0.5) / W   (atan2(y, x) of the direction: column 0 looks
//                                               towards -X, the centre column W/2 towards +X,
//                                               increasing columns turn clockwise seen from above,
//                                               i.e. to the right as in a viewer)
//   latitude  lat = pi/2 - pi (r + 0.5) / H   (row 0 looks up (+Z), the last row down)
//   direction d  = (cos lat cos lon, cos lat sin lon, sin lat) in the world frame.
// The cube map's axes are the world axes; face selection and face coordinates follow the
// OpenGL ES 3.2 table "Selection of cube map images" (CubeFaceLookup reproduces it).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "articover/core/image.h"
#include "articover/core/world.h"
#include "articover/gpu/grid.h"

namespace articover::gpu {

class GlContext;

enum class PanoramaClass : uint8_t {
  kBackground = 0,  // obstacle, floor, nothing, or the back of an ROI
  kRoiUnobserved = 1,
  kRoiObserved = 2,
  kReachable = 3,
};

struct PanoramaParams {
  int width_px = 512;  // equirectangular width; height = width / 2 (width must be even)
  int face_px = 0;     // cube face side; 0 = width_px / 2 (about 1.6 face texels per pixel)
  double near_m = 0.01;
  double far_m = 100.0;
  /// Throws InputError naming the field (width_px < 2 or odd, face_px < 0, bad near/far).
  void Validate() const;
};

/// The result: per pixel a class and a grid cell index (row-major, row 0 = top).
struct Panorama {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> classes;  // PanoramaClass values
  std::vector<int32_t> cells;    // GridGeometry::Index of the reachable cell, else -1
  /// The global ROI texel index of ROI pixels (classes 1 and 2), else -1. Global index: the
  /// ROIs in World::rois order, each texture row-major, offset by the texel counts
  /// (width x height) of the ROIs before it (RoiTexelOffsets). With it a panorama can be
  /// re-classified for another coverage without rendering again (Reclassify).
  std::vector<int32_t> texels;
  /// Per World::links entry: 1 if some pixel shows that link's geometry (movable links only:
  /// the static ones never move, and are always 0 here) or one of its ROIs (either side). A
  /// panorama at the same centre in a state where only unseen links moved is identical except where
  /// the moved links now cover pixels: it shows no more reachable pixels (UtilityEstimator reuses
  /// that for enclosed anchors).
  std::vector<uint8_t> links_seen;
  /// Per pixel: the movable link whose geometry the pixel shows (class 0), else -1 (what
  /// links_seen is made of; PanoramaRenderer::RenderUpdate carries it over).
  std::vector<int32_t> links;
  PanoramaClass ClassAt(int col, int row) const {
    return PanoramaClass(classes[size_t(row) * width + col]);
  }
  int32_t CellAt(int col, int row) const { return cells[size_t(row) * width + col]; }
};

/// First global texel index of each ROI (size World::rois.size() + 1; the last entry is the
/// total).
std::vector<int64_t> RoiTexelOffsets(const World& world);
/// Sets the ROI classes of `panorama` from its texel ids for `coverage` (observed -> class 2,
/// else 1): the same classes a render with that coverage gives. Throws InputError if the
/// coverage does not match the world.
void Reclassify(const World& world, const CoverageState& coverage, Panorama* panorama);

/// World-frame unit direction of continuous panorama coordinates (col, row) (pixel centres at
/// +0.5), by the convention above.
Eigen::Vector3d PanoramaDirection(double col, double row, int width, int height);
/// Continuous panorama coordinates of a direction (inverse of PanoramaDirection; col in
/// [0, W), row in [0, H]).
Eigen::Vector2d PanoramaPixel(const Eigen::Vector3d& dir, int width, int height);

/// OpenGL cube-map face selection of a direction: face 0..5 = +X -X +Y -Y +Z -Z, and the face
/// coordinates s, t in [0, 1] (t = 0 is the face's first row in memory / window y = 0).
struct CubeTexel {
  int face = 0;
  double s = 0.0, t = 0.0;
};
CubeTexel CubeFaceLookup(const Eigen::Vector3d& dir);
/// Direction through the centre of texel (i, j) of a face of side n (inverse of the lookup).
Eigen::Vector3d CubeTexelDirection(int face, int i, int j, int n);

/// Fig. 2b-style picture: obstacles dark grey, ROI red (unobserved) / green (observed), the
/// reachable surface blue with a checkerboard of its grid cells.
Image PanoramaImage(const Panorama& panorama);

/// Renders panoramas of one world. Needs a current GLES 3.2 context (its own textures and
/// framebuffers; not thread-safe).
/// All six cube faces as a PanoramaRenderer face mask.
inline constexpr uint8_t kAllCubeFaces = 0x3f;

class PanoramaRenderer {
 public:
  /// `grid` gives the cell indices of the reachable surface (usually
  /// MakeGridGeometry(world, world.grid.resolution_m)).
  PanoramaRenderer(GlContext& ctx, const World& world, const GridGeometry& grid,
                   const PanoramaParams& params = {});
  ~PanoramaRenderer();
  PanoramaRenderer(const PanoramaRenderer&) = delete;
  PanoramaRenderer& operator=(const PanoramaRenderer&) = delete;

  /// Articulation state (link poses). Default: WorldState::Initial(world).
  void SetState(const WorldState& state);
  /// Observed texels (ROI class 2). Default: nothing observed.
  void SetCoverage(const CoverageState& coverage);
  /// The panorama seen from center_W.
  Panorama Render(const Eigen::Vector3d& center_W);
  /// The same into *out, reusing its buffers (no allocation, no page faults when *out already
  /// holds a panorama of this size: a fresh 1024 x 512 one is 4.5 MB of new pages, which cost
  /// as much as rendering it on a VM).
  void Render(const Eigen::Vector3d& center_W, Panorama* out);

  /// The cube faces (bit f for face f, +X -X +Y -Y +Z -Z) whose render around center_W may
  /// differ between link poses X_a and X_b: those that the geometry or an ROI of a link posed
  /// differently can cover in either pose, by the same box test that culls draws from a face.
  /// Every other face gets the same draws at both poses, so the same texels.
  uint8_t FacesChangedBetween(const Eigen::Vector3d& center_W, const std::vector<Iso3>& X_a,
                              const std::vector<Iso3>& X_b) const;
  /// The panorama at the current state and coverage from `previous`, a panorama at the same
  /// centre from this renderer at other link poses: only `faces` are drawn again, and the
  /// pixels that the projection takes from the other faces are copied from `previous`. With
  /// faces ⊇ FacesChangedBetween(previous's poses, the current ones), the result equals
  /// Render(center_W) in every field except the ROI classes, which keep previous's coverage
  /// where copied (Reclassify sets them).
  void RenderUpdate(const Eigen::Vector3d& center_W, const Panorama& previous, uint8_t faces,
                    Panorama* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace articover::gpu
