# The fields of the structs of setik/perception/unknown_space.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

UnknownSpaceOptions:
  max_lost_fraction:
    type: double
    default: 0.5
    doc: "fraction of the window's baseline-valid pixels lost above which the point is unknown"
  min_expected_pixels:
    type: int
    default: 500
    doc: "fewer baseline-valid pixels in the window: no judgement"
  own_pixel_radius:
    type: int
    default: 4
    doc: "r: the (2r+1)² pixels around P's own pixel"
  own_invalid_fraction:
    type: double
    default: 0.9
    doc: "fraction of the pixels around the own pixel invalid above which the point is unknown (a blocked camera: all)"
  outside_view_is_unknown:
    type: bool
    default: false
    doc: "a point no camera has in view"
