# The fields of the structs of setik/tasks/field_of_view_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

FieldOfViewTaskConfig:
  name:
    type: std::string
    default: '"field_of_view"'
    field: nameField
  link:
    type: std::string
    field: linkField
  p_link:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: offset
    doc: "the viewpoint in the link frame [m]"
  axis_link:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::UnitZ()
    yaml: axis
    doc: "the tool or camera axis in the link frame, not zero (normalised)"
  p_B_target:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: target
    doc: "default target point, the one to keep in view [m, base frame]"
  safety_angle_rad:
    type: double
    default: 0.35
    doc: "σ_s: the angle between axis and target the task restores when inserted [rad], > epsilon_rad"
  physical_angle_rad:
    type: double
    default: 0.6
    doc: "σ_M: the angle that must never be exceeded [rad], > σ_s, <= π"
  epsilon_rad:
    type: double
    default: 0.05
    doc: "the activation band below σ_s [rad], > 0"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
