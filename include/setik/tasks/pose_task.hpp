#pragma once
// End-effector configuration (pose) task, equality-based: position and orientation stacked.
//   rows 0..2: σ = p_B_E, J_pos(E); rows 3..5: orientation as in OrientationTask.
//   goal.desired = (x, y, z [m], w, qx, qy, qz) (7); goal.velocity = (v [m/s], ω [rad/s]) (6).
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class PoseTask;

struct PoseTaskConfig : TaskConfigBase<PoseTaskConfig, PoseTask, 6> {
  static constexpr std::string_view kType = "pose";
  static constexpr std::string_view kSummary =
      "Position and orientation stacked, equality task (6 rows). Goal: x, y, z [m], w, qx, qy, qz.";

  #include "setik/tasks/fields/PoseTaskConfig.inc"  // members and fields() from schema/tasks/pose_task.yaml
};

class PoseTask : public Task {
 public:
  PoseTask(const PoseTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 7; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override;
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;
  double rowGain(int row) const override { return row < 3 ? gain() : orientation_gain_; }
  void computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                    Eigen::Ref<Eigen::VectorXd> error) const override;

 private:
  LinkPoint point_;
  Eigen::Vector3d p_B_desired_;
  Eigen::Quaterniond q_desired_;
  double orientation_gain_;
  Jacobian J6_;
};

}  // namespace setik
