// SafetySummary::add — accumulates the SafetySupervisor's per-step outcome.
#include <algorithm>
#include <cmath>

#include "setik/sim/run_summary.hpp"

namespace setik::sim {

void SafetySummary::add(double t_s, double dt_s, const SafetyDiagnostics& d) {
  using namespace safety_reason;
  if (d.state == SafetyState::Waiting) {  // the start-up wait for the first frame: not a stop
    start_wait_s += dt_s;
    return;
  }
  const bool stopped_before = last_state_stopped_;
  switch (d.state) {
    case SafetyState::Refused: ++refused_steps; break;
    case SafetyState::Stopping: ++stopping_steps; break;
    case SafetyState::Holding: ++holding_steps; break;
    case SafetyState::Resuming: ++resuming_steps; break;
    case SafetyState::Normal:
    case SafetyState::Waiting: break;
  }
  const bool stopped = d.state == SafetyState::Stopping || d.state == SafetyState::Holding;
  if (stopped && !stopped_before) {
    ++stops;
    if (!first_stop_s) first_stop_s = t_s;
    for (int b = 0; b < kNumSafetyReasons; ++b)
      if (d.reasons & (1u << b)) ++stop_reasons[static_cast<std::size_t>(b)];
  }
  for (int b = 0; b < kNumSafetyReasons; ++b)
    if (d.reasons & (1u << b)) ++reason_steps[static_cast<std::size_t>(b)];
  last_state_stopped_ = stopped;
  if (stopped) time_stopped_s += dt_s;
  if (d.reasons & kPerceptionStale) ++stale_steps;
  if (d.reasons & kObstacleUnknown) ++unknown_steps;
  if (std::isfinite(d.perception_age_s)) max_perception_age_s = std::max(max_perception_age_s, d.perception_age_s);
  else max_perception_age_s = d.perception_age_s;
}

}  // namespace setik::sim
