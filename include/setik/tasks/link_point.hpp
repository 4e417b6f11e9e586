#pragma once
// LinkPoint — a point fixed in a chain link, the object of the position, pose, wall,
// field-of-view and obstacle tasks: its link, its position in the link frame, the position in
// the base frame of the last update() and the scratch of its position Jacobian (sized at
// construction: update() and positionJacobian() do not allocate).
#include <Eigen/Core>
#include <string>

#include "setik/kinematics.hpp"
#include "setik/robot_model.hpp"

namespace setik {

class LinkPoint {
 public:
  // The link by name (empty = the tip); an unknown name throws setik::Error(source, "link", …).
  LinkPoint(const RobotModel& model, const std::string& link, const Eigen::Vector3d& p_link,
            const std::string& source);
  // The link by index.
  LinkPoint(const RobotModel& model, int link_index, const Eigen::Vector3d& p_link);

  int link() const { return link_; }
  const Eigen::Vector3d& p_link() const { return p_link_; }
  // The point at the kinematics' q [m, base frame]; kept as p_B() for the same cycle's Jacobian.
  const Eigen::Vector3d& update(const Kinematics& kin) {
    p_B_ = kin.X_B_link(link_) * p_link_;
    return p_B_;
  }
  const Eigen::Vector3d& p_B() const { return p_B_; }
  // J_pos (3×n) of the point of the last update().
  const Eigen::Matrix3Xd& positionJacobian(const Kinematics& kin) {
    kin.positionJacobian(link_, p_B_, Jp_);
    return Jp_;
  }

 private:
  int link_;
  Eigen::Vector3d p_link_;
  Eigen::Vector3d p_B_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd Jp_;
};

}  // namespace setik
