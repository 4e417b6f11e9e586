#include "setik/tasks/position_task.hpp"

#include "task_util.hpp"

namespace setik {

void PositionTaskConfig::validate(const RobotModel& model, const std::string& source,
                                  const std::string& field) const {
  if (name.empty()) throw Error(source, detail::sub(field, "name"), "must not be empty");
  detail::resolveLink(model, link, source, detail::sub(field, "link"));
  detail::requireFiniteVec(p_link, source, detail::sub(field, "p_link"));
  detail::requireFiniteVec(p_B_desired, source, detail::sub(field, "p_B_desired"));
  detail::requireGain(gain, source, detail::sub(field, "gain"));
}

PositionTask::PositionTask(const PositionTaskConfig& config, const RobotModel& model)
    : Task(config.name, 3, config.gain),
      link_(detail::resolveLink(model, config.link, "PositionTask " + config.name, "link")),
      p_link_(config.p_link),
      p_B_desired_(config.p_B_desired),
      p_B_(Eigen::Vector3d::Zero()),
      Jp_(Eigen::Matrix3Xd::Zero(3, model.dof())) {}

void PositionTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  p_B_ = ctx.kin.X_B_link(link_) * p_link_;
  value = p_B_;
}

void PositionTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  ctx.kin.positionJacobian(link_, p_B_, Jp_);
  J = Jp_;
}

}  // namespace setik
