#include "articover/experiments/overrides.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "articover/core/error.h"
#include "articover/core/fields.h"
#include "articover/core/numbers.h"
#include "articover/core/text.h"
#include "articover/experiments/run_options.h"
#include "articover/planner/param_fields.h"

namespace articover::experiments {
namespace {

constexpr const char* kCostScalePrefix = "articulation_cost_scale.";
constexpr const char* kGridPrefix = "grid_";

struct Target {
  World& world;
  planner::PlannerParams& params;
};

using Setter = std::function<void(const std::string& value, const std::string& element, Target&)>;

double ParseDouble(const std::string& text, const std::string& element) {
  return ParseNumber(text, "", element);
}

double NonNegative(const std::string& text, const std::string& element) {
  const double v = ParseDouble(text, element);
  if (v < 0.0) throw InputError("", element, "must be >= 0, got " + text);
  return v;
}

double Positive(const std::string& text, const std::string& element) {
  const double v = ParseDouble(text, element);
  if (!(v > 0.0)) throw InputError("", element, "must be > 0, got " + text);
  return v;
}

bool ParseBool(const std::string& text, const std::string& element) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "1" || t == "yes" || t == "on") return true;
  if (t == "false" || t == "0" || t == "no" || t == "off") return false;
  throw InputError("", element, "'" + text + "' is not a boolean (true/false)");
}

// "0.5,1" or "0.5;1" or "[0.5, 1]".
std::vector<double> ParseList(const std::string& text, const std::string& element) {
  std::string t = text;
  for (char& c : t) {
    if (c == ';' || c == '[' || c == ']') c = c == ';' ? ',' : ' ';
  }
  std::vector<double> values;
  std::stringstream ss(t);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a == std::string::npos) continue;
    values.push_back(ParseDouble(item.substr(a, b - a + 1), element));
  }
  if (values.empty())
    throw InputError("", element, "expected a list of numbers, got '" + text + "'");
  return values;
}

void ScaleCost(ArticulatedObject& o, double s) {
  o.cost.fixed *= s;
  o.cost.per_unit *= s;
}

struct KeyEntry {
  OverrideKeyInfo info;
  Setter set;
};

// Sets the real field `key` of a struct with a field table (core/fields.h: CostParams,
// GridParams) from `text`.
struct AssignReal {
  const std::string& key;
  const std::string& text;
  const std::string& el;
  void Real(const char* k, double& f, const char*, const RealRange& r) {
    if (key != k) return;
    const double v = ParseDouble(text, el);
    const std::string problem = Problem(v, r);
    if (!problem.empty()) throw InputError("", el, problem);
    f = v;
  }
};

// One `--set` entry per CostParams field, under its own key.
struct CostEntries {
  std::vector<KeyEntry>& e;
  void Real(const char* key, const double&, const char* help, const RealRange&) {
    e.push_back({{key, help},
                 [k = std::string(key)](const std::string& v, const std::string& el, Target& t) {
                   VisitFields(t.world.costs, AssignReal{k, v, el});
                 }});
  }
};

// One `--set` entry per GridParams field, as grid_KEY (the rule between the fields is checked
// once all overrides are applied: setting both radii may pass through a state that breaks it).
struct GridEntries {
  std::vector<KeyEntry>& e;
  void Real(const char* key, const double&, const char* help, const RealRange&) {
    e.push_back({{std::string(kGridPrefix) + key, help},
                 [k = std::string(key)](const std::string& v, const std::string& el, Target& t) {
                   VisitFields(t.world.grid, AssignReal{k, v, el});
                 }});
  }
};

// Sets the PlannerParams field `key` from `text` (param_fields.h): parsed by the field's type
// and checked by the rule PlannerParams::Validate applies, so `--set` and a sweep spec reject
// what the planner would.
struct AssignField {
  const std::string& key;
  const std::string& text;
  const std::string& el;

  bool Is(const char* k) const { return key == k; }
  void Check(const std::string& problem) const {
    if (!problem.empty()) throw InputError("", el, problem);
  }
  template <class R>
  void Int(const char* k, int& f, const char*, const R& r) {
    if (!Is(k)) return;
    const double v = ParseDouble(text, el);
    if (v != std::floor(v) || std::abs(v) > 1e9) {
      throw InputError("", el, "must be an integer, got " + text);
    }
    Check(Problem(int(v), r));
    f = int(v);
  }
  template <class R>
  void Real(const char* k, double& f, const char*, const R& r) {
    if (!Is(k)) return;
    const double v = ParseDouble(text, el);
    Check(Problem(v, r));
    f = v;
  }
  void Flag(const char* k, bool& f, const char*) {
    if (Is(k)) f = ParseBool(text, el);
  }
  void Choice(const char* k, std::string& f, const char*, Choices c) {
    if (!Is(k)) return;
    Check(Problem(text, c));
    f = text;
  }
  void Name(const char* k, std::string& f, const char*) {
    if (!Is(k)) return;
    if (text.empty()) throw InputError("", el, "must not be empty");
    f = text;
  }
  template <class R>
  void Reals(const char* k, std::vector<double>& f, const char*, const R& r) {
    if (!Is(k)) return;
    std::vector<double> v = ParseList(text, el);
    for (double x : v) Check(Problem(x, r));
    f = std::move(v);
  }
  void Seed(const char*, uint64_t&, const char*) {}  // the run's --seed, not a `--set` key
};

// One `--set` entry per PlannerParams field but the seed.
struct ParamEntries {
  std::vector<KeyEntry>& e;

  void Add(const char* key, const char* help) {
    e.push_back({{key, help},
                 [k = std::string(key)](const std::string& v, const std::string& el, Target& t) {
                   planner::VisitFields(t.params, AssignField{k, v, el});
                 }});
  }
  template <class F, class... R>
  void Int(const char* k, const F&, const char* help, const R&...) {
    Add(k, help);
  }
  template <class F, class... R>
  void Real(const char* k, const F&, const char* help, const R&...) {
    Add(k, help);
  }
  template <class F>
  void Flag(const char* k, const F&, const char* help) {
    Add(k, help);
  }
  template <class F, class... R>
  void Choice(const char* k, const F&, const char* help, const R&...) {
    Add(k, help);
  }
  template <class F>
  void Name(const char* k, const F&, const char* help) {
    Add(k, help);
  }
  template <class F, class... R>
  void Reals(const char* k, const F&, const char* help, const R&...) {
    Add(k, help);
  }
  template <class F>
  void Seed(const char*, const F&, const char*) {}
};

const std::vector<KeyEntry>& Entries() {
  static const std::vector<KeyEntry> entries = [] {
    std::vector<KeyEntry> e;
    const CostParams cost_defaults;
    VisitFields(cost_defaults, CostEntries{e});
    e.push_back({{"articulation_cost_scale",
                  "multiplies the articulation cost (fixed and per_unit) of every object"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   const double s = NonNegative(v, el);
                   for (auto& o : t.world.objects) ScaleCost(o, s);
                 }});
    e.push_back({{std::string(kCostScalePrefix) + "NAME",
                  "multiplies the articulation cost of the objects of kind NAME (door, drawer, "
                  "sliding_door, ...) or of the object named NAME"},
                 nullptr});  // handled specially (world-dependent suffix)
    const GridParams grid_defaults;
    VisitFields(grid_defaults, GridEntries{e});
    e.push_back({{"far_m", "sensing range: the camera's far plane (robot camera far_m)"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   const double f = Positive(v, el);
                   if (f <= t.world.robot.camera.near_m) {
                     throw InputError("", el, "must be beyond the near plane, got " + v);
                   }
                   t.world.robot.camera.far_m = f;
                 }});
    const planner::PlannerParams defaults;
    planner::VisitFields(defaults, ParamEntries{e});
    return e;
  }();
  return entries;
}

std::vector<std::string> KeyNames() {
  std::vector<std::string> names;
  for (const auto& e : Entries()) names.push_back(e.info.key);
  return names;
}

std::string KnownList() {
  std::string s;
  for (const auto& n : KeyNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

const std::vector<OverrideKeyInfo>& OverrideKeys() {
  static const std::vector<OverrideKeyInfo> keys = [] {
    std::vector<OverrideKeyInfo> k;
    for (const auto& e : Entries()) k.push_back(e.info);
    return k;
  }();
  return keys;
}

Override ParseOverride(const std::string& text, const std::string& element) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("", element, "'" + text + "' is not KEY=VALUE (keys: " + KnownList() + ")");
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

void CheckOverrideKey(const std::string& key, const std::string& element) {
  if (key.rfind(kCostScalePrefix, 0) == 0 && key.size() > std::string(kCostScalePrefix).size()) {
    return;
  }
  for (const auto& e : Entries()) {
    if (e.set && e.info.key == key) return;
  }
  if (IsRunOptionKey(key)) {
    throw InputError("", element,
                     "'" + key + "' is an option of articover run: use " + RunOptionFlag(key) +
                         " (a sweep spec sets it in params: or grid:)");
  }
  const std::string near = DidYouMean(key, KeyNames());
  throw InputError("", element,
                   "unknown parameter '" + key + "'" +
                       (near.empty() ? std::string() : " (did you mean " + near + "?)") +
                       "; known: " + KnownList());
}

void ApplyOverrides(const std::vector<Override>& overrides, World& world,
                    planner::PlannerParams& params, const std::string& element) {
  Target t{world, params};
  for (const Override& o : overrides) {
    const std::string el = element.empty() ? o.key : element + " " + o.key;
    CheckOverrideKey(o.key, el);
    try {
      if (o.key.rfind(kCostScalePrefix, 0) == 0) {
        const std::string name = o.key.substr(std::string(kCostScalePrefix).size());
        const double s = NonNegative(o.value, el);
        int matched = 0;
        for (auto& obj : world.objects) {
          if (obj.name == name || obj.kind == name) {
            ScaleCost(obj, s);
            ++matched;
          }
        }
        if (matched == 0) {
          std::vector<std::string> known;
          for (const auto& obj : world.objects) {
            if (!obj.kind.empty() &&
                std::find(known.begin(), known.end(), obj.kind) == known.end()) {
              known.push_back(obj.kind);
            }
          }
          for (const auto& obj : world.objects) known.push_back(obj.name);
          std::string list;
          for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
          const std::string near = DidYouMean(name, known);
          throw InputError(world.source.string(), el,
                           "'" + name + "' is neither an object kind nor an object name" +
                               (near.empty() ? std::string() : " (did you mean " + near + "?)") +
                               "; known: " + (list.empty() ? "none" : list));
        }
        continue;
      }
      for (const auto& e : Entries()) {
        if (e.set && e.info.key == o.key) e.set(o.value, el, t);
      }
    } catch (const InputError& e) {
      if (!e.file().empty()) throw;
      throw InputError(world.source.string(), e.element(), e.problem());
    }
  }
  const GridProblem grid = CheckGrid(world.grid);
  if (!grid.problem.empty()) {
    const std::string el = (element.empty() ? "" : element + " ") + kGridPrefix + grid.key;
    throw InputError(world.source.string(), el, grid.problem);
  }
}

}  // namespace articover::experiments
