#pragma once
// SolverConfig — options of the set-based task-priority solver.
#include <string>
#include <string_view>
#include <tuple>

#include "setik/fields.hpp"

namespace setik {

// How the levels are composed (docs/design.md §2).
enum class Composition {
  NullSpace,  // NSB (default, the paper's): q̇ = q̇_1 + N_{1,1} q̇_2 + … + N_{1,h−1} q̇_h
  Recursive,  // q̇_k = q̇_{k−1} + (J_k N_{1,k−1})^# (σ̇_d,k + K_k σ̃_k − J_k q̇_{k−1})
};

// How the set of inserted zone tasks is chosen each cycle.
enum class ActivationMode {
  // Reference: try the 2^k combinations of the k zone tasks, preferring fewer insertions,
  // ties broken by priority (among sets of equal size the one whose sorted priority ranks
  // are lexicographically smallest, i.e. that inserts the higher-priority tasks, first);
  // take the first valid one. Falls back to Bounded when k > exhaustive_max_zone_tasks.
  Exhaustive,
  // Incremental active set warm-started from the previous cycle's inserted set (restricted
  // to the current zone tasks): (1) while the solution is invalid, insert the highest-priority
  // violator; (2) then try removing each inserted task once, lowest priority first, keeping
  // each removal that leaves the solution valid. At most 2k+1 hierarchy solves; always valid
  // (inserting every zone task is valid by definition).
  Bounded,
};

// How the joint limits are met by the command.
enum class LimitMode {
  // Saturation in the null space (HierarchySolver::setBox): level by level, in priority
  // order, joints are saturated at their box — the velocity limits, and (q_max − q)/Δt,
  // (q_min − q)/Δt from the position limits — and a level that still does not fit has only
  // its own task scaled. Whenever the higher levels fit, they are served as without limits.
  Sns,
  // The first version: the whole command scaled by min(1, min_j q̇max_j / |q̇_j|) after the
  // solve (position limits not part of it). A far-away low-priority goal then slows the
  // safety levels too. Kept for comparison.
  UniformScaling,
};

const char* toString(Composition c);
const char* toString(ActivationMode m);
const char* toString(LimitMode m);
// "sns" / "uniform_scaling".
LimitMode parseLimitMode(std::string_view text, const std::string& source, const std::string& field);
// "nsb"/"null_space"/"recursive"; "exhaustive"/"bounded". Throws setik::Error(source, field, …).
Composition parseComposition(std::string_view text, const std::string& source, const std::string& field);
ActivationMode parseActivationMode(std::string_view text, const std::string& source, const std::string& field);

struct SolverConfig {
  Composition composition = Composition::NullSpace;
  ActivationMode activation = ActivationMode::Bounded;
  bool damping = true;                  // Baerlocher damping per level; false: λ = 0
  double rank_tolerance = 1e-9;         // relative: projector row independence, DLS cutoff
  double max_joint_velocity_norm_rad_s = 0.0; // ‖q̇‖_max in σ* [rad/s]; 0 = ‖velocity limits‖
  int exhaustive_max_zone_tasks = 16;   // above: Exhaustive falls back to Bounded
  bool warm_start = true;               // Bounded starts from the previous inserted set
  LimitMode limits = LimitMode::Sns;    // how velocity (and position) limits are met
  double control_period_s = 0.01;       // Δt of the position-limit box (q_max − q)/Δt [s]
  // A task inserted at t stays inserted until t + min_inserted_s while it is in its zone
  // (inserting is always valid): no insertion/removal chattering. 0 = off. [s]
  double min_inserted_s = 0.1;
  // Removal hysteresis: a task inserted in the previous cycle may be left out only if the
  // command without it moves it back toward its valid set at least at
  // removal_margin_fraction · K · ε [units of σ per s] (K its gain, ε its activation band),
  // not merely "not deeper" as for a task that was out. Without it, a task whose rest-of-command
  // rate hovers around 0 (a goal pulling gently toward a person standing still, noisy ∂σ/∂t)
  // is inserted and removed every dwell period. 0 = the plain rule.
  double removal_margin_fraction = 0.2;
  // The margin never holds a task in place for good: a task that the rest of the command has
  // moved toward its valid set (at any rate above validity_tolerance) in every cycle for
  // removal_release_s leaves under the plain rule. A lower task that wants out of the set
  // slower than the margin (a goal a few centimetres beyond it, a low gain) is then held at
  // most this long. 0 = the plain rule after one cycle. [s]
  double removal_release_s = 0.25;
  // Stall detection (ControlOutput::stall): an equality task whose error is at least
  // stall_min_error (its σ units: m, rad) and whose reference r the command serves at less than
  // stall_progress_fraction along r ((J q̇)·r < fraction·‖r‖²) for stall_time_s is reported as
  // stalled. 0 s = off.
  double stall_time_s = 1.0;
  double stall_min_error = 0.01;
  double stall_progress_fraction = 0.05;
  // Validity rule tolerance: a non-inserted zone task needs J_A q̇ ≤ tol (upper side) or
  // ≥ −tol (lower side) [units of σ per s]. "= 0 is allowed" (docs/design.md §2).
  double validity_tolerance = 1e-12;
  void validate(const std::string& source, const std::string& field) const;

  // YAML: these keys stand in the `controller:` mapping itself (config_yaml.hpp); the choices
  // are read by their names there, the fields without a YAML key are set in code only.
  static constexpr auto fields() {
    using C = SolverConfig;
    return std::tuple{
        ownYaml(Field{"composition", &C::composition,
                      "how the levels are composed: NullSpace (NSB, the paper's) or Recursive (YAML: nsb, "
                      "null_space or recursive)"}),
        ownYaml(Field{"activation", &C::activation,
                      "how the inserted zone tasks are chosen: Bounded (warm-started active set, at most 2k+1 "
                      "solves) or Exhaustive (2^k combinations; YAML: bounded or exhaustive)"}
                    .inYaml("solver")),
        Field{"damping", &C::damping, "Baerlocher damping per level (false: λ = 0, plain pseudo-inverses)"},
        ownYaml(Field{"rank_tolerance", &C::rank_tolerance,
                      "relative tolerance of row independence in the projectors and of the damped inverse, "
                      "in (0, 1e-2)"}
                    .inYaml(kNotInYaml)),
        ownYaml(Field{"max_joint_velocity_norm_rad_s", &C::max_joint_velocity_norm_rad_s,
                      "‖q̇‖_max of the damping [rad/s], >= 0; 0 = the norm of the velocity limits"}
                    .inYaml(kNotInYaml)),
        ownYaml(Field{"exhaustive_max_zone_tasks", &C::exhaustive_max_zone_tasks,
                      "above this many zone tasks Exhaustive falls back to Bounded, in [0, 24]"}
                    .inYaml(kNotInYaml)),
        ownYaml(Field{"warm_start", &C::warm_start, "Bounded starts from the previous cycle's inserted set"}
                    .inYaml(kNotInYaml)),
        ownYaml(Field{"limits", &C::limits,
                      "how the joint box is met: Sns (saturation in the null space, level by level) or "
                      "UniformScaling (one scale of the whole command, for comparison; YAML: sns or "
                      "uniform_scaling)"}),
        Field{"control_period_s", &C::control_period_s,
              "Δt of the position-limit box (q_max − q)/Δt [s], in (0, 1]"},
        Field{"min_inserted_s", &C::min_inserted_s,
              "an inserted task stays inserted at least this long while in its zone [s], >= 0; 0 = off"},
        Field{"removal_margin_fraction", &C::removal_margin_fraction,
              "an inserted task leaves only when the rest of the command moves it back at >= this fraction "
              "of K·ε, in [0, 1]; 0 = the plain rule"},
        Field{"removal_release_s", &C::removal_release_s,
              "... or when moved back at any rate in every cycle for this long [s], >= 0; 0 = after one cycle"},
        Field{"stall_time_s", &C::stall_time_s,
              "an equality task starved this long is reported stalled [s], >= 0; 0 = no stall detection"},
        Field{"stall_min_error", &C::stall_min_error, "the smallest task error that counts for a stall [σ units], >= 0"},
        Field{"stall_progress_fraction", &C::stall_progress_fraction,
              "starved: (J q̇)·r below this fraction of ‖r‖², in [0, 1)"},
        ownYaml(Field{"validity_tolerance", &C::validity_tolerance,
                      "tolerance of the validity rule [σ units/s], >= 0"}
                    .inYaml(kNotInYaml))};
  }
};

}  // namespace setik
