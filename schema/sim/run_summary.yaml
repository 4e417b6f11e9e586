# The fields of the structs of setik/sim/run_summary.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

ControlPointSummary:
  name:
    type: std::string
    doc: "the control point"
  min_distance_m:
    type: double
    default: 0.0
    doc: "measured: least over the control steps of ‖O_i − P_i(q)‖ [m] (null: never)"
  min_distance_at_s:
    type: double
    default: 0.0
    doc: "when [s]"
  min_true_distance_m:
    type: double
    default: 0.0
    doc: "ground truth: least distance to any simulated solid [m]"
  safety_threshold_m:
    type: double
    default: 0.0
    doc: "σ_s of its obstacle task [m] (null when there is none)"

JointSummary:
  name:
    type: std::string
    doc: "the joint"
  min_rad:
    type: double
    default: 0.0
    doc: "least position over the run [rad|m]"
  max_rad:
    type: double
    default: 0.0
    doc: "greatest position over the run [rad|m]"
  lower_limit_rad:
    type: double
    default: 0.0
    doc: "URDF (physical) lower limit [rad|m] (null: none)"
  upper_limit_rad:
    type: double
    default: 0.0
    doc: "URDF (physical) upper limit [rad|m] (null: none)"
  velocity_limit_rad_s:
    type: double
    default: 0.0
    doc: "the controller's |q̇| limit (its config's or the URDF's) [rad/s|m/s]"

WallSummary:
  name:
    type: std::string
    doc: "the wall task"
  min_signed_distance_m:
    type: double
    default: 0.0
    doc: "least over the run of nᵀ(p − c) [m] (< 0: outside)"

VisitSummary:
  target:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    doc: "the waypoint [m, B]"
  reached_at_s:
    type: std::optional<double>
    doc: "when the end effector came within the tolerance [s] (null: never)"
  final_error_m:
    type: double
    default: 0.0
    doc: "end-effector distance to the waypoint when the visit ended [m]"
  started_at_s:
    type: double
    default: 0.0
    doc: "the visit's start [s]"

TaskActivity:
  name:
    type: std::string
    doc: "the task"
  type:
    type: std::string
    doc: "its type: joint_limit, wall, obstacle, ..."
  level:
    type: int
    default: 0
    doc: "its priority level (0: highest)"
  set_based:
    type: bool
    default: false
    doc: "a set-based task"
  # Thresholds of set-based tasks (±inf / NaN when absent): σ_m, σ_s,l, σ_s,u, σ_M, ε.
  physical_lower:
    type: double
    default: 0
    doc: "σ_m (null: none)"
  safety_lower:
    type: double
    default: 0
    doc: "σ_s,l (null: none)"
  safety_upper:
    type: double
    default: 0
    doc: "σ_s,u (null: none)"
  physical_upper:
    type: double
    default: 0
    doc: "σ_M (null: none)"
  epsilon:
    type: double
    default: 0
    doc: "ε, the activation band (null: none)"
  steps_active:
    type: int
    default: 0
    doc: "control steps in which the task's rows were solved"
  first_active_s:
    type: std::optional<double>
    doc: "the first of them [s] (null: never)"

StallSummary:
  steps:
    type: long
    default: 0
    doc: "control steps with an equality task starved for the stall time"
  first_s:
    type: std::optional<double>
    doc: "the first of them [s] (null: none)"
  longest_s:
    type: double
    default: 0.0
    doc: "the longest starvation [s]"
  first_task:
    type: std::string
    doc: "the starved task at the first stalled step"
  first_holding_task:
    type: std::string
    doc: "the task that held it there"

SafetySummary:
  supervised:
    type: bool
    default: false
    doc: "the SafetySupervisor was in the loop"
  refused_steps:
    type: long
    default: 0
    doc: "control steps refused: joint state NaN/Inf or jumping, or a controller error"
  stopping_steps:
    type: long
    default: 0
    doc: "control steps stopping"
  holding_steps:
    type: long
    default: 0
    doc: "control steps holding at rest"
  resuming_steps:
    type: long
    default: 0
    doc: "control steps resuming"
  stale_steps:
    type: long
    default: 0
    doc: "control steps with perception stale"
  unknown_steps:
    type: long
    default: 0
    doc: "control steps with a control point's surroundings unknown"
  stops:
    type: int
    default: 0
    doc: "entries into Stopping or Holding"
  time_stopped_s:
    type: double
    default: 0.0
    doc: "time in Stopping or Holding [s]"
  first_stop_s:
    type: std::optional<double>
    doc: "the first stop's first step [s] (null: none)"
  max_perception_age_s:
    type: double
    default: 0.0
    doc: "oldest the newest obstacle data got [s]"
  # At rest from the start until the first obstacle data (SafetyState::Waiting); these steps
  # count in none of the fields above.
  start_wait_s:
    type: double
    default: 0.0
    doc: "at rest from the start until the first obstacle data [s]"

JudgeSummary:
  protective_distance_m:
    type: double
    default: 0.0
    doc: "the judge's protective distance [m]"
  violation_distance_m:
    type: double
    default: 0.0
    doc: "the judge's violation distance [m]"
  moving_speed_mps:
    type: double
    default: 0.0
    per_run: true
    doc: "the arm counts as moving toward above this [m/s]"
  min_separation_m:
    type: double
    default: 0.0
    doc: "arm surface to any person, least over the run [m] (null: none)"
  min_separation_at_s:
    type: double
    default: 0.0
    per_run: true
    doc: "when [s]"
  violations:
    type: long
    default: 0
    doc: "control steps, robot-caused, below the violation distance"
  protective_breaches:
    type: long
    default: 0
    doc: "control steps, robot-caused, below the protective distance"
  person_caused:
    type: long
    default: 0
    doc: "control steps below the protective distance with the arm not moving toward the person"
  time_below_protective_s:
    type: double
    default: 0.0
    doc: "time below the protective distance [s]"
  max_approach_speed_mps:
    type: double
    default: 0.0
    doc: "fastest approach of the arm's closest point while below the protective distance [m/s]"
  min_object_separation_m:
    type: double
    default: 0.0
    per_run: true
    doc: "moving links to the static objects, least (information) [m]"
  joint_limit_steps:
    type: long
    default: 0
    doc: "control steps with a joint beyond its URDF limits"
  wall_crossing_steps:
    type: long
    default: 0
    doc: "control steps with a wall's guarded point beyond its plane"
