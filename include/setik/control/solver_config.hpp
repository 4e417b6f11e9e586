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
  // YAML: these keys stand in the `controller:` mapping itself (config_yaml.hpp); the choices
  // are read by their names there, the fields without a YAML key are set in code only.
  #include "setik/control/fields/SolverConfig.inc"  // members and fields() from schema/control/solver_config.yaml
  void validate(const std::string& source, const std::string& field) const;
};

}  // namespace setik
