#pragma once
// End-effector configuration (pose) task, equality-based: position and orientation stacked.
//   rows 0..2: σ = p_B_E, J_pos(E); rows 3..5: orientation as in OrientationTask.
//   goal.desired = (x, y, z [m], w, qx, qy, qz) (7); goal.velocity = (v [m/s], ω [rad/s]) (6).
#include "setik/tasks/link_point.hpp"
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class PoseTask;

struct PoseTaskConfig : TaskConfigBase<PoseTaskConfig, PoseTask, 6> {
  static constexpr std::string_view kType = "pose";
  static constexpr std::string_view kSummary =
      "Position and orientation stacked, equality task (6 rows). Goal: x, y, z [m], w, qx, qy, qz.";

  std::string name = "ee_pose";
  std::string link;
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_desired = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_B_desired = Eigen::Quaterniond::Identity();
  double gain_per_s = 1.0;
  double orientation_gain_per_s = 1.0;

  static constexpr auto fields() {
    using C = PoseTaskConfig;
    return std::tuple{
        nameField(&C::name), linkField(&C::link),
        Field{"p_link", &C::p_link, "origin of the task's frame in the link frame [m] (its axes: the link's)"}
            .inYaml("offset"),
        Field{"p_B_desired", &C::p_B_desired, "default position goal [m, base frame]"}.inYaml("target"),
        Field{"R_B_desired", &C::R_B_desired, task_doc::kOrientationGoal}.inYaml("rotation"),
        Field{"gain_per_s", &C::gain_per_s, "K of the position rows [1/s], > 0"},
        Field{"orientation_gain_per_s", &C::orientation_gain_per_s, "K of the orientation rows [1/s], > 0"}};
  }
};

class PoseTask : public Task {
 public:
  PoseTask(const PoseTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 7; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override;
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;
  double rowGain(int row) const override { return row < 3 ? gain() : orientation_gain_; }
  void computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                    Eigen::Ref<Eigen::VectorXd> error) const override;

 private:
  LinkPoint point_;
  Eigen::Vector3d p_B_desired_;
  Eigen::Quaterniond q_desired_;
  double orientation_gain_;
  Jacobian J6_;
};

}  // namespace setik
