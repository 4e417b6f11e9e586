#pragma once
// Axis alignment, equality-based, 2 rows: a body axis of a link points along a desired
// direction of the base frame, the rotation about that axis left free (a 7-DOF arm keeps its
// redundancy; a full orientation task would spend it). With a = R_B_link axis_link (unit, base
// frame), d the desired unit direction, θ = atan2(‖a × d‖, a·d) ∈ [0, π] and
// k = (a × d)/‖a × d‖ the axis of the shortest rotation taking a onto d:
//   error  σ̃ = [uᵀ; vᵀ] θ k        (2; u, v: an orthonormal basis of the plane ⟂ a)
//   value  σ = −σ̃                   (‖σ‖ = θ [rad], the misalignment angle: the diagnostics' value)
//   J = [uᵀ; vᵀ] J_rot (2×n)
// u = R_B_link u_link, v = a × u, with u_link ⟂ axis_link fixed in the link frame: the basis is
// smooth in q and never degenerate. Since ȧ = ω × a, only ω ⟂ a moves a; ω = J⁺ K σ̃ turns a
// about k at K θ, so θ̇ = −K θ. Rotation about a is in the null space of J (J J_rot⁺ a = 0).
// Antiparallel (a = −d, the cross product vanishes): k = u, a half turn about an axis ⟂ a —
// never a zero error; u moves with the link, so the turn keeps its axis in the next cycles.
// J is not the derivative of σ in general (a tangent basis of the sphere is not a coordinate
// frame, as the orientation task's error is not): J q̇ is the part of the angular velocity that
// moves a, and it is exact for ‖σ‖ (d‖σ‖/dq = σᵀJ/‖σ‖) and for σ at the goal.
// goal.desired = d [base frame] (3), normalised by the task; a zero (or near-zero, < 1e-9)
// vector is invalid input: the task keeps the last valid direction (the config's
// direction_B until one is given; reset() goes back to it). goal.velocity (2): feed-forward
// angular velocity along u, v [rad/s], normally zero.
// YAML: {type: axis_alignment, name, link, axis: [x, y, z] (axis_link, link frame),
//        direction: [x, y, z] (direction_B, base frame), gain_per_s}.
#include "setik/tasks/task_config_base.hpp"

namespace setik {

class AxisAlignmentTask;

struct AxisAlignmentTaskConfig : TaskConfigBase<AxisAlignmentTaskConfig, AxisAlignmentTask, 2> {
  static constexpr std::string_view kType = "axis_alignment";
  static constexpr std::string_view kSummary =
      "Axis alignment, equality task (2 rows): a body axis of a link points along a direction of the base frame, "
      "the rotation about it left free. Goal: the direction x, y, z (base frame; a zero vector keeps the last).";

  #include "setik/tasks/fields/AxisAlignmentTaskConfig.inc"  // members and fields() from schema/tasks/axis_alignment_task.yaml

  void validate(const TaskSetup& setup, const std::string& source, const std::string& field) const;
  void readOwnYaml(detail::YamlReader& r, const TaskSetup& setup);  // axis, direction: not zero
};

class AxisAlignmentTask : public Task {
 public:
  AxisAlignmentTask(const AxisAlignmentTaskConfig& config, const RobotModel& model);
  int goalDim() const override { return 3; }
  void defaultGoal(Eigen::Ref<Eigen::VectorXd> desired) const override { desired = direction_default_B_; }
  void reset() override { d_B_ = direction_default_B_; }
  void computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) override;
  void computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) override;
  void computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                    Eigen::Ref<Eigen::VectorXd> error) const override;

  // Of the last computeValue (base frame): the axis a, the direction d in use, the basis u, v.
  const Eigen::Vector3d& axis() const { return a_B_; }
  const Eigen::Vector3d& direction() const { return d_B_; }
  const Eigen::Vector3d& basisU() const { return u_B_; }
  const Eigen::Vector3d& basisV() const { return v_B_; }

 private:
  int link_;
  Eigen::Vector3d axis_link_, u_link_;               // unit, link frame; u_link ⟂ axis_link
  Eigen::Vector3d direction_default_B_;              // unit
  Eigen::Vector3d d_B_;                              // the direction in use (last valid goal)
  Eigen::Vector3d a_B_, u_B_, v_B_;
  Jacobian J6_;
};

// The rotation vector θ k taking the unit vector a onto the unit vector d (base frame,
// ‖·‖ = θ ∈ [0, π], ⟂ a); when they are antiparallel, θ = π about `fallback_axis` (unit, ⟂ a).
Eigen::Vector3d axisAlignmentError(const Eigen::Vector3d& a, const Eigen::Vector3d& d,
                                   const Eigen::Vector3d& fallback_axis);

}  // namespace setik
