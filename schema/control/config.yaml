# The fields of the structs of setik/control/config.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

LevelConfig:
  name:
    type: std::string
    doc: "the level's name, for diagnostics (e.g. \"safety\"); YAML default level<i>, i from 1"

ControllerConfig:
  source:
    type: std::string
    default: '"controller config"'
    yaml: "-"
    doc: "named first in every validation error (read: the file's name)"
  # [rad/s|m/s] per joint; empty = the URDF's
  # (must be finite and > 0)
  velocity_limits:
    type: Eigen::VectorXd
    own_yaml: true
    doc: "joint velocity limits, one per joint [rad/s|m/s], finite and > 0; empty = the URDF's"
  # Bound on the command's change per second [rad/s²|m/s²] per joint; empty = each joint's
  # velocity limit / acceleration_time_s; an entry of +inf: no limit for that joint. Part of
  # the joint box the solver saturates in priority order (SolverConfig::limits = Sns; the
  # UniformScaling comparison mode has no acceleration limit).
  acceleration_limits:
    type: Eigen::VectorXd
    yaml: acceleration_limits_rad_s2
    own_yaml: true
    doc: "bound on the command's change per second, one per joint [rad/s²|m/s²]; +inf: none for that joint; empty = each velocity limit / acceleration_time_s"
  # Jaco² default: no acceleration figure is published for its velocity mode (kinova-ros's
  # MoveIt configuration leaves has_acceleration_limits false); setik assumes each actuator
  # reaches its velocity limit in 0.1 s: 6.3 rad/s² for the 36°/s joints, 8.4 rad/s² for the
  # 48°/s joints. 0: no acceleration limit at all.
  acceleration_time_s:
    type: double
    default: 0.1
    doc: "the default acceleration limits reach the velocity limit in this time [s]; 0 = no acceleration limit (Jaco²: no published figure, 0.1 s assumed)"
