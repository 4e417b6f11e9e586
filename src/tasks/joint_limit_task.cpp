#include "setik/tasks/joint_limit_task.hpp"

#include "task_util.hpp"

namespace setik {

int JointLimitTaskConfig::resolveJoint(const RobotModel& model) const {
  if (!joint.empty()) {
    auto j = model.findJoint(joint);
    if (!j) {
      std::string names;
      for (const auto& ji : model.joints()) names += (names.empty() ? "" : ", ") + ji.name;
      throw Error("joint limit task", "joint", "unknown movable joint '" + joint + "' (joints: " + names + ")");
    }
    return *j;
  }
  if (joint_index < 0 || joint_index >= model.dof())
    throw Error("joint limit task", "joint_index",
                "must be in [0, " + std::to_string(model.dof()) + "), got " + std::to_string(joint_index));
  return joint_index;
}

namespace {
Thresholds limitThresholds(const JointLimitTaskConfig& c, const RobotModel& model, int j) {
  const double lo = std::isnan(c.lower) ? model.lowerLimits()[j] : c.lower;
  const double hi = std::isnan(c.upper) ? model.upperLimits()[j] : c.upper;
  return Thresholds::twoSided(lo, lo + c.safety_margin, hi - c.safety_margin, hi, c.epsilon);
}
}  // namespace

void JointLimitTaskConfig::validate(const RobotModel& model, const std::string& source,
                                    const std::string& field) const {
  int j = 0;
  try {
    j = resolveJoint(model);
  } catch (const Error& e) {
    throw Error(source, detail::sub(field, joint.empty() ? "joint_index" : "joint"), e.what());
  }
  const double lo = std::isnan(lower) ? model.lowerLimits()[j] : lower;
  const double hi = std::isnan(upper) ? model.upperLimits()[j] : upper;
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw Error(source, detail::sub(field, "joint"),
                "joint '" + model.joint(j).name + "' has no finite position limits (continuous?)");
  if (!(lo < hi)) throw Error(source, detail::sub(field, "lower"), "must be < upper");
  if (!std::isfinite(safety_margin) || safety_margin <= 0.0)
    throw Error(source, detail::sub(field, "safety_margin"), "must be finite and > 0, got " + detail::num(safety_margin));
  limitThresholds(*this, model, j).validate(source, field);
  detail::requireGain(gain, source, detail::sub(field, "gain"));
}

JointLimitTask::JointLimitTask(const JointLimitTaskConfig& config, const RobotModel& model)
    : SetBasedTask(config.name.empty() ? "limit_" + model.joint(config.resolveJoint(model)).name : config.name,
                   config.gain, limitThresholds(config, model, config.resolveJoint(model))),
      joint_(config.resolveJoint(model)) {}

void JointLimitTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  value[0] = ctx.kin.q()[joint_];
}

void JointLimitTask::computeJacobian(const TaskContext&, Eigen::Ref<Eigen::MatrixXd> J) {
  J.setZero();
  J(0, joint_) = 1.0;
}

}  // namespace setik
