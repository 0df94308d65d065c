#pragma once
// Texel parameterisation of regions of interest: every ROI gets its own texture ("atlas") whose
// texels are the units of coverage.
//
// TEXEL CONVENTION (the renderers and the coverage state depend on it):
//  - An ROI texture is W x H texels (RoiSurface::texture_width / texture_height).
//  - Texel (i, j), 0 <= i < W, 0 <= j < H, covers u in [i/W, (i+1)/W) and v in [j/H, (j+1)/H)
//    of the ROI mesh's uvs; its centre is ((i + 0.5)/W, (j + 0.5)/H).
//  - Masks (RoiSurface::texel_mask, CoverageState::observed) are row-major: index j*W + i.
//  - A texel is an ROI texel (mask = 1) iff its centre lies inside (or on the edge of) one of
//    the ROI mesh's triangles in uv space. texel_count is the number of such texels.
//  - In the automatic atlas every triangle (or pair of triangles forming a rectangle) has its
//    own chart, charts are separated by at least one texel that belongs to no chart, so a texel
//    never mixes two charts.
#include <cstdint>

#include "articover/core/world.h"

namespace articover {

/// Largest ROI texture side. An ROI that would need more at the requested density is built at
/// a lower density; RoiSurface::texels_per_m records the density actually used.
inline constexpr int kMaxRoiTextureSide = 4096;

/// Builds the automatic per-triangle atlas of `mesh` (in the link frame) at `texels_per_m`
/// texels per metre: each triangle is laid out flat and unstretched in its own chart (two
/// triangles that form a rectangle share one rectangular chart, so a box face gives one
/// rectangle of about area * density^2 texels), charts are shelf-packed with a 1-texel gutter.
/// Vertices are duplicated per chart; normals are the flat face normals. Zero-area triangles
/// are left out. Fills mesh, texture size, texel_mask, texel_count, area_m2 and texels_per_m;
/// name and link are left for the caller. Triangles smaller than a texel may contain no texel
/// centre and then add nothing to texel_count.
/// Throws std::invalid_argument if texels_per_m <= 0 or the mesh cannot fit even at a reduced
/// density (more than a few million triangles).
RoiSurface BuildRoiAtlas(const TriangleMesh& mesh, double texels_per_m);

/// Sets texel_mask/texel_count from the ROI mesh's uvs by the convention above (centre inside a
/// triangle), for a texture of the given size. Used by BuildRoiAtlas and by tests.
void RasterizeRoiMask(RoiSurface& roi, int width, int height);

}  // namespace articover
