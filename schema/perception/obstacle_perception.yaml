# The fields of the structs of setik/perception/obstacle_perception.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

ObstaclePerceptionOptions:
  filter:
    type: SelfFilterOptions
    doc: "the self-filter (SelfFilterOptions)"
  # applied to the self-filtered frame (on by default)
  outliers:
    type: OutlierRejectionOptions
    doc: "outlier rejection on the self-filtered frame (OutlierRejectionOptions)"
  distance:
    type: DepthDistanceOptions
    doc: "depth-space distances (DepthDistanceOptions)"
