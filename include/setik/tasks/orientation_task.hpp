#pragma once
// End-effector (or any link frame) orientation task, equality-based:
//   J = J_rot(E) (3×n, base frame); the error is the angle-axis vector of R_d R_Eᵀ (base frame),
//   computed from the quaternion q_d q_E⁻¹ taken with non-negative w (shortest rotation).
//   σ (value) is the angle-axis vector of R_E itself (3); goal.desired = quaternion (w,x,y,z).
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class OrientationTask;

struct OrientationTaskConfig : TaskConfigBase<OrientationTaskConfig, OrientationTask, 3> {
  static constexpr std::string_view kType = "orientation";
  static constexpr std::string_view kSummary =
      "Orientation of a link frame, equality task (3 rows): the error is the angle-axis vector of R_d R_Eᵀ. "
      "Goal: a quaternion w, x, y, z.";

  #include "setik/tasks/fields/OrientationTaskConfig.inc"  // members and fields() from schema/tasks/orientation_task.yaml
};

// Angle-axis error vector e with exp([e]×) R_E = R_d, |e| ≤ π (base frame).
Eigen::Vector3d orientationError(const Eigen::Quaterniond& q_desired, const Eigen::Quaterniond& q_current);

class OrientationTask : public Task {
 public:
  OrientationTask(const OrientationTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 4; }  // (w, x, y, z)
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override;
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;
  void computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                    Eigen::Ref<Eigen::VectorXd> error) const override;

 private:
  int link_;
  Eigen::Quaterniond q_desired_;
  Jacobian J6_;
};

}  // namespace setik
