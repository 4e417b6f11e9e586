#pragma once
// ControlPoint — a point rigidly attached to a chain link, watched by perception (its
// distance to the nearest obstacle) and protected by an obstacle-avoidance task.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "setik/robot_model.hpp"

namespace setik {

struct ControlPoint {
  std::string name;
  int link_index = 0;                                  // chain link the point is fixed to
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();    // position in that link's frame [m]
};

// The paper's control points: the origins of the 4th, 6th and 7th movable joints (elbow,
// wrist, hand), i.e. the frame origins of the links those joints move. Named after the joints.
// Throws setik::Error when the chain has fewer than 7 movable joints.
std::vector<ControlPoint> paperControlPoints(const RobotModel& model);

}  // namespace setik
