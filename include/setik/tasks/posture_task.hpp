#pragma once
// Joint posture task, equality-based: σ = q (n), J = I, goal.desired = q desired (n) [rad|m].
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class PostureTask;

struct PostureTaskConfig : TaskConfigBase<PostureTaskConfig, PostureTask, 0> {
  static constexpr std::string_view kType = "posture";
  static constexpr std::string_view kSummary =
      "Joint posture, equality task (one row per joint): σ = q. Goal: q [rad|m].";

  #include "setik/tasks/fields/PostureTaskConfig.inc"  // members and fields() from schema/tasks/posture_task.yaml

  int rows(const TaskSetup& setup) const { return setup.robot().dof(); }
  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  void readOwnYaml(detail::YamlReader& r, const TaskSetup& setup);  // q_desired: dof() values
};

class PostureTask : public Task {
 public:
  PostureTask(const PostureTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return dim(); }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override { desired = q_desired_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  Eigen::VectorXd q_desired_;
};

}  // namespace setik
