# The fields of the structs of setik/tasks/thresholds.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

Thresholds:
  physical_lower:
    type: double
    default: "-kInf"
    doc: "σ_m: the lower physical limit (−inf: none)"
  # σ_s,l  (−inf: no lower side)
  safety_lower:
    type: double
    default: "-kInf"
    doc: "σ_s,l: the lower safety threshold (−inf: no lower side)"
  # σ_s,u  (+inf: no upper side)
  safety_upper:
    type: double
    default: kInf
    doc: "σ_s,u: the upper safety threshold (+inf: no upper side)"
  physical_upper:
    type: double
    default: kInf
    doc: "σ_M: the upper physical limit (+inf: none)"
  # activation band width ε > 0 (same units as σ)
  epsilon:
    type: double
    default: 0.0
    doc: "ε: the activation band inside the safety thresholds, > 0 (units of σ)"
