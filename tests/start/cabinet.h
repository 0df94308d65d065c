#pragma once
// A generated cabinet for the start tests: a 0.5 (x) x 0.8 (y) x 0.9 (z) carcass on the floor,
// open at +x, closed by one door hinged at its -y front edge that swings out towards +x, and a
// mid shelf whose visual name marks it as the ROI (the `roi` visual-name convention), or, with
// mark_roi false, marks nothing (the automatic ROIs then find the shelf and the bottom).
#include <string>

namespace articover::test {

inline std::string Box(const std::string& name, double x, double y, double z, double sx, double sy,
                       double sz) {
  const std::string o = "<origin xyz=\"" + std::to_string(x) + " " + std::to_string(y) + " " +
                        std::to_string(z) + "\"/>";
  const std::string g = "<geometry><box size=\"" + std::to_string(sx) + " " + std::to_string(sy) +
                        " " + std::to_string(sz) + "\"/></geometry>";
  return "<visual name=\"" + name + "\">" + o + g + "</visual><collision>" + o + g + "</collision>";
}

inline std::string CabinetUrdf(bool mark_roi = true) {
  std::string carcass = "<link name=\"carcass\">";
  carcass += Box("back", -0.24, 0.0, 0.45, 0.02, 0.8, 0.9);
  carcass += Box("left", 0.0, -0.39, 0.45, 0.5, 0.02, 0.9);
  carcass += Box("right", 0.0, 0.39, 0.45, 0.5, 0.02, 0.9);
  carcass += Box("bottom", 0.0, 0.0, 0.05, 0.5, 0.8, 0.1);
  carcass += Box("top", 0.0, 0.0, 0.89, 0.5, 0.8, 0.02);
  carcass += Box(mark_roi ? "roi_shelf" : "shelf", 0.0, 0.0, 0.45, 0.44, 0.74, 0.02);
  carcass += "</link>";
  const std::string door =
      "<link name=\"door\">" + Box("panel", 0.01, 0.4, 0.0, 0.02, 0.8, 0.9) + "</link>";
  // Rotating about -z by q in [0, 1.6] swings the door's free edge out towards +x.
  const std::string joint =
      "<joint name=\"door_hinge\" type=\"revolute\"><parent link=\"carcass\"/>"
      "<child link=\"door\"/><origin xyz=\"0.26 -0.4 0.45\"/><axis xyz=\"0 0 -1\"/>"
      "<limit lower=\"0\" upper=\"1.6\" effort=\"10\" velocity=\"1\"/></joint>";
  return "<?xml version=\"1.0\"?>\n<robot name=\"cabinet\">" + carcass + door + joint +
         "</robot>\n";
}

}  // namespace articover::test
