# The fields of the structs of setik/studies/cell_options.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

CellOptions:
  # Cameras: one, or two with this probability; each from the base scenario's camera (model,
  # intrinsics, noise profile, rate), at a new pose with a new latency and calibration error.
  two_cameras_probability:
    type: double
    default: 0.5
    doc: "probability of two cameras (else one)"
  camera_distance_min_m:
    type: double
    default: 1.5
    doc: "camera eye's horizontal distance from B's z axis, least [m]"
  camera_distance_max_m:
    type: double
    default: 3.5
    doc: "... and most [m]"
  camera_height_min_m:
    type: double
    default: 0.3
    doc: "camera eye's z in B, least [m]"
  camera_height_max_m:
    type: double
    default: 2.2
    doc: "... and most [m]"
  camera_target_jitter_m:
    type: double
    default: 0.1
    doc: "look-at target: workspace centre ± this per axis [m]"
  latency_min_s:
    type: double
    default: 0.033
    doc: "camera latency, capture to perception, least [s]"
  latency_max_s:
    type: double
    default: 0.100
    doc: "... and most [s]"
  calibration_translation_max_m:
    type: double
    default: 0.005
    doc: "|translation error of the believed X_BC|, uniform in [0, max] [m]"
  calibration_rotation_max_deg:
    type: double
    default: 0.25
    doc: "its rotation error's angle, uniform in [0, max] [deg]"
  # A camera pose the scenario loader's coverage rule refuses (requireCameraCoverage, on that
  # camera alone) is drawn again, at most this many times; then the run's draw is an error.
  max_camera_redraws:
    type: int
    default: 20
    doc: "redraws of a camera pose the coverage rule refuses, at most (then the draw is an error)"
  # People: one, or two with this probability; person k is the base scenario's person
  # k mod (number of people), its script rotated about B's z axis to a new azimuth (anywhere)
  # and re-timed to a body speed drawn in [min, max] with the hands at most hand_speed_max_mps.
  two_people_probability:
    type: double
    default: 0.5
    doc: "probability of two people (else one)"
  body_speed_min_mps:
    type: double
    default: 0.1
    doc: "a person's peak body speed, least [m/s]"
  body_speed_max_mps:
    type: double
    default: 1.6
    doc: "... and most (ISO 13855 walking speed: 1.6 m/s) [m/s]"
  hand_speed_max_mps:
    type: double
    default: 2.0
    doc: "a person's peak hand speed, most (ISO 13855: 2.0 m/s) [m/s]"
  second_person_min_separation_deg:
    type: double
    default: 60.0
    doc: "the two people's script rotations differ by this at least [deg]"
  # The occlusion map (perception.occlusion) on in every run: a drawn camera can stand behind
  # the arm, whose self-filtered pixels hide a person. false only to measure what the map
  # costs and what it buys (`--cell-without-occlusion`).
  occlusion:
    type: bool
    default: true
    doc: "the occlusion map on in every run"
