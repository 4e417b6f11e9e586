#include "setik/tasks/position_task.hpp"

#include "task_util.hpp"

namespace setik {

void PositionTaskConfig::validate(const TaskSetup&, const std::string& source, const std::string& field) const {
  for (auto [v, member] : {std::pair{goal_max_speed_mps, "goal_max_speed_mps"}, {goal_max_accel_mps2, "goal_max_accel_mps2"}})
    if (!std::isfinite(v) || v < 0.0)
      throw Error(source, detail::sub(field, member), "must be finite and >= 0 (0 = no goal shaping), got " + detail::num(v));
}

PositionTask::PositionTask(const PositionTaskConfig& config, const RobotModel& model)
    : Task(config.name, 3, config.gain_per_s),
      point_(model, config.link, config.p_link, "PositionTask " + config.name),
      p_B_desired_(config.p_B_desired),
      p_B_tracked_(config.p_B_desired),
      shaper_(config.goal_max_speed_mps, config.goal_max_accel_mps2) {}

void PositionTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  const Eigen::Vector3d& p_B = point_.update(ctx.kin);
  value = p_B;
  const Eigen::Vector3d goal = ctx.goal.desired.size() == 3 ? Eigen::Vector3d(ctx.goal.desired) : p_B_desired_;
  if (shaper_.enabled()) {
    goal_velocity_ = ctx.goal.velocity.size() == 3 ? Eigen::Vector3d(ctx.goal.velocity) : Eigen::Vector3d::Zero();
    if (goal_velocity_.squaredNorm() > 0.0) shaper_.follow(ctx.time_s, goal, goal_velocity_);
    else shaper_.update(ctx.time_s, goal, p_B);
    p_B_tracked_ = shaper_.point();
  } else {
    p_B_tracked_ = goal;
  }
}

void PositionTask::computeError(const TaskContext&, const Eigen::Ref<const Eigen::VectorXd>& value,
                                Eigen::Ref<Eigen::VectorXd> error) const {
  error = p_B_tracked_ - value;
}

void PositionTask::referenceVelocity(Eigen::Ref<Eigen::VectorXd> velocity) const {
  // The controller adds the goal's own velocity: the shaped reference's velocity beyond it.
  if (shaper_.enabled()) velocity = shaper_.velocity() - goal_velocity_;
  else velocity.setZero();
}

void PositionTask::reset() { shaper_.reset(); }

void PositionTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  J = point_.positionJacobian(ctx.kin);
}

}  // namespace setik
