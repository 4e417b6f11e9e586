#include "setik/tasks/pose_task.hpp"

#include "setik/tasks/orientation_task.hpp"
#include "task_util.hpp"

namespace setik {

PoseTask::PoseTask(const PoseTaskConfig& config, const RobotModel& model)
    : Task(config.name, 6, config.gain_per_s),
      point_(model, config.link, config.p_link, "PoseTask " + config.name),
      p_B_desired_(config.p_B_desired),
      q_desired_(config.R_B_desired.normalized()),
      orientation_gain_(config.orientation_gain_per_s),
      J6_(Jacobian::Zero(6, model.dof())) {}

void PoseTask::defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const {
  desired << p_B_desired_, q_desired_.w(), q_desired_.x(), q_desired_.y(), q_desired_.z();
}

void PoseTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  value.head<3>() = point_.update(ctx.kin);
  const Eigen::AngleAxisd aa(ctx.kin.X_B_link(point_.link()).linear());
  value.tail<3>() = aa.angle() * aa.axis();
}

void PoseTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  ctx.kin.pointJacobian(point_.link(), point_.update(ctx.kin), J6_);
  J = J6_;
}

void PoseTask::computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                            Eigen::Ref<Eigen::VectorXd> error) const {
  const auto& d = ctx.goal.desired;
  error.head<3>() = d.head<3>() - value.head<3>();
  const Eigen::Quaterniond qd(d[3], d[4], d[5], d[6]);
  error.tail<3>() = orientationError(qd, Eigen::Quaterniond(ctx.kin.X_B_link(point_.link()).linear()));
}

}  // namespace setik
