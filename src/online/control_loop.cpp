#include "setik/online/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik::online {

namespace {
// The task the goals drive: the configuration's goal.task, by default ee_position.
std::string goalTaskName(const OnlineConfig& c) { return c.goal ? c.goal->task : std::string("ee_position"); }
}

const char* toString(GoalSource source) {
  switch (source) {
    case GoalSource::Configured: return "configured";
    case GoalSource::Target: return "target";
    case GoalSource::Twist: return "twist";
    case GoalSource::JointJog: return "joint_jog";
  }
  return "?";
}

void ControlLoopOptions::validate() const {
  auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0) throw Error("ControlLoopOptions", field, "must be finite and > 0");
  };
  positive(control_period_s, "control_period_s");
  if (!std::isfinite(joint_state_timeout_s) || joint_state_timeout_s < 0)
    throw Error("ControlLoopOptions", "joint_state_timeout_s", "must be finite and >= 0 (0: two control periods)");
  positive(command_timeout_s, "command_timeout_s");
  positive(max_target_lead_m, "max_target_lead_m");
  positive(max_target_lead_rad, "max_target_lead_rad");
}

ControlLoop::ControlLoop(const OnlineConfig& config, ControlLoopOptions options)
    : config_(config),
      options_(options),
      ctrl_(config.model, controllerConfigFor(config.controller_kind, config.controller)),
      safety_(ctrl_, config.safety.supervisor),
      law_(makeControlLaw({config.controller_kind, config.safety.enabled, config.servo, goalTaskName(config)},
                          config.model, ctrl_, safety_)),
      in_(ctrl_.makeInput()),
      out_(ctrl_.makeOutput()),
      kin_(config.model),
      J_(Jacobian::Zero(6, config.model->dof())) {
  options_.validate();
  if (options_.joint_state_timeout_s == 0.0) options_.joint_state_timeout_s = 2.0 * options_.control_period_s;
  const RobotModel& model = *config.model;
  goal_link_ = model.numLinks() - 1;
  if (const auto g = findGoalTask(config.controller, goalTaskName(config))) {
    goal_task_ = g->task;
    goal_is_pose_ = g->pose;
    goal_link_ = g->link.empty() ? model.numLinks() - 1 : model.linkIndex(g->link);
    goal_p_link_ = g->p_link;
  }
  int k = 0;
  for (const auto& level : config.controller.levels)
    for (const auto& tc : level.tasks) {
      if (std::holds_alternative<PostureTaskConfig>(tc) && posture_task_ < 0) posture_task_ = k;
      ++k;
    }
  // No frame yet: perception is stale from the first cycle on, whatever the caller's epoch.
  for (auto& o : in_.obstacles) o.stamp_s = -std::numeric_limits<double>::infinity();
  q_state_ = Eigen::VectorXd::Zero(model.dof());
  qdot_jog_ = Eigen::VectorXd::Zero(model.dof());
  p_cp_.assign(config.controller.control_points.size(), Eigen::Vector3d::Zero());
  d_cp_.assign(config.controller.control_points.size(), kNaN);
}

bool ControlLoop::setJointState(double stamp_s, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != q_state_.size() || !q.allFinite() || !std::isfinite(stamp_s)) return false;
  q_state_ = q;
  state_stamp_s_ = stamp_s;
  has_state_ = true;
  return true;
}

void ControlLoop::setObstacles(std::span<const ObstacleInput> obstacles) {
  for (std::size_t i = 0; i < obstacles.size() && i < in_.obstacles.size(); ++i) in_.obstacles[i] = obstacles[i];
}

bool ControlLoop::setTarget(const Eigen::Vector3d& p_B, const std::optional<Eigen::Quaterniond>& R_B) {
  if (goal_task_ < 0 || !p_B.allFinite() || (R_B && (!R_B->coeffs().allFinite() || R_B->norm() < 1e-9))) return false;
  source_ = GoalSource::Target;
  target_ = p_B;
  if (R_B && goal_is_pose_) R_target_ = R_B->normalized();
  return true;
}

bool ControlLoop::setTwist(double t_s, const Eigen::Vector3d& v_B, const Eigen::Vector3d& w_B) {
  if (goal_task_ < 0 || !std::isfinite(t_s) || !v_B.allFinite() || !w_B.allFinite()) return false;
  if (source_ != GoalSource::Twist && goals_started_) holdHere();
  source_ = GoalSource::Twist;
  v_cmd_ = v_B;
  w_cmd_ = w_B;
  command_t_s_ = t_s;
  command_expired_ = false;
  return true;
}

bool ControlLoop::setJointJog(double t_s, const Eigen::Ref<const Eigen::VectorXd>& qdot) {
  if (goal_task_ < 0 || !std::isfinite(t_s) || qdot.size() != qdot_jog_.size() || !qdot.allFinite()) return false;
  if (source_ != GoalSource::JointJog && goals_started_) holdHere();
  source_ = GoalSource::JointJog;
  qdot_jog_ = qdot;
  command_t_s_ = t_s;
  command_expired_ = false;
  return true;
}

int ControlLoop::waypointVisit() const {
  return tracker_ ? static_cast<int>(tracker_->visits().size()) - 1 : -1;
}

Eigen::Quaterniond ControlLoop::goalOrientation() const { return Eigen::Quaterniond(kin_.X_B_link(goal_link_).linear()); }

void ControlLoop::holdHere() {
  target_ = p_ee_;
  if (goal_is_pose_) R_target_ = goalOrientation();
}

void ControlLoop::startGoals() {
  goals_started_ = true;
  holdHere();
  if (config_.goal && source_ == GoalSource::Configured) {
    tracker_.emplace(*config_.goal, p_ee_);
    target_ = tracker_->target();
  }
}

void ControlLoop::updateGoal(double t_s, double dt_s) {
  if (goal_task_ < 0) return;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  const bool fresh = std::abs(t_s - command_t_s_) <= options_.command_timeout_s;
  const bool moving = (source_ == GoalSource::Twist || source_ == GoalSource::JointJog) && !command_expired_;
  if (moving && !fresh) {
    holdHere();  // the command timed out: stop where the arm is
    command_expired_ = true;
    if (source_ == GoalSource::JointJog && posture_task_ >= 0) {
      TaskGoal& g = in_.goals[static_cast<std::size_t>(posture_task_)];
      g.desired = q_state_;
      g.velocity.setZero();
    }
  }
  switch (source_) {
    case GoalSource::Configured:
      if (tracker_) target_ = tracker_->update(t_s, p_ee_);
      break;
    case GoalSource::Target: break;
    case GoalSource::Twist:
      if (command_expired_) break;
      v = v_cmd_;
      target_ += v * dt_s;
      if (const Eigen::Vector3d lead = target_ - p_ee_; lead.norm() > options_.max_target_lead_m)
        target_ = p_ee_ + lead * (options_.max_target_lead_m / lead.norm());
      if (goal_is_pose_) {
        w = w_cmd_;
        const double angle = w.norm() * dt_s;
        if (angle > 0) R_target_ = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w.normalized())) * R_target_).normalized();
        const Eigen::Quaterniond R_ee = goalOrientation();
        const double off = R_ee.angularDistance(R_target_);
        if (off > options_.max_target_lead_rad) R_target_ = R_ee.slerp(options_.max_target_lead_rad / off, R_target_);
      }
      break;
    case GoalSource::JointJog: {
      if (command_expired_) break;
      holdHere();
      kin_.pointJacobian(goal_link_, p_ee_, J_);
      v.noalias() = J_.topRows<3>() * qdot_jog_;
      if (goal_is_pose_) w.noalias() = J_.bottomRows<3>() * qdot_jog_;
      if (posture_task_ >= 0) {
        TaskGoal& g = in_.goals[static_cast<std::size_t>(posture_task_)];
        g.desired = q_state_;
        g.velocity = qdot_jog_;
      }
      break;
    }
  }
  TaskGoal& g = in_.goals[static_cast<std::size_t>(goal_task_)];
  g.desired.head<3>() = target_;
  g.velocity.head<3>() = v;
  if (goal_is_pose_) {
    g.desired[3] = R_target_.w();
    g.desired[4] = R_target_.x();
    g.desired[5] = R_target_.y();
    g.desired[6] = R_target_.z();
    g.velocity.tail<3>() = w;
  }
}

Status ControlLoop::step(double t_s) {
  const double dt = has_last_ ? std::clamp(t_s - t_last_s_, 0.0, 0.1) : 0.0;
  t_last_s_ = t_s;
  has_last_ = true;
  state_age_s_ = has_state_ ? t_s - state_stamp_s_ : std::numeric_limits<double>::infinity();
  const double timeout = options_.joint_state_timeout_s;
  if (!has_state_ || !(state_age_s_ <= timeout) || state_age_s_ < -timeout)
    return safety_.refuseCycle(ctrl_, t_s, safety_reason::kStateStale, Status::StateStale, out_);
  if (stop_requested_) return safety_.refuseCycle(ctrl_, t_s, safety_reason::kStopRequested, Status::Stopping, out_);

  kin_.update(q_state_);
  p_ee_ = kin_.X_B_link(goal_link_) * goal_p_link_;
  if (!goals_started_) startGoals();
  updateGoal(t_s, dt);
  in_.time_s = t_s;
  in_.q = q_state_;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Status status = law_->update(in_, out_);
  last_us_ = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  const auto& cps = config_.controller.control_points;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    p_cp_[i] = kin_.X_B_link(cps[i].link_index) * cps[i].p_link;
    const ObstacleInput& o = in_.obstacles[i];
    d_cp_[i] = o.valid ? (o.p_B_obstacle - p_cp_[i]).norm() : kNaN;
  }
  return status;
}

}  // namespace setik::online
