# The fields of the structs of setik/tasks/pose_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

PoseTaskConfig:
  name:
    type: std::string
    default: '"ee_pose"'
    field: nameField
  link:
    type: std::string
    field: linkField
  p_link:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: offset
    doc: "origin of the task's frame in the link frame [m] (its axes: the link's)"
  p_B_desired:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    yaml: target
    doc: "default position goal [m, base frame]"
  R_B_desired:
    type: Eigen::Quaterniond
    default: Eigen::Quaterniond::Identity()
    yaml: rotation
    doc_expr: task_doc::kOrientationGoal
  gain_per_s:
    type: double
    default: 1.0
    doc: "K of the position rows [1/s], > 0"
  orientation_gain_per_s:
    type: double
    default: 1.0
    doc: "K of the orientation rows [1/s], > 0"
