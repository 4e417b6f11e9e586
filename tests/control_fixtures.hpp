#pragma once
// Shared helpers of the control tests (Jaco2 model, random states).
#include <Eigen/Core>
#include <memory>
#include <random>
#include <string>

#include "setik/robot_model.hpp"

namespace setik::testing {

inline RobotModelPtr jaco() {
  static RobotModelPtr model = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(std::string(SETIK_SOURCE_DIR) + "/robots/j2s7s300.urdf"));
  return model;
}

inline Eigen::VectorXd jacoHome() {
  Eigen::VectorXd q(7);
  q << 4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88;
  return q;
}

// Uniform inside the position limits shrunk by `margin` (continuous joints: [0, 2π)).
inline Eigen::VectorXd randomQ(const RobotModel& model, std::mt19937& rng, double margin = 0.0) {
  Eigen::VectorXd q(model.dof());
  for (int j = 0; j < model.dof(); ++j) {
    double lo = model.lowerLimits()[j], hi = model.upperLimits()[j];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = 0.0;
      hi = 2.0 * M_PI;
    } else {
      lo += margin;
      hi -= margin;
    }
    q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace setik::testing
