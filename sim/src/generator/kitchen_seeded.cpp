// The seeded kitchen generator: a random plan (room, layout, rows of modules, appliances, which
// containers hold ROIs, doorway, table, robot start) built with the shared furniture builders,
// checked with the geometric checks and rejected until a layout passes.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/sim/generator.h"
#include "checks.h"
#include "furniture.h"
#include "model.h"
#include "writers.h"

namespace articover {
namespace {

using namespace gen;  // NOLINT(build/namespaces): the generator's internal vocabulary

constexpr double kCornerFiller = 0.05;  // L-shape: filler between the corner and the west run

// ---------------------------------------------------------------------------------------------
// Deterministic random numbers (portable: no std distributions)
// ---------------------------------------------------------------------------------------------
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double Uniform() { return double(engine_() >> 11) * 0x1.0p-53; }  // [0,1)
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  /// Uniform on a grid: a + k*step, k integer, within [a, b].
  double Grid(double a, double b, double step) {
    const int n = int(std::floor((b - a) / step + 1e-9)) + 1;
    return a + step * Index(n);
  }
  int Index(int n) { return std::min(n - 1, int(Uniform() * n)); }
  bool Chance(double p) { return Uniform() < p; }
  template <class T>
  const T& Pick(const std::vector<T>& v) {
    return v[size_t(Index(int(v.size())))];
  }

 private:
  std::mt19937_64 engine_;
};

uint64_t SplitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct Scene {
  Model m{"kitchen"};
  double rx = 5, ry = 4;
  Pose2 start;  // yaw in radians
  std::string layout;
  std::vector<GeneratedModule> modules;
};

// ---------------------------------------------------------------------------------------------
// Layout
// ---------------------------------------------------------------------------------------------
// A row of base (or wall) modules along a wall. Positions s run along the row; `dir` is the
// world direction of increasing s; the cabinet's +x axis is `cab_x` (+1: along dir, -1: against).
struct ModulePlan {
  std::string type;  // door, double, drawers, dishwasher, corner
  double width = 0.6;
  int drawers = 0;
  std::vector<bool> roi;                  // per container in the module
  bool free_lo = false, free_hi = false;  // neighbour along -s / +s is an ordinary module
};

std::vector<ModulePlan> PlanRow(Rng& rng, double length, bool& dishwasher_used, bool upper) {
  std::vector<ModulePlan> row;
  double left = length;
  const std::vector<double> narrow = {0.4, 0.45, 0.5, 0.6};
  while (left >= 0.4 - 1e-9) {
    ModulePlan p;
    if (upper) {
      p.type = "door";
      std::vector<double> w;
      for (double v : {0.4, 0.5, 0.6})
        if (v <= left + 1e-9) w.push_back(v);
      p.width = rng.Pick(w);
    } else {
      const double u = rng.Uniform();
      if (!dishwasher_used && left >= 0.6 - 1e-9 && u < 0.15) {
        p.type = "dishwasher";
        p.width = 0.6;
        dishwasher_used = true;
      } else if (left >= 0.8 - 1e-9 && u < 0.3) {
        p.type = "double";
        std::vector<double> w;
        for (double v : {0.8, 0.9, 1.0})
          if (v <= left + 1e-9) w.push_back(v);
        p.width = rng.Pick(w);
      } else {
        p.type = u < 0.65 ? "drawers" : "door";
        std::vector<double> w;
        for (double v : narrow)
          if (v <= left + 1e-9) w.push_back(v);
        p.width = rng.Pick(w);
        if (p.type == "drawers") p.drawers = 2 + rng.Index(3);
      }
    }
    left -= p.width;
    row.push_back(p);
  }
  for (size_t i = 0; i < row.size(); ++i) {
    row[i].free_lo = i > 0;
    row[i].free_hi = i + 1 < row.size();
  }
  return row;
}

double RowLength(const std::vector<ModulePlan>& row) {
  double s = 0;
  for (const auto& p : row) s += p.width;
  return s;
}

struct Builder {
  Scene& sc;
  Rng& rng;
  std::map<std::string, int> type_count;

  std::string NextName(const std::string& type) {
    return type + "_" + std::to_string(++type_count[type]);
  }

  // Places a module at row position s (centre) of row `row` (N, W, S).
  void Place(char row, double s, double depth, V3& xyz, double& yaw_deg) const {
    if (row == 'N') {
      xyz = {s, sc.ry - depth, 0.0};
      yaw_deg = 0.0;
    } else if (row == 'W') {
      xyz = {depth, s, 0.0};
      yaw_deg = 90.0;
    } else {  // S
      xyz = {s, depth, 0.0};
      yaw_deg = 180.0;
    }
  }

  // Where a module goes: its cabinet's placement, width, and whether the neighbour on the
  // cabinet's -x / +x side is an ordinary module (a door may swing over it).
  struct Slot {
    V3 xyz;
    double yaw, W;
    bool free_xl, free_xr;
  };

  std::string BuildUpper(const ModulePlan& p, const Slot& at) {
    const std::string name = NextName("upper");
    Section sec;
    sec.type = "door";
    sec.name = name + "_door";
    sec.shelves = {0.33};
    sec.shelf_roi = false;
    sec.roi = p.roi[0];
    sec.door.mass = 3.5;
    sec.door.cost = kUpperCost;
    sec.door.handle = "bottom";
    if (at.free_xr) {
      sec.door.hinge = "right";
    } else {
      sec.door.hinge = at.free_xl ? "left" : (rng.Chance(0.5) ? "left" : "right");
      if (!at.free_xl) sec.door.upper = 1.45;
    }
    Cabinet(sc.m, name, at.xyz, at.yaw, at.W, 0.35, 0.7, 1.40, {sec}, T, false);
    return name;
  }

  std::string BuildDoors(const ModulePlan& p, const Slot& at) {
    const std::string name = NextName(p.type == "door" ? "cupboard" : "double");
    Section sec;
    sec.type = p.type;
    sec.name = name + (p.type == "door" ? "_door" : "_door_l");
    sec.name_r = name + "_door_r";
    sec.shelves = {0.32};
    sec.roi = p.roi[0];
    sec.door.mass = p.type == "door" ? 4.0 : 3.0;
    if (p.type == "door") {
      if (at.free_xr && (!at.free_xl || rng.Chance(0.5))) {
        sec.door.hinge = "right";
      } else if (at.free_xl) {
        sec.door.hinge = "left";
      } else {
        sec.door.hinge = "left";
        sec.door.upper = 1.45;
      }
    } else if (!at.free_xl || !at.free_xr) {
      sec.door.upper = 1.45;
    }
    Cabinet(sc.m, name, at.xyz, at.yaw, at.W, 0.6, 0.77, 0.1, {sec});
    return name;
  }

  std::string BuildDishwasher(const ModulePlan& p, const Slot& at) {
    const std::string name = NextName("dishwasher");
    Section sec;
    sec.type = "dishwasher";
    sec.name = name + "_door";
    sec.Td = 0.03;
    sec.mass = 6.0;
    sec.door.upper = 1.55;
    sec.roi = p.roi[0];
    Cabinet(sc.m, name, at.xyz, at.yaw, at.W, 0.6, 0.77, 0.1, {sec}, T, true, "steel");
    return name;
  }

  std::string BuildDrawers(const ModulePlan& p, const Slot& at) {
    const std::string name = NextName("drawers");
    // heights of the upper drawers (bottom to top after the free bottom one)
    std::vector<double> hs;
    if (p.drawers == 2) hs = {0.3};
    if (p.drawers == 3) hs = {0.22, 0.16};
    if (p.drawers == 4) hs = {0.2, 0.16, 0.14};
    std::vector<Section> secs;
    for (int i = 0; i < p.drawers; ++i) {
      Section sec;
      sec.type = "drawer";
      sec.name = name + "_" + std::to_string(p.drawers - i);  // numbered from the top
      sec.h = i == 0 ? 0.0 : hs[size_t(i - 1)];
      sec.mass = i == 0 ? 4.0 : (i == 1 ? 3.5 : 2.5);
      sec.roi = p.roi[size_t(i)];
      secs.push_back(sec);
    }
    Cabinet(sc.m, name, at.xyz, at.yaw, at.W, 0.6, 0.77, 0.1, secs);
    return name;
  }

  std::string BuildCorner(const Slot& at, bool upper) {
    const std::string name = NextName(upper ? "upper_corner" : "corner");
    Section sec;
    sec.type = "panel";
    sec.roi = false;
    Cabinet(sc.m, name, at.xyz, at.yaw, at.W, 0.6, 0.77, 0.1, {sec});
    return name;
  }

  // Builds a base (upper = false) or wall row. s0: row start; sign: +1 if the row runs towards
  // increasing world coordinate, -1 otherwise. cab_x_along: whether the cabinet's +x points
  // along the row direction.
  void BuildRow(char row, double s0, int sign, const std::vector<ModulePlan>& plans, bool upper) {
    double s = s0;
    // The cabinet's +x runs along +world x (N), +world y (W), -world x (S).
    const int cab_x = row == 'N' ? 1 : row == 'W' ? 1 : -1;
    const bool along = cab_x * sign > 0;  // cabinet +x along the row direction
    for (const auto& p : plans) {
      const double centre = s + sign * p.width / 2;
      s += sign * p.width;
      // free on the cabinet's -x / +x side
      const bool free_xl = along ? p.free_lo : p.free_hi;
      const bool free_xr = along ? p.free_hi : p.free_lo;
      const double depth = upper ? 0.35 : 0.6;
      V3 xyz;
      double yaw;
      Place(row, centre, depth, xyz, yaw);
      GeneratedModule gm;
      gm.type = upper ? "wall_" + p.type : p.type;
      gm.width_m = p.width;
      const size_t obj0 = sc.m.objects.size(), roi0 = sc.m.rois.size();
      const Slot slot{xyz, yaw, p.width, free_xl, free_xr};
      if (upper)
        gm.name = BuildUpper(p, slot);
      else if (p.type == "door" || p.type == "double")
        gm.name = BuildDoors(p, slot);
      else if (p.type == "dishwasher")
        gm.name = BuildDishwasher(p, slot);
      else if (p.type == "drawers")
        gm.name = BuildDrawers(p, slot);
      else if (p.type == "corner")
        gm.name = BuildCorner(slot, upper);
      for (size_t i = obj0; i < sc.m.objects.size(); ++i)
        gm.objects.push_back(sc.m.objects[i].name);
      for (size_t i = roi0; i < sc.m.rois.size(); ++i) gm.rois.push_back(sc.m.rois[i].name);
      sc.modules.push_back(gm);
    }
  }

  void Record(const std::string& name, const std::string& type, double width, size_t obj0,
              size_t roi0) {
    GeneratedModule gm;
    gm.name = name;
    gm.type = type;
    gm.width_m = width;
    for (size_t i = obj0; i < sc.m.objects.size(); ++i) gm.objects.push_back(sc.m.objects[i].name);
    for (size_t i = roi0; i < sc.m.rois.size(); ++i) gm.rois.push_back(sc.m.rois[i].name);
    sc.modules.push_back(gm);
  }
};

struct Rect {
  double x0, y0, x1, y1;
  bool Overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// One kitchen: the plan (room, layout, rows, which containers hold ROIs, doorway) is drawn
// first, then the rows, appliances, countertops, table and robot start are built. The units run
// in a fixed order because every one of them draws from the same random sequence.
class KitchenBuilder {
 public:
  KitchenBuilder(uint64_t seed, int attempt)
      : rng_(SplitMix(seed ^ SplitMix(uint64_t(attempt) + 0x5EEDull))), b_{sc_, rng_, {}} {}

  Scene Build() {
    PlanRoom();
    PlanRows();
    PlanRois();
    AddRoomShell();
    BuildRows();
    BuildFridge();
    BuildPantry();
    BuildCountertops();
    keepout_.push_back(doorway_keepout_);
    PlaceTable();
    PlaceRobotStart();
    return std::move(sc_);
  }

 private:
  // The room, the layout, the fridge and the pantry.
  void PlanRoom() {
    rx_ = rng_.Grid(4.0, 6.0, 0.05);
    ry_ = rng_.Grid(3.0, 5.0, 0.05);
    sc_.rx = rx_;
    sc_.ry = ry_;
    Reachable floor;
    floor.max = {rx_, ry_};
    sc_.m.reachable = {floor};
    const int li = rng_.Index(3);
    sc_.layout = li == 0 ? "single" : li == 1 ? "L" : "galley";
    l_shape_ = sc_.layout == "L";
    galley_ = sc_.layout == "galley";
    fridge_ = rng_.Chance(0.85);
    fw_ = rng_.Pick(std::vector<double>{0.6, 0.65, 0.7});
    fh_ = rng_.Grid(1.75, 1.9, 0.01);
    fridge_west_ = fridge_ && !l_shape_ && rng_.Chance(0.5);
    pantry_ = rng_.Chance(galley_ ? 0.6 : 0.7);
    pw_ = rng_.Grid(0.6, 1.0, 0.05);
  }

  // The base rows (north; west for L; south for galley) and the wall rows above them.
  void PlanRows() {
    // north row range [n0, n1] of base modules (fridge outside it)
    n0_ = l_shape_ ? 0.65 : (fridge_west_ ? fw_ : 0.0);
    const double n_avail_end =
        rx_ - ((pantry_ && !galley_) ? 0.6 : 0.0) - ((fridge_ && !fridge_west_) ? fw_ : 0);
    const double n_target = std::max(2.0, rng_.Uniform(0.6, 1.0) * (n_avail_end - n0_));
    bool dishwasher_used = false;
    north_ = PlanRow(rng_, std::min(n_target, n_avail_end - n0_), dishwasher_used, false);
    if (l_shape_) {
      const double avail = ry_ - 0.6 - kCornerFiller - 0.3;
      const double w_len = std::max(1.2, rng_.Uniform(0.5, 1.0) * avail);
      west_ = PlanRow(rng_, std::min(w_len, avail), dishwasher_used, false);
    }
    if (galley_) {
      const double avail = rx_ - (pantry_ ? 2 * pw_ + 0.15 : 0.0);
      const double s_len = std::max(1.2, rng_.Uniform(0.5, 1.0) * avail);
      south_ = PlanRow(rng_, std::min(s_len, avail), dishwasher_used, false);
    }
    uppers_n_ = rng_.Chance(0.85);
    uppers_w_ = l_shape_ && rng_.Chance(0.85);
    n1_ = n0_ + RowLength(north_);
    un0_ = l_shape_ ? 0.4 : n0_;
    if (uppers_n_) upper_n_ = PlanRow(rng_, n1_ - un0_, dishwasher_used, true);
    // south end of the west base row
    w_end_ = ry_ - 0.6 - (l_shape_ ? kCornerFiller : 0.0) - RowLength(west_);
    if (uppers_w_) upper_w_ = PlanRow(rng_, (ry_ - 0.35) - w_end_, dishwasher_used, true);
  }

  // Which containers hold ROIs: a random subset, at least 3.
  void PlanRois() {
    std::vector<std::vector<bool>*> flags;
    for (auto* row : {&north_, &west_, &south_, &upper_n_, &upper_w_}) {
      for (auto& p : *row) {
        p.roi.assign(size_t(std::max(1, p.drawers)), false);
        for (size_t i = 0; i < p.roi.size(); ++i) p.roi[i] = rng_.Chance(0.6);
        flags.push_back(&p.roi);
      }
    }
    fridge_roi_ = rng_.Chance(0.6);
    pantry_roi_ = rng_.Chance(0.6);
    auto count_rois = [&] {
      int n = (fridge_ && fridge_roi_ ? 1 : 0) + (pantry_ && pantry_roi_ ? 1 : 0);
      for (auto* f : flags)
        for (bool v : *f) n += v;
      return n;
    };
    for (int guard = 0; count_rois() < 3 && guard < 100 && !flags.empty(); ++guard) {
      auto* f = flags[size_t(rng_.Index(int(flags.size())))];
      (*f)[size_t(rng_.Index(int(f->size())))] = true;
    }
  }

  // Floor and walls with the doorway (east wall for galley, else south).
  void AddRoomShell() {
    std::vector<WallGap> gaps;
    if (galley_) {
      const double lo = pantry_ ? 1.0 : 0.8, hi = ry_ - 0.75 - 0.9;
      const double a = hi > lo ? rng_.Grid(lo, hi, 0.05) : lo;
      gaps.push_back({'E', a, a + 0.9});
      doorway_keepout_ = {rx_ - 1.0, a, rx_, a + 0.9};
    } else {
      const double a = rng_.Grid(l_shape_ ? 1.0 : 0.6, rx_ - 1.6, 0.05);
      gaps.push_back({'S', a, a + 0.9});
      doorway_keepout_ = {a, 0.0, a + 0.9, 1.0};
    }
    FloorAndWalls(sc_.m, 0.0, 0.0, rx_, ry_, gaps);
  }

  // The planned rows; the table keeps out of the fronts + 1 m.
  void BuildRows() {
    Model& m = sc_.m;
    if (l_shape_) {
      ModulePlan corner;
      corner.type = "corner";
      corner.width = 0.65;
      b_.BuildRow('N', 0.0, +1, {corner}, false);
    }
    b_.BuildRow('N', n0_, +1, north_, false);
    keepout_.push_back({0.0, ry_ - 1.75, rx_, ry_});
    if (l_shape_) {
      // A filler between the corner and the west run: without it a west drawer (or the
      // dishwasher door) next to the corner runs into the handles of the north run's first
      // module.
      m.AddLink("corner_filler", "world");
      m.Box("corner_filler", "panel", {0.0, ry_ - 0.6 - kCornerFiller, 0.1}, {0.6, ry_ - 0.6, 0.87},
            "front");
      m.Box("corner_filler", "plinth", {0.02, ry_ - 0.6 - kCornerFiller, 0.0},
            {0.54, ry_ - 0.6, 0.1}, "dark");
      b_.BuildRow('W', ry_ - 0.6 - kCornerFiller, -1, west_, false);
      keepout_.push_back({0.0, w_end_ - 0.3, 1.75, ry_});
    }
    if (galley_) {
      b_.BuildRow('S', 0.0, +1, south_, false);
      keepout_.push_back({0.0, 0.0, rx_, 1.75});
    }
    if (uppers_n_) {
      if (l_shape_) {
        const size_t roi0 = m.rois.size(), obj0 = m.objects.size();
        Section sec;
        sec.type = "panel";
        sec.roi = false;
        Cabinet(m, "upper_corner", {0.2, ry_ - 0.35, 0.0}, 0.0, 0.4, 0.35, 0.7, 1.40, {sec}, T,
                false);
        b_.Record("upper_corner", "wall_corner", 0.4, obj0, roi0);
      }
      b_.BuildRow('N', un0_, +1, upper_n_, true);
    }
    if (uppers_w_) b_.BuildRow('W', ry_ - 0.35, -1, upper_w_, true);
  }

  // The fridge at an end of the north row, hinged towards the counter.
  void BuildFridge() {
    if (!fridge_) return;
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size(), obj0 = m.objects.size();
    const double cx = fridge_west_ ? fw_ / 2 : n1_ + fw_ / 2;
    Section sec = FridgeDoorSection(fridge_west_ ? "right" : "left");
    sec.roi = fridge_roi_;
    Cabinet(m, "fridge", {cx, ry_ - 0.7, 0.0}, 0.0, fw_, 0.7, fh_, 0.02, {sec}, 0.04, false,
            "appliance");
    b_.Record("fridge", "fridge", fw_, obj0, roi0);
  }

  // The pantry with a sliding door: on the east wall (door slides towards -y), or at the east
  // end of the galley's south row (door slides towards -x into the free gap).
  void BuildPantry() {
    if (!pantry_) return;
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size(), obj0 = m.objects.size();
    Rect pantry_rect{};
    if (galley_) {
      SlidingCabinet(m, "pantry", {rx_ - pw_ / 2 - 0.02, 0.5, 0.0}, 180.0, pw_, 0.5, 2.0, 0.02,
                     {0.45, 0.85, 1.25}, "pantry_door", 8.0, pantry_roi_);
      pantry_rect = {rx_ - 2 * pw_ - 0.1, 0.0, rx_, 1.6};
    } else {
      const double cy = ry_ - 0.1 - pw_ / 2;
      SlidingCabinet(m, "pantry", {rx_ - 0.5, cy, 0.0}, -90.0, pw_, 0.5, 2.0, 0.02,
                     {0.45, 0.85, 1.25}, "pantry_door", 8.0, pantry_roi_);
      pantry_rect = {rx_ - 1.6, cy - 1.5 * pw_ - 0.1, rx_, ry_};
    }
    keepout_.push_back(pantry_rect);
    b_.Record("pantry", "pantry", pw_, obj0, roi0);
  }

  // Countertops over the base rows, maybe with an ROI on the north one.
  void BuildCountertops() {
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size();
    m.AddLink("countertop", "world");
    const double fy = ry_ - 0.6, zc = 0.87;
    const double c0 = l_shape_ ? 0.0 : n0_;
    if (n1_ > c0 + 1e-9)
      m.Box("countertop", "north", {c0, fy - 0.02, zc}, {n1_, ry_, zc + 0.03}, "counter");
    if (l_shape_ && !west_.empty())
      m.Box("countertop", "west", {0.0, w_end_, zc}, {0.62, fy - 0.02, zc + 0.03}, "counter");
    const double s1 = RowLength(south_);
    if (galley_ && s1 > 0)
      m.Box("countertop", "south", {0.0, 0.0, zc}, {s1, 0.62, zc + 0.03}, "counter");
    if (n1_ - n0_ >= 1.0 && rng_.Chance(0.7)) {
      const double len = rng_.Grid(0.8, std::min(1.7, n1_ - n0_ - 0.1), 0.05);
      const double x = rng_.Uniform(n0_ + 0.05 + len / 2, n1_ - 0.05 - len / 2);
      m.rois.push_back(
          {"countertop", "countertop", {x, fy + 0.28, zc + 0.03 + ROI_LIFT}, {len, 0.5, 0.0}, {}});
    }
    if (m.L("countertop").shapes.empty()) {
      m.Box("countertop", "north", {c0, fy - 0.02, zc}, {c0 + 0.1, ry_, zc + 0.03}, "counter");
    }
    b_.Record("countertop", "countertop", n1_ - c0, m.objects.size(), roi0);
  }

  // Table and chairs in the free floor (1 m in front of every front, 0.35 m from walls).
  void PlaceTable() {
    if (!rng_.Chance(0.8)) return;
    const std::vector<std::array<double, 2>> sizes = {
        {1.2, 0.8}, {1.0, 0.7}, {1.4, 0.8}, {0.8, 0.8}};
    const auto ts = rng_.Pick(sizes);
    const int chairs = rng_.Chance(0.5) ? 4 : 2;
    for (int tries = 0; tries < 60; ++tries) {
      const double hx = ts[0] / 2 + 0.05, hy = 0.86 + 0.05;
      if (rx_ - 2 * hx - 0.7 <= 0 || ry_ - 2 * hy - 0.7 <= 0) break;
      const double cx = rng_.Grid(0.35 + hx, rx_ - 0.35 - hx, 0.05);
      const double cy = rng_.Grid(0.35 + hy, ry_ - 0.35 - hy, 0.05);
      const Rect r{cx - hx, cy - hy, cx + hx, cy + hy};
      bool ok = true;
      for (const auto& k : keepout_) ok = ok && !r.Overlaps(k);
      if (!ok) continue;
      AddTable(ts, chairs, cx, cy);
      keepout_.push_back(r);
      break;
    }
  }

  void AddTable(const std::array<double, 2>& ts, int chairs, double cx, double cy) {
    Model& m = sc_.m;
    const size_t roi0 = m.rois.size();
    Table(m, "table", cx, cy, ts[0], ts[1]);
    if (rng_.Chance(0.7)) {
      m.rois.push_back(
          {"table_top", "table", {0.0, 0.0, 0.75 + ROI_LIFT}, {ts[0] - 0.1, ts[1] - 0.1, 0.0}, {}});
    }
    // chairs along the long sides (backs away from the table), as in worlds/kitchen
    const double off = ts[0] >= 1.2 ? 0.3 : 0.0;
    const std::vector<double> dxs =
        chairs == 4 && off > 0 ? std::vector<double>{-off, off} : std::vector<double>{0.0};
    int k = 0;
    for (double dx : dxs) {
      Chair(m, "chair_" + std::to_string(++k), cx + dx, cy + 0.65, 0.0);
      Chair(m, "chair_" + std::to_string(++k), cx + dx, cy - 0.65, 180.0);
    }
    b_.Record("table", "table", ts[0], m.objects.size(), roi0);
  }

  // Robot start: a free spot (>= 0.35 m from every obstacle in the height band).
  void PlaceRobotStart() {
    const std::vector<Obb> closed = WorldBoxes(sc_.m, {});
    sc_.start = {rx_ / 2, ry_ / 2, std::numbers::pi / 2};
    for (int tries = 0; tries < 400; ++tries) {
      const double x = rng_.Grid(0.4, rx_ - 0.4, 0.05), y = rng_.Grid(0.4, ry_ - 0.4, 0.05);
      if (FootprintClearance(closed, x, y) >= 0.35) {
        sc_.start.x = x;
        sc_.start.y = y;
        break;
      }
    }
    const double yaws[4] = {0.0, 90.0, 180.0, -90.0};
    sc_.m.start_yaw_deg = yaws[rng_.Index(4)];
    sc_.start.yaw = sc_.m.start_yaw_deg * std::numbers::pi / 180.0;
    sc_.m.start_x = sc_.start.x;
    sc_.m.start_y = sc_.start.y;
  }

  Rng rng_;
  Scene sc_;
  Builder b_;  // refers to sc_ and rng_
  double rx_ = 0, ry_ = 0;
  bool l_shape_ = false, galley_ = false;
  bool fridge_ = false, fridge_west_ = false, pantry_ = false;
  double fw_ = 0, fh_ = 0, pw_ = 0;
  double n0_ = 0, n1_ = 0, un0_ = 0, w_end_ = 0;
  std::vector<ModulePlan> north_, west_, south_, upper_n_, upper_w_;
  bool uppers_n_ = false, uppers_w_ = false;
  bool fridge_roi_ = false, pantry_roi_ = false;
  Rect doorway_keepout_{};
  std::vector<Rect> keepout_;  // table keep-out
};

Scene BuildKitchen(uint64_t seed, int attempt) { return KitchenBuilder(seed, attempt).Build(); }

GeneratedWorld Finish(const Scene& sc, uint64_t seed, int attempt) {
  GeneratedWorld g;
  g.kind = "kitchen";
  g.seed = seed;
  g.attempt = attempt;
  g.layout = sc.layout;
  g.room_x_m = sc.rx;
  g.room_y_m = sc.ry;
  const std::string header = "Generated by `articover generate kitchen --seed " +
                             std::to_string(seed) + "` (layout " + sc.layout +
                             "); regenerate, do not edit.";
  g.urdf = WriteUrdf(sc.m, header);
  g.yaml =
      WriteYaml(sc.m, {header,
                       "kitchen.urdf",
                       {"# gain_per_texel: as in the shipped worlds (worlds/README.md, Costs)."}});
  g.modules = sc.modules;
  for (const auto& o : sc.m.objects) {
    g.objects.push_back(o.name);
    g.object_kinds.push_back(o.kind);
  }
  for (const auto& r : sc.m.rois) {
    g.rois.push_back(r.name);
    g.container_rois += r.reveal.empty() ? 0 : 1;
  }
  g.initial_pose = sc.start;
  return g;
}

// The geometric checks plus what a generated kitchen must hold.
std::vector<std::string> CheckModel(const Scene& sc) {
  const Model& m = sc.m;
  std::vector<std::string> errors = CheckGeometry(m);
  std::set<std::string> kinds;
  for (const auto& o : m.objects) kinds.insert(o.kind);
  int inside = 0;
  for (const auto& r : m.rois) inside += r.reveal.empty() ? 0 : 1;
  if (m.objects.size() < 10) errors.push_back("fewer than 10 articulated objects");
  if (kinds.size() < 3) errors.push_back("fewer than 3 kinds of articulated objects");
  if (inside < 1) errors.push_back("no ROI inside a container");
  return errors;
}

}  // namespace

std::vector<std::string> CheckGeneratedKitchen(uint64_t seed, int attempt) {
  return CheckModel(BuildKitchen(seed, attempt));
}

GeneratedWorld GenerateKitchen(uint64_t seed) {
  constexpr int kMaxAttempts = 200;
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const Scene sc = BuildKitchen(seed, attempt);
    if (CheckModel(sc).empty()) return Finish(sc, seed, attempt);
  }
  ARTICOVER_CHECK(!"no valid kitchen layout in 200 attempts");
  return {};
}

void WriteWorldFiles(const std::vector<WorldFile>& files, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(
        dir.string(), "--out",
        "cannot create the directory" + (ec ? " (" + ec.message() + ")" : std::string()));
  }
  for (const auto& file : files) {
    const std::filesystem::path p = dir / file.name;
    std::filesystem::create_directories(p.parent_path(), ec);  // an object's folder
    std::ofstream f(p, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(p.string(), "--out", "cannot write the file");
    f << file.bytes;
    f.close();
    if (!f) throw InputError(p.string(), "--out", "cannot write the file");
  }
}

void WriteGeneratedWorld(const GeneratedWorld& g, const std::filesystem::path& dir) {
  WriteWorldFiles({{g.kind + ".urdf", g.urdf}, {g.kind + ".yaml", g.yaml}}, dir);
}

std::vector<std::string> ValidateLoadedWorld(const GeneratedWorld& g, const World& world) {
  std::vector<std::string> errors;
  for (const auto& r : world.rois) {
    if (r.texel_count <= 0) errors.push_back("ROI " + r.name + " has no texels");
  }
  if (world.rois.size() != g.rois.size())
    errors.push_back("ROI count differs from the generator's");
  if (world.objects.size() != g.objects.size())
    errors.push_back("object count differs from the generator's");
  std::set<std::string> kinds;
  for (const auto& o : world.objects) kinds.insert(o.kind);
  if (world.objects.size() < 10) errors.push_back("fewer than 10 articulated objects");
  if (kinds.size() < 3) errors.push_back("fewer than 3 kinds of articulated objects");
  if (g.container_rois < 1) errors.push_back("no ROI inside a container");
  // initial pose: footprint circle vs obstacle bounds (link frame boxes in the world, closed)
  const WorldState state = WorldState::Initial(world);
  const std::vector<Iso3> X_WL = LinkPoses(world, state);
  const Pose2 p = world.robot.initial_pose;
  for (const auto& geo : world.geometries) {
    if (geo.role != GeometryRole::kObstacle || !geo.collision) continue;
    const auto& mesh = world.meshes[size_t(geo.mesh)];
    AlignedBox3 box;
    for (const auto& v : mesh.positions) box.extend(X_WL[size_t(geo.link)] * v.cast<double>());
    if (box.isEmpty()) continue;
    if (box.max().z() < world.robot.height_band_min_m ||
        box.min().z() > world.robot.height_band_max_m)
      continue;
    const double dx = std::max({box.min().x() - p.x, 0.0, p.x - box.max().x()});
    const double dy = std::max({box.min().y() - p.y, 0.0, p.y - box.max().y()});
    if (dx * dx + dy * dy < world.robot.footprint_radius_m * world.robot.footprint_radius_m) {
      errors.push_back("initial pose overlaps " + world.links[size_t(geo.link)].name + "/" +
                       mesh.name);
    }
  }
  return errors;
}

}  // namespace articover
