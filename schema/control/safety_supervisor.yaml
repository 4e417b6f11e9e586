# The fields of the structs of setik/control/safety_supervisor.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

SafetyConfig:
  perception_timeout_s:
    type: double
    default: 0.100
    doc: "max age of the newest obstacle data [s]"
  max_deceleration_rad_s2:
    type: double
    default: 0.0
    doc: "deceleration bound of every joint while stopping [rad/s²]; 0: each joint's acceleration limit in the controller (none set: the stop is immediate)"
  max_acceleration_rad_s2:
    type: double
    default: 1.0
    doc: "growth of the largest joint speed while resuming [rad/s²]"
  jump_ratio:
    type: double
    default: 1.5
    doc: "tolerance factor on q̇max·Δt of the joint-state jump check"
  jump_abs_rad:
    type: double
    default: 0.01
    doc: "absolute tolerance added to the jump check [rad|m]"
  check_perception:
    type: bool
    default: true
    doc: "stale and unknown-space checks (with control points)"
  stop_on_unknown:
    type: bool
    default: true
    doc: "unknown surroundings of a control point stop the arm"
  stop_inside_physical:
    type: bool
    default: true
    doc: "contact, not evading inside σ_m, and pushed set-based tasks stop the arm"
  contact_distance_m:
    type: double
    default: 0.02
    doc: "an obstacle this close counts as contact [m]"
  evading_speed_mps:
    type: double
    default: 0.001
    doc: "inside σ_m, J q̇ above this counts as evading [m/s]"
  pushed_tolerance:
    type: double
    default: 0.005
    doc: "an inserted task driven toward its invalid side faster than this (its σ per s) stops the arm"
