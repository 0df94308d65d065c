#pragma once
// Reading the JSON files of run and sweep folders (manifest.json, sweep_run.json, ...), where a
// missing or half-written file is an expected state (a run in flight, a killed sweep), not an
// error: the caller decides from the null value.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace articover::experiments::detail {

/// The parsed file, or a null json when it is missing or does not parse.
inline nlohmann::json ReadJsonOrNull(const std::filesystem::path& p) {
  std::ifstream f(p);
  if (!f) return nlohmann::json();
  try {
    return nlohmann::json::parse(f);
  } catch (const std::exception&) {
    return nlohmann::json();
  }
}

}  // namespace articover::experiments::detail
