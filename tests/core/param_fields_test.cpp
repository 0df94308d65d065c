#include <gtest/gtest.h>

#include <set>
#include <string>

#include "articover/core/error.h"
#include "articover/core/field_visitors.h"
#include "articover/experiments/overrides.h"
#include "articover/gpu/utility.h"
#include "articover/planner/param_fields.h"
#include "articover/planner/plan_json.h"

using namespace articover;
using planner::PlannerParams;

namespace {

// Collects every field's key and the kind of visit it got.
struct Keys {
  std::set<std::string> all, settable;
  template <class F, class... R>
  void Int(const char* k, const F&, const char*, const R&...) {
    Both(k);
  }
  template <class F, class... R>
  void Real(const char* k, const F&, const char*, const R&...) {
    Both(k);
  }
  template <class F>
  void Flag(const char* k, const F&, const char*) {
    Both(k);
  }
  template <class F, class... R>
  void Choice(const char* k, const F&, const char*, const R&...) {
    Both(k);
  }
  template <class F>
  void Name(const char* k, const F&, const char*) {
    Both(k);
  }
  template <class F, class... R>
  void Reals(const char* k, const F&, const char*, const R&...) {
    Both(k);
  }
  template <class F>
  void Seed(const char* k, const F&, const char*) {
    all.insert(k);
  }
  void Both(const char* k) {
    all.insert(k);
    settable.insert(k);
  }
};

// Whether `--set key=value` is accepted, and whether Validate accepts the same value set
// directly must agree; returns the --set verdict.
bool SetAccepts(const std::string& key, const std::string& value) {
  World w;
  PlannerParams p;
  try {
    experiments::ApplyOverrides({{key, value}}, w, p);
  } catch (const InputError&) {
    return false;
  }
  p.Validate();  // what --set accepted, Validate accepts
  return true;
}

}  // namespace

TEST(ParamFields, ManifestAndSetKeysComeFromTheOneTable) {
  Keys k;
  const PlannerParams defaults;
  planner::VisitFields(defaults, k);
  std::set<std::string> json_keys;
  const nlohmann::json manifest = planner::ToJson(defaults);
  for (const auto& [key, value] : manifest.items()) json_keys.insert(key);
  EXPECT_EQ(json_keys, k.all);
  std::set<std::string> override_keys;
  for (const auto& info : experiments::OverrideKeys()) override_keys.insert(info.key);
  for (const std::string& key : k.settable) EXPECT_TRUE(override_keys.count(key)) << key;
  EXPECT_FALSE(override_keys.count("seed"));  // the run's --seed
  EXPECT_NO_THROW(defaults.Validate());
}

TEST(ParamFields, SetAndValidateRejectTheSameValues) {
  struct Case {
    const char* key;
    const char* value;
    bool ok;
  };
  for (const Case& c : std::initializer_list<Case>{{"lookahead_horizon", "8", true},
                                                   {"lookahead_horizon", "9", false},
                                                   {"lookahead_horizon", "2.5", false},
                                                   {"panorama_width_px", "256", true},
                                                   {"panorama_width_px", "6", false},
                                                   {"ig_width_px", "1", false},
                                                   {"yaw_step_deg", "0", false},
                                                   {"yaw_step_deg", "360", true},
                                                   {"opening_tolerance", "0.5", false},
                                                   {"opening_tolerance", "0", true},
                                                   {"openings", "0.5,1", true},
                                                   {"openings", "0.5,1.5", false},
                                                   {"ig_mode", "pixels", true},
                                                   {"ig_mode", "voxels", false},
                                                   {"orientation_search", "exhaustive", true},
                                                   {"lookahead_stop", "never", false},
                                                   {"lookahead_route", "base", true},
                                                   {"lookahead_route", "handle", false},
                                                   {"ig_backend", "", false},
                                                   {"consider_pairs", "yes", true},
                                                   {"consider_pairs", "maybe", false}}) {
    EXPECT_EQ(SetAccepts(c.key, c.value), c.ok) << c.key << "=" << c.value;
  }
}

TEST(ParamFields, ValidateNamesTheField) {
  PlannerParams p;
  p.lookahead_beam = 0;
  try {
    p.Validate();
    FAIL() << "accepted lookahead_beam = 0";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "planner.lookahead_beam: must be an integer in 1..256, got 0");
  }
  p = PlannerParams{};
  p.openings = {};
  EXPECT_THROW(p.Validate(), InputError);
  for (double d : {0.0, -0.5, 1.5}) {
    p = PlannerParams{};
    p.lookahead_discount = d;
    EXPECT_THROW(p.Validate(), InputError) << d;
  }
  p.lookahead_discount = 1.0;
  EXPECT_NO_THROW(p.Validate());
  p = PlannerParams{};
  p.max_incidence_deg = 90.5;
  EXPECT_THROW(p.Validate(), InputError);
}

namespace {

struct CostKeys {
  std::set<std::string> keys;
  void Real(const char* k, const double&, const char*, const RealRange&) { keys.insert(k); }
};

}  // namespace

TEST(ParamFields, CostKeysAreTheManifestsAndSetAcceptsOnlyTheirRange) {
  CostKeys k;
  const CostParams defaults;
  VisitFields(defaults, k);
  const nlohmann::json j = planner::ToJson(defaults);
  std::set<std::string> json_keys;
  for (const auto& [key, value] : j.items()) json_keys.insert(key);
  EXPECT_EQ(json_keys, k.keys);
  World w;
  PlannerParams p;
  experiments::ApplyOverrides({{"beta", "0.5"}, {"travel_cost_per_m", "0"}}, w, p);
  EXPECT_EQ(w.costs.beta, 0.5);
  EXPECT_EQ(w.costs.travel_cost_per_m, 0.0);
  EXPECT_THROW(experiments::ApplyOverrides({{"alpha", "-1"}}, w, p), InputError);
}

TEST(ParamFields, GridKeysAreTheManifestsAndSetTakesThemWithAPrefix) {
  CostKeys k;  // GridParams' fields are reals too
  const GridParams defaults;
  VisitFields(defaults, k);
  std::set<std::string> json_keys;
  const nlohmann::json manifest = FieldsJson(defaults);
  for (const auto& [key, value] : manifest.items()) json_keys.insert(key);
  EXPECT_EQ(json_keys, k.keys);
  std::set<std::string> override_keys;
  for (const auto& info : experiments::OverrideKeys()) override_keys.insert(info.key);
  for (const std::string& key : k.keys) EXPECT_TRUE(override_keys.count("grid_" + key)) << key;

  World w;
  PlannerParams p;
  // Both radii in one go, through a state (inscribed 0.6 > inflation 0.55) the rule rejects.
  experiments::ApplyOverrides({{"grid_inscribed_radius_m", "0.6"},
                               {"grid_inflation_radius_m", "0.8"},
                               {"grid_resolution_m", "0.1"}},
                              w, p);
  EXPECT_EQ(w.grid.inscribed_radius_m, 0.6);
  EXPECT_EQ(w.grid.inflation_radius_m, 0.8);
  EXPECT_EQ(w.grid.resolution_m, 0.1);
  try {
    experiments::ApplyOverrides({{"grid_inflation_radius_m", "0.5"}}, w, p);
    FAIL() << "accepted an inflation radius below the inscribed radius";
  } catch (const InputError& e) {
    EXPECT_EQ(e.element(), "--set grid_inflation_radius_m");
    EXPECT_NE(e.problem().find("inscribed_radius_m"), std::string::npos) << e.problem();
  }
  EXPECT_THROW(experiments::ApplyOverrides({{"grid_resolution_m", "2"}}, w, p), InputError);
  EXPECT_THROW(experiments::ApplyOverrides({{"inflation_radius_m", "1"}}, w, p), InputError);
}

TEST(ParamFields, AnchorOptionsValidateByTheirTableAndAgreeWithThePlanner) {
  gpu::AnchorOptions a;
  EXPECT_NO_THROW(a.Validate());
  const nlohmann::json j = FieldsJson(a);
  EXPECT_EQ(j.at("points_per_edge"), 3);
  EXPECT_EQ(j.at("world_anchors"), true);
  a.points_per_edge = 17;
  try {
    a.Validate();
    FAIL() << "accepted 17 points per edge";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "anchors.points_per_edge: must be an integer in 1..16, got 17");
  }
  a = gpu::AnchorOptions{};
  a.edge_inset_m = -0.01;
  EXPECT_THROW(a.Validate(), InputError);
  // The planner's anchor_points_per_edge is the same field: what one rejects, the other does.
  EXPECT_TRUE(SetAccepts("anchor_points_per_edge", "16"));
  EXPECT_FALSE(SetAccepts("anchor_points_per_edge", "17"));
}
