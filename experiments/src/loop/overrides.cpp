#include "articover/experiments/overrides.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "articover/experiments/run_options.h"
#include "articover/sim/error.h"

namespace articover::experiments {
namespace {

constexpr const char* kCostScalePrefix = "articulation_cost_scale.";

struct Target {
  World& world;
  planner::PlannerParams& params;
};

using Setter = std::function<void(const std::string& value, const std::string& element, Target&)>;

double ParseDouble(const std::string& text, const std::string& element) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw InputError("", element, "'" + text + "' is not a number");
  }
  if (!std::isfinite(v)) throw InputError("", element, "must be finite, got '" + text + "'");
  return v;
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

int ParseInt(const std::string& text, const std::string& element, int min_value) {
  const double v = ParseDouble(text, element);
  if (v != std::floor(v) || v < min_value || v > 1e9) {
    throw InputError("", element,
                     "must be an integer >= " + std::to_string(min_value) + ", got " + text);
  }
  return int(v);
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

const std::vector<KeyEntry>& Entries() {
  static const std::vector<KeyEntry> entries = [] {
    std::vector<KeyEntry> e;
    auto world_double = [&](const char* key, const char* help, double CostParams::*field) {
      e.push_back({{key, help}, [field](const std::string& v, const std::string& el, Target& t) {
                     t.world.costs.*field = NonNegative(v, el);
                   }});
    };
    world_double("alpha", "weight of the information gain in Eq. 2 (world costs.alpha)",
                 &CostParams::alpha);
    world_double("beta", "weight of the cost in Eq. 2 (world costs.beta)", &CostParams::beta);
    world_double("gain_per_texel", "utility per newly seen ROI texel (costs.gain_per_texel)",
                 &CostParams::gain_per_texel);
    world_double("travel_cost_per_m", "travel cost per metre (costs.travel_cost_per_m)",
                 &CostParams::travel_cost_per_m);
    world_double("inflation_weight", "weight of the inflation cost (costs.inflation_weight)",
                 &CostParams::inflation_weight);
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
    e.push_back({{"grid_resolution_m", "navigation grid cell size (world grid.resolution_m)"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   const double r = Positive(v, el);
                   if (r < 0.005 || r > 1.0) {
                     throw InputError("", el, "must be in [0.005, 1] m, got " + v);
                   }
                   t.world.grid.resolution_m = r;
                 }});
    e.push_back({{"inflation_radius_m", "costmap inflation radius (grid.inflation_radius_m)"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   t.world.grid.inflation_radius_m = NonNegative(v, el);
                 }});
    e.push_back({{"cost_scaling_factor", "costmap decay (grid.cost_scaling_factor)"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   t.world.grid.cost_scaling_factor = NonNegative(v, el);
                 }});
    e.push_back({{"far_m", "sensing range: the camera's far plane (robot camera far_m)"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   const double f = Positive(v, el);
                   if (f <= t.world.robot.camera.near_m) {
                     throw InputError("", el, "must be beyond the near plane, got " + v);
                   }
                   t.world.robot.camera.far_m = f;
                 }});
    auto pp_int = [&](const char* key, const char* help, int planner::PlannerParams::*field,
                      int min_value) {
      e.push_back(
          {{key, help}, [field, min_value](const std::string& v, const std::string& el, Target& t) {
             t.params.*field = ParseInt(v, el, min_value);
           }});
    };
    auto pp_double = [&](const char* key, const char* help, double planner::PlannerParams::*field) {
      e.push_back({{key, help}, [field](const std::string& v, const std::string& el, Target& t) {
                     t.params.*field = Positive(v, el);
                   }});
    };
    auto pp_bool = [&](const char* key, const char* help, bool planner::PlannerParams::*field) {
      e.push_back({{key, help}, [field](const std::string& v, const std::string& el, Target& t) {
                     t.params.*field = ParseBool(v, el);
                   }});
    };
    e.push_back({{"openings", "candidate openings p per object, e.g. 0.5,1"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   t.params.openings = ParseList(v, el);
                 }});
    pp_bool("consider_pairs", "also articulate pairs of objects",
            &planner::PlannerParams::consider_pairs);
    pp_bool("include_handle_detour", "add the detour to the handle to the travel cost",
            &planner::PlannerParams::include_handle_detour);
    pp_bool("stop_on_negative_utility",
            "the planner stops on U < 0 (set by the stop rule; must agree with it)",
            &planner::PlannerParams::stop_on_negative_utility);
    pp_int("top_cells", "utility-map cells confirmed with Alg. 4",
           &planner::PlannerParams::top_cells, 1);
    pp_double("yaw_step_deg", "orientation sampling: yaw step",
              &planner::PlannerParams::yaw_step_deg);
    pp_double("pitch_step_deg", "orientation sampling: pitch step",
              &planner::PlannerParams::pitch_step_deg);
    pp_int("random_samples", "planner random: best of N", &planner::PlannerParams::random_samples,
           1);
    pp_double("ompl_time_s", "OMPL budget per candidate", &planner::PlannerParams::ompl_time_s);
    pp_int("height_samples", "camera heights sampled", &planner::PlannerParams::height_samples, 1);
    pp_int("exhaustive_stride_cells", "greedy-exhaustive: every n-th cell",
           &planner::PlannerParams::exhaustive_stride_cells, 1);
    pp_int("ig_width_px", "planner's Alg. 4 render width", &planner::PlannerParams::ig_width_px, 1);
    pp_int("ig_height_px", "planner's Alg. 4 render height", &planner::PlannerParams::ig_height_px,
           1);
    pp_int("top_alternatives", "alternatives kept per step",
           &planner::PlannerParams::top_alternatives, 0);
    pp_int("max_ompl_attempts", "candidates tried with OMPL",
           &planner::PlannerParams::max_ompl_attempts, 1);
    pp_int("panorama_width_px", "Alg. 5 panorama width", &planner::PlannerParams::panorama_width_px,
           8);
    pp_int("anchor_points_per_edge", "panorama anchors per opening edge (Alg. 6)",
           &planner::PlannerParams::anchor_points_per_edge, 1);
    pp_int("cells_per_config", "best cells of EACH configuration confirmed with Alg. 4",
           &planner::PlannerParams::cells_per_config, 0);
    pp_int("pair_candidates", "with consider_pairs: pairs among the best N singles",
           &planner::PlannerParams::pair_candidates, 2);
    pp_int("lookahead_horizon", "lookahead: steps per planned sequence",
           &planner::PlannerParams::lookahead_horizon, 1);
    pp_int("lookahead_beam", "lookahead: sequences kept per depth",
           &planner::PlannerParams::lookahead_beam, 1);
    e.push_back({{"lookahead_stop", "lookahead: horizon (sequence gain below cost) or utility"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   if (v != "horizon" && v != "utility")
                     throw InputError("", el, "must be 'horizon' or 'utility', got '" + v + "'");
                   t.params.lookahead_stop = v;
                 }});
    e.push_back({{"opening_tolerance", "an object this close to an opening counts as at it"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   t.params.opening_tolerance = ParseDouble(v, el);
                 }});
    e.push_back({{"orientation_search", "panorama (id cubes + top-k Alg. 4) or exhaustive"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   if (v != "panorama" && v != "exhaustive")
                     throw InputError("", el,
                                      "must be 'panorama' or 'exhaustive', got '" + v + "'");
                   t.params.orientation_search = v;
                 }});
    pp_int("orientation_confirm", "orientations confirmed by Alg. 4 per camera height",
           &planner::PlannerParams::orientation_confirm, 1);
    pp_int("orientation_face_px", "id cube face side (0: default)",
           &planner::PlannerParams::orientation_face_px, 0);
    e.push_back({{"ig_mode", "observation model: texels (default) or pixels (the paper's)"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   gpu::ParseIgMode(v, el);
                   t.params.ig_mode = v;
                 }});
    e.push_back({{"max_incidence_deg", "texels mode: steepest incidence that still observes"},
                 [](const std::string& v, const std::string& el, Target& t) {
                   t.params.max_incidence_deg = Positive(v, el);
                 }});
    e.push_back({{"ig_backend", "information-gain backend: auto, gles, cpu-raycast, ..."},
                 [](const std::string& v, const std::string& el, Target& t) {
                   if (v.empty()) throw InputError("", el, "empty backend name");
                   t.params.ig_backend = v;
                 }});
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

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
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

std::string DidYouMean(const std::string& word, const std::vector<std::string>& known) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const auto& k : known) {
    const size_t d = EditDistance(word, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  // Close enough: a third of the word's length (at least 2 edits) away.
  if (best.empty() || best_d > std::max<size_t>(2, word.size() / 3)) return "";
  return best;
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
}

}  // namespace articover::experiments
