# The fields of the structs of setik/studies/sweep.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

SweepOptions:
  runs:
    type: int
    default: 100
    doc: "variants in the whole sweep"
  seed:
    type: std::uint64_t
    default: 1
    doc: "the sweep's seed (each run's is a hash of it and the run's index)"
  min_speed_mps:
    type: double
    default: 0.1
    doc: "approach speed drawn, least [m/s]"
  max_speed_mps:
    type: double
    default: 0.5
    doc: "... and most [m/s]"
  duration_s:
    type: double
    default: 0.0
    doc: "each run's length [s]; 0: the warped timeline's end + 2 s"
  lead_min_s:
    type: double
    default: 1.0
    doc: "idle lead-in before the first motion, least [s]"
  lead_max_s:
    type: double
    default: 3.0
    doc: "... and most [s]"
  max_idle_s:
    type: double
    default: 2.0
    doc: "idle segments keep at most this [s]"
  every_motion_at_speed:
    type: bool
    default: false
    doc: "each moving segment peaks at the drawn speed (else the fastest, the others in proportion)"
  path_rotation_deg:
    type: double
    default: 10.0
    doc: "people's paths rotated about B's z axis by up to ± this [deg]"
  path_shift_m:
    type: double
    default: 0.05
    doc: "... and shifted by up to this [m]"
  target_jitter_m:
    type: double
    default: 0.05
    doc: "each goal coordinate jittered by up to ± this [m]"
  noise_scale_min:
    type: double
    default: 0.5
    doc: "camera noise σ scaled by a factor drawn from this"
  noise_scale_max:
    type: double
    default: 2.0
    doc: "... to this"

SweepRun:
  index:
    type: int
    default: 0
    doc: "the run's index in the sweep"
  seed:
    type: std::uint64_t
    default: 0
    doc: "the run's seed (camera noise, random faults)"
  # The approach speed: the peak scripted body-part speed; in a cell sweep, the fastest
  # person's measured feet-centre peak.
  speed_mps:
    type: double
    default: 0.0
    doc: "the approach speed [m/s]"
  duration_s:
    type: double
    default: 0.0
    doc: "simulated time [s]"
  min_distance_m:
    type: double
    default: 0.0
    doc: "perceived, least over the control points [m] (null: never seen)"
  min_true_distance_m:
    type: double
    default: 0.0
    doc: "true, least over the control points [m]"
  non_finite_commands:
    type: long
    default: 0
    doc: "commands that were not finite"
  stops:
    type: int
    default: 0
    doc: "SafetySupervisor stops"
  time_stopped_s:
    type: double
    default: 0.0
    doc: "time in Stopping or Holding [s]"
  waypoints_reached:
    type: int
    default: 0
    doc: "visits that reached their waypoint"
  waypoints_started:
    type: int
    default: 0
    doc: "visits started"
  wall_time_s:
    type: double
    default: 0.0
    doc: "wall time of the run [s]"
  error:
    type: std::string
    doc: "what the run threw (\"\": nothing; a throw counts as a violation)"
