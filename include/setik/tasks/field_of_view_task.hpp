#pragma once
// Field of view, set-based, one-sided upper: the angle θ [rad] between the tool axis a (fixed
// in the link frame, a_B = R_B_link a_link) and the direction d from the frame's point p to a
// target point t (base frame): θ = atan2(‖a×d‖, a·d). With r = ‖t − p‖, d = (t − p)/r:
//   J = −1/sinθ · ( (a × d)ᵀ J_rot − aᵀ(I − d dᵀ) J_pos(p) / r );   J = 0 when sinθ ≈ 0 or r ≈ 0.
// goal.desired = the target point t [m, base frame] (3), settable each cycle.
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class FieldOfViewTask;

struct FieldOfViewTaskConfig : TaskConfigBase<FieldOfViewTaskConfig, FieldOfViewTask, 1> {
  static constexpr std::string_view kType = "field_of_view";
  static constexpr std::string_view kSummary =
      "Field of view, set-based, upper bound (1 row): the angle θ [rad] between a tool axis and the direction to "
      "a target point. Goal: the target x, y, z [m, base frame].";

  #include "setik/tasks/fields/FieldOfViewTaskConfig.inc"  // members and fields() from schema/tasks/field_of_view_task.yaml

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  void readOwnYaml(detail::YamlReader& r, const TaskSetup& setup);  // axis: not zero
};

class FieldOfViewTask : public SetBasedTask {
 public:
  FieldOfViewTask(const FieldOfViewTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 3; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override { desired = p_B_target_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  LinkPoint point_;
  Eigen::Vector3d axis_link_, p_B_target_;
  Eigen::Vector3d a_B_, d_B_;
  double theta_ = 0.0, r_ = 0.0;
  Jacobian J6_;
};

}  // namespace setik
