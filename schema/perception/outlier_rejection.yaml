# The fields of the structs of setik/perception/outlier_rejection.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

OutlierRejectionOptions:
  enabled:
    type: bool
    default: true
    doc: "drop depth pixels too few neighbours support"
  window_radius_px:
    type: int
    default: 1
    doc: "1: 3×3 window, 2: 5×5 (1..3)"
  min_neighbours:
    type: int
    default: 2
    doc: "supporting neighbours needed, of the window's other pixels (1..(2r+1)²−1)"
  depth_tolerance_m:
    type: double
    default: 0.02
    doc: "similar depth: |d_n − d| <= this + per_m · d [m]"
  depth_tolerance_per_m:
    type: double
    default: 0.03
    doc: "plus this per metre of depth (noise grows with depth) [m/m]"
