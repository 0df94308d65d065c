#include "articover/planner/param_fields.h"

#include <cmath>
#include <cstdio>

#include "articover/core/error.h"
#include "articover/planner/plan_json.h"

namespace articover::planner {

namespace {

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

void PlannerParams::Validate() const { VisitFields(*this, Validator{}); }

nlohmann::json ToJson(const PlannerParams& p) {
  nlohmann::json j = nlohmann::json::object();
  VisitFields(p, JsonWriter{j});
  return j;
}

nlohmann::json ToJson(const CostParams& c) {
  nlohmann::json j = nlohmann::json::object();
  VisitFields(c, JsonWriter{j});
  return j;
}

}  // namespace articover::planner
