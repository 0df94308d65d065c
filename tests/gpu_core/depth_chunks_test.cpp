// SceneGpu's depth chunks (the visual geometry merged per link and 1 m cell) and their culling:
// ClosedSolid's test of closed, outward-oriented meshes, and the depth a chunked draw with
// back-face and clip-volume culling leaves equals, bit for bit, the depth of one draw per
// geometry without any culling, from eyes everywhere (inside furniture, touching surfaces):
// exactly without back-face culling, within 1e-6 of window depth on at most 0.1 % of the pixels
// with it (where two solids touch, the culled back face of one and the kept front face of the
// other are the same plane, rounded a few ulps apart).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../common/gl_suite.h"
#include "articover/gpu/context.h"
#include "articover/sim/loader.h"
#include "cube_faces.h"
#include "gl/gl.h"
#include "scene_gpu.h"

namespace articover::gpu {
namespace {

// A unit box [0,1]^3 with 8 shared corners, counter-clockwise seen from outside.
TriangleMesh SharedBox() {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.positions.emplace_back(float(k & 1), float((k >> 1) & 1), float(k >> 2));
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    for (uint32_t i : {f[0], f[1], f[2], f[0], f[2], f[3]}) m.indices.push_back(i);
  }
  return m;
}

// The same box with 4 own corners per face (as loaders give it for per-face normals).
TriangleMesh SplitBox(const Vec3f& offset = Vec3f::Zero()) {
  const TriangleMesh shared = SharedBox();
  TriangleMesh m;
  for (size_t t = 0; t < shared.indices.size(); ++t) {
    m.positions.push_back(shared.positions[shared.indices[t]] + offset);
    m.indices.push_back(uint32_t(t));
  }
  return m;
}

double SignedVolume(const TriangleMesh& m, const std::vector<uint32_t>& idx) {
  double v = 0.0;
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    const Vec3 a = m.positions[idx[t]].cast<double>(), b = m.positions[idx[t + 1]].cast<double>(),
               c = m.positions[idx[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(ClosedSolid, BoxesAreClosedAndComeOutOutward) {
  std::vector<uint32_t> idx;
  const TriangleMesh shared = SharedBox();
  ASSERT_TRUE(ClosedSolid(shared, &idx));
  EXPECT_EQ(idx, shared.indices);
  EXPECT_NEAR(SignedVolume(shared, idx), 1.0, 1e-9);
  // Split corners are welded by position.
  const TriangleMesh split = SplitBox();
  ASSERT_TRUE(ClosedSolid(split, &idx));
  EXPECT_NEAR(SignedVolume(split, idx), 1.0, 1e-9);
  // Inside-out: closed, reversed.
  TriangleMesh inverted = shared;
  for (size_t t = 0; t < inverted.indices.size(); t += 3)
    std::swap(inverted.indices[t + 1], inverted.indices[t + 2]);
  ASSERT_TRUE(ClosedSolid(inverted, &idx));
  EXPECT_NEAR(SignedVolume(inverted, idx), 1.0, 1e-9);
  // Two components, one inverted: each comes out outward.
  TriangleMesh two = SplitBox();
  const TriangleMesh other = SplitBox(Vec3f(3, 0, 0));
  const uint32_t base = uint32_t(two.positions.size());
  two.positions.insert(two.positions.end(), other.positions.begin(), other.positions.end());
  for (size_t t = 0; t < other.indices.size(); t += 3) {
    two.indices.push_back(base + other.indices[t]);
    two.indices.push_back(base + other.indices[t + 2]);
    two.indices.push_back(base + other.indices[t + 1]);
  }
  ASSERT_TRUE(ClosedSolid(two, &idx));
  EXPECT_NEAR(SignedVolume(two, idx), 2.0, 1e-9);
  const std::vector<uint32_t> second(idx.begin() + 36, idx.end());
  EXPECT_NEAR(SignedVolume(two, second), 1.0, 1e-9);
}

TEST(ClosedSolid, OpenInconsistentAndDegenerateMeshesAreNot) {
  std::vector<uint32_t> idx{42};
  TriangleMesh open = SharedBox();
  open.indices.resize(open.indices.size() - 6);  // one face missing
  EXPECT_FALSE(ClosedSolid(open, &idx));
  TriangleMesh quad;
  quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  quad.indices = {0, 1, 2, 0, 2, 3};
  EXPECT_FALSE(ClosedSolid(quad, &idx));
  // Both sides of the quad: every edge has its reverse, but the volume is 0.
  quad.indices = {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2};
  EXPECT_FALSE(ClosedSolid(quad, &idx));
  TriangleMesh flipped_face = SharedBox();
  std::swap(flipped_face.indices[1], flipped_face.indices[2]);  // one triangle the wrong way
  EXPECT_FALSE(ClosedSolid(flipped_face, &idx));
  TriangleMesh degenerate = SharedBox();
  degenerate.indices.insert(degenerate.indices.end(), {0, 0, 1});
  EXPECT_FALSE(ClosedSolid(degenerate, &idx));
  EXPECT_FALSE(ClosedSolid(TriangleMesh{}, &idx));
  EXPECT_EQ(idx, std::vector<uint32_t>{42});  // untouched on failure
}

class DepthChunks : public articover::testing::GlSuite {
 protected:
  // Depth bits (gl_FragCoord.z as uint) of one n x n view: either SceneGpu::DrawVisualDepth with
  // clip-volume and back-face culling (runs of chunks, link poses fetched from a texture), or one
  // draw per visual geometry with a u_model uniform, nothing culled.
  struct Target {
    int n = 0;
    gl::Texture color;
    gl::Renderbuffer depth;
    gl::Framebuffer fbo;
    gl::Program program;        // per geometry: u_model
    gl::Program chunk_program;  // DrawVisualDepth's vertex shader: link poses from a texture
    explicit Target(int side) : n(side) {
      color = gl::Texture::Create2D(GL_R32UI, n, n);
      depth = gl::Renderbuffer::Create(GL_DEPTH_COMPONENT32F, n, n);
      fbo = gl::Framebuffer::Create();
      fbo.AttachColor(color);
      fbo.AttachDepth(depth);
      fbo.CheckComplete("test/depth_chunks");
      const gl::ShaderSource frag = {
          "depth_bits.frag",
          "#version 320 es\nprecision highp float;\nlayout(location = 0) out uint o;\n"
          "void main() { o = floatBitsToUint(gl_FragCoord.z); }\n"};
      program = gl::Program::FromSources(
          {{"depth_bits.vert",
            "#version 320 es\nlayout(location = 0) in vec3 a_position;\nuniform mat4 u_model;\n"
            "uniform mat4 u_view_proj;\nvoid main() { gl_Position = u_view_proj * (u_model * "
            "vec4(a_position, 1.0)); }\n"},
           frag});
      chunk_program =
          gl::Program::FromSources({{"ig_depth.vert", gl::AssembleShader("ig_depth.vert")}, frag});
    }
    std::vector<uint32_t> Draw(const SceneGpu& scene, const std::vector<Iso3>& X_WL,
                               const Eigen::Matrix4f& clip, GLenum front,
                               const SceneGpu::DepthCulling* culling) {
      glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
      glViewport(0, 0, n, n);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
      glDepthMask(GL_TRUE);
      const GLuint none[4] = {0xFFFFFFFFu, 0, 0, 0};
      glClearBufferuiv(GL_COLOR, 0, none);
      const GLfloat far_depth = 1.f;
      glClearBufferfv(GL_DEPTH, 0, &far_depth);
      glFrontFace(front);
      if (culling != nullptr) {
        scene.DrawVisualDepth(X_WL, clip, chunk_program, {}, culling);
      } else {
        DrawOptions all;
        all.require_visual = true;
        scene.DrawGeometry(X_WL, clip, kRoleAll, program, all);
      }
      glFrontFace(GL_CCW);
      std::vector<uint32_t> rgba(size_t(n) * n * 4), out(size_t(n) * n);
      glReadPixels(0, 0, n, n, GL_RGBA_INTEGER, GL_UNSIGNED_INT, rgba.data());
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      for (size_t k = 0; k < out.size(); ++k) out[k] = rgba[4 * k];
      return out;
    }
  };
};

TEST_F(DepthChunks, CulledChunkedDepthEqualsUnculledPerGeometryDepth) {
  for (const char* file : {"worlds/kitchen/kitchen.yaml", "worlds/cupboard/cupboard.yaml"}) {
    const World w = LoadWorld(std::string(ARTICOVER_SOURCE_DIR) + "/" + file);
    SceneGpu scene(w);
    ASSERT_GT(scene.depth_chunk_count(), 0);
    size_t visual = 0;
    for (const Geometry& g : w.geometries) visual += g.visual;
    EXPECT_LT(size_t(scene.depth_chunk_count()), visual) << file;  // fewer draws
    WorldState s = WorldState::Initial(w);
    for (size_t i = 0; i < s.articulation.size(); i += 2) s.articulation[i] = 0.7;
    const std::vector<Iso3> X_WL = LinkPoses(w, s);
    Target target(96);
    const double near_m = 0.01;
    std::mt19937 rng(3);
    const AlignedBox3 b = w.Bounds();
    std::uniform_real_distribution<double> ux(b.min().x(), b.max().x()),
        uy(b.min().y(), b.max().y()), uz(0.05, b.max().z());
    std::vector<Vec3> eyes;
    for (int k = 0; k < 14; ++k) eyes.emplace_back(ux(rng), uy(rng), uz(rng));
    // Eyes on ROIs (inside furniture) and a hair above a board (within the near distance).
    for (size_t r = 0; r < w.rois.size(); r += 3) {
      const Vec3 c = X_WL[size_t(w.rois[r].link)] * w.rois[r].mesh.bounds().center();
      eyes.push_back(c + Vec3(0, 0, 0.05));
      eyes.push_back(c + Vec3(0, 0, 0.004));
    }
    int64_t covered = 0, differing = 0, total = 0;
    double max_diff = 0.0;
    for (const Vec3& eye : eyes) {
      SceneGpu::DepthCulling culling;
      culling.eye_W = eye;
      culling.clearance_m = 1.01 * std::sqrt(3.0) * near_m;
      for (int face = 0; face < 6; ++face) {
        const Eigen::Matrix4f clip = detail::CubeFaceClip(face, eye, near_m, 10.0);
        const detail::FaceBasis fb = detail::CubeFaceBasis(face);
        const GLenum front = fb.S.dot(fb.T.cross(fb.A)) < 0 ? GL_CCW : GL_CW;
        const std::vector<uint32_t> ref = target.Draw(scene, X_WL, clip, front, nullptr);
        // Chunked, clip-volume culled, no back-face culling (clearance beyond the room): exact.
        SceneGpu::DepthCulling never = culling;
        never.clearance_m = 1e9;
        ASSERT_EQ(target.Draw(scene, X_WL, clip, front, &never), ref)
            << file << " eye (" << eye.transpose() << ") face " << face;
        // With back-face culling: where two solids touch, the culled back face of one and the
        // kept front face of the other are the same plane and round a few ulps apart.
        const std::vector<uint32_t> got = target.Draw(scene, X_WL, clip, front, &culling);
        for (size_t k = 0; k < ref.size(); ++k) {
          if (got[k] == ref[k]) continue;
          ++differing;
          ASSERT_TRUE(got[k] != 0xFFFFFFFFu && ref[k] != 0xFFFFFFFFu) << file << " pixel " << k;
          float g = 0.f, r = 0.f;
          std::memcpy(&g, &got[k], 4);
          std::memcpy(&r, &ref[k], 4);
          max_diff = std::max(max_diff, double(std::abs(g - r)));
        }
        total += int64_t(ref.size());
        for (uint32_t v : ref) covered += v != 0xFFFFFFFFu;
      }
    }
    EXPECT_GT(covered, total / 4) << file;  // the views do see geometry
    std::printf(
        "[ stats    ] %s: %lld of %lld pixels differ with back-face culling, by at most %.3g\n",
        file, static_cast<long long>(differing), static_cast<long long>(total), max_diff);
    EXPECT_LE(differing, total / 1000) << file;
    EXPECT_LE(max_diff, 1e-6) << file;
  }
}

}  // namespace
}  // namespace articover::gpu
