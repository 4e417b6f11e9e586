#include "setik/tasks/wall_task.hpp"

#include "task_util.hpp"

namespace setik {

void WallTaskConfig::validate(const RobotModel& model, const std::string& source,
                              const std::string& field) const {
  if (name.empty()) throw Error(source, detail::sub(field, "name"), "must not be empty");
  detail::resolveLink(model, link, source, detail::sub(field, "link"));
  detail::requireFiniteVec(p_link, source, detail::sub(field, "p_link"));
  detail::requireFiniteVec(normal_B, source, detail::sub(field, "normal_B"));
  detail::requireFiniteVec(point_B, source, detail::sub(field, "point_B"));
  if (normal_B.norm() < 1e-9) throw Error(source, detail::sub(field, "normal_B"), "must not be zero");
  detail::requireFinite(physical_distance, source, detail::sub(field, "physical_distance"));
  detail::requireFinite(safety_distance, source, detail::sub(field, "safety_distance"));
  Thresholds::lowerOnly(physical_distance, safety_distance, epsilon).validate(source, field);
  detail::requireGain(gain, source, detail::sub(field, "gain"));
}

WallTask::WallTask(const WallTaskConfig& config, const RobotModel& model)
    : SetBasedTask(config.name, config.gain,
                   Thresholds::lowerOnly(config.physical_distance, config.safety_distance, config.epsilon)),
      link_(detail::resolveLink(model, config.link, "WallTask " + config.name, "link")),
      p_link_(config.p_link),
      n_B_(config.normal_B.normalized()),
      c_B_(config.point_B),
      p_B_(Eigen::Vector3d::Zero()),
      Jp_(Eigen::Matrix3Xd::Zero(3, model.dof())) {}

void WallTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  p_B_ = ctx.kin.X_B_link(link_) * p_link_;
  value[0] = n_B_.dot(p_B_ - c_B_);
}

void WallTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  ctx.kin.positionJacobian(link_, p_B_, Jp_);
  J.row(0).noalias() = n_B_.transpose() * Jp_;
}

}  // namespace setik
