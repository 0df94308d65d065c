#include "articover/planner/param_fields.h"

#include <cmath>
#include <cstdio>

#include "articover/core/error.h"
#include "articover/planner/plan_json.h"

namespace articover::planner {

namespace {

// Shortest text that reads back as the same double for the values people type (0.5, 360).
std::string Short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

// The visitor of PlannerParams::Validate: the first field out of its range is an InputError
// naming it as "planner.KEY".
struct Validator {
  static void Check(const char* key, const std::string& problem) {
    if (!problem.empty()) throw InputError("", std::string("planner.") + key, problem);
  }
  void Int(const char* key, int v, const char*, const IntRange& r) { Check(key, Problem(v, r)); }
  void Real(const char* key, double v, const char*, const RealRange& r) {
    Check(key, Problem(v, r));
  }
  void Flag(const char*, bool, const char*) {}
  void Choice(const char* key, const std::string& v, const char*, Choices c) {
    Check(key, Problem(v, c));
  }
  void Name(const char* key, const std::string& v, const char*) {
    if (v.empty()) Check(key, "must not be empty");
  }
  void Reals(const char* key, const std::vector<double>& v, const char*, const RealRange& r) {
    if (v.empty()) Check(key, "needs at least one value");
    for (double x : v) Check(key, Problem(x, r));
  }
  void Seed(const char*, uint64_t, const char*) {}
};

// The visitor of ToJson: every field under its key.
struct JsonWriter {
  nlohmann::json& j;
  template <class F>
  void Write(const char* key, const F& v) {
    j[key] = v;
  }
  void Int(const char* key, int v, const char*, const IntRange&) { Write(key, v); }
  void Real(const char* key, double v, const char*, const RealRange&) { Write(key, v); }
  void Flag(const char* key, bool v, const char*) { Write(key, v); }
  void Choice(const char* key, const std::string& v, const char*, Choices) { Write(key, v); }
  void Name(const char* key, const std::string& v, const char*) { Write(key, v); }
  void Reals(const char* key, const std::vector<double>& v, const char*, const RealRange&) {
    Write(key, v);
  }
  void Seed(const char* key, uint64_t v, const char*) { Write(key, v); }
};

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

void PlannerParams::Validate() const { VisitFields(*this, Validator{}); }

nlohmann::json ToJson(const PlannerParams& p) {
  nlohmann::json j = nlohmann::json::object();
  VisitFields(p, JsonWriter{j});
  return j;
}

}  // namespace articover::planner
