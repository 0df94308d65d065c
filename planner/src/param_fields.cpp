#include "articover/planner/param_fields.h"

#include "articover/core/field_visitors.h"
#include "articover/planner/plan_json.h"

namespace articover::planner {

void PlannerParams::Validate() const { VisitFields(*this, FieldValidator{"planner."}); }

nlohmann::json ToJson(const PlannerParams& p) { return FieldsJson(p); }

nlohmann::json ToJson(const CostParams& c) { return FieldsJson(c); }

}  // namespace articover::planner
