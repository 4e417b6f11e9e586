# The fields of the structs of setik/tasks/orientation_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

OrientationTaskConfig:
  name:
    type: std::string
    default: '"ee_orientation"'
    field: nameField
  link:
    type: std::string
    field: linkField
  R_B_desired:
    type: Eigen::Quaterniond
    default: Eigen::Quaterniond::Identity()
    yaml: rotation
    doc_expr: task_doc::kOrientationGoal
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
