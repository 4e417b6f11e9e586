#include "setik/tasks/thresholds.hpp"

#include <cmath>
#include <sstream>

#include "setik/error.hpp"

namespace setik {

const char* toString(ZoneSide side) {
  switch (side) {  // a switch, so that -Wswitch names a new side without its name
    case ZoneSide::None: return "none";
    case ZoneSide::Lower: return "lower";
    case ZoneSide::Upper: return "upper";
  }
  return "?";
}

ZoneSide Thresholds::zone(double sigma) const {
  if (hasLower() && sigma <= activationLower()) return ZoneSide::Lower;
  if (hasUpper() && sigma >= activationUpper()) return ZoneSide::Upper;
  return ZoneSide::None;
}

namespace {
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

void Thresholds::validate(const std::string& source, const std::string& field) const {
  auto fail = [&](const std::string& member, const std::string& reason) {
    throw Error(source, field.empty() ? member : field + "." + member, reason);
  };
  for (auto [v, member] : {std::pair{physical_lower, "physical_lower"}, {safety_lower, "safety_lower"},
                           {safety_upper, "safety_upper"}, {physical_upper, "physical_upper"},
                           {epsilon, "epsilon"}})
    if (std::isnan(v)) fail(member, "is NaN");
  if (!std::isfinite(epsilon) || epsilon <= 0.0)
    fail("epsilon", "must be finite and > 0, got " + num(epsilon));
  if (!hasLower() && !hasUpper()) fail("safety", "a set-based task needs a lower or an upper safety threshold");
  if (safety_lower == kInf) fail("safety_lower", "must not be +inf");
  if (safety_upper == -kInf) fail("safety_upper", "must not be -inf");
  if (hasLower() && !(physical_lower < safety_lower))
    fail("safety_lower", "must be > physical_lower (" + num(physical_lower) + "), got " + num(safety_lower));
  if (hasUpper() && !(safety_upper < physical_upper))
    fail("safety_upper", "must be < physical_upper (" + num(physical_upper) + "), got " + num(safety_upper));
  if (hasLower() && hasUpper() && !(activationLower() <= activationUpper()))
    fail("epsilon", "activation thresholds cross: safety_lower + epsilon = " + num(activationLower()) +
                        " > safety_upper - epsilon = " + num(activationUpper()));
}

// Designated initializers: the member order comes from schema/tasks/thresholds.yaml, and a
// reordered schema must not swap thresholds silently.
Thresholds Thresholds::lowerOnly(double physical, double safety, double epsilon) {
  return {.physical_lower = physical, .safety_lower = safety, .epsilon = epsilon};
}

Thresholds Thresholds::upperOnly(double safety, double physical, double epsilon) {
  return {.safety_upper = safety, .physical_upper = physical, .epsilon = epsilon};
}

Thresholds Thresholds::twoSided(double physical_lower, double safety_lower, double safety_upper,
                                double physical_upper, double epsilon) {
  return {.physical_lower = physical_lower,
          .safety_lower = safety_lower,
          .safety_upper = safety_upper,
          .physical_upper = physical_upper,
          .epsilon = epsilon};
}

}  // namespace setik
