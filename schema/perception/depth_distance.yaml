# The fields of the structs of setik/perception/depth_distance.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

DepthDistanceOptions:
  rho_m:
    type: double
    default: 0.5
    doc: "half side of the region of surveillance [m]"
  min_valid_depth_m:
    type: double
    default: 0.0
    doc: "depths at or below this are invalid [m]"
  max_valid_depth_m:
    type: double
    default: std::numeric_limits<double>::infinity()
    doc: "depths above this are invalid [m]"
  # the shadow rule: see the comment at the top of setik/perception/depth_distance.hpp
  shadows_from_any_depth:
    type: bool
    default: true
    doc: "an occluder nearer than the point's depth minus ρ still casts its shadow"
