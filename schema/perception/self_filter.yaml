# The fields of the structs of setik/perception/self_filter.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

SelfFilterOptions:
  scale:
    type: double
    default: 1.0
    doc: "multiplies every dimension of each collision shape"
  padding_m:
    type: double
    default: 0.0
    doc: "then added on every surface [m]"
  tolerance_m:
    type: double
    default: 0.05
    doc: "a pixel is the robot's when its depth exceeds the virtual depth minus this [m] (realtime_urdf_filter's default)"
