#include "setik/sim/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "setik/yaml/field_json.hpp"

namespace setik::sim {

Stats Stats::of(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double f) {
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(f * static_cast<double>(v.size())) - 1));
    return v[i];
  };
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  s.p99 = q(0.99);
  s.max = v.back();
  return s;
}

namespace {
nlohmann::json stats(const Stats& s) { return {{"median", s.median}, {"p99", s.p99}, {"max", s.max}}; }
// {reason name: count} of the reasons that occurred (an empty object when none did).
template <typename Counts>
nlohmann::json reasonCounts(const Counts& counts) {
  nlohmann::json j = nlohmann::json::object();
  for (int b = 0; b < safety_reason::kNumSafetyReasons; ++b)
    if (counts[static_cast<std::size_t>(b)] > 0) j[safetyReasonName(b)] = counts[static_cast<std::size_t>(b)];
  return j;
}
}  // namespace

std::string RunSummary::toJson() const {
  using nlohmann::json;
  json j;
  j["scenario"] = scenario;
  j["duration_s"] = duration_s;
  j["control_rate_hz"] = control_rate_hz;
  j["perception_rate_hz"] = perception_rate_hz;
  j["control_points"] = fieldJson(control_points);
  j["joints"] = fieldJson(joints);
  j["walls"] = fieldJson(walls);
  j["waypoints"] = fieldJson(waypoints);
  j["tasks"] = fieldJson(tasks);
  j["levels"] = json::array();
  for (const auto& l : levels)
    j["levels"].push_back({{"name", l.name}, {"scaled_steps", l.scaled_steps}, {"change_steps", l.change_steps},
                           {"min_scale", l.min_scale},
                           {"mean_scale_when_scaled", l.scaled_steps > 0 ? json(l.scale_sum / static_cast<double>(l.scaled_steps)) : json(nullptr)}});
  j["stall"] = fieldsJson(stall);
  j["solver_time_us"] = stats(solver_time_us);
  j["perception_time_ms"] = stats(perception_time_ms);
  j["render_time_ms"] = stats(render_time_ms);
  j["non_finite_commands"] = non_finite_commands;
  j["control_steps"] = control_steps;
  j["frames"] = frames;
  j["wall_time_s"] = wall_time_s;
  j["real_time_factor"] = wall_time_s > 0 ? duration_s / wall_time_s : 0.0;
  j["closest_approach_s"] = closest_approach_s;
  json& js = j["safety"] = fieldsJson(safety);  // docs/safety.md
  js["reason_steps"] = reasonCounts(safety.reason_steps);
  js["stop_reasons"] = reasonCounts(safety.stop_reasons);
  j["judge"] = fieldsJson(judge);
  j["coverage"] = {{"enabled", coverage.enabled}, {"radius_m", coverage.radius_m}, {"voxel_m", coverage.voxel_m},
                   {"human_speed_mps", coverage.human_speed_mps}, {"control_points", json::array()}};
  for (const auto& c : coverage.points) {
    const double n = c.steps > 0 ? static_cast<double>(c.steps) : 1.0;
    j["coverage"]["control_points"].push_back({{"name", c.name},
                                               {"steps_unknown_fraction", static_cast<double>(c.unknown_steps) / n},
                                               {"mean_unseen_fraction", c.unseen_sum / n},
                                               {"max_unseen_fraction", c.max_unseen_fraction},
                                               {"min_unknown_distance_m", jsonNumber(c.min_unknown_distance_m)}});
  }
  return j.dump(2);
}

}  // namespace setik::sim
