#include "robot_options.hpp"

#include <memory>

#include "parse.hpp"
#include "setik/error.hpp"

namespace setik::cli {

void addRobotOptions(CLI::App& cmd, RobotOptions& o, bool required) {
  auto* urdf = cmd.add_option("--urdf", o.urdf, "robot URDF");
  if (required) urdf->required();
  cmd.add_option("--base", o.base, "base link of the chain (default: the URDF's root)");
  cmd.add_option("--tip", o.tip, "tip link of the chain (default: the single leaf)");
  cmd.add_option("--package-path", o.package_path,
                 "directory holding ROS packages for package:// mesh URIs (repeatable; before ROS_PACKAGE_PATH)");
}

RobotModelPtr loadRobot(const RobotOptions& o) {
  UrdfLoadOptions load;
  load.package_path = o.package_path;
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(o.urdf, o.base, o.tip, load));
}

Eigen::VectorXd parseJointPositions(const std::string& text, const RobotModel& model) {
  const Eigen::VectorXd q = parseVector(text, "--q");
  if (q.size() != model.dof())
    throw Error("", "--q", "got " + std::to_string(q.size()) + " values, the robot '" + model.name() + "' has " +
                               std::to_string(model.dof()) + " joints");
  return q;
}

}  // namespace setik::cli
