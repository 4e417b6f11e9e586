# The fields of the structs of setik/tasks/position_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

PositionTaskConfig:
  name:
    type: std::string
    default: '"ee_position"'
    field: nameField
  link:
    type: std::string
    field: linkField
  p_link:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: offset
    doc_expr: task_doc::kPoint
  p_B_desired:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: target
    doc: "default goal [m, base frame], used while ControlInput gives the task no goal"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
  # Goal shaping default: the Jaco² datasheet's maximum linear arm speed, 0.2 m/s, reached in 0.4 s.
  goal_max_speed_mps:
    type: double
    default: 0.2
    doc: "goal shaping: the tracked point moves toward the goal at most this fast [m/s]; 0 = no shaping"
  goal_max_accel_mps2:
    type: double
    default: 0.5
    doc: "goal shaping: and accelerates and brakes at most this much [m/s²]; 0 = no shaping"
