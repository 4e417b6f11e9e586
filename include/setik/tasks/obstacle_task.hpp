#pragma once
// Obstacle avoidance task at a control point P, set-based, one-sided lower:
//   σ = ‖O − P‖ [m], J = −(O − P)ᵀ/‖O − P‖ · J_pos(P)   (DESIGN.md §2).
// O is the latest closest obstacle point (ControlInput::obstacles[control point], base frame);
// when it is not valid the task is unavailable, i.e. out of its zone. At ‖O − P‖ = 0 the
// direction is undefined and J is set to zero (the task stays in its zone, finite).
#include <Eigen/Core>
#include <string>

#include "setik/control_point.hpp"
#include "setik/tasks/task.hpp"

namespace setik {

struct ObstacleTaskConfig {
  std::string name;                 // empty = "obstacle_" + control point name
  std::string control_point;        // name in ControllerConfig::control_points; empty = index
  int control_point_index = -1;
  double physical_distance = 0.0;   // σ_m [m]
  double safety_distance = 0.35;    // σ_s,l [m] (the paper's minimum distance)
  double epsilon = 0.05;            // [m]
  double gain = 1.0;                // K [1/s]
  void validate(const RobotModel& model, std::span<const ControlPoint> points,
                const std::string& source, const std::string& field) const;
  int resolveControlPoint(std::span<const ControlPoint> points) const;  // throws when unknown
};

class ObstacleTask : public SetBasedTask {
 public:
  ObstacleTask(const ObstacleTaskConfig& config, const RobotModel& model,
               std::span<const ControlPoint> points);
  int controlPoint() const { return cp_index_; }
  bool available(const TaskContext& ctx) const override;
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  int cp_index_;
  ControlPoint cp_;
  Eigen::Vector3d p_B_, d_B_;  // P and O − P of the last computeValue
  Eigen::Matrix3Xd Jp_;
};

}  // namespace setik
