#pragma once
// The shipped worlds (worlds/cupboard, worlds/kitchen, worlds/office, worlds/compat_cupboard),
// built with the same furniture builders as the seeded kitchens.
#include <string>
#include <vector>

#include "articover/sim/generator.h"
#include "model.h"

namespace articover::gen {

Model BuildCanonicalCupboard();
Model BuildCanonicalKitchen();
Model BuildCanonicalOffice();

/// The cupboard world in the original implementation's Collada conventions: cupboard.dae and
/// its ROI texture target.png. header: the comment's first line.
std::vector<WorldFile> WriteCompatCupboard(const Model& cupboard, const std::string& header);

}  // namespace articover::gen
