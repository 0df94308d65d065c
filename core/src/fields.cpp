#include "articover/core/fields.h"

#include <cmath>
#include <cstdio>

namespace articover {

namespace {

// Shortest text that reads back as the same double for the values people type (0.5, 360).
std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

}  // namespace

std::string Problem(int v, const IntRange& r) {
  const bool in = v >= r.lo && v <= r.hi && (r.multiple_of <= 1 || v % r.multiple_of == 0);
  if (in) return "";
  std::string want = r.hi == INT_MAX
                         ? "an integer >= " + std::to_string(r.lo)
                         : "an integer in " + std::to_string(r.lo) + ".." + std::to_string(r.hi);
  if (r.multiple_of > 1) want += ", a multiple of " + std::to_string(r.multiple_of);
  return "must be " + want + ", got " + std::to_string(v);
}

std::string Problem(double v, const RealRange& r) {
  const bool above = r.lo_open ? v > r.lo : v >= r.lo;
  const bool below = r.hi_open ? v < r.hi : v <= r.hi;
  if (std::isfinite(v) && above && below) return "";
  std::string want;
  if (std::isinf(r.hi)) {
    want = std::string(r.lo_open ? "> " : ">= ") + Short(r.lo);
  } else {
    want = std::string("in ") + (r.lo_open ? "(" : "[") + Short(r.lo) + ", " + Short(r.hi) +
           (r.hi_open ? ")" : "]");
  }
  return "must be " + want + ", got " + Short(v);
}

std::string Problem(const std::string& v, Choices choices) {
  std::string list;
  for (const char* c : choices) {
    if (v == c) return "";
    list += (list.empty() ? "'" : ", '") + std::string(c) + "'";
  }
  return "must be one of " + list + ", got '" + v + "'";
}

GridProblem CheckGrid(const GridParams& g) {
  if (g.inflation_radius_m < g.inscribed_radius_m) {
    return {"inflation_radius_m", "must not be smaller than inscribed_radius_m (" +
                                      Short(g.inscribed_radius_m) + "), got " +
                                      Short(g.inflation_radius_m)};
  }
  return {};
}

}  // namespace articover
