# The fields of the structs of setik/tasks/wall_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

WallTaskConfig:
  name:
    type: std::string
    default: '"wall"'
    own_yaml: true
    doc: "the task's name, not empty (walls_box names its walls wall_x_min, wall_x_max, …, wall_z_max)"
  link:
    type: std::string
    field: linkField
  p_link:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: offset
    doc: "the guarded point in the link frame [m]"
  normal_B:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::UnitZ()
    yaml: normal
    own_yaml: true
    doc: "the plane's normal into the allowed side [base frame], not zero (normalised); YAML: required"
  point_B:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: point
    own_yaml: true
    doc: "a point of the plane [m, base frame]; YAML: required"
  physical_distance_m:
    type: double
    default: 0.0
    doc: "σ_m: the point's signed distance to the plane that must never be crossed [m]"
  safety_distance_m:
    type: double
    default: 0.05
    doc: "σ_s: the distance the task restores when inserted [m], > σ_m"
  epsilon_m:
    type: double
    default: 0.05
    doc: "the activation band above σ_s [m], > 0"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
