#include "setik/tasks/axis_alignment_task.hpp"

#include "task_util.hpp"

namespace setik {

namespace {
constexpr double kMinNorm = 1e-9;  // below: a zero vector (config: an error; goal: ignored)

// A unit vector ⟂ n (unit): n × the base axis least aligned with n, so never degenerate.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& n) {
  Eigen::Index i = 0;
  n.cwiseAbs().minCoeff(&i);
  return n.cross(Eigen::Vector3d::Unit(i)).normalized();
}
}  // namespace

void AxisAlignmentTaskConfig::validate(const TaskSetup&, const std::string& source, const std::string& field) const {
  if (axis_link.norm() < kMinNorm) throw Error(source, detail::sub(field, "axis_link"), "must not be zero");
  if (direction_B.norm() < kMinNorm) throw Error(source, detail::sub(field, "direction_B"), "must not be zero");
}

void AxisAlignmentTaskConfig::readOwnYaml(detail::YamlReader& r, const TaskSetup&) {
  // finite: the reader refuses .nan and .inf
  if (axis_link.norm() < kMinNorm) r.fail("axis", "must be non-zero (a body axis in the link frame)");
  if (direction_B.norm() < kMinNorm) r.fail("direction", "must be non-zero (a direction in the base frame)");
}

Eigen::Vector3d axisAlignmentError(const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                                   const Eigen::Vector3d& fallback_axis) {
  const Eigen::Vector3d axd = a.cross(d);
  const double s = axd.norm(), c = a.dot(d);
  const double theta = std::atan2(s, c);
  if (s > kMinNorm) return axd * (theta / s);
  if (c > 0.0) return axd;               // aligned: θ ≈ s, the small-angle limit without division
  return theta * fallback_axis;          // antiparallel: a×d has no direction; half turn about ⟂ a
}

AxisAlignmentTask::AxisAlignmentTask(const AxisAlignmentTaskConfig& config, const RobotModel& model)
    : Task(config.name, 2, config.gain_per_s),
      link_(detail::resolveLink(model, config.link, "AxisAlignmentTask " + config.name, "link")),
      axis_link_(config.axis_link.normalized()),
      u_link_(perpendicular(axis_link_)),
      direction_default_B_(config.direction_B.normalized()),
      d_B_(direction_default_B_),
      a_B_(Eigen::Vector3d::UnitZ()),
      u_B_(Eigen::Vector3d::UnitX()),
      v_B_(Eigen::Vector3d::UnitY()),
      J6_(Jacobian::Zero(6, model.dof())) {}

void AxisAlignmentTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  const Eigen::Matrix3d R = ctx.kin.X_B_link(link_).linear();
  a_B_ = R * axis_link_;
  u_B_ = R * u_link_;
  v_B_ = a_B_.cross(u_B_);
  // The goal's direction when it is one (finite, non-zero); otherwise the last valid one.
  if (ctx.goal.desired.size() == 3) {
    const Eigen::Vector3d g = ctx.goal.desired;
    const double n = g.norm();
    if (std::isfinite(n) && n >= kMinNorm) d_B_ = g / n;
  }
  const Eigen::Vector3d e = axisAlignmentError(a_B_, d_B_, u_B_);
  value[0] = -u_B_.dot(e);
  value[1] = -v_B_.dot(e);
}

void AxisAlignmentTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  ctx.kin.linkJacobian(link_, J6_);
  J.row(0).noalias() = u_B_.transpose() * J6_.bottomRows<3>();
  J.row(1).noalias() = v_B_.transpose() * J6_.bottomRows<3>();
}

void AxisAlignmentTask::computeError(const TaskContext&, const Eigen::Ref<const Eigen::VectorXd>& value,
                                     Eigen::Ref<Eigen::VectorXd> error) const {
  error = -value;
}

}  // namespace setik
