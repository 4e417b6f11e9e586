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
  const double lo = std::isnan(c.lower_rad) ? model.lowerLimits()[j] : c.lower_rad;
  const double hi = std::isnan(c.upper_rad) ? model.upperLimits()[j] : c.upper_rad;
  return Thresholds::twoSided(lo, lo + c.safety_margin_rad, hi - c.safety_margin_rad, hi, c.epsilon_rad);
}
}  // namespace

std::string JointLimitTaskConfig::taskName(const TaskSetup& setup) const {
  return name.empty() ? "limit_" + setup.robot().joint(resolveJoint(setup.robot())).name : name;
}

void JointLimitTaskConfig::validate(const TaskSetup& setup, const std::string& source,
                                    const std::string& field) const {
  const RobotModel& model = setup.robot();
  int j = 0;
  try {
    j = resolveJoint(model);
  } catch (const Error& e) {
    throw Error(source, detail::sub(field, joint.empty() ? "joint_index" : "joint"), e.what());
  }
  const double lo = std::isnan(lower_rad) ? model.lowerLimits()[j] : lower_rad;
  const double hi = std::isnan(upper_rad) ? model.upperLimits()[j] : upper_rad;
  if (!std::isfinite(lo) || !std::isfinite(hi))
    throw Error(source, detail::sub(field, "joint"),
                "joint '" + model.joint(j).name + "' has no finite position limits (continuous?)");
  if (!(lo < hi)) throw Error(source, detail::sub(field, "lower_rad"), "must be < upper_rad");
  if (!std::isfinite(safety_margin_rad) || safety_margin_rad <= 0.0)
    throw Error(source, detail::sub(field, "safety_margin_rad"),
                "must be finite and > 0, got " + detail::num(safety_margin_rad));
  limitThresholds(*this, model, j).validate(source, field);
}

void JointLimitTaskConfig::expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view,
                                      std::vector<JointLimitTaskConfig>& out) const {
  if (r.has("joints") == r.has("joint")) r.fail("joints", "give joints: [names] or joint: name");
  const auto joints = r.has("joints") ? r.strings("joints") : std::vector<std::string>{r.string("joint")};
  if (joints.empty()) r.fail("joints", "needs at least one joint name");
  if (r.has("name") && joints.size() != 1) r.fail("name", "a name needs a single joint (joint: name)");
  const RobotModel& model = setup.robot();
  for (const auto& j : joints) {
    if (!model.findJoint(j)) r.fail(r.has("joints") ? "joints" : "joint", "no joint '" + j + "' on the chain");
    JointLimitTaskConfig cj = *this;
    cj.joint = j;
    if (cj.name.empty()) cj.name = "limit_" + j;
    out.push_back(cj);
  }
}

JointLimitTask::JointLimitTask(const JointLimitTaskConfig& config, const RobotModel& model)
    : SetBasedTask(config.name.empty() ? "limit_" + model.joint(config.resolveJoint(model)).name : config.name,
                   config.gain_per_s, limitThresholds(config, model, config.resolveJoint(model))),
      joint_(config.resolveJoint(model)) {}

void JointLimitTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  value[0] = ctx.kin.q()[joint_];
}

void JointLimitTask::computeJacobian(const TaskContext&, Eigen::Ref<Eigen::MatrixXd> J) {
  J.setZero();
  J(0, joint_) = 1.0;
}

}  // namespace setik
