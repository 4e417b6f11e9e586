# The fields of the structs of setik/tasks/posture_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

PostureTaskConfig:
  name:
    type: std::string
    default: '"posture"'
    field: nameField
  q_desired:
    type: Eigen::VectorXd
    yaml: q
    own_yaml: true
    doc: "default goal, one value per joint [rad|m]; empty = the middle of each joint's limits (0 for a joint without limits)"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
