#pragma once
// Manipulability lower bound, set-based, one-sided lower: w = sqrt(det(J Jᵀ)) of the link's
// geometric Jacobian (6×n, or the 3×n position rows). Its Jacobian is the gradient ∂w/∂q,
//   analytic: ∂w/∂q_i = w · tr(J⁺ ∂J/∂q_i) with the closed-form ∂J/∂q_i (revolute joints only),
//   or finite differences (central, step fd_step) on a preallocated scratch Kinematics.
#include <Eigen/Cholesky>

#include "setik/tasks/task_config_base.hpp"

namespace setik {

enum class GradientMethod { Analytic, FiniteDifference };

class ManipulabilityTask;

struct ManipulabilityTaskConfig : TaskConfigBase<ManipulabilityTaskConfig, ManipulabilityTask, 1> {
  static constexpr std::string_view kType = "manipulability";
  static constexpr std::string_view kSummary =
      "Manipulability lower bound, set-based (1 row): w = sqrt(det(J Jᵀ)) of a link's Jacobian.";

  #include "setik/tasks/fields/ManipulabilityTaskConfig.inc"  // members and fields() from schema/tasks/manipulability_task.yaml

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  std::unique_ptr<Task> build(const TaskSetup& setup) const;
  void readOwnYaml(detail::YamlReader& r, const TaskSetup& setup);  // gradient
};

// w of a 6×n (or 3×n with position_only) Jacobian.
double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J);

class ManipulabilityTask : public SetBasedTask {
 public:
  ManipulabilityTask(const ManipulabilityTaskConfig& config, RobotModelPtr model);
  ~ManipulabilityTask() override;
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  double evaluate(const Kinematics& kin);  // w at kin's q, fills J_ / JJt_ / llt_
  int link_, rows_;
  GradientMethod gradient_;
  double fd_step_, w_ = 0.0;
  Jacobian J6_;
  Eigen::MatrixXd J_, JJt_, Jpinv_, dJ_, M_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd q_scratch_;
  std::unique_ptr<Kinematics> kin_scratch_;
};

}  // namespace setik
