# The fields of the structs of setik/online/perception_spec.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

PerceptionSpec:
  rho_m:
    type: double
    default: 0.5
    doc: "half side of the region of surveillance [m]"
  # The self-filter pads the arm's collision geometry by 3 cm: the Kinect v2's noise and the
  # calibration error put the arm's own surface in front of its model by about that much.
  self_filter:
    type: SelfFilterOptions
    init: "{.scale = 1.0, .padding_m = 0.03, .tolerance_m = 0.05}"
    doc: "the robot's own pixels removed (SelfFilterOptions)"
  outliers:
    type: OutlierRejectionOptions
    doc: "unsupported pixels ignored (OutlierRejectionOptions)"
  # Without `box`, the occlusion map's box is raised above the highest horizontal scene plane
  # below the arm (the floor).
  occlusion:
    type: OcclusionMapOptions
    doc: "the occlusion map: unseen space, fused over the cameras, remembered at human speed, treated as an obstacle (OcclusionMapOptions)"
