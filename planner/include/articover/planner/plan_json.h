#pragma once
// JSON form of a planning step (step.json of `articover plan`, one row per step of the closed
// loop). Object indices are written together with their World::objects names.
#include <nlohmann/json.hpp>

#include "articover/planner/planner.h"

namespace articover::planner {

nlohmann::json ToJson(const CostTerms& c);
nlohmann::json ToJson(const Candidate& c, const World& world);
/// Everything in StepPlan except the utility map (see StepPlan::utility_map).
nlohmann::json ToJson(const StepPlan& plan, const World& world);
nlohmann::json ToJson(const PlannerParams& p);
/// The world's Eq. 1-2 weights under their `costs:` keys (core/fields.h).
nlohmann::json ToJson(const CostParams& c);

}  // namespace articover::planner
