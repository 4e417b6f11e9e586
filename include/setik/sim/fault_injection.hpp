#pragma once
// Fault injection for simulation runs (issue 5): applies a FaultSpec (fault_spec.hpp, the
// scenario's `faults:` section) through RunHooks without touching the loop.
#include <Eigen/Geometry>
#include <cstdint>

#include "setik/sim/fault_spec.hpp"
#include "setik/sim/simulation_run.hpp"

namespace setik::sim {

Eigen::Isometry3d applyCalibrationError(const Eigen::Isometry3d& X_BC, const CalibrationError& error);

// Wraps `hooks` (keeping any callbacks already there, which run first) with the faults.
// Each call gets its own state: use one installation per SimulationRun.
void installFaults(const FaultSpec& faults, std::uint64_t seed, int num_cameras, RunHooks& hooks);

}  // namespace setik::sim
