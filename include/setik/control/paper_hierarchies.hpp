#pragma once
// The paper's two case-study hierarchies (docs/design.md, Reference data) as ControllerConfigs.
//   Case study 1: (1) limits of joints 2, 4, 6; (2) obstacle avoidance at the three control
//                 points (paperControlPoints, or PaperHierarchyOptions::control_points);
//                 (3) end-effector position.
//   Case study 2: (1) limits of joints 2, 4, 6; (2) six walls keeping the end effector in
//                 x, y ∈ [−0.5, 0.5], z ∈ [0.2, 0.9] m; (3) obstacle avoidance at the three
//                 control points; (4) end-effector position.
// Task names: "limit_<joint name>", "wall_x_min", "wall_x_max", "wall_y_min", "wall_y_max",
// "wall_z_min", "wall_z_max", "obstacle_<control point name>", "ee_position".
#include <Eigen/Core>
#include <tuple>
#include <vector>

#include "setik/control/config.hpp"
#include "setik/fields.hpp"

namespace setik {

struct PaperHierarchyOptions {
  // Set in code only (no YAML): the field list gives the Python attributes.
  #include "setik/control/fields/PaperHierarchyOptions.inc"  // members and fields() from schema/control/paper_hierarchies.yaml
};

ControllerConfig paperCaseStudy1(const RobotModel& model, const PaperHierarchyOptions& options = {});
ControllerConfig paperCaseStudy2(const RobotModel& model, const PaperHierarchyOptions& options = {});

// The paper's controller settings on any hierarchy: the whole command scaled uniformly for the
// velocity limits (LimitMode::UniformScaling), no dwell and no removal hysteresis
// (min_inserted_s 0, removal_margin_fraction 0), no acceleration limit (acceleration_time_s 0,
// no per-joint limits), no goal shaping of the position tasks (goal_max_speed_mps 0) and
// fixed obstacle sets (ObstacleTaskConfig::estimate_rate false). Tasks and thresholds stay.
ControllerConfig withPaperSettings(ControllerConfig config);

}  // namespace setik
