#pragma once
// End-effector (or any link point) position task, equality-based:
//   σ = p_B_E [m, base frame],  J = J_pos(E) (3×n),  goal.desired = p_B_E desired (3).
// With goal shaping on (goal_max_speed_mps > 0) the task does not track goal.desired itself
// but a reference point that moves toward it at ≤ goal_max_speed_mps, accelerating at
// ≤ goal_max_accel_mps2 and braking to arrive at rest; the reference's speed is fed forward.
// A goal that jumps (a new waypoint) then never steps the task's reference velocity. A goal
// that carries its own velocity (goal.velocity ≠ 0: twists, jogs) is tracked as is.
// YAML: {type: position, name, link, offset: [x, y, z] (p_link), target: [x, y, z] (p_B_desired),
//        gain_per_s, goal_max_speed_mps, goal_max_accel_mps2}.
#include "setik/tasks/goal_shaper.hpp"
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class PositionTask;

struct PositionTaskConfig : TaskConfigBase<PositionTaskConfig, PositionTask, 3> {
  static constexpr std::string_view kType = "position";
  static constexpr std::string_view kSummary =
      "Position of a link point, equality task (3 rows): σ = p_B [m, base frame]. Goal: x, y, z [m, base frame].";

  #include "setik/tasks/fields/PositionTaskConfig.inc"  // members and fields() from schema/tasks/position_task.yaml

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
};

class PositionTask : public Task {
 public:
  PositionTask(const PositionTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 3; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override { desired = p_B_desired_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;
  void computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                    Eigen::Ref<Eigen::VectorXd> error) const override;
  void referenceVelocity(Eigen::Ref<Eigen::VectorXd> velocity) const override;
  void reset() override;
  // The point the task tracks this cycle [m, B] (the goal itself without shaping).
  const Eigen::Vector3d& trackedGoal() const { return p_B_tracked_; }

 private:
  LinkPoint point_;
  Eigen::Vector3d p_B_desired_, p_B_tracked_;
  Eigen::Vector3d goal_velocity_ = Eigen::Vector3d::Zero();  // the goal's own velocity this cycle [m/s]
  GoalShaper shaper_;
};

}  // namespace setik
