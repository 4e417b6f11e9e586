#pragma once
// The robot options shared by the subcommands that load a URDF: --urdf, --base, --tip,
// --package-path (repeatable; searched for package:// mesh URIs before ROS_PACKAGE_PATH), and
// the joint positions --q of that robot.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "setik/robot_model.hpp"

namespace setik::cli {

struct RobotOptions {
  std::string urdf, base, tip;
  std::vector<std::string> package_path;
};

// `required`: whether --urdf must be given.
void addRobotOptions(CLI::App& cmd, RobotOptions& o, bool required = true);
RobotModelPtr loadRobot(const RobotOptions& o);
// --q "v1,...,vn": one finite value per joint of `model`; throws setik::Error naming --q.
Eigen::VectorXd parseJointPositions(const std::string& text, const RobotModel& model);

}  // namespace setik::cli
