# The fields of the structs of setik/tasks/joint_limit_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

JointLimitTaskConfig:
  name:
    type: std::string
    doc: "the task's name; empty = \"limit_\" + the joint's name (YAML: only with a single joint)"
  joint:
    type: std::string
    own_yaml: true
    doc: "the movable joint by name; empty = joint_index (YAML: `joint: name`, or `joints: [names]` for one task each)"
  joint_index:
    type: int
    default: "-1"
    yaml: "-"
    doc: "the joint by its index in q (0-based) when `joint` is empty"
  safety_margin_rad:
    type: double
    default: 0.1
    doc: "σ_s − σ_m: how far inside each limit the safety threshold lies [rad|m], > 0"
  epsilon_rad:
    type: double
    default: 0.05
    doc: "σ_a − σ_s: the activation band inside the safety thresholds [rad|m], > 0"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
  lower_rad:
    type: double
    default: std::numeric_limits<double>::quiet_NaN()
    doc: "the lower position limit σ_m [rad|m]; NaN (YAML: absent) = the URDF's"
  upper_rad:
    type: double
    default: std::numeric_limits<double>::quiet_NaN()
    doc: "the upper position limit σ_M [rad|m]; NaN (YAML: absent) = the URDF's"
