#pragma once
// Virtual wall task, set-based, one-sided lower: a plane with unit normal n_B pointing into the
// allowed side through point c_B; σ = nᵀ(p_E − c) [m], J = nᵀ J_pos(E).
// σ_m = physical_distance, σ_s,l = safety_distance, σ_a,l = safety_distance + epsilon.
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class WallTask;

struct WallTaskConfig : TaskConfigBase<WallTaskConfig, WallTask, 1> {
  static constexpr std::string_view kType = "wall";
  static constexpr std::string_view kSummary =
      "Virtual wall, set-based, lower bound (1 row): σ = nᵀ(p − c) [m] for a link point p and a plane through c. "
      "`type: walls_box` with `min: [x, y, z]`, `max: [x, y, z]` [m, base frame] gives the six walls of a box "
      "(no `name`, `point`, `normal`).";
  static constexpr std::array<std::string_view, 1> kYamlAliases{"walls_box"};

  #include "setik/tasks/fields/WallTaskConfig.inc"  // members and fields() from schema/tasks/wall_task.yaml

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  // One YAML entry: a wall (name, point, normal), or the six walls of a box (walls_box: min, max).
  void expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view type,
                  std::vector<WallTaskConfig>& out) const;
};

class WallTask : public SetBasedTask {
 public:
  WallTask(const WallTaskConfig& config, const RobotModel& model);
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  LinkPoint point_;
  Eigen::Vector3d n_B_, c_B_;
};

}  // namespace setik
