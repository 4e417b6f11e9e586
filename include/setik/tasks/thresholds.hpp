#pragma once
// Thresholds of a scalar set-based task (docs/design.md §2), ordered on the real line:
//   σ_m < σ_s,l < σ_a,l ≤ … ≤ σ_a,u < σ_s,u < σ_M,   σ_a,l = σ_s,l + ε,  σ_a,u = σ_s,u − ε.
// σ_m/σ_M: physical limits, σ_s: safety thresholds (the value the task is driven to when it is
// inserted), σ_a: activation thresholds (the task is "in its zone" beyond them).
// A one-sided task leaves the other side at ±infinity.
#include <limits>
#include <string>
#include <tuple>

#include "setik/fields.hpp"

namespace setik {

// Which side of its valid set a set-based task is on.
enum class ZoneSide { None, Lower, Upper };
const char* toString(ZoneSide side);

struct Thresholds {
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  #include "setik/tasks/fields/Thresholds.inc"  // members and fields() from schema/tasks/thresholds.yaml

  bool hasLower() const { return safety_lower > -kInf; }
  bool hasUpper() const { return safety_upper < kInf; }
  double activationLower() const { return safety_lower + epsilon; }  // σ_a,l
  double activationUpper() const { return safety_upper - epsilon; }  // σ_a,u

  // The side whose activation threshold σ is beyond (σ ≤ σ_a,l or σ ≥ σ_a,u), else None.
  ZoneSide zone(double sigma) const;
  // Safety threshold of a side (the desired value when inserted).
  double safety(ZoneSide side) const { return side == ZoneSide::Upper ? safety_upper : safety_lower; }

  // Throws setik::Error("<source>", "<field>.<member>", reason) unless the ordering above
  // holds, ε > 0, at least one side exists and all finite values are finite numbers.
  void validate(const std::string& source, const std::string& field) const;

  static Thresholds lowerOnly(double physical, double safety, double epsilon);
  static Thresholds upperOnly(double safety, double physical, double epsilon);
  static Thresholds twoSided(double physical_lower, double safety_lower, double safety_upper,
                             double physical_upper, double epsilon);
};

}  // namespace setik
