# setik_msgs/Status: one control cycle of the setik_ros node (topic ~status, every cycle by
# default). Arrays named after the robot's joints, the hierarchy's tasks or the control points
# run in parallel with joint_names, task_names and control_points.

# safety_state: what the safety supervisor did this cycle (setik::SafetyState)
uint8 NORMAL=0       # the controller's command went out unchanged
uint8 STOPPING=1     # a fault: the last command's direction, its speed ramped down
uint8 HOLDING=2      # stopped (zero command) until the fault clears
uint8 RESUMING=3     # the fault cleared: the controller's command, speed ramped up
uint8 REFUSED=4      # zero command at once: joint state stale, invalid or jumping, operator stop
uint8 WAITING=5      # zero command from the start until the first obstacle data (no frame yet)
# task_zone: where a set-based task's value lies
uint8 ZONE_NONE=0    # between its activation thresholds (equality tasks: always)
uint8 ZONE_LOWER=1   # beyond its lower activation threshold
uint8 ZONE_UPPER=2   # beyond its upper activation threshold
# inputs_applied: the operator inputs given to the controller before this cycle's step
uint8 INPUT_TARGET=1 # a goal point or pose (~goal, ~goal_pose)
uint8 INPUT_TWIST=2  # an end-effector twist (~delta_twist_cmds)
uint8 INPUT_JOG=4    # joint velocities (~delta_joint_cmds)

Header header                # stamp: when this cycle's command was published; frame_id: the arm's base link
time joint_state_stamp       # header.stamp of the joint state the command was computed from (0: none yet)
float64 joint_state_age      # [s] cycle time minus joint_state_stamp
time perception_stamp        # capture time of the newest depth frame in the obstacle inputs (0: none yet)
float64 perception_age       # [s] cycle time minus perception_stamp
time[] camera_stamps         # per camera (the node's camera order): capture time of its newest frame in the obstacle inputs (0: none yet)
string status                # ok, perception_stale, stopping, state_stale, state_jump, invalid_input, ...
uint8 safety_state
uint32 safety_reasons        # bit set; safety_reasons_text names the bits
string safety_reasons_text   # e.g. "perception_stale|obstacle_unknown"; "none"
string goal_source           # configured (the config's goal: waypoints/position/hold), target, twist, joint_jog
float64[3] end_effector      # the goal task's point [m, base frame]
float64[3] target            # its target [m, base frame]
int32 waypoint_visit         # index of the configured waypoint visit (-1: none)
string[] joint_names
float64[] joint_positions    # the q the command was computed from [rad or m]
float64[] command            # the joint velocities commanded [rad/s or m/s]
string[] task_names          # the hierarchy's tasks, highest priority first
float64[] task_values        # sigma (the norm for vector tasks) [m or rad]
uint8[] task_zone
bool[] task_inserted         # set-based: inserted into the hierarchy this cycle
bool[] task_active           # its rows were solved this cycle
string[] control_points
float64[] obstacle_distances # distance of each control point to its closest obstacle point [m]; NaN: none within rho
bool[] obstacle_unknown      # the point's surroundings could not be seen (treated as occupied)
float64 compute_time         # [s] wall time of the supervised controller update
# The inputs as the controller received them, the latest of each since the previous status (a
# replay of a bag applies these at this cycle, whenever the recorder received the input topics):
uint8 inputs_applied         # bit set of INPUT_*; 0: none
float64[3] input_target      # INPUT_TARGET: the goal point [m, base frame]
float64[4] input_orientation # INPUT_TARGET: its orientation [w, x, y, z], base frame; all 0: position only
float64[6] input_twist       # INPUT_TWIST: linear [m/s] then angular [rad/s] velocity, base frame
time input_twist_stamp       # INPUT_TWIST: when the node received it (its command timeout runs from here)
float64[] input_jog          # INPUT_JOG: joint velocities in joint_names order [rad/s or m/s]
time input_jog_stamp         # INPUT_JOG: when the node received it
