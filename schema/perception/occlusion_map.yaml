# The fields of the structs of setik/perception/occlusion_map.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

OcclusionMapOptions:
  enabled:
    type: bool
    default: false
    doc: "the occlusion map on (opt-in: see docs/design.md)"
  voxel_m:
    type: double
    default: 0.05
    doc: "voxel side [m]"
  human_speed_mps:
    type: double
    default: 2.0
    doc: "growth of the possible region (ISO 13855 hand speed) [m/s]"
  person_reach_m:
    type: double
    default: 0.85
    doc: "hidden space a seen person's surface can reach into (ISO 13855 C) [m]"
  free_margin_m:
    type: double
    default: 0.02
    doc: "a voxel is free when its far side is this much in front of the pixels [m]"
  foreground_tolerance_m:
    type: double
    default: 0.05
    doc: "a depth nearer than the static depth by more than this is foreground [m]"
  foreground_tolerance_per_m:
    type: double
    default: 0.02
    doc: "plus this per metre of depth [m/m]"
