# The fields of the structs of setik/control/solver_config.hpp: scripts/generate_fields.py writes each
# struct's members and fields() from them (the script's docstring says what each key means).

SolverConfig:
  composition:
    type: Composition
    default: Composition::NullSpace
    own_yaml: true
    doc: "how the levels are composed: NullSpace (NSB, the paper's) or Recursive (YAML: nsb, null_space or recursive)"
  activation:
    type: ActivationMode
    default: ActivationMode::Bounded
    yaml: solver
    own_yaml: true
    doc: "how the inserted zone tasks are chosen: Bounded (warm-started active set, at most 2k+1 solves) or Exhaustive (2^k combinations; YAML: bounded or exhaustive)"
  # Baerlocher damping per level; false: λ = 0
  damping:
    type: bool
    default: true
    doc: "Baerlocher damping per level (false: λ = 0, plain pseudo-inverses)"
  # relative: projector row independence, DLS cutoff
  rank_tolerance:
    type: double
    default: 1e-9
    yaml: "-"
    doc: "relative tolerance of row independence in the projectors and of the damped inverse, in (0, 1e-2)"
  # ‖q̇‖_max in σ* [rad/s]; 0 = ‖velocity limits‖
  max_joint_velocity_norm_rad_s:
    type: double
    default: 0.0
    yaml: "-"
    doc: "‖q̇‖_max of the damping [rad/s], >= 0; 0 = the norm of the velocity limits"
  # above: Exhaustive falls back to Bounded
  exhaustive_max_zone_tasks:
    type: int
    default: 16
    yaml: "-"
    doc: "above this many zone tasks Exhaustive falls back to Bounded, in [0, 24]"
  # Bounded starts from the previous inserted set
  warm_start:
    type: bool
    default: true
    yaml: "-"
    doc: "Bounded starts from the previous cycle's inserted set"
  # how velocity (and position) limits are met
  limits:
    type: LimitMode
    default: LimitMode::Sns
    own_yaml: true
    doc: "how the joint box is met: Sns (saturation in the null space, level by level) or UniformScaling (one scale of the whole command, for comparison; YAML: sns or uniform_scaling)"
  control_period_s:
    type: double
    default: 0.01
    doc: "Δt of the position-limit box (q_max − q)/Δt [s], in (0, 1]"
  # A task inserted at t stays inserted until t + min_inserted_s while it is in its zone
  # (inserting is always valid): no insertion/removal chattering. 0 = off. [s]
  min_inserted_s:
    type: double
    default: 0.1
    doc: "an inserted task stays inserted at least this long while in its zone [s], >= 0; 0 = off"
  # Removal hysteresis: a task inserted in the previous cycle may be left out only if the
  # command without it moves it back toward its valid set at least at
  # removal_margin_fraction · K · ε [units of σ per s] (K its gain, ε its activation band),
  # not merely "not deeper" as for a task that was out. Without it, a task whose rest-of-command
  # rate hovers around 0 (a goal pulling gently toward a person standing still, noisy ∂σ/∂t)
  # is inserted and removed every dwell period. 0 = the plain rule.
  removal_margin_fraction:
    type: double
    default: 0.2
    doc: "an inserted task leaves only when the rest of the command moves it back at >= this fraction of K·ε, in [0, 1]; 0 = the plain rule"
  # The margin never holds a task in place for good: a task that the rest of the command has
  # moved toward its valid set (at any rate above validity_tolerance) in every cycle for
  # removal_release_s leaves under the plain rule. A lower task that wants out of the set
  # slower than the margin (a goal a few centimetres beyond it, a low gain) is then held at
  # most this long. 0 = the plain rule after one cycle. [s]
  removal_release_s:
    type: double
    default: 0.25
    doc: "... or when moved back at any rate in every cycle for this long [s], >= 0; 0 = after one cycle"
  # Stall detection (ControlOutput::stall): an equality task whose error is at least
  # stall_min_error (its σ units: m, rad) and whose reference r the command serves at less than
  # stall_progress_fraction along r ((J q̇)·r < fraction·‖r‖²) for stall_time_s is reported as
  # stalled. 0 s = off.
  stall_time_s:
    type: double
    default: 1.0
    doc: "an equality task starved this long is reported stalled [s], >= 0; 0 = no stall detection"
  stall_min_error:
    type: double
    default: 0.01
    doc: "the smallest task error that counts for a stall [σ units], >= 0"
  stall_progress_fraction:
    type: double
    default: 0.05
    doc: "starved: (J q̇)·r below this fraction of ‖r‖², in [0, 1)"
  # Validity rule tolerance: a non-inserted zone task needs J_A q̇ ≤ tol (upper side) or
  # ≥ −tol (lower side) [units of σ per s]. "= 0 is allowed" (docs/design.md §2).
  validity_tolerance:
    type: double
    default: 1e-12
    yaml: "-"
    doc: "tolerance of the validity rule [σ units/s], >= 0"
