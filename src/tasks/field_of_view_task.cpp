#include "setik/tasks/field_of_view_task.hpp"

#include "task_util.hpp"

namespace setik {

void FieldOfViewTaskConfig::validate(const TaskSetup&, const std::string& source, const std::string& field) const {
  if (axis_link.norm() < 1e-9) throw Error(source, detail::sub(field, "axis_link"), "must not be zero");
  detail::requireFinite(safety_angle_rad, source, detail::sub(field, "safety_angle_rad"));
  detail::requireFinite(physical_angle_rad, source, detail::sub(field, "physical_angle_rad"));
  if (physical_angle_rad > M_PI)
    throw Error(source, detail::sub(field, "physical_angle_rad"),
                "must be <= pi, got " + detail::num(physical_angle_rad));
  Thresholds::upperOnly(safety_angle_rad, physical_angle_rad, epsilon_rad).validate(source, field);
  if (safety_angle_rad - epsilon_rad <= 0.0)
    throw Error(source, detail::sub(field, "epsilon_rad"), "safety_angle_rad - epsilon_rad must be > 0");
}

void FieldOfViewTaskConfig::readOwnYaml(detail::YamlReader& r, const TaskSetup&) {
  if (axis_link.norm() < 1e-9) r.fail("axis", "must be non-zero");
}

FieldOfViewTask::FieldOfViewTask(const FieldOfViewTaskConfig& config, const RobotModel& model)
    : SetBasedTask(config.name, config.gain_per_s,
                   Thresholds::upperOnly(config.safety_angle_rad, config.physical_angle_rad, config.epsilon_rad)),
      point_(model, config.link, config.p_link, "FieldOfViewTask " + config.name),
      axis_link_(config.axis_link.normalized()),
      p_B_target_(config.p_B_target),
      a_B_(Eigen::Vector3d::UnitZ()),
      d_B_(Eigen::Vector3d::UnitZ()),
      J6_(Jacobian::Zero(6, model.dof())) {}

void FieldOfViewTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  const Eigen::Vector3d& p_B = point_.update(ctx.kin);
  a_B_ = ctx.kin.X_B_link(point_.link()).linear() * axis_link_;
  const Eigen::Vector3d t = ctx.goal.desired.size() == 3 ? Eigen::Vector3d(ctx.goal.desired) : p_B_target_;
  const Eigen::Vector3d v = t - p_B;
  r_ = v.norm();
  if (r_ < 1e-12) {
    d_B_ = a_B_;
    theta_ = 0.0;
  } else {
    d_B_ = v / r_;
    theta_ = std::atan2(a_B_.cross(d_B_).norm(), a_B_.dot(d_B_));
  }
  value[0] = theta_;
}

void FieldOfViewTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  const double s = std::sin(theta_);
  if (r_ < 1e-12 || std::abs(s) < 1e-9) {
    J.setZero();
    return;
  }
  ctx.kin.pointJacobian(point_.link(), point_.p_B(), J6_);
  const Eigen::Vector3d axd = a_B_.cross(d_B_);
  const Eigen::Vector3d a_perp = a_B_ - d_B_ * d_B_.dot(a_B_);  // (I − d dᵀ) a
  J.row(0).noalias() = (-axd / s).transpose() * J6_.bottomRows<3>();
  J.row(0).noalias() += (a_perp / (r_ * s)).transpose() * J6_.topRows<3>();
}

}  // namespace setik
