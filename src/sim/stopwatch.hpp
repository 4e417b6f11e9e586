#pragma once
// Wall-clock timing of the simulator's stages (solver, perception, rendering), for the summary.
#include <chrono>

namespace setik::sim {

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
inline double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace setik::sim
