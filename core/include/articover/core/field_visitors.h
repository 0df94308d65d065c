#pragma once
// The visitors every field table shares (core/fields.h): the validation that names the first
// field out of its range, and the JSON object of a struct's fields under their keys (the
// manifests'). A table's own readers (a YAML section, `--set`) stay next to their parsers.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "articover/core/error.h"
#include "articover/core/fields.h"

namespace articover {

/// Throws InputError("", prefix + key, problem) for the first field out of its range.
struct FieldValidator {
  std::string prefix;  // "planner.", "grid.", "anchors."

  void Check(const char* key, const std::string& problem) const {
    if (!problem.empty()) throw InputError("", prefix + key, problem);
  }
  void Int(const char* key, int v, const char*, const IntRange& r) const {
    Check(key, Problem(v, r));
  }
  void Real(const char* key, double v, const char*, const RealRange& r) const {
    Check(key, Problem(v, r));
  }
  void Flag(const char*, bool, const char*) const {}
  void Choice(const char* key, const std::string& v, const char*, Choices c) const {
    Check(key, Problem(v, c));
  }
  void Name(const char* key, const std::string& v, const char*) const {
    if (v.empty()) Check(key, "must not be empty");
  }
  void Reals(const char* key, const std::vector<double>& v, const char*, const RealRange& r) const {
    if (v.empty()) Check(key, "needs at least one value");
    for (double x : v) Check(key, Problem(x, r));
  }
  void Seed(const char*, uint64_t, const char*) const {}
};

/// Writes every field into `j` under its key.
struct FieldJsonWriter {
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

/// The JSON object of a struct with a field table.
template <class S>
nlohmann::json FieldsJson(const S& s) {
  nlohmann::json j = nlohmann::json::object();
  VisitFields(s, FieldJsonWriter{j});
  return j;
}

}  // namespace articover
