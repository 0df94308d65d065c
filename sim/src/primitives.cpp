#include "primitives.h"

#include <cmath>
#include <numbers>

namespace articover::detail {

namespace {

void AddVertex(TriangleMesh& m, const Vec3& p, const Vec3& n) {
  m.positions.push_back(p.cast<float>());
  m.normals.push_back(n.cast<float>());
}

// Quad a-b-c-d counter-clockwise seen from the side `n` points to.
void AddQuad(TriangleMesh& m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
             const Vec3& n) {
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  AddVertex(m, a, n);
  AddVertex(m, b, n);
  AddVertex(m, c, n);
  AddVertex(m, d, n);
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

}  // namespace

TriangleMesh MakeBox(const Vec3& size_m, unsigned faces) {
  TriangleMesh m;
  const Vec3 h = 0.5 * size_m;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    if (h[u] <= 0.0 || h[v] <= 0.0) continue;  // this face would have zero area
    for (int sign : {+1, -1}) {
      const int bit = axis * 2 + (sign > 0 ? 0 : 1);
      if (!(faces & (1u << bit))) continue;
      Vec3 n = Vec3::Zero();
      n[axis] = sign;
      auto corner = [&](double su, double sv) {
        Vec3 p = Vec3::Zero();
        p[axis] = sign * h[axis];
        p[u] = su * h[u];
        p[v] = sv * h[v];
        return p;
      };
      // (u, v, axis) is right-handed, so (-,-) (+,-) (+,+) (-,+) is CCW seen from +axis.
      if (sign > 0) {
        AddQuad(m, corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1), n);
      } else {
        AddQuad(m, corner(-1, -1), corner(-1, 1), corner(1, 1), corner(1, -1), n);
      }
    }
  }
  return m;
}

TriangleMesh MakeCylinder(double r, double length, int segments) {
  TriangleMesh m;
  const double hz = 0.5 * length;
  auto ring = [&](int i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    return Vec3(std::cos(a), std::sin(a), 0.0);
  };
  // Side: one quad per segment, normals radial (smooth).
  for (int i = 0; i < segments; ++i) {
    const Vec3 d0 = ring(i), d1 = ring(i + 1);
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    AddVertex(m, r * d0 + Vec3(0, 0, -hz), d0);
    AddVertex(m, r * d1 + Vec3(0, 0, -hz), d1);
    AddVertex(m, r * d1 + Vec3(0, 0, hz), d1);
    AddVertex(m, r * d0 + Vec3(0, 0, hz), d0);
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  // Caps: fans around a centre vertex.
  for (int sign : {+1, -1}) {
    const Vec3 n(0, 0, sign);
    const uint32_t centre = static_cast<uint32_t>(m.positions.size());
    AddVertex(m, Vec3(0, 0, sign * hz), n);
    for (int i = 0; i < segments; ++i) AddVertex(m, r * ring(i) + Vec3(0, 0, sign * hz), n);
    for (int i = 0; i < segments; ++i) {
      const uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % segments;
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {centre, a, b});
      } else {
        m.indices.insert(m.indices.end(), {centre, b, a});
      }
    }
  }
  return m;
}

TriangleMesh MakeSphere(double r, int segments) {
  TriangleMesh m;
  const int rings = std::max(2, segments / 2);
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * i / rings;  // from +z down
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / segments;
      const Vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                   std::cos(theta));
      AddVertex(m, r * n, n);
    }
  }
  const int stride = segments + 1;
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = i * stride + j, b = a + 1, c = a + stride, d = c + 1;
      // Poles produce one degenerate triangle per quad: leave it out here.
      if (i != 0) m.indices.insert(m.indices.end(), {a, c, b});
      if (i != rings - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  }
  return m;
}

TriangleMesh MakeQuad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TriangleMesh m;
  Vec3 n = (b - a).cross(c - a) + (c - a).cross(d - a);
  if (n.norm() > 0) n.normalize();
  AddQuad(m, a, b, c, d, n);
  return m;
}

void TransformMesh(TriangleMesh& mesh, const Eigen::Affine3d& X) {
  const Eigen::Matrix3d normal_matrix = X.linear().inverse().transpose();
  for (Vec3f& p : mesh.positions) p = (X * p.cast<double>()).cast<float>();
  for (Vec3f& n : mesh.normals) {
    Vec3 t = normal_matrix * n.cast<double>();
    const double len = t.norm();
    n = (len > 0 ? Vec3(t / len) : t).cast<float>();
  }
  // A mirroring transform (negative scale) flips the winding: restore outward orientation.
  if (X.linear().determinant() < 0) {
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
  }
}

}  // namespace articover::detail
