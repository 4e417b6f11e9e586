#include "run_outputs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "figures.hpp"
#include "setik/error.hpp"
#include "setik/report/plot_script.hpp"
#include "setik/sim/overlay.hpp"

namespace setik::cli {

namespace fs = std::filesystem;

void printScenarioWarnings(const sim::Scenario& scenario) {
  for (const auto& w : scenario.warnings) std::cerr << "setik: warning: " << w << "\n";
}

void makeOutputDirectory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Error(dir, "--out", "cannot create the directory: " + ec.message());
}

void writeRunOutputs(const std::string& dir, const sim::RunLog& log, const sim::RunSummary& summary,
                     const sim::ClosestFrame& closest, bool no_plots) {
  const fs::path out(dir);
  log.writeCsv((out / "log.csv").string());
  {
    std::ofstream f(out / "summary.json");
    f << summary.toJson() << "\n";
    if (!f) throw Error((out / "summary.json").string(), "", "cannot be written");
  }
  if (closest.valid) sim::writeOverlayPng((out / "closest_approach.png").string(), closest);
  if (!no_plots) writeFigures(sim::findPlotScript(), out.string());
}

namespace {

// "name n, name n" of the reasons with a non-zero count.
template <typename Counts>
std::string reasonList(const Counts& counts) {
  std::string s;
  for (int b = 0; b < safety_reason::kNumSafetyReasons; ++b)
    if (const auto n = counts[static_cast<std::size_t>(b)]; n > 0)
      s += (s.empty() ? "" : ", ") + std::string(safetyReasonName(b)) + " " + std::to_string(n);
  return s;
}

// The SafetySupervisor's stops: how many, for how long, why; and the steps each fault held.
void printSupervisorReport(const sim::SafetySummary& s) {
  if (!s.supervised) {
    std::printf("  supervisor: off\n");
    return;
  }
  const std::string why = reasonList(s.stop_reasons);
  if (s.stops == 0) std::printf("  supervisor: no stops");
  else
    std::printf("  supervisor: %d stop%s (first at %.2f s), %.2f s stopped; stops caused by: %s", s.stops,
                s.stops == 1 ? "" : "s", s.first_stop_s.value_or(0.0), s.time_stopped_s,
                why.empty() ? "none recorded" : why.c_str());
  if (s.start_wait_s > 0) std::printf("; waited %.2f s at the start for the first frame", s.start_wait_s);
  if (s.refused_steps) std::printf("; %ld refused steps", s.refused_steps);
  const std::string held = reasonList(s.reason_steps);
  if (!held.empty()) std::printf("; steps per reason: %s", held.c_str());
  std::printf("\n");
}

}  // namespace

void printRunReport(const sim::RunSummary& summary, bool judged) {
  for (const auto& c : summary.control_points) {
    std::printf("  control point %-18s min distance %.3f m (threshold %.2f m)", c.name.c_str(), c.min_distance_m,
                c.safety_threshold_m);
    if (std::isfinite(c.min_true_distance_m)) std::printf(", true %.3f m", c.min_true_distance_m);
    std::printf("\n");
  }
  for (const auto& v : summary.waypoints)
    std::printf("  waypoint [%.2f, %.2f, %.2f] from %.1f s: %s, final error %.4f m\n", v.target.x(), v.target.y(),
                v.target.z(), v.started_at_s,
                v.reached_at_s ? ("reached at " + std::to_string(*v.reached_at_s).substr(0, 6) + " s").c_str()
                               : "not reached",
                v.final_error_m);
  const sim::JudgeSummary& j = summary.judge;
  if (judged)
    std::printf("  judge: min arm-person separation %.3f m at %.2f s; %ld violation steps (< %.2f m, arm moving toward),"
                " %ld protective breaches (< %.2f m), %ld person-caused steps, %.2f s below protective\n",
                j.min_separation_m, j.min_separation_at_s, j.violations, j.violation_distance_m, j.protective_breaches,
                j.protective_distance_m, j.person_caused, j.time_below_protective_s);
  if (j.joint_limit_steps || j.wall_crossing_steps)
    std::printf("  judge: %ld steps beyond a joint limit, %ld beyond a wall\n", j.joint_limit_steps, j.wall_crossing_steps);
  printSupervisorReport(summary.safety);
  std::printf("  solver median %.1f us; perception median %.2f ms\n", summary.solver_time_us.median,
              summary.perception_time_ms.median);
}

}  // namespace setik::cli
