#include "setik/sim/arm_simulator.hpp"

#include <cmath>

#include "setik/error.hpp"

namespace setik::sim {

void ArmSimulatorConfig::validate(const std::string& source) const {
  if (!(velocity_lag_s >= 0.0) || !std::isfinite(velocity_lag_s))
    throw Error(source, "arm.velocity_lag_s", "must be a finite number >= 0");
  if (!(velocity_limit_scale > 0.0 && velocity_limit_scale <= 1.0))
    throw Error(source, "arm.velocity_limit_scale", "must be in (0, 1]");
}

ArmSimulator::ArmSimulator(RobotModelPtr model, ArmSimulatorConfig config, const Eigen::VectorXd& q0)
    : model_(std::move(model)), config_(config), q_(q0) {
  config_.validate("ArmSimulator");
  const int n = model_->dof();
  if (q0.size() != n)
    throw Error("ArmSimulator", "q0", "has " + std::to_string(q0.size()) + " values, the robot has " +
                                          std::to_string(n) + " joints");
  if (!q0.allFinite()) throw Error("ArmSimulator", "q0", "must be finite");
  qdot_ = Eigen::VectorXd::Zero(n);
  target_ = Eigen::VectorXd::Zero(n);
  qdot_max_ = model_->velocityLimits() * config_.velocity_limit_scale;
}

void ArmSimulator::step(const Eigen::Ref<const Eigen::VectorXd>& cmd, double dt_s) {
  const Eigen::Index n = q_.size();
  bool finite = cmd.size() == n && cmd.allFinite();
  if (!finite) ++non_finite_;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double c = finite ? cmd[j] : 0.0;
    const double m = qdot_max_[j];
    target_[j] = std::isfinite(m) ? std::clamp(c, -m, m) : c;
  }
  if (config_.velocity_lag_s > 0.0) {
    const double alpha = 1.0 - std::exp(-dt_s / config_.velocity_lag_s);
    qdot_ += alpha * (target_ - qdot_);
  } else {
    qdot_ = target_;
  }
  q_ += qdot_ * dt_s;
}

}  // namespace setik::sim
