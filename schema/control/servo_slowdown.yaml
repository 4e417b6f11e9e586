# The fields of the structs of setik/control/servo_slowdown.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

ServoSlowdownConfig:
  collision_check:
    type: bool
    default: true
    doc: "the obstacle slow-down and halt"
  singularity_check:
    type: bool
    default: true
    doc: "the singularity slow-down and halt"
  collision_check_rate_hz:
    type: double
    default: 10.0
    doc: "rate of the distance checks [Hz] (MoveIt Servo default)"
  scene_collision_proximity_threshold_m:
    type: double
    default: 0.02
    doc: "distance below which the command slows down to a halt [m] (MoveIt Servo default)"
  robot_radius_m:
    type: double
    default: 0.05
    doc: "arm radius about a control point [m]"
  joint_limit_margin_rad:
    type: double
    default: 0.1
    doc: "a joint this near its limit and moving toward it halts [rad] (MoveIt Servo default)"
  lower_singularity_threshold:
    type: double
    default: 17.0
    doc: "condition number where the slow-down starts (MoveIt Servo default)"
  hard_stop_singularity_threshold:
    type: double
    default: 30.0
    doc: "condition number of the halt (MoveIt Servo default)"
  damping_m:
    type: double
    default: 0.01
    doc: "λ of the damped least squares [m]"
  max_linear_speed_mps:
    type: double
    default: 0.2
    doc: "end-effector speed bound [m/s] (the Jaco² datasheet's maximum)"
