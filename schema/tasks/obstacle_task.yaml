# The fields of the structs of setik/tasks/obstacle_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

ObstacleTaskConfig:
  name:
    type: std::string
    yaml: "-"
    doc: "the task's name; empty = \"obstacle_\" + the control point's name, + \"_<rank>\" above rank 0 (YAML names every task so)"
  control_point:
    type: std::string
    yaml: control_points
    own_yaml: true
    doc: "the control point by name (ControllerConfig.control_points); empty = control_point_index (YAML: `control_points: [names]`, one task each; default every control point)"
  control_point_index:
    type: int
    default: "-1"
    yaml: "-"
    doc: "the control point by index when control_point is empty"
  rank:
    type: int
    default: 0
    own_yaml: true
    doc: "which obstacle point of the control point, 0 = the nearest (the one perception gives), in [0, 63] (YAML: `rank: r`, or `points: k` for the ranks 0 … k−1)"
  physical_distance_m:
    type: double
    default: 0.0
    doc: "σ_m: the clearance that must never be lost [m], >= 0"
  safety_distance_m:
    type: double
    default: 0.35
    doc: "σ_s: the clearance the task restores when inserted [m], > σ_m (the paper's minimum distance)"
  epsilon_m:
    type: double
    default: 0.05
    doc: "the activation band above σ_s [m], > 0"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
  estimate_rate:
    type: bool
    default: true
    doc: "estimate ∂σ/∂t, how fast the obstacle itself approaches (false: a fixed set, as in the paper)"
  rate_filter_s:
    type: double
    default: 0.1
    doc: "time constant of the ∂σ/∂t estimate's low-pass filter [s], > 0"
  max_approach_mps:
    type: double
    default: 1.6
    doc: "bound of |∂σ/∂t| [m/s], > 0 (ISO 13855 walking speed)"
  # ISO 13855: a hand within 0.5 m
  max_approach_near_mps:
    type: double
    default: 2.0
    doc: "the bound within near_distance_m [m/s], > 0 (ISO 13855: a reaching hand)"
  near_distance_m:
    type: double
    default: 0.5
    doc: "where the near bound applies [m]"
  predict_approach:
    type: bool
    default: true
    doc: "extrapolate σ from the depth frame's capture time to now at the approach rate"
