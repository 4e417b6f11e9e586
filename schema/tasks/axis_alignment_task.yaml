# The fields of the structs of setik/tasks/axis_alignment_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

AxisAlignmentTaskConfig:
  name:
    type: std::string
    default: '"ee_axis"'
    field: nameField
  link:
    type: std::string
    field: linkField
  axis_link:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::UnitZ()
    yaml: axis
    doc: "the body axis a in the link frame, not zero (normalised)"
  direction_B:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::UnitZ()
    yaml: direction
    doc: "default goal: the direction d the axis is to point along [base frame], not zero (normalised)"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
