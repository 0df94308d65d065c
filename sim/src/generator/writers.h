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

using M3 = std::array<std::array<double, 3>, 3>;

/// A link's mass (its own, else 650 kg/m^3 times its shapes' volume), centre of mass and inertia
/// tensor about it, in the link frame.
void Inertial(const MLink& link, double& M, V3& com, M3& I);

/// The URDF: materials, links with inertials from their shapes, joints. header: the text of the
/// comment on the second line.
std::string WriteUrdf(const Model& m, const std::string& header);

std::string WriteYaml(const Model& m, const YamlText& text);

/// The YAML's `reachable`, `robot` and `panorama_anchors` sections (each after an empty line).
std::string ReachableAndRobotYaml(const Model& m);

/// The YAML's `costs` and `grid` sections after an empty line and the comment lines.
std::string CostsAndGridYaml(const std::vector<std::string>& gain_comment);

}  // namespace articover::gen
