# The fields of the structs of setik/control/paper_hierarchies.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

PaperHierarchyOptions:
  joint_safety_margin_rad:
    type: double
    default: 0.1
    doc: "σ_s − σ_m of the joint-limit tasks [rad], > 0"
  joint_epsilon_rad:
    type: double
    default: 0.05
    doc: "activation band of the joint-limit tasks [rad], > 0"
  obstacle_safety_m:
    type: double
    default: 0.35
    doc: "σ_s of the obstacle tasks, the paper's minimum distance [m]"
  obstacle_epsilon_m:
    type: double
    default: 0.05
    doc: "activation band of the obstacle tasks [m], > 0"
  wall_safety_m:
    type: double
    default: 0.05
    doc: "σ_s of the walls (case study 2): how far inside the box [m]"
  wall_epsilon_m:
    type: double
    default: 0.05
    doc: "activation band of the walls [m], > 0"
  set_gain_per_s:
    type: double
    default: 1.0
    doc: "K of the set-based tasks [1/s], > 0"
  position_gain_per_s:
    type: double
    default: 1.0
    doc: "K of the end-effector position [1/s], > 0"
  p_B_target:
    type: Eigen::Vector3d
    init: "{-0.5, 0.4, 0.7}"
    doc: "default goal of \"ee_position\" [m, base frame] (the paper's p1)"
  solver:
    type: SolverConfig
    doc: "the solver options of the hierarchies (SolverConfig)"
  control_points:
    type: std::vector<ControlPoint>
    doc: "the obstacle level's points, one task each; empty = the paper's (paper_control_points), e.g. along_link_control_points(model) to watch the whole arm"
