#pragma once
// Joint posture task, equality-based: σ = q (n), J = I, goal.desired = q desired (n) [rad|m].
#include <Eigen/Core>
#include <string>

#include "setik/tasks/task.hpp"

namespace setik {

struct PostureTaskConfig {
  std::string name = "posture";
  Eigen::VectorXd q_desired;  // size dof() [rad|m]; empty = the middle of each joint's limits
                              // (0 for unlimited joints)
  double gain = 1.0;          // K [1/s]
  void validate(const RobotModel& model, const std::string& source, const std::string& field) const;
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
