#pragma once
// ArmSimulator — a velocity-controlled arm: integrates the commanded joint velocity at the
// control rate, clamped to the joint velocity limits, optionally through a first-order lag
// (a real arm does not follow a new command instantly). Position limits are NOT enforced, so
// a controller that drives a joint past its limit shows it in the log (a safety violation).
#include <Eigen/Core>

#include "setik/robot_model.hpp"

namespace setik::sim {

struct ArmSimulatorConfig {
  double velocity_lag_s = 0.0;  // first-order time constant of the actuators [s]; 0 = none
  double velocity_limit_scale = 1.0;  // fraction of the URDF velocity limits enforced (0, 1]

  // Throws setik::Error naming `source` when a field is invalid.
  void validate(const std::string& source) const;
};

class ArmSimulator {
 public:
  ArmSimulator(RobotModelPtr model, ArmSimulatorConfig config, const Eigen::VectorXd& q0);

  // Advance by dt [s] with the commanded velocity [rad/s]. Non-finite commands are treated as
  // zero (and counted). No allocation.
  void step(const Eigen::Ref<const Eigen::VectorXd>& qdot_command, double dt_s);

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qdot() const { return qdot_; }  // actual velocity [rad/s]
  long nonFiniteCommands() const { return non_finite_; }
  const RobotModel& model() const { return *model_; }

 private:
  RobotModelPtr model_;
  ArmSimulatorConfig config_;
  Eigen::VectorXd q_, qdot_, qdot_max_, target_;
  long non_finite_ = 0;
};

}  // namespace setik::sim
