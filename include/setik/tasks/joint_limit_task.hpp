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

  std::string name;
  std::string joint;
  int joint_index = -1;
  double safety_margin_rad = 0.1;
  double epsilon_rad = 0.05;
  double gain_per_s = 1.0;
  double lower_rad = std::numeric_limits<double>::quiet_NaN();
  double upper_rad = std::numeric_limits<double>::quiet_NaN();

  std::string taskName(const TaskSetup&) const;
  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  // One YAML entry: one task per joint of `joints: [names]` (or the one `joint: name`).
  void expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view type,
                  std::vector<JointLimitTaskConfig>& out) const;
  int resolveJoint(const RobotModel& model) const;  // throws when unknown
  static constexpr auto fields() {
    using C = JointLimitTaskConfig;
    return std::tuple{
        Field{"name", &C::name, "the task's name; empty = \"limit_\" + the joint's name (YAML: only with a single joint)"},
        ownYaml(Field{"joint", &C::joint,
                      "the movable joint by name; empty = joint_index (YAML: `joint: name`, or `joints: [names]` "
                      "for one task each)"}),
        ownYaml(Field{"joint_index", &C::joint_index, "the joint by its index in q (0-based) when `joint` is empty"}
                    .inYaml(kNotInYaml)),
        Field{"safety_margin_rad", &C::safety_margin_rad,
              "σ_s − σ_m: how far inside each limit the safety threshold lies [rad|m], > 0"},
        Field{"epsilon_rad", &C::epsilon_rad, "σ_a − σ_s: the activation band inside the safety thresholds [rad|m], > 0"},
        gainField(&C::gain_per_s),
        Field{"lower_rad", &C::lower_rad, "the lower position limit σ_m [rad|m]; NaN (YAML: absent) = the URDF's"},
        Field{"upper_rad", &C::upper_rad, "the upper position limit σ_M [rad|m]; NaN (YAML: absent) = the URDF's"}};
  }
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
