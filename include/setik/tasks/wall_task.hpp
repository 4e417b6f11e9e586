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

  std::string name = "wall";
  std::string link;
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_B = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d point_B = Eigen::Vector3d::Zero();
  double physical_distance_m = 0.0;
  double safety_distance_m = 0.05;
  double epsilon_m = 0.05;
  double gain_per_s = 1.0;

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  // One YAML entry: a wall (name, point, normal), or the six walls of a box (walls_box: min, max).
  void expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view type,
                  std::vector<WallTaskConfig>& out) const;
  static constexpr auto fields() {
    using C = WallTaskConfig;
    return std::tuple{
        ownYaml(Field{"name", &C::name,
                      "the task's name, not empty (walls_box names its walls wall_x_min, wall_x_max, …, wall_z_max)"}),
        linkField(&C::link),
        Field{"p_link", &C::p_link, "the guarded point in the link frame [m]"}.inYaml("offset"),
        ownYaml(Field{"normal_B", &C::normal_B,
                      "the plane's normal into the allowed side [base frame], not zero (normalised); YAML: required"}
                    .inYaml("normal")),
        ownYaml(Field{"point_B", &C::point_B, "a point of the plane [m, base frame]; YAML: required"}.inYaml("point")),
        Field{"physical_distance_m", &C::physical_distance_m,
              "σ_m: the point's signed distance to the plane that must never be crossed [m]"},
        Field{"safety_distance_m", &C::safety_distance_m, "σ_s: the distance the task restores when inserted [m], > σ_m"},
        Field{"epsilon_m", &C::epsilon_m, "the activation band above σ_s [m], > 0"},
        gainField(&C::gain_per_s)};
  }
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
