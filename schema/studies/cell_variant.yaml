# The fields of the structs of setik/studies/cell_variant.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

CellCamera:
  p_B_eye:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    key: eye_m
    doc: "the camera's eye [m, B]"
  p_B_target:
    type: Eigen::Vector3d
    default: Eigen::Vector3d::Zero()
    key: target_m
    doc: "its look-at target [m, B]"
  azimuth_deg:
    type: double
    default: 0.0
    doc: "the eye's azimuth about B's z axis, atan2(y, x), in [0, 360) [deg]"
  distance_m:
    type: double
    default: 0.0
    doc: "the eye's horizontal distance from B's z axis [m]"
  height_m:
    type: double
    default: 0.0
    doc: "the eye's z in B [m]"
  latency_s:
    type: double
    default: 0.0
    doc: "capture to perception [s]"
  calibration_translation_m:
    type: double
    default: 0.0
    doc: "|translation of the calibration error ΔX| (drawn) [m]"
  calibration_rotation_deg:
    type: double
    default: 0.0
    doc: "rotation angle of ΔX (drawn) [deg]"
  redraws:
    type: int
    default: 0
    doc: "poses refused by the coverage rule before this one"

CellPerson:
  rotation_deg:
    type: double
    default: 0.0
    doc: "the script's rotation about B's z axis, in [0, 360) [deg]"
  start_azimuth_deg:
    type: double
    default: 0.0
    doc: "the feet centre's azimuth at t = 0 about B's z axis, in [0, 360) [deg]"
  body_speed_mps:
    type: double
    default: 0.0
    doc: "body speed drawn [m/s]"
  lead_s:
    type: double
    default: 0.0
    doc: "idle lead-in before the first motion [s]"
  peak_body_speed_mps:
    type: double
    default: 0.0
    doc: "measured over the run: the feet centre's peak [m/s]"
  peak_hand_speed_mps:
    type: double
    default: 0.0
    doc: "measured over the run: the faster hand's peak [m/s]"

CellDraw:
  cameras:
    type: std::vector<CellCamera>
    doc: "the cameras drawn"
  people:
    type: std::vector<CellPerson>
    doc: "the people drawn"
  occlusion:
    type: bool
    default: true
    doc: "the occlusion map was on"
