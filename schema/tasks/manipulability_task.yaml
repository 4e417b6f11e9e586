# The fields of the structs of setik/tasks/manipulability_task.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

ManipulabilityTaskConfig:
  name:
    type: std::string
    default: '"manipulability"'
    field: nameField
  link:
    type: std::string
    doc: "chain link whose Jacobian J gives w = sqrt(det(J Jᵀ)); empty = the tip link"
  position_only:
    type: bool
    default: false
    doc: "w of the 3×n position rows of J (false: of the whole 6×n J)"
  physical_minimum:
    type: double
    default: 0.0
    doc: "σ_m: the w that must never be reached (units of w), >= 0"
  safety_minimum:
    type: double
    default: 0.02
    doc: "σ_s: the w the task restores when inserted (units of w), > σ_m"
  epsilon:
    type: double
    default: 0.01
    doc: "the activation band above σ_s (units of w), > 0"
  gradient:
    type: GradientMethod
    default: GradientMethod::Analytic
    own_yaml: true
    doc: "how ∂w/∂q is computed: analytic (revolute joints only) or finite_difference (YAML: `gradient: analytic | finite_difference`)"
  fd_step_rad:
    type: double
    default: 1e-6
    doc: "the central differences' step [rad|m], in (0, 0.1]"
  gain_per_s:
    type: double
    default: 1.0
    field: gainField
