// ROI texel atlas: texel counts equal area x density^2, charts never share texels, the texel
// convention of roi_atlas.h holds, oversized ROIs fall back to a lower density.
#include "articover/sim/roi_atlas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace articover {
namespace {

TriangleMesh Quad(double w, double h) {
  TriangleMesh m;
  m.positions = {Vec3f(0, 0, 0), Vec3f(w, 0, 0), Vec3f(w, h, 0), Vec3f(0, h, 0)};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// Box with shared corner vertices (8 vertices), as a mesh importer might deliver it.
TriangleMesh SharedBox(double sx, double sy, double sz) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.positions.emplace_back((i & 1) ? sx : 0, (i & 2) ? sy : 0, (i & 4) ? sz : 0);
  }
  m.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
               2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return m;
}

// Texel (i, j) centre in uv space, per the convention.
Vec2 TexelCentre(const RoiSurface& r, int i, int j) {
  return Vec2((i + 0.5) / r.texture_width, (j + 0.5) / r.texture_height);
}

TEST(RoiAtlasTest, AxisAlignedQuadTexelCountIsAreaTimesDensitySquared) {
  for (auto [w, h, d] :
       {std::tuple{0.6, 0.3, 100.0}, {1.0, 1.0, 50.0}, {0.123, 0.456, 100.0}, {2.0, 0.05, 200.0}}) {
    const RoiSurface r = BuildRoiAtlas(Quad(w, h), d);
    const double expected = w * h * d * d;
    // One rectangular chart: round(w d) x round(h d) texels, within 3 % plus one texel row.
    EXPECT_NEAR(double(r.texel_count), expected, 0.03 * expected + std::max(w, h) * d)
        << w << "x" << h;
    EXPECT_EQ(r.texel_count, std::lround(w * d) * std::lround(h * d));
    EXPECT_DOUBLE_EQ(r.texels_per_m, d);
    EXPECT_NEAR(r.area_m2, w * h, 1e-6);
    EXPECT_EQ(r.texel_mask.size(), size_t(r.texture_width) * r.texture_height);
    EXPECT_LE(r.texture_width, kMaxRoiTextureSide);
    // One chart packs tightly: its texels plus the gutter on each side.
    const int64_t tw = std::lround(std::ceil(w * d - 1e-3)),
                  th = std::lround(std::ceil(h * d - 1e-3));
    EXPECT_LE(int64_t(r.texture_width) * r.texture_height, (tw + 2) * (th + 2)) << w << "x" << h;
    for (const Vec2f& uv : r.mesh.uvs) {
      EXPECT_GE(uv.x(), 0.0f);
      EXPECT_LE(uv.x(), 1.0f);
      EXPECT_GE(uv.y(), 0.0f);
      EXPECT_LE(uv.y(), 1.0f);
    }
  }
}

TEST(RoiAtlasTest, BoxFacesAreRectanglesWithinTolerance) {
  const RoiSurface r = BuildRoiAtlas(SharedBox(0.6, 0.3, 0.2), 100.0);
  const double area = 2 * (0.6 * 0.3 + 0.6 * 0.2 + 0.3 * 0.2);
  EXPECT_NEAR(r.area_m2, area, 1e-6);
  EXPECT_EQ(r.texel_count, 2 * (60 * 30 + 60 * 20 + 30 * 20));
  EXPECT_EQ(r.mesh.triangle_count(), 12u);
  EXPECT_EQ(r.mesh.positions.size(), 24u);  // 4 vertices per rectangular chart
}

TEST(RoiAtlasTest, TexelsNeverMixCharts) {
  // Rasterise every triangle on its own: a texel centre may lie in triangles of one chart only,
  // and texels of different charts are never 4-neighbours (the gutter).
  const RoiSurface r = BuildRoiAtlas(SharedBox(0.2, 0.1, 0.05), 100.0);
  const int W = r.texture_width, H = r.texture_height;
  std::vector<int> owner(size_t(W) * H, -1);
  const size_t tris = r.mesh.triangle_count();
  for (size_t t = 0; t < tris; ++t) {
    RoiSurface one;
    one.mesh.positions = r.mesh.positions;
    one.mesh.uvs = r.mesh.uvs;
    one.mesh.indices.assign(r.mesh.indices.begin() + 3 * t, r.mesh.indices.begin() + 3 * t + 3);
    RasterizeRoiMask(one, W, H);
    const int chart = static_cast<int>(t / 2);  // a box: two triangles per chart, in order
    for (size_t k = 0; k < one.texel_mask.size(); ++k) {
      if (!one.texel_mask[k]) continue;
      EXPECT_TRUE(owner[k] == -1 || owner[k] == chart) << "texel " << k;
      owner[k] = chart;
    }
  }
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i + 1 < W; ++i) {
      const int a = owner[size_t(j) * W + i], b = owner[size_t(j) * W + i + 1];
      EXPECT_FALSE(a >= 0 && b >= 0 && a != b) << i << "," << j;
    }
  }
  for (int j = 0; j + 1 < H; ++j) {
    for (int i = 0; i < W; ++i) {
      const int a = owner[size_t(j) * W + i], b = owner[size_t(j + 1) * W + i];
      EXPECT_FALSE(a >= 0 && b >= 0 && a != b) << i << "," << j;
    }
  }
}

TEST(RoiAtlasTest, TexelConventionCentreInsideTriangle) {
  // A 10 x 10 texel quad: the mask marks exactly the texels whose centre is in the chart.
  const RoiSurface r = BuildRoiAtlas(Quad(0.1, 0.1), 100.0);
  ASSERT_EQ(r.texel_count, 100);
  int found = 0;
  for (int j = 0; j < r.texture_height; ++j) {
    for (int i = 0; i < r.texture_width; ++i) {
      const Vec2 c = TexelCentre(r, i, j);
      // Chart uv bounds from the mesh.
      Eigen::AlignedBox2d box;
      for (const Vec2f& uv : r.mesh.uvs) box.extend(uv.cast<double>());
      const bool inside = box.contains(c);
      EXPECT_EQ(r.texel_mask[size_t(j) * r.texture_width + i], inside ? 1 : 0) << i << "," << j;
      found += inside;
    }
  }
  EXPECT_EQ(found, 100);
}

TEST(RoiAtlasTest, SingleTrianglesAndTiltedQuads) {
  // A right triangle: half the texels of its square.
  TriangleMesh tri;
  tri.positions = {Vec3f(0, 0, 0), Vec3f(0.5, 0, 0), Vec3f(0, 0.5, 0)};
  tri.indices = {0, 1, 2};
  const RoiSurface rt = BuildRoiAtlas(tri, 100.0);
  EXPECT_NEAR(double(rt.texel_count), 0.125 * 1e4, 0.03 * 0.125 * 1e4);
  // A quad tilted 30 degrees out of every axis plane keeps its texel count (laid out flat).
  TriangleMesh q = Quad(0.4, 0.2);
  const Eigen::Matrix3f R =
      (Eigen::AngleAxisf(0.5f, Eigen::Vector3f(1, 2, 3).normalized())).toRotationMatrix();
  for (Vec3f& p : q.positions) p = R * p + Vec3f(1, 2, 3);
  const RoiSurface rq = BuildRoiAtlas(q, 100.0);
  EXPECT_NEAR(double(rq.texel_count), 800.0, 0.03 * 800.0);
}

TEST(RoiAtlasTest, DegenerateTrianglesAreSkipped) {
  TriangleMesh m = Quad(0.1, 0.1);
  m.positions.push_back(Vec3f(2, 0, 0));
  m.indices.insert(m.indices.end(), {0, 1, 4});  // collinear
  const RoiSurface r = BuildRoiAtlas(m, 100.0);
  EXPECT_EQ(r.texel_count, 100);
  EXPECT_EQ(r.mesh.triangle_count(), 2u);
}

TEST(RoiAtlasTest, OversizedRoiLowersTheDensity) {
  // 50 m x 50 m at 100 texels/m would need 5000^2 texels: built at a lower density instead.
  const RoiSurface r = BuildRoiAtlas(Quad(50, 50), 100.0);
  EXPECT_LE(r.texture_width, kMaxRoiTextureSide);
  EXPECT_LE(r.texture_height, kMaxRoiTextureSide);
  EXPECT_LT(r.texels_per_m, 100.0);
  EXPECT_GT(r.texels_per_m, 70.0);
  const double expected = 2500 * r.texels_per_m * r.texels_per_m;
  EXPECT_NEAR(double(r.texel_count), expected, 0.03 * expected);
}

TEST(RoiAtlasTest, RejectsBadDensity) {
  EXPECT_THROW(BuildRoiAtlas(Quad(1, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(BuildRoiAtlas(Quad(1, 1), std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace articover
