#include "setik/control_point.hpp"

#include "setik/error.hpp"

namespace setik {

std::vector<ControlPoint> paperControlPoints(const RobotModel& model) {
  if (model.dof() < 7)
    throw Error(model.name(), "control points",
                "the paper's control points need 7 movable joints, the chain has " +
                    std::to_string(model.dof()));
  std::vector<ControlPoint> points;
  for (int j : {3, 5, 6}) {
    const JointInfo& joint = model.joint(j);
    points.push_back({joint.name, joint.link_index, Eigen::Vector3d::Zero()});
  }
  return points;
}

}  // namespace setik
