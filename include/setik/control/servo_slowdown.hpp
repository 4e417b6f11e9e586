#pragma once
// ServoSlowdownController — the peer users know, MoveIt Servo, reduced to what it does for a
// position goal, for side-by-side comparison with the set-based Controller:
//
//  1. the operator's command: a Cartesian velocity ẋ_d = K (p_goal − p_E), its norm capped
//     at max_linear_speed_mps (MoveIt Servo takes a twist in m/s; here the goal tracker plays
//     the operator);
//  2. damped least squares on the end-effector position task: q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ẋ_d;
//  3. the singularity check (moveit_servo servo_calcs.cpp, velocityScalingFactorForSingularity):
//     κ = σ_max/σ_min of J; the direction toward the singularity is the left singular vector
//     of σ_min, its sign chosen by looking ahead (q + J⁺ u/100: does κ grow?); when ẋ_d points
//     toward it, the command is scaled by 1 − (κ − κ_lower)/(κ_hard − κ_lower) between the
//     thresholds and halted beyond κ_hard;
//  4. the collision check (moveit_servo collision_check.cpp), at collision_check_rate_hz with
//     the scale held between checks: d = the smallest perceived obstacle distance over the
//     control points minus robot_radius_m (MoveIt measures between collision geometries; the
//     control points are points, so their distance is reduced by the arm's radius about them):
//       scale = 1                       d ≥ threshold
//             = exp(k (d − threshold))  0 < d < threshold,  k = −ln(0.001) / threshold
//             = 0 (halt)                d ≤ 0 (in collision)
//     so the scale is 1 at the threshold and 0.001 at contact. It looks at the distance only,
//     not at the direction of motion: it slows down moving away from an obstacle too;
//  5. the velocity limits: the whole command scaled uniformly so that no joint exceeds its
//     limit (enforceVelocityLimits);
//  6. the joint-limit halt (enforcePositionLimits with halt_all_joints_in_cartesian_mode):
//     a joint within joint_limit_margin_rad of a position limit whose command drives it
//     further toward that limit halts all joints.
// MoveIt Servo's published defaults (moveit_servo config and servo_parameters): collision check
// at 10 Hz, scene_collision_proximity_threshold 0.02 m, self_collision_proximity_threshold
// 0.01 m (the perceived distances here are to the scene only: no self-collision term),
// joint_limit_margin 0.1 rad, lower_singularity_threshold 17, hard_stop_singularity_threshold
// 30. Its smoothing filter and command timeout are left out (the command is computed every
// cycle).
//
// collision_check / singularity_check switch those steps off (the command without them).
// update() makes no heap allocation.
#include <Eigen/Core>
#include <span>
#include <string>

#include "setik/control/config.hpp"
#include "setik/control/status.hpp"
#include "setik/kinematics.hpp"
#include "setik/tasks/task.hpp"
#include "setik/fields.hpp"

namespace setik {

struct ServoSlowdownConfig {
  #include "setik/control/fields/ServoSlowdownConfig.inc"  // members and fields() from schema/control/servo_slowdown.yaml

  // Throws setik::Error(source, "servo.<field>", reason).
  void validate(const std::string& source) const;
};

// The collision-check law above for surface distance d [m] (0 at and below contact).
double servoCollisionScale(double d_m, double threshold_m);
// The singularity law above for condition number κ moving toward the singularity.
double servoSingularityScale(double kappa, double lower, double hard);

// MoveIt Servo's status codes, the ones this reduction can produce.
enum class ServoStatus { NoWarning, DecelerateForSingularity, HaltForSingularity, DecelerateForCollision,
                         HaltForCollision, JointBound };
const char* toString(ServoStatus status);

class ServoSlowdownController {
 public:
  // The end effector is the point of `controller`'s position task named `position_task` (its
  // gain K), the control points and velocity limits are `controller`'s; throws setik::Error.
  ServoSlowdownController(RobotModelPtr model, const ControllerConfig& controller, const std::string& position_task,
                          ServoSlowdownConfig config);

  // One cycle: q [rad], one ObstacleInput per control point (base frame), the goal [m, B].
  // Writes qdot (size dof()); InvalidInput (qdot = 0) on wrong sizes or non-finite input.
  Status update(double t_s, const Eigen::Ref<const Eigen::VectorXd>& q, std::span<const ObstacleInput> obstacles,
                const Eigen::Vector3d& p_B_goal, Eigen::Ref<Eigen::VectorXd> qdot);
  void reset();  // the next update runs a collision check

  const ServoSlowdownConfig& config() const { return config_; }
  int dof() const { return model_->dof(); }
  // Of the last update:
  ServoStatus status() const { return status_; }
  double collisionScale() const { return collision_scale_; }      // held between checks
  double singularityScale() const { return singularity_scale_; }
  double velocityLimitScale() const { return velocity_scale_; }   // ≤ 1 (velocity limits)
  double conditionNumber() const { return kappa_; }
  double surfaceDistance() const { return d_surface_m_; }         // at the last check (inf: none)

 private:
  double conditionAndDirection(const Eigen::Matrix3Xd& J, Eigen::Vector3d* u_min) const;

  RobotModelPtr model_;
  ServoSlowdownConfig config_;
  Kinematics kin_, kin_ahead_;
  int ee_link_ = 0;
  Eigen::Vector3d ee_p_link_ = Eigen::Vector3d::Zero();
  double gain_per_s_ = 1.0;
  std::vector<ControlPoint> points_;
  Eigen::VectorXd qdot_max_, lower_, upper_, q_ahead_;
  Eigen::Matrix3Xd J_, J_ahead_;
  double next_check_s_ = -1.0;
  bool checked_ = false;
  ServoStatus status_ = ServoStatus::NoWarning, collision_status_ = ServoStatus::NoWarning;
  double collision_scale_ = 1.0, singularity_scale_ = 1.0, velocity_scale_ = 1.0, kappa_ = 1.0;
  double d_surface_m_ = 0.0;
};

}  // namespace setik
