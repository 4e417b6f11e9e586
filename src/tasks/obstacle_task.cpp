#include "setik/tasks/obstacle_task.hpp"

#include "task_util.hpp"

namespace setik {

int ObstacleTaskConfig::resolveControlPoint(std::span<const ControlPoint> points) const {
  if (!control_point.empty()) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].name == control_point) return static_cast<int>(i);
    std::string names;
    for (const auto& p : points) names += (names.empty() ? "" : ", ") + p.name;
    throw Error("obstacle task", "control_point",
                "unknown control point '" + control_point + "' (control points: " + names + ")");
  }
  if (control_point_index < 0 || control_point_index >= static_cast<int>(points.size()))
    throw Error("obstacle task", "control_point_index",
                "must be in [0, " + std::to_string(points.size()) + "), got " + std::to_string(control_point_index));
  return control_point_index;
}

void ObstacleTaskConfig::validate(const RobotModel& model, std::span<const ControlPoint> points,
                                  const std::string& source, const std::string& field) const {
  int i = 0;
  try {
    i = resolveControlPoint(points);
  } catch (const Error& e) {
    throw Error(source, detail::sub(field, control_point.empty() ? "control_point_index" : "control_point"), e.what());
  }
  const ControlPoint& cp = points[static_cast<std::size_t>(i)];
  if (cp.link_index < 0 || cp.link_index >= model.numLinks())
    throw Error(source, detail::sub(field, "control_point"), "control point '" + cp.name + "' has link index " +
                                                                 std::to_string(cp.link_index) + " outside the chain");
  detail::requireFinite(physical_distance, source, detail::sub(field, "physical_distance"));
  detail::requireFinite(safety_distance, source, detail::sub(field, "safety_distance"));
  if (physical_distance < 0.0)
    throw Error(source, detail::sub(field, "physical_distance"), "must be >= 0, got " + detail::num(physical_distance));
  Thresholds::lowerOnly(physical_distance, safety_distance, epsilon).validate(source, field);
  detail::requireGain(gain, source, detail::sub(field, "gain"));
}

ObstacleTask::ObstacleTask(const ObstacleTaskConfig& config, const RobotModel& model,
                           std::span<const ControlPoint> points)
    : SetBasedTask(config.name.empty()
                       ? "obstacle_" + points[static_cast<std::size_t>(config.resolveControlPoint(points))].name
                       : config.name,
                   config.gain,
                   Thresholds::lowerOnly(config.physical_distance, config.safety_distance, config.epsilon)),
      cp_index_(config.resolveControlPoint(points)),
      cp_(points[static_cast<std::size_t>(cp_index_)]),
      p_B_(Eigen::Vector3d::Zero()),
      d_B_(Eigen::Vector3d::Zero()),
      Jp_(Eigen::Matrix3Xd::Zero(3, model.dof())) {}

bool ObstacleTask::available(const TaskContext& ctx) const {
  if (cp_index_ >= static_cast<int>(ctx.obstacles.size())) return false;
  const ObstacleInput& o = ctx.obstacles[static_cast<std::size_t>(cp_index_)];
  return o.valid && o.p_B_obstacle.allFinite();
}

void ObstacleTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  p_B_ = ctx.kin.X_B_link(cp_.link_index) * cp_.p_link;
  if (!available(ctx)) {
    d_B_.setZero();
    value[0] = std::numeric_limits<double>::infinity();
    return;
  }
  d_B_ = ctx.obstacles[static_cast<std::size_t>(cp_index_)].p_B_obstacle - p_B_;
  value[0] = d_B_.norm();
}

void ObstacleTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  const double dist = d_B_.norm();
  if (dist < 1e-12) {
    J.setZero();
    return;
  }
  ctx.kin.positionJacobian(cp_.link_index, p_B_, Jp_);
  J.row(0).noalias() = (-d_B_ / dist).transpose() * Jp_;
}

}  // namespace setik
