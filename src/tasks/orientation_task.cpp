#include "setik/tasks/orientation_task.hpp"

#include "task_util.hpp"

namespace setik {

Eigen::Vector3d orientationError(const Eigen::Quaterniond& q_desired, const Eigen::Quaterniond& q_current) {
  Eigen::Quaterniond e = q_desired.normalized() * q_current.normalized().conjugate();
  if (e.w() < 0.0) e.coeffs() = -e.coeffs();
  const double s = e.vec().norm();
  if (s < 1e-12) return 2.0 * e.vec();  // small angle: angle·axis ≈ 2 v
  const double angle = 2.0 * std::atan2(s, e.w());
  return e.vec() * (angle / s);
}

OrientationTask::OrientationTask(const OrientationTaskConfig& config, const RobotModel& model)
    : Task(config.name, 3, config.gain_per_s),
      link_(detail::resolveLink(model, config.link, "OrientationTask " + config.name, "link")),
      q_desired_(config.R_B_desired.normalized()),
      J6_(Jacobian::Zero(6, model.dof())) {}

void OrientationTask::defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const {
  desired << q_desired_.w(), q_desired_.x(), q_desired_.y(), q_desired_.z();
}

void OrientationTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  const Eigen::AngleAxisd aa(ctx.kin.X_B_link(link_).linear());
  value = aa.angle() * aa.axis();
}

void OrientationTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  ctx.kin.linkJacobian(link_, J6_);
  J = J6_.bottomRows<3>();
}

void OrientationTask::computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>&,
                                   Eigen::Ref<Eigen::VectorXd> error) const {
  const auto& d = ctx.goal.desired;
  const Eigen::Quaterniond qd(d[0], d[1], d[2], d[3]);
  error = orientationError(qd, Eigen::Quaterniond(ctx.kin.X_B_link(link_).linear()));
}

}  // namespace setik
