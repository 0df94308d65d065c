#pragma once
// Parameter overrides "key=value" applied to a loaded World and the PlannerParams before a run:
// the knobs that sweeps vary (`articover run --set KEY=VALUE`, the `params:` / `grid:` entries of
// a sweep spec, docs/experiments.md). Keys are validated: an unknown key is an InputError that
// suggests the nearest known key and lists all of them, so that a typo in a sweep spec can never
// silently run the default.
#include <string>
#include <vector>

#include "articover/core/world.h"
#include "articover/planner/planner.h"

namespace articover::experiments {

struct Override {
  std::string key;
  std::string value;
};

/// One known key (or key prefix, for `articulation_cost_scale.NAME`) and what it sets.
struct OverrideKeyInfo {
  std::string key;
  std::string help;
};
const std::vector<OverrideKeyInfo>& OverrideKeys();

/// "key=value" -> Override. InputError(element, ...) when there is no '=' or the key is empty.
Override ParseOverride(const std::string& text, const std::string& element = "--set");

/// Throws InputError("", element, "unknown parameter 'KEY' (did you mean ...?; known: ...)")
/// when `key` is not a known key (the world-dependent part of articulation_cost_scale.NAME is
/// checked by ApplyOverrides).
void CheckOverrideKey(const std::string& key, const std::string& element = "--set");

/// Applies the overrides in order. Cost scales multiply (a global and a per-class scale
/// combine). Throws InputError(world file, element, ...) for an unknown key, an unparsable or
/// out-of-range value, or an articulation_cost_scale.NAME that names neither an object nor an
/// object kind of the world. PlannerParams::Validate is left to the caller.
void ApplyOverrides(const std::vector<Override>& overrides, World& world,
                    planner::PlannerParams& params, const std::string& element = "--set");

}  // namespace articover::experiments
