#pragma once
// Obstacle avoidance task at a control point P, set-based, one-sided lower:
//   σ = ‖O − P‖ − r [m], J = −(O − P)ᵀ/‖O − P‖ · J_pos(P)   (docs/design.md §2),
// r = the point's radius_m: σ is the surface clearance of the ball the point stands for (r = 0
// for the paper's bare points; the rate estimate below works on ‖O − P‖, where r cancels).
// O is the latest obstacle point of its input slot (base frame); when it is not valid the task
// is unavailable, i.e. out of its zone. At ‖O − P‖ = 0 the direction is undefined and J is set
// to zero (the task stays in its zone, finite).
//
// Several obstacle points per control point: a task of rank r reads the slot
// ControlInput::obstacles[control point + r × number of control points] (Controller::
// obstacleSlot). Rank 0, the first block of slots, is the nearest obstacle point, the one
// perception fills; the higher ranks are further points the caller gives through the API (e.g.
// two known spheres beside the tool), each avoided by its own task. A slot nobody fills stays
// invalid: its task is out of its zone. YAML `points: k` gives ranks 0 … k−1.
//
// Moving obstacles (docs/design.md §2, "Moving obstacles"): σ also changes with the obstacle,
// σ̇ = J q̇ + ∂σ/∂t. ∂σ/∂t is estimated from the distance signal itself: when a new frame
// arrives (a new capture stamp), the new distance minus the distance to the previous frame's
// obstacle point, both at the current q (so the arm's own motion cancels), over the stamps'
// difference; clamped to what people can do (ISO 13855: 1.6 m/s walking, 2.0 m/s for a hand
// within 0.5 m) and low-pass filtered. Only approach (∂σ/∂t < 0) is trusted: valueRate() is
// min(0, estimate). With predict_approach the value is extrapolated from the frame's capture
// time to now at that rate (the distance perceived in a frame taken L seconds ago is up to
// v·L too large).
#include <span>

#include "setik/control_point.hpp"
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class ObstacleTask;

struct ObstacleTaskConfig : TaskConfigBase<ObstacleTaskConfig, ObstacleTask, 1> {
  static constexpr std::string_view kType = "obstacle";
  static constexpr std::string_view kSummary =
      "Obstacle avoidance at a control point P, set-based, lower bound (1 row): σ = ‖O − P‖ − radius_m [m], O the "
      "obstacle point of the point's input slot. One task per control point and rank.";
  static constexpr std::array<std::string_view, 1> kYamlAliases{"obstacles"};

  #include "setik/tasks/fields/ObstacleTaskConfig.inc"  // members and fields() from schema/tasks/obstacle_task.yaml

  std::string taskName(const TaskSetup&) const;
  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  std::unique_ptr<Task> build(const TaskSetup& setup) const;
  // One YAML entry: per control point of `control_points: [names]` (default: all) one task of
  // each rank 0 … k−1 of `points: k` (default 1), or of `rank: r` alone.
  void expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view type,
                  std::vector<ObstacleTaskConfig>& out) const;
  int resolveControlPoint(std::span<const ControlPoint> points) const;  // throws when unknown
  static constexpr int kMaxRank = 63;  // bound of `rank` (the input holds ranks × points slots)
};

// The name of a task without an explicit one: "obstacle_" + control point, "_<rank>" for rank > 0.
std::string defaultObstacleTaskName(const std::string& control_point, int rank);
// Index in ControlInput::obstacles of a control point's obstacle point of rank `rank`.
inline int obstacleSlot(int control_point, int rank, int num_control_points) {
  return control_point + rank * num_control_points;
}

class ObstacleTask : public SetBasedTask {
 public:
  ObstacleTask(const ObstacleTaskConfig& config, const RobotModel& model,
               std::span<const ControlPoint> points);
  int controlPoint() const { return cp_index_; }
  int rank() const { return rank_; }
  int slot() const { return slot_; }  // index in ControlInput::obstacles
  bool available(const TaskContext& ctx) const override;
  double valueRate() const override { return approach_rate_; }
  void reset() override;
  double rateEstimate() const { return rate_; }  // filtered ∂σ/∂t, both signs [m/s]
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  int cp_index_;
  int rank_, slot_;
  double radius_m_;                              // of the control point's ball
  LinkPoint point_;                              // the control point
  ObstacleTaskConfig rate_cfg_;                  // estimator settings
  bool has_prev_ = false;                        // a previous frame's obstacle point is held
  Eigen::Vector3d prev_O_ = Eigen::Vector3d::Zero();
  double prev_stamp_s_ = 0.0;
  double rate_ = 0.0, approach_rate_ = 0.0;      // [m/s]
  Eigen::Vector3d d_B_;  // O − P of the last computeValue
};

}  // namespace setik
