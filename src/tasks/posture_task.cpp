#include "setik/tasks/posture_task.hpp"

#include "task_util.hpp"

namespace setik {

void PostureTaskConfig::validate(const TaskSetup& setup, const std::string& source,
                                 const std::string& field) const {
  const int dof = setup.robot().dof();
  if (q_desired.size() != 0 && q_desired.size() != dof)
    throw Error(source, detail::sub(field, "q_desired"),
                "has " + std::to_string(q_desired.size()) + " values, the chain has " + std::to_string(dof) +
                    " joints");
}

void PostureTaskConfig::readOwnYaml(detail::YamlReader& r, const TaskSetup& setup) {
  if (!r.has("q")) return;
  const auto q = r.numbers("q", setup.robot().dof());
  q_desired = Eigen::Map<const Eigen::VectorXd>(q.data(), setup.robot().dof());
}

PostureTask::PostureTask(const PostureTaskConfig& config, const RobotModel& model)
    : Task(config.name, model.dof(), config.gain_per_s), q_desired_(config.q_desired) {
  if (q_desired_.size() == 0) {
    q_desired_ = Eigen::VectorXd::Zero(model.dof());
    for (int j = 0; j < model.dof(); ++j) {
      const double lo = model.lowerLimits()[j], hi = model.upperLimits()[j];
      if (std::isfinite(lo) && std::isfinite(hi)) q_desired_[j] = 0.5 * (lo + hi);
    }
  }
}

void PostureTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  value = ctx.kin.q();
}

void PostureTask::computeJacobian(const TaskContext&, Eigen::Ref<Eigen::MatrixXd> J) {
  J.setIdentity();
}

}  // namespace setik
