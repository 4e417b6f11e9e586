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
  // The plain fields (the tasks are a list of any task type, read and bound on their own).
  #include "setik/control/fields/LevelConfig.inc"  // members and fields() from schema/control/config.yaml
  std::vector<TaskConfig> tasks;  // ≥ 1; YAML `tasks:`, each entry by its `type:` (task_yaml.hpp)
};

struct ControllerConfig {
  // The plain fields (control_points, levels and solver have YAML readings of their own).
  #include "setik/control/fields/ControllerConfig.inc"  // members and fields() from schema/control/config.yaml
  std::vector<ControlPoint> control_points;   // ControlInput::obstacles[i] belongs to point i
                                              // (and slot i + r × size() to its rank-r point)
  std::vector<LevelConfig> levels;            // priority order, highest first; ≥ 1
  SolverConfig solver;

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
