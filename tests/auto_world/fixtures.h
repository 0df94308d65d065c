#pragma once
// Worlds of the automatic ROI and articulation tests: the shipped worlds with their hand-made
// ROIs stripped (a YAML copy in a temporary folder, everything else as shipped), and a bare
// cabinet with a stove knob and a push button on top (small moving parts that reveal nothing).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../start/cabinet.h"

namespace articover::test {

/// The world YAML `yaml` with its `roi:` section replaced by `roi_section` and its `urdf:` made
/// absolute (the copy lives elsewhere), written to dir/NAME.
inline std::filesystem::path StrippedCopy(const std::filesystem::path& yaml,
                                          const std::filesystem::path& dir,
                                          const std::string& roi_section) {
  std::ifstream in(yaml);
  std::string line, out;
  bool in_roi = false;
  while (std::getline(in, line)) {
    const bool top_level = !line.empty() && line[0] != ' ' && line[0] != '#';
    if (top_level) in_roi = line.rfind("roi:", 0) == 0;
    if (in_roi) continue;
    if (line.rfind("urdf: ", 0) == 0) {
      line = "urdf: " + (yaml.parent_path() / line.substr(6)).string();
    }
    out += line + "\n";
  }
  out += roi_section + "\n";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / yaml.filename();
  std::ofstream(p) << out;
  return p;
}

/// The cabinet of tests/start with nothing marked, a 4 cm stove knob (continuous) and a 2 cm
/// push button (prismatic) on its top.
inline std::string CabinetWithKnobsUrdf() {
  std::string urdf = CabinetUrdf(false);
  const std::string knob =
      "<link name=\"knob\">" + Box("cap", 0, 0, 0.015, 0.04, 0.04, 0.03) +
      "</link>"
      "<joint name=\"knob_spin\" type=\"continuous\"><parent link=\"carcass\"/>"
      "<child link=\"knob\"/><origin xyz=\"0.1 0.2 0.9\"/>"
      "<axis xyz=\"0 0 1\"/></joint>";
  const std::string button =
      "<link name=\"button\">" + Box("cap", 0, 0, 0.005, 0.02, 0.02, 0.01) +
      "</link>"
      "<joint name=\"button_push\" type=\"prismatic\"><parent link=\"carcass\"/>"
      "<child link=\"button\"/><origin xyz=\"0.1 -0.2 0.9\"/><axis xyz=\"0 0 -1\"/>"
      "<limit lower=\"0\" upper=\"0.005\" effort=\"1\" velocity=\"0.1\"/></joint>";
  return urdf.insert(urdf.rfind("</robot>"), knob + button);
}

/// A box on the floor: no joint, so nothing can be revealed.
inline std::string BoxUrdf() {
  return "<?xml version=\"1.0\"?>\n<robot name=\"box\"><link name=\"box\">" +
         Box("body", 0, 0, 0.4, 0.6, 0.6, 0.8) + "</link></robot>\n";
}

/// A box with a flap hinged at its -y face: opening the flap shows the box's side, which faces
/// no camera upwards, so nothing is revealed.
inline std::string FlapBoxUrdf() {
  return "<?xml version=\"1.0\"?>\n<robot name=\"flapbox\"><link name=\"box\">" +
         Box("body", 0, 0, 0.4, 0.6, 0.6, 0.8) + "</link><link name=\"flap\">" +
         Box("panel", 0.3, -0.01, 0.0, 0.6, 0.02, 0.8) +
         "</link><joint name=\"flap_hinge\" type=\"revolute\"><parent link=\"box\"/>"
         "<child link=\"flap\"/><origin xyz=\"-0.3 -0.3 0.4\"/><axis xyz=\"0 0 -1\"/>"
         "<limit lower=\"0\" upper=\"1.6\" effort=\"10\" velocity=\"1\"/></joint></robot>\n";
}

}  // namespace articover::test
