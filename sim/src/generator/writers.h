#pragma once
// The URDF and world-YAML writers of the generator's model (docs/world-format.md).
#include <string>
#include <vector>

#include "model.h"

namespace articover::gen {

/// The comment lines and file names the YAML carries besides the model.
struct YamlText {
  std::string header;                     // first comment line, without "# "
  std::string urdf;                       // the URDF's file name next to the YAML
  std::vector<std::string> gain_comment;  // comment lines above `costs:` (with "# ")
};

/// The URDF: materials, links with inertials from their shapes, joints. header: the text of the
/// comment on the second line.
std::string WriteUrdf(const Model& m, const std::string& header);

std::string WriteYaml(const Model& m, const YamlText& text);

}  // namespace articover::gen
