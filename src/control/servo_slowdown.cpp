#include "setik/control/servo_slowdown.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik {

namespace {

// Jᵀ (J Jᵀ + λ² I)⁻¹ v with a fixed-size 3×3 solve (no allocation).
void dampedSolve(const Eigen::Matrix3Xd& J, double lambda, const Eigen::Vector3d& v, Eigen::Ref<Eigen::VectorXd> out) {
  Eigen::Matrix3d A;
  A.noalias() = J * J.transpose();
  A.diagonal().array() += lambda * lambda;
  const Eigen::Vector3d y = A.ldlt().solve(v);
  out.noalias() = J.transpose() * y;
}
}  // namespace

void ServoSlowdownConfig::validate(const std::string& source) const {
  auto positive = [&](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0)) throw Error(source, std::string("servo.") + field, "must be finite and > 0");
  };
  positive("collision_check_rate_hz", collision_check_rate_hz);
  positive("scene_collision_proximity_threshold_m", scene_collision_proximity_threshold_m);
  positive("max_linear_speed_mps", max_linear_speed_mps);
  positive("lower_singularity_threshold", lower_singularity_threshold);
  if (!(std::isfinite(robot_radius_m) && robot_radius_m >= 0))
    throw Error(source, "servo.robot_radius_m", "must be finite and >= 0");
  if (!(std::isfinite(joint_limit_margin_rad) && joint_limit_margin_rad >= 0))
    throw Error(source, "servo.joint_limit_margin_rad", "must be finite and >= 0");
  if (!(std::isfinite(damping_m) && damping_m >= 0)) throw Error(source, "servo.damping_m", "must be finite and >= 0");
  if (!(std::isfinite(hard_stop_singularity_threshold) && hard_stop_singularity_threshold > lower_singularity_threshold))
    throw Error(source, "servo.hard_stop_singularity_threshold", "must be finite and > lower_singularity_threshold");
}

double servoCollisionScale(double d_m, double threshold_m) {
  if (d_m >= threshold_m) return 1.0;
  if (d_m <= 0.0) return 0.0;
  const double k = -std::log(0.001) / threshold_m;
  return std::exp(k * (d_m - threshold_m));
}

double servoSingularityScale(double kappa, double lower, double hard) {
  if (kappa <= lower) return 1.0;
  if (kappa >= hard) return 0.0;
  return 1.0 - (kappa - lower) / (hard - lower);
}

const char* toString(ServoStatus s) {
  switch (s) {
    case ServoStatus::NoWarning: return "no_warning";
    case ServoStatus::DecelerateForSingularity: return "decelerate_for_singularity";
    case ServoStatus::HaltForSingularity: return "halt_for_singularity";
    case ServoStatus::DecelerateForCollision: return "decelerate_for_collision";
    case ServoStatus::HaltForCollision: return "halt_for_collision";
    case ServoStatus::JointBound: return "joint_bound";
  }
  return "?";
}

ServoSlowdownController::ServoSlowdownController(RobotModelPtr model, const ControllerConfig& controller,
                                                 const std::string& position_task, ServoSlowdownConfig config)
    : model_(std::move(model)), config_(config), kin_(model_), kin_ahead_(model_) {
  config_.validate(controller.source);
  controller.validate(*model_);
  const auto found = findGoalTask(controller, position_task);
  if (!found || found->pose) throw Error(controller.source, "goal.task", "no position task named '" + position_task + "'");
  ee_link_ = found->link.empty() ? model_->numLinks() - 1 : model_->linkIndex(found->link);
  ee_p_link_ = found->p_link;
  gain_per_s_ = found->gain_per_s;
  points_ = controller.control_points;
  qdot_max_ = controller.resolvedVelocityLimits(*model_);
  lower_ = model_->lowerLimits();
  upper_ = model_->upperLimits();
  const int n = model_->dof();
  q_ahead_ = Eigen::VectorXd::Zero(n);
  J_ = Eigen::Matrix3Xd::Zero(3, n);
  J_ahead_ = Eigen::Matrix3Xd::Zero(3, n);
}

void ServoSlowdownController::reset() {
  checked_ = false;
  collision_scale_ = 1.0;
  collision_status_ = ServoStatus::NoWarning;
}

double ServoSlowdownController::conditionAndDirection(const Eigen::Matrix3Xd& J, Eigen::Vector3d* u_min) const {
  // The singular values of J are the square roots of the eigenvalues of J Jᵀ (3×3, fixed
  // size: no allocation), its left singular vectors their eigenvectors (ascending order).
  Eigen::Matrix3d A;
  A.noalias() = J * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  const double lo = std::max(es.eigenvalues()[0], 0.0), hi = es.eigenvalues()[2];
  if (u_min) *u_min = es.eigenvectors().col(0);
  return lo > 0.0 ? std::sqrt(hi / lo) : kInf;
}

Status ServoSlowdownController::update(double t_s, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       std::span<const ObstacleInput> obstacles, const Eigen::Vector3d& p_B_goal,
                                       Eigen::Ref<Eigen::VectorXd> qdot) {
  const int n = model_->dof();
  if (qdot.size() == n) qdot.setZero();
  if (q.size() != n || qdot.size() != n || !q.allFinite() || !p_B_goal.allFinite() || !std::isfinite(t_s) ||
      obstacles.size() != points_.size())
    return Status::InvalidInput;
  status_ = ServoStatus::NoWarning;
  kin_.update(q);
  const Eigen::Vector3d p_E = kin_.X_B_link(ee_link_) * ee_p_link_;
  kin_.positionJacobian(ee_link_, p_E, J_);

  // 1. the operator's Cartesian command, 2. damped least squares.
  Eigen::Vector3d xdot = gain_per_s_ * (p_B_goal - p_E);
  if (xdot.norm() > config_.max_linear_speed_mps) xdot *= config_.max_linear_speed_mps / xdot.norm();
  dampedSolve(J_, config_.damping_m, xdot, qdot);

  // 3. singularity: slow down or halt when moving toward it.
  singularity_scale_ = 1.0;
  if (config_.singularity_check) {
    Eigen::Vector3d toward;
    kappa_ = conditionAndDirection(J_, &toward);
    dampedSolve(J_, config_.damping_m, toward / 100.0, q_ahead_);
    q_ahead_ += q;
    kin_ahead_.update(q_ahead_);
    kin_ahead_.positionJacobian(ee_link_, kin_ahead_.X_B_link(ee_link_) * ee_p_link_, J_ahead_);
    if (kappa_ >= conditionAndDirection(J_ahead_, nullptr)) toward = -toward;  // it pointed away
    if (toward.dot(xdot) > 0.0) {
      singularity_scale_ = servoSingularityScale(kappa_, config_.lower_singularity_threshold,
                                                 config_.hard_stop_singularity_threshold);
      if (singularity_scale_ <= 0.0) status_ = ServoStatus::HaltForSingularity;
      else if (singularity_scale_ < 1.0) status_ = ServoStatus::DecelerateForSingularity;
    }
  } else {
    kappa_ = conditionAndDirection(J_, nullptr);
  }

  // 4. collision check at its own rate, the scale held in between.
  if (config_.collision_check && (!checked_ || t_s >= next_check_s_)) {
    checked_ = true;
    next_check_s_ = t_s + 1.0 / config_.collision_check_rate_hz;
    d_surface_m_ = kInf;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (!obstacles[i].valid) continue;
      const Eigen::Vector3d p = kin_.X_B_link(points_[i].link_index) * points_[i].p_link;
      d_surface_m_ = std::min(d_surface_m_, (obstacles[i].p_B_obstacle - p).norm() - config_.robot_radius_m);
    }
    collision_scale_ = servoCollisionScale(d_surface_m_, config_.scene_collision_proximity_threshold_m);
    collision_status_ = collision_scale_ <= 0.0  ? ServoStatus::HaltForCollision
                        : collision_scale_ < 1.0 ? ServoStatus::DecelerateForCollision
                                                 : ServoStatus::NoWarning;
  }
  if (collision_status_ != ServoStatus::NoWarning) status_ = collision_status_;
  qdot *= singularity_scale_ * collision_scale_;

  // 5. velocity limits: uniform scaling.
  velocity_scale_ = 1.0;
  for (int j = 0; j < n; ++j)
    if (std::abs(qdot[j]) > qdot_max_[j]) velocity_scale_ = std::min(velocity_scale_, qdot_max_[j] / std::abs(qdot[j]));
  qdot *= velocity_scale_;

  // 6. joint limits: halt everything when a joint inside its margin is driven further in.
  for (int j = 0; j < n; ++j) {
    const double m = config_.joint_limit_margin_rad;
    if ((qdot[j] < 0.0 && q[j] < lower_[j] + m) || (qdot[j] > 0.0 && q[j] > upper_[j] - m)) {
      qdot.setZero();
      status_ = ServoStatus::JointBound;
      break;
    }
  }
  if (!qdot.allFinite()) {
    qdot.setZero();
    return Status::NonFiniteResult;
  }
  return Status::Ok;
}

}  // namespace setik
