#pragma once
// Geometric checks of a generator model (oriented boxes in the world, separating-axis tests):
// closed articulated parts keep >= 1.8 mm from everything else, each object opens fully (the
// others closed) without touching anything and moves outwards (sliding doors: far enough), the
// required blocking pairs block, and the robot's initial pose is >= 0.3 m from every obstacle
// in its height band.
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "model.h"

namespace articover::gen {

struct Obb {
  Eigen::Vector3d c;
  Eigen::Matrix3d ax;  // columns: unit axes
  Eigen::Vector3d h;
  Eigen::Vector3d lo, hi;
  int link;
  std::string name, role;
};

/// Every shape as an oriented box, with the objects at p (object name -> p in [0,1], others
/// closed); only_link >= 0: that link's shapes only.
std::vector<Obb> WorldBoxes(const Model& m, const std::map<std::string, double>& p,
                            int only_link = -1);

/// Distance in the floor plane from (x, y) to the nearest obstacle box in the robot's height band.
double FootprintClearance(const std::vector<Obb>& boxes, double x, double y);

/// The world pose of every link with the objects at p (object name -> p in [0,1]).
std::vector<Eigen::Isometry3d> LinkPosesOf(const Model& m, const std::map<std::string, double>& p);

/// One line per problem; empty = passed.
std::vector<std::string> CheckGeometry(const Model& m);

/// Ray-cast visibility (visibility.cpp): ROIs in closed containers are hidden from every
/// feasible camera position (0.3 m grid, base 0.3 m from obstacles, within far_m) and from rays
/// through the gaps around their container's fronts; opened, at least half of their samples are
/// seen; plain-view ROIs too; opening one object reveals no ROI of another compartment of the
/// same carcass. One line per problem.
std::vector<std::string> CheckVisibility(const Model& m);

}  // namespace articover::gen
