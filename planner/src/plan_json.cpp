// JSON serialisation of planning steps.
#include "articover/planner/plan_json.h"

namespace articover::planner {

nlohmann::json ToJson(const CostTerms& c) {
  return {{"inflation", c.inflation},
          {"travel", c.travel},
          {"articulation", c.articulation},
          {"total", c.total()}};
}

nlohmann::json ToJson(const Candidate& c, const World& world) {
  nlohmann::json objects = nlohmann::json::array();
  for (int j : c.objects) {
    objects.push_back({{"index", j}, {"name", world.objects.at(size_t(j)).name}});
  }
  nlohmann::json articulation = nlohmann::json::object();
  for (size_t j = 0; j < c.articulation.size() && j < world.objects.size(); ++j) {
    articulation[world.objects[j].name] = c.articulation[j];
  }
  return {{"mode", c.mode},
          {"objects", objects},
          {"opening", c.opening},
          {"articulation", articulation},
          {"base", {{"x_m", c.base.x}, {"y_m", c.base.y}, {"yaw_rad", c.base.yaw}}},
          {"camera_height_m", c.camera_height_m},
          {"camera_yaw_rad", c.camera_yaw_rad},
          {"camera_pitch_rad", c.camera_pitch_rad},
          {"ig_estimated", c.ig_estimated},
          {"ig_confirmed", c.ig_confirmed},
          {"gain_utility", c.gain_utility},
          {"path_cost_m", c.path_cost_m},
          {"cost", ToJson(c.cost)},
          {"utility", c.utility}};
}

nlohmann::json ToJson(const StepPlan& plan, const World& world) {
  nlohmann::json path = nlohmann::json::array();
  for (const auto& p : plan.path_m) path.push_back({p.x(), p.y()});
  nlohmann::json alternatives = nlohmann::json::array();
  for (const Candidate& c : plan.alternatives) alternatives.push_back(ToJson(c, world));
  nlohmann::json timings = nlohmann::json::array();
  for (const auto& [name, ms] : plan.timings_ms) timings.push_back({{"stage", name}, {"ms", ms}});
  return {{"planner", plan.planner},
          {"step_index", plan.step_index},
          {"seed", plan.seed},
          {"stop", plan.stop},
          {"stop_reason", plan.stop_reason},
          {"chosen", ToJson(plan.chosen, world)},
          {"path_m", path},
          {"path_length_m", plan.path_length_m},
          {"grid_path_length_m", plan.grid_path_length_m},
          {"ompl_status", plan.ompl_status},
          {"ompl_attempts", plan.ompl_attempts},
          {"start_snapped", plan.start_snapped},
          {"counts_for_no_progress", plan.counts_for_no_progress},
          {"candidates_evaluated", plan.candidates_evaluated},
          {"ig_renders", plan.ig_renders},
          {"id_cubes", plan.id_cubes},
          {"alternatives", alternatives},
          {"events", plan.events},
          {"timings_ms", timings}};
}

}  // namespace articover::planner
