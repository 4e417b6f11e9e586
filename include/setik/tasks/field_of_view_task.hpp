#pragma once
// Field of view, set-based, one-sided upper: the angle θ [rad] between the tool axis a (fixed
// in the link frame, a_B = R_B_link a_link) and the direction d from the frame's point p to a
// target point t (base frame): θ = atan2(‖a×d‖, a·d). With r = ‖t − p‖, d = (t − p)/r:
//   J = −1/sinθ · ( (a × d)ᵀ J_rot − aᵀ(I − d dᵀ) J_pos(p) / r );   J = 0 when sinθ ≈ 0 or r ≈ 0.
// goal.desired = the target point t [m, base frame] (3), settable each cycle.
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class FieldOfViewTask;

struct FieldOfViewTaskConfig : TaskConfigBase<FieldOfViewTaskConfig, FieldOfViewTask, 1> {
  static constexpr std::string_view kType = "field_of_view";
  static constexpr std::string_view kSummary =
      "Field of view, set-based, upper bound (1 row): the angle θ [rad] between a tool axis and the direction to "
      "a target point. Goal: the target x, y, z [m, base frame].";

  std::string name = "field_of_view";
  std::string link;
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_link = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d p_B_target = Eigen::Vector3d::Zero();
  double safety_angle_rad = 0.35;
  double physical_angle_rad = 0.6;
  double epsilon_rad = 0.05;
  double gain_per_s = 1.0;

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  void readOwnYaml(detail::YamlReader& r, const TaskSetup& setup);  // axis: not zero
  static constexpr auto fields() {
    using C = FieldOfViewTaskConfig;
    return std::tuple{
        nameField(&C::name), linkField(&C::link),
        Field{"p_link", &C::p_link, "the viewpoint in the link frame [m]"}.inYaml("offset"),
        Field{"axis_link", &C::axis_link, "the tool or camera axis in the link frame, not zero (normalised)"}
            .inYaml("axis"),
        Field{"p_B_target", &C::p_B_target, "default target point, the one to keep in view [m, base frame]"}
            .inYaml("target"),
        Field{"safety_angle_rad", &C::safety_angle_rad,
              "σ_s: the angle between axis and target the task restores when inserted [rad], > epsilon_rad"},
        Field{"physical_angle_rad", &C::physical_angle_rad,
              "σ_M: the angle that must never be exceeded [rad], > σ_s, <= π"},
        Field{"epsilon_rad", &C::epsilon_rad, "the activation band below σ_s [rad], > 0"},
        gainField(&C::gain_per_s)};
  }
};

class FieldOfViewTask : public SetBasedTask {
 public:
  FieldOfViewTask(const FieldOfViewTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 3; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override { desired = p_B_target_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;

 private:
  LinkPoint point_;
  Eigen::Vector3d axis_link_, p_B_target_;
  Eigen::Vector3d a_B_, d_B_;
  double theta_ = 0.0, r_ = 0.0;
  Jacobian J6_;
};

}  // namespace setik
