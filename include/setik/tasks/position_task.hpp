#pragma once
// End-effector (or any link point) position task, equality-based:
//   σ = p_B_E [m, base frame],  J = J_pos(E) (3×n),  goal.desired = p_B_E desired (3).
#include <Eigen/Core>
#include <string>

#include "setik/tasks/task.hpp"

namespace setik {

struct PositionTaskConfig {
  std::string name = "ee_position";
  std::string link;                                       // chain link; empty = tip
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();       // point in that link's frame [m]
  Eigen::Vector3d p_B_desired = Eigen::Vector3d::Zero();  // default goal [m, base frame]
  double gain = 1.0;                                      // K [1/s]
  void validate(const RobotModel& model, const std::string& source, const std::string& field) const;
};

class PositionTask : public Task {
 public:
  PositionTask(const PositionTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 3; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override { desired = p_B_desired_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  int link_;
  Eigen::Vector3d p_link_, p_B_desired_, p_B_;
  Eigen::Matrix3Xd Jp_;
};

}  // namespace setik
