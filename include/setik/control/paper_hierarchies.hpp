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
  double joint_safety_margin_rad = 0.1;
  double joint_epsilon_rad = 0.05;
  double obstacle_safety_m = 0.35;  // the paper's minimum distance
  double obstacle_epsilon_m = 0.05;
  double wall_safety_m = 0.05;
  double wall_epsilon_m = 0.05;
  double set_gain_per_s = 1.0;
  double position_gain_per_s = 1.0;
  Eigen::Vector3d p_B_target{-0.5, 0.4, 0.7};  // the paper's p1
  SolverConfig solver;
  std::vector<ControlPoint> control_points;

  // Set in code only (no YAML): the field list gives the Python attributes.
  static constexpr auto fields() {
    using C = PaperHierarchyOptions;
    return std::tuple{
        Field{"joint_safety_margin_rad", &C::joint_safety_margin_rad,
              "σ_s − σ_m of the joint-limit tasks [rad], > 0"},
        Field{"joint_epsilon_rad", &C::joint_epsilon_rad, "activation band of the joint-limit tasks [rad], > 0"},
        Field{"obstacle_safety_m", &C::obstacle_safety_m,
              "σ_s of the obstacle tasks, the paper's minimum distance [m]"},
        Field{"obstacle_epsilon_m", &C::obstacle_epsilon_m, "activation band of the obstacle tasks [m], > 0"},
        Field{"wall_safety_m", &C::wall_safety_m, "σ_s of the walls (case study 2): how far inside the box [m]"},
        Field{"wall_epsilon_m", &C::wall_epsilon_m, "activation band of the walls [m], > 0"},
        Field{"set_gain_per_s", &C::set_gain_per_s, "K of the set-based tasks [1/s], > 0"},
        Field{"position_gain_per_s", &C::position_gain_per_s, "K of the end-effector position [1/s], > 0"},
        Field{"p_B_target", &C::p_B_target, "default goal of \"ee_position\" [m, base frame] (the paper's p1)"},
        Field{"solver", &C::solver, "the solver options of the hierarchies (SolverConfig)"},
        Field{"control_points", &C::control_points,
              "the obstacle level's points, one task each; empty = the paper's (paper_control_points), e.g. "
              "along_link_control_points(model) to watch the whole arm"}};
  }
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
