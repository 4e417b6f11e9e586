#pragma once
// ControllerConfig — the immutable definition of a controller: control points, the task
// hierarchy (priority levels, highest first, each with one or more tasks) and solver options.
// Build one in code (see paper_hierarchies.hpp) or from a file, then construct a Controller.
//
// Priority inside a level: the order of its tasks. Set-based tasks are inserted at their own
// level, their rows stacked with the level's other active rows.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "setik/control/solver_config.hpp"
#include "setik/fields.hpp"
#include "setik/control_point.hpp"
#include "setik/robot_model.hpp"
#include "setik/tasks/task_registry.hpp"

namespace setik {

struct LevelConfig {
  std::string name;
  std::vector<TaskConfig> tasks;  // ≥ 1; YAML `tasks:`, each entry by its `type:` (task_yaml.hpp)

  // The plain fields (the tasks are a list of any task type, read and bound on their own).
  static constexpr auto fields() {
    return std::tuple{Field{"name", &LevelConfig::name,
                            "the level's name, for diagnostics (e.g. \"safety\"); YAML default level<i>, i from 1"}};
  }
};

struct ControllerConfig {
  std::string source = "controller config";  // named first in every validation error
  std::vector<ControlPoint> control_points;   // ControlInput::obstacles[i] belongs to point i
                                              // (and slot i + r × size() to its rank-r point)
  std::vector<LevelConfig> levels;            // priority order, highest first; ≥ 1
  SolverConfig solver;
  Eigen::VectorXd velocity_limits;            // [rad/s|m/s] per joint; empty = the URDF's
                                              // (must be finite and > 0)
  // Bound on the command's change per second [rad/s²|m/s²] per joint; empty = each joint's
  // velocity limit / acceleration_time_s; an entry of +inf: no limit for that joint. Part of
  // the joint box the solver saturates in priority order (SolverConfig::limits = Sns; the
  // UniformScaling comparison mode has no acceleration limit).
  Eigen::VectorXd acceleration_limits;
  // Jaco² default: no acceleration figure is published for its velocity mode (kinova-ros's
  // MoveIt configuration leaves has_acceleration_limits false); setik assumes each actuator
  // reaches its velocity limit in 0.1 s: 6.3 rad/s² for the 36°/s joints, 8.4 rad/s² for the
  // 48°/s joints. 0: no acceleration limit at all.
  double acceleration_time_s = 0.1;

  // The plain fields (control_points, levels and solver have YAML readings of their own).
  static constexpr auto fields() {
    using C = ControllerConfig;
    return std::tuple{
        ownYaml(Field{"source", &C::source, "named first in every validation error (read: the file's name)"}
                    .inYaml(kNotInYaml)),
        ownYaml(Field{"velocity_limits", &C::velocity_limits,
                      "joint velocity limits, one per joint [rad/s|m/s], finite and > 0; empty = the URDF's"}),
        ownYaml(Field{"acceleration_limits", &C::acceleration_limits,
                      "bound on the command's change per second, one per joint [rad/s²|m/s²]; +inf: none for "
                      "that joint; empty = each velocity limit / acceleration_time_s"}
                    .inYaml("acceleration_limits_rad_s2")),
        Field{"acceleration_time_s", &C::acceleration_time_s,
              "the default acceleration limits reach the velocity limit in this time [s]; 0 = no "
              "acceleration limit (Jaco²: no published figure, 0.1 s assumed)"}};
  }

  // The setup the tasks are built with (model and this config's control points); the model
  // pointer does not own `model`, which must outlive the returned value.
  TaskSetup taskSetup(const RobotModel& model) const;

  // Throws setik::Error(source, "levels[1].tasks[0].safety_distance", "must be …") on the
  // first problem: sizes, unknown links/joints/control points, threshold ordering, gains,
  // duplicate task names, non-finite values.
  void validate(const RobotModel& model) const;
  // 1 + the largest ObstacleTaskConfig::rank of the hierarchy (1 without obstacle tasks of rank
  // > 0): ControlInput::obstacles holds control_points.size() × obstacleRanks() slots.
  int obstacleRanks() const;
  // Resolved joint velocity limits (config's or the URDF's).
  Eigen::VectorXd resolvedVelocityLimits(const RobotModel& model) const;
  // Resolved acceleration limits (+inf entries: none).
  Eigen::VectorXd resolvedAccelerationLimits(const RobotModel& model) const;
};

// The task a goal drives (a configuration's `goal.task`): a position or pose task, found by
// name. `task` is its index in level order (Controller::task), `link` its link ("" = the tip).
struct GoalTaskRef {
  int task = -1;
  std::string link;
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();
  bool pose = false;
  double gain_per_s = 0.0;
};
// nullopt when no position or pose task of `config` is named `name`.
std::optional<GoalTaskRef> findGoalTask(const ControllerConfig& config, std::string_view name);

}  // namespace setik
