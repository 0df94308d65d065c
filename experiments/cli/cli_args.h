#pragma once
// Parsing helpers shared by the subcommands: numbers, comma lists and --articulation NAME=P.
// Every failure is an InputError naming the option and the offending text.
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "articover/core/error.h"
#include "articover/core/numbers.h"
#include "articover/core/world.h"

namespace articover::cli {

/// A finite double, the whole text consumed (InputError naming the option otherwise).
inline double ParseFinite(const std::string& text, const std::string& option) {
  return ParseNumber(text, "", option);
}

/// "a,b,c" with exactly `count` finite numbers; `what` describes them for the error message.
inline std::vector<double> ParseNumberList(const std::string& text, const std::string& option,
                                           size_t count, const std::string& what) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) values.push_back(ParseFinite(item, option));
  if (values.size() != count) {
    throw InputError("", option, "expected " + what + ", got '" + text + "'");
  }
  return values;
}

/// Applies each "NAME=P" (p in [0,1]) to state.articulation. world_file names the world in
/// the error for an unknown object.
inline void ApplyArticulations(const World& world, const std::string& world_file,
                               const std::vector<std::string>& specs, WorldState& state) {
  for (const std::string& s : specs) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("", "--articulation", "'" + s + "' is not NAME=P");
    }
    const std::string name = s.substr(0, eq);
    const int idx = world.FindObject(name);
    if (idx < 0) {
      std::string known;
      for (const auto& o : world.objects) known += (known.empty() ? "" : ", ") + o.name;
      throw InputError(world_file, "--articulation",
                       "unknown articulated object '" + name +
                           "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    const double p = ParseFinite(s.substr(eq + 1), "--articulation " + name);
    if (p < 0.0 || p > 1.0) {
      throw InputError("", "--articulation " + name,
                       "p must be in [0, 1], got " + s.substr(eq + 1));
    }
    state.articulation[static_cast<size_t>(idx)] = p;
  }
}

}  // namespace articover::cli
