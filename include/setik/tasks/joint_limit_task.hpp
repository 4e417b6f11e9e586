#pragma once
// Joint limit task, set-based, two-sided, one joint j: σ = q_j, J = e_jᵀ.
// Thresholds from the URDF limits [lower, upper]: σ_m = lower, σ_s,l = lower + safety_margin,
// σ_a,l = σ_s,l + epsilon; symmetric at the upper side.
#include <limits>

#include "setik/tasks/task_config_base.hpp"

namespace setik {

class JointLimitTask;

struct JointLimitTaskConfig : TaskConfigBase<JointLimitTaskConfig, JointLimitTask, 1> {
  static constexpr std::string_view kType = "joint_limit";
  static constexpr std::string_view kSummary =
      "Joint limit, set-based, two-sided (1 row): σ = q_j; thresholds inside the position limits. One task per "
      "joint of `joints: [names]`, or the one of `joint: name`.";
  static constexpr std::array<std::string_view, 1> kYamlAliases{"joint_limits"};

  #include "setik/tasks/fields/JointLimitTaskConfig.inc"  // members and fields() from schema/tasks/joint_limit_task.yaml

  std::string taskName(const TaskSetup&) const;
  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  // One YAML entry: one task per joint of `joints: [names]` (or the one `joint: name`).
  void expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view type,
                  std::vector<JointLimitTaskConfig>& out) const;
  int resolveJoint(const RobotModel& model) const;  // throws when unknown
};

class JointLimitTask : public SetBasedTask {
 public:
  JointLimitTask(const JointLimitTaskConfig& config, const RobotModel& model);
  int joint() const { return joint_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  int joint_;
};

}  // namespace setik
