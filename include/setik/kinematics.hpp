#pragma once
// Kinematics — forward kinematics and geometric Jacobians of a RobotModel.
//
// Holds only per-cycle buffers, all sized at construction: update() and the Jacobian
// functions never allocate. Frames: B is the chain's base link; every result is in B.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "setik/robot_model.hpp"

namespace setik {

// 6×n geometric Jacobian in the base frame, linear rows (0..2) first, angular rows (3..5) last.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class Kinematics {
 public:
  explicit Kinematics(RobotModelPtr model);

  const RobotModel& model() const { return *model_; }
  const RobotModelPtr& modelPtr() const { return model_; }

  // Forward kinematics for joint positions q [rad|m] (size dof()). No allocation.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q);
  const Eigen::VectorXd& q() const { return q_; }

  // Pose of chain link i in the base frame.
  const Eigen::Isometry3d& X_B_link(int i) const { return X_B_link_[static_cast<std::size_t>(i)]; }
  const Eigen::Isometry3d& X_B_tip() const { return X_B_link_.back(); }
  // Unit axis of movable joint j [base frame] and a point on it (the joint origin) [m].
  Eigen::Vector3d axis_B(int j) const { return axis_B_.col(j); }
  Eigen::Vector3d p_B_joint(int j) const { return p_B_joint_.col(j); }

  // Geometric Jacobian of a point p_B [m, base frame] rigidly attached to chain link
  // `link`; the columns of joints that do not move that link are zero. J must be 6×dof().
  void pointJacobian(int link, const Eigen::Vector3d& p_B, Eigen::Ref<Jacobian> J) const;
  // Jacobian of link `link`'s frame origin.
  void linkJacobian(int link, Eigen::Ref<Jacobian> J) const;
  // Only the 3×n position rows of pointJacobian().
  void positionJacobian(int link, const Eigen::Vector3d& p_B, Eigen::Ref<Eigen::Matrix3Xd> Jp) const;

 private:
  int lastJointMoving(int link) const;  // throws setik::Error for an index off the chain

  RobotModelPtr model_;
  Eigen::VectorXd q_;
  std::vector<Eigen::Isometry3d> X_B_link_;
  Eigen::Matrix3Xd axis_B_;
  Eigen::Matrix3Xd p_B_joint_;
  std::vector<int> last_joint_of_link_;  // highest joint index moving each link, -1 if none
};

}  // namespace setik
