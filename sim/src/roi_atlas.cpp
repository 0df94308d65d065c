#include "articover/sim/roi_atlas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <tuple>

namespace articover {

namespace {

constexpr int kGutter = 1;

// A chart: one or two triangles laid out in a rectangle of w x h metres. local[k] are the
// chart coordinates (metres) of corner k of the chart's triangles.
struct Chart {
  double w = 0, h = 0;
  std::vector<std::array<Vec3, 3>> tris;  // link-frame corners, original winding
  std::vector<std::array<Vec2, 3>> local;
  Vec3 normal = Vec3::UnitZ();
  // Placement in texels.
  int tw = 0, th = 0, x0 = 0, y0 = 0;
};

struct Tri {
  std::array<Vec3, 3> p;
  Vec3 normal;
  double area;
};

// Quantised position key so duplicated vertices (one per face) still share edges.
using Key = std::tuple<int64_t, int64_t, int64_t>;
Key Quantise(const Vec3& p) {
  const double q = 1e6;  // 1 micrometre
  return {std::llround(p.x() * q), std::llround(p.y() * q), std::llround(p.z() * q)};
}

// If triangles a and b share an edge and together form a rectangle, returns the rectangle's
// chart; otherwise nothing.
std::optional<Chart> RectangleChart(const Tri& a, const Tri& b) {
  if (a.normal.dot(b.normal) < 1.0 - 1e-6) return std::nullopt;
  for (int ea = 0; ea < 3; ++ea) {
    const Vec3& p = a.p[ea];
    const Vec3& q = a.p[(ea + 1) % 3];
    const Vec3& oa = a.p[(ea + 2) % 3];
    for (int eb = 0; eb < 3; ++eb) {
      // Consistent winding: b runs the shared edge the other way (q -> p).
      if (Quantise(b.p[eb]) != Quantise(q) || Quantise(b.p[(eb + 1) % 3]) != Quantise(p)) continue;
      const Vec3& ob = b.p[(eb + 2) % 3];
      const double scale = (q - p).norm();
      const double tol = 1e-5 * scale;
      const Vec3 u = p - oa, v = q - oa;  // sides from the corner opposite the diagonal
      if (std::abs(u.dot(v)) > tol * scale) return std::nullopt;  // right angle at oa
      if ((oa + ob - p - q).norm() > tol) return std::nullopt;    // parallelogram
      Chart c;
      c.w = u.norm();
      c.h = v.norm();
      c.normal = a.normal;
      const Vec3 ud = u / c.w, vd = v / c.h;
      auto to_local = [&](const Vec3& x) { return Vec2((x - oa).dot(ud), (x - oa).dot(vd)); };
      for (const Tri* t : {&a, &b}) {
        c.tris.push_back(t->p);
        c.local.push_back({to_local(t->p[0]), to_local(t->p[1]), to_local(t->p[2])});
      }
      return c;
    }
  }
  return std::nullopt;
}

Chart TriangleChart(const Tri& t) {
  // Longest edge along the chart's x axis: the third corner then projects inside it.
  int e = 0;
  double best = -1;
  for (int k = 0; k < 3; ++k) {
    const double len = (t.p[(k + 1) % 3] - t.p[k]).norm();
    if (len > best) best = len, e = k;
  }
  const Vec3& A = t.p[e];
  const Vec3& B = t.p[(e + 1) % 3];
  const Vec3 xd = (B - A) / best;
  const Vec3 yd = t.normal.cross(xd);
  Chart c;
  c.normal = t.normal;
  c.tris.push_back(t.p);
  std::array<Vec2, 3> loc;
  for (int k = 0; k < 3; ++k) loc[k] = Vec2((t.p[k] - A).dot(xd), (t.p[k] - A).dot(yd));
  // Flip so the chart lies in y >= 0 (yd may point either way relative to the third corner).
  const double ymin = std::min({loc[0].y(), loc[1].y(), loc[2].y()});
  if (ymin < 0) {
    for (Vec2& l : loc) l.y() = -l.y();
  }
  double xmin = 0, xmax = 0, ymax = 0;
  for (Vec2& l : loc) {
    xmin = std::min(xmin, l.x()), xmax = std::max(xmax, l.x()), ymax = std::max(ymax, l.y());
    l.y() = std::max(0.0, l.y());
  }
  for (Vec2& l : loc) l.x() -= xmin;
  c.w = xmax - xmin;
  c.h = ymax;
  c.local.push_back(loc);
  return c;
}

// Shelf packing at density d; returns the atlas size (may exceed the limit).
std::pair<int, int> Pack(std::vector<Chart>& charts, double d) {
  int64_t area = 0;
  int max_w = 1;
  // Chart sizes round up, less a 1e-3 texel slack: float vertex noise (0.6f * 100 = 60.0000024)
  // must not add a texel column; the slack stays inside the gutter.
  for (Chart& c : charts) {
    c.tw = std::max(1, static_cast<int>(std::ceil(c.w * d - 1e-3)));
    c.th = std::max(1, static_cast<int>(std::ceil(c.h * d - 1e-3)));
    area += int64_t(c.tw + kGutter) * (c.th + kGutter);
    max_w = std::max(max_w, c.tw);
  }
  std::vector<size_t> order(charts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return charts[a].th > charts[b].th; });
  // Roughly square, but never wider than all charts side by side (one chart: a tight fit).
  int64_t row_w = kGutter;
  for (const Chart& c : charts) row_w += c.tw + kGutter;
  const int square = static_cast<int>(std::ceil(std::sqrt(double(area)) * 1.05)) + kGutter;
  const int width =
      static_cast<int>(std::max<int64_t>(max_w + 2 * kGutter, std::min<int64_t>(square, row_w)));
  int x = kGutter, y = kGutter, shelf = 0;
  for (size_t i : order) {
    Chart& c = charts[i];
    if (x + c.tw + kGutter > width) {
      y += shelf + kGutter;
      x = kGutter;
      shelf = 0;
    }
    c.x0 = x;
    c.y0 = y;
    x += c.tw + kGutter;
    shelf = std::max(shelf, c.th);
  }
  return {width, y + shelf + kGutter};
}

double Edge(const Vec2& a, const Vec2& b, const Vec2& p) {
  return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
}

}  // namespace

void RasterizeRoiMask(RoiSurface& roi, int width, int height) {
  roi.texture_width = width;
  roi.texture_height = height;
  roi.texel_mask.assign(static_cast<size_t>(width) * height, 0);
  const TriangleMesh& m = roi.mesh;
  if (m.uvs.size() != m.positions.size()) {
    roi.texel_count = 0;
    return;
  }
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    Vec2 p[3];
    for (int k = 0; k < 3; ++k) {
      const Vec2f& uv = m.uvs[m.indices[t + k]];
      p[k] = Vec2(double(uv.x()) * width, double(uv.y()) * height);
    }
    const double area = Edge(p[0], p[1], p[2]);
    if (area == 0.0) continue;
    const double s = area > 0 ? 1.0 : -1.0;
    const double eps = 1e-9 * std::abs(area);
    const int i0 = std::max(0, int(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int i1 = std::min(width - 1, int(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int j0 = std::max(0, int(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int j1 = std::min(height - 1, int(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Vec2 c(i + 0.5, j + 0.5);
        if (s * Edge(p[0], p[1], c) >= -eps && s * Edge(p[1], p[2], c) >= -eps &&
            s * Edge(p[2], p[0], c) >= -eps) {
          roi.texel_mask[size_t(j) * width + i] = 1;
        }
      }
    }
  }
  roi.texel_count = std::count(roi.texel_mask.begin(), roi.texel_mask.end(), uint8_t{1});
}

RoiSurface BuildRoiAtlas(const TriangleMesh& mesh, double texels_per_m) {
  if (!(texels_per_m > 0.0) || !std::isfinite(texels_per_m)) {
    throw std::invalid_argument("BuildRoiAtlas: texels_per_m must be positive");
  }
  for (const Vec3f& p : mesh.positions) {
    if (!p.allFinite()) throw std::invalid_argument("BuildRoiAtlas: NaN or infinite vertex");
  }
  std::vector<Tri> tris;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    if (mesh.indices[t] >= mesh.positions.size() || mesh.indices[t + 1] >= mesh.positions.size() ||
        mesh.indices[t + 2] >= mesh.positions.size()) {
      throw std::invalid_argument("BuildRoiAtlas: vertex index out of range");
    }
    Tri tri;
    for (int k = 0; k < 3; ++k) tri.p[k] = mesh.positions[mesh.indices[t + k]].cast<double>();
    const Vec3 n = (tri.p[1] - tri.p[0]).cross(tri.p[2] - tri.p[0]);
    tri.area = 0.5 * n.norm();
    if (!(tri.area > 1e-14)) continue;
    tri.normal = n.normalized();
    tris.push_back(tri);
  }
  // Pair triangles into rectangles through shared edges (greedy, in mesh order).
  std::map<std::pair<Key, Key>, std::vector<size_t>> by_edge;
  for (size_t i = 0; i < tris.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      Key a = Quantise(tris[i].p[k]), b = Quantise(tris[i].p[(k + 1) % 3]);
      if (b < a) std::swap(a, b);
      by_edge[{a, b}].push_back(i);
    }
  }
  std::vector<uint8_t> used(tris.size(), 0);
  std::vector<Chart> charts;
  for (size_t i = 0; i < tris.size(); ++i) {
    if (used[i]) continue;
    used[i] = 1;
    std::optional<Chart> rect;
    for (int k = 0; k < 3 && !rect; ++k) {
      Key a = Quantise(tris[i].p[k]), b = Quantise(tris[i].p[(k + 1) % 3]);
      if (b < a) std::swap(a, b);
      for (size_t j : by_edge[{a, b}]) {
        if (used[j]) continue;
        rect = RectangleChart(tris[i], tris[j]);
        if (rect) {
          used[j] = 1;
          break;
        }
      }
    }
    charts.push_back(rect ? std::move(*rect) : TriangleChart(tris[i]));
  }

  RoiSurface roi;
  roi.mesh.name = mesh.name;
  roi.mesh.material = mesh.material;
  double d = texels_per_m;
  // No chart may be wider than the texture: lower the density up front (this also keeps the
  // texel sizes of absurdly large inputs within int range).
  double max_dim = 0;
  for (const Chart& c : charts) max_dim = std::max({max_dim, c.w, c.h});
  const double max_chart = kMaxRoiTextureSide - 2 * kGutter;
  if (max_dim * d > max_chart) d = 0.999 * max_chart / max_dim;
  std::pair<int, int> size{1, 1};
  bool fits = false;
  for (int attempt = 0; attempt < 40; ++attempt) {
    size = Pack(charts, d);
    const int side = std::max(size.first, size.second);
    if (side <= kMaxRoiTextureSide) {
      fits = true;
      break;
    }
    d *= std::min(0.95, double(kMaxRoiTextureSide) / side);
  }
  if (!fits) {
    throw std::invalid_argument("BuildRoiAtlas: " + std::to_string(charts.size()) +
                                " charts do not fit a " + std::to_string(kMaxRoiTextureSide) +
                                "^2 texture");
  }
  const double W = size.first, H = size.second;
  for (const Chart& c : charts) {
    // Vertices are shared inside a chart (a rectangle has 4) and duplicated across charts.
    std::vector<std::pair<Key, uint32_t>> chart_vertices;
    for (size_t t = 0; t < c.tris.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const Key key = Quantise(c.tris[t][k]);
        auto it = std::find_if(chart_vertices.begin(), chart_vertices.end(),
                               [&](const auto& e) { return e.first == key; });
        if (it != chart_vertices.end()) {
          roi.mesh.indices.push_back(it->second);
          continue;
        }
        const uint32_t index = static_cast<uint32_t>(roi.mesh.positions.size());
        chart_vertices.emplace_back(key, index);
        roi.mesh.positions.push_back(c.tris[t][k].cast<float>());
        roi.mesh.normals.push_back(c.normal.cast<float>());
        const Vec2 texel = Vec2(c.x0, c.y0) + d * c.local[t][k];
        roi.mesh.uvs.emplace_back(float(texel.x() / W), float(texel.y() / H));
        roi.mesh.indices.push_back(index);
      }
    }
  }
  roi.area_m2 = roi.mesh.area_m2();
  roi.texels_per_m = d;
  RasterizeRoiMask(roi, size.first, size.second);
  return roi;
}

}  // namespace articover
