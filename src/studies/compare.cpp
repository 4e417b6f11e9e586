#include "setik/studies/compare.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "setik/error.hpp"
#include "setik/sim/log_columns.hpp"
#include "setik/sim/simulation_run.hpp"

namespace setik::sim {

namespace {
int needColumn(const RunLog& log, std::string_view name) {
  const int c = log.column(name);
  if (c < 0) throw Error("run log", std::string(name), "column missing (compare needs the recorder's log)");
  return c;
}
}  // namespace

ControllerRun measureRun(const Scenario& sc, const RunSummary& s, const RunLog& log, int series_rate_hz) {
  ControllerRun r;
  r.kind = sc.controller_kind;
  r.min_separation_m = s.judge.min_separation_m;
  r.violations = s.judge.violations;
  r.protective_breaches = s.judge.protective_breaches;
  r.joint_limit_steps = s.judge.joint_limit_steps;
  r.non_finite_commands = s.non_finite_commands;
  r.cycle_time_us_median = s.solver_time_us.median;
  if (sc.goal.kind == GoalSpec::Kind::Waypoints)
    r.waypoints_total = static_cast<int>(sc.goal.waypoints_B.size()) * sc.goal.laps;
  for (const auto& v : s.waypoints)
    if (v.reached_at_s) ++r.waypoints_completed;
  if (r.waypoints_total > 0 && r.waypoints_completed == r.waypoints_total && !s.waypoints.empty())
    r.completion_time_s = s.waypoints.back().reached_at_s;

  const int dof = sc.model->dof();
  std::vector<int> qdot_col;
  for (int j = 0; j < dof; ++j) qdot_col.push_back(needColumn(log, log_column::jointVelocity(sc.model->joint(j).name)));
  const int ex = needColumn(log, log_column::axis(log_column::kEndEffector, 0));
  const int ey = needColumn(log, log_column::axis(log_column::kEndEffector, 1));
  const int ez = needColumn(log, log_column::axis(log_column::kEndEffector, 2));
  const int err = needColumn(log, log_column::kGoalError), sep = needColumn(log, log_column::kJudgeSeparation);
  const double dt = 1.0 / sc.control_rate_hz;
  const long every = std::max(1L, std::lround(sc.control_rate_hz / std::max(1, series_rate_hz)));
  auto ee = [&](std::size_t k) { return Eigen::Vector3d(log.at(k, ex), log.at(k, ey), log.at(k, ez)); };
  for (std::size_t k = 0; k < log.numRows(); ++k) {
    double speed = 0.0;
    for (int c : qdot_col) speed = std::max(speed, std::abs(log.at(k, c)));
    if (log.at(k, err) > sc.goal.tolerance_m && speed < kStoppedSpeedRadPerS) r.time_held_off_goal_s += dt;
    double ee_speed = 0.0;
    if (k > 0) {
      const double step = (ee(k) - ee(k - 1)).norm();
      r.path_length_m += step;
      ee_speed = step / dt;
      for (int c : qdot_col)
        r.max_joint_accel_rad_s2 = std::max(r.max_joint_accel_rad_s2, std::abs(log.at(k, c) - log.at(k - 1, c)) / dt);
    }
    if (static_cast<long>(k) % every == 0) {
      r.t_s.push_back(static_cast<double>(k) * dt);
      r.separation_m.push_back(log.at(k, sep));
      r.ee_speed_mps.push_back(ee_speed);
    }
  }
  return r;
}

CompareResult runCompare(const std::vector<Scenario>& scenarios, const CompareOptions& opt,
                         const std::function<void(const std::string&, ControllerKind)>& progress) {
  if (opt.kinds.empty()) throw Error("compare", "kinds", "at least one controller kind");
  if (opt.sweep_runs < 0) throw Error("compare", "--sweep-runs", "must be >= 0");
  CompareResult res;
  res.seed = opt.seed;
  res.sweep_runs = opt.sweep_runs;
  for (const Scenario& base : scenarios) {
    CompareScenario cs;
    cs.name = base.name;
    cs.violation_distance_m = base.judge.violation_distance_m;
    for (ControllerKind kind : opt.kinds) {
      if (progress) progress(base.name, kind);
      Scenario sc = base;
      sc.controller_kind = kind;
      if (opt.seed) sc.seed = *opt.seed;
      RunOptions ro;
      ro.record_closest_frame = false;
      SimulationRun run(sc, ro);
      const RunSummary& summary = run.run();
      ControllerRun r = measureRun(sc, summary, run.log(), opt.series_rate_hz);
      if (opt.sweep_runs > 0) {
        SweepOptions so = opt.sweep;
        so.runs = opt.sweep_runs;
        if (opt.seed) so.seed = *opt.seed;
        r.sweep = runSweep(sc, so);
      }
      cs.controllers.push_back(std::move(r));
    }
    res.scenarios.push_back(std::move(cs));
  }
  return res;
}

std::string CompareResult::toJson() const {
  using nlohmann::json;
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["seed"] = seed ? json(*seed) : json(nullptr);
  j["sweep_runs"] = sweep_runs;
  j["stopped_speed_rad_s"] = kStoppedSpeedRadPerS;
  j["scenarios"] = json::array();
  for (const CompareScenario& cs : scenarios) {
    json s{{"name", cs.name}, {"violation_distance_m", cs.violation_distance_m}, {"controllers", json::array()}};
    for (const ControllerRun& r : cs.controllers) {
      json c{{"kind", toString(r.kind)},
             {"min_separation_m", num(r.min_separation_m)},
             {"violations", r.violations},
             {"protective_breaches", r.protective_breaches},
             {"time_held_off_goal_s", r.time_held_off_goal_s},
             {"waypoints_completed", r.waypoints_completed},
             {"waypoints_total", r.waypoints_total},
             {"completion_time_s", r.completion_time_s ? json(*r.completion_time_s) : json(nullptr)},
             {"path_length_m", r.path_length_m},
             {"max_joint_accel_rad_s2", r.max_joint_accel_rad_s2},
             {"cycle_time_us_median", r.cycle_time_us_median},
             {"joint_limit_steps", r.joint_limit_steps},
             {"non_finite_commands", r.non_finite_commands}};
      if (r.sweep)
        c["sweep"] = {{"runs", r.sweep->runs},
                      {"violations", r.sweep->violations},
                      {"breached", r.sweep->breached},
                      {"min_separation_m", num(r.sweep->judge.min_separation_m)},
                      {"first_violation_speed_mps", num(r.sweep->first_violation_speed_mps)}};
      s["controllers"].push_back(c);
    }
    j["scenarios"].push_back(s);
  }
  return j.dump(2);
}

std::string CompareResult::toMarkdown() const {
  std::ostringstream o;
  o << std::fixed;
  auto fmt = [](double x, int digits) {
    if (!std::isfinite(x)) return std::string("—");
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << x;
    return s.str();
  };
  o << "# Controllers side by side\n\n"
    << "Same scenario, seed and perceived obstacle distances for every controller; min separation "
       "and violations are the judge's (true geometry: arm surface to person; a violation is a "
       "robot-caused control step below the violation distance). Stopped: goal point off its "
       "target while every |q̇_j| < "
    << fmt(kStoppedSpeedRadPerS, 2)
    << " rad/s. Max |q̈|: of the command, from consecutive commands. Cycle: the control law's "
       "median wall time.\n";
  if (seed) o << "\nSeed: " << *seed << ".\n";
  for (const CompareScenario& cs : scenarios) {
    o << "\n## " << cs.name << "\n\n"
      << "| controller | min separation [m] | violations [steps] | held off goal [s] | waypoints | completion [s] "
         "| path [m] | max abs q̈ [rad/s²] | cycle [µs] |";
    const bool swept = !cs.controllers.empty() && cs.controllers.front().sweep.has_value();
    if (swept) o << " sweep: runs violated | sweep: min separation [m] |";
    o << "\n|---|---|---|---|---|---|---|---|---|" << (swept ? "---|---|" : "") << "\n";
    for (const ControllerRun& r : cs.controllers) {
      o << "| " << toString(r.kind) << " | " << fmt(r.min_separation_m, 3) << " | " << r.violations << " | "
        << fmt(r.time_held_off_goal_s, 2) << " | " << r.waypoints_completed << " / " << r.waypoints_total << " | "
        << (r.completion_time_s ? fmt(*r.completion_time_s, 2) : "—") << " | " << fmt(r.path_length_m, 2) << " | "
        << fmt(r.max_joint_accel_rad_s2, 1) << " | " << fmt(r.cycle_time_us_median, 1) << " |";
      if (swept && r.sweep)
        o << " " << r.sweep->violations << " / " << r.sweep->runs << " | " << fmt(r.sweep->judge.min_separation_m, 3)
          << " |";
      o << "\n";
    }
    o << "\nJudge violation distance: " << fmt(cs.violation_distance_m, 2) << " m.\n";
  }
  return o.str();
}

std::string CompareResult::seriesCsv(std::size_t index) const {
  const CompareScenario& cs = scenarios.at(index);
  std::ostringstream o;
  o << std::setprecision(9) << log_column::kTime;
  for (const ControllerRun& r : cs.controllers) o << "," << toString(r.kind) << "_separation_m," << toString(r.kind) << "_ee_speed_mps";
  o << "\n";
  std::size_t rows = 0;
  for (const ControllerRun& r : cs.controllers) rows = std::max(rows, r.t_s.size());
  for (std::size_t k = 0; k < rows; ++k) {
    const ControllerRun* with_t = nullptr;
    for (const ControllerRun& r : cs.controllers)
      if (k < r.t_s.size()) with_t = &r;
    o << with_t->t_s[k];
    for (const ControllerRun& r : cs.controllers) {
      if (k < r.t_s.size()) {
        const double d = r.separation_m[k];
        o << ",";
        if (std::isfinite(d)) o << d;
        else o << "nan";
        o << "," << r.ee_speed_mps[k];
      } else {
        o << ",nan,nan";
      }
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace setik::sim
