#pragma once
// Recorder — the per-step log of a run and the summary of what the controller and perception
// did (the Judge fills the judged part). Every log column is declared once, by name, with the
// value it records (recorder.cpp); the CSV header and the rows come from that one list. Codes
// (status, supervisor state and reasons, the pushed task) are written to CSV as names.
#include <Eigen/Core>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "setik/control/control_io.hpp"
#include "setik/control/controller.hpp"
#include "setik/online/goal_tracker.hpp"
#include "setik/sim/run_log.hpp"
#include "setik/sim/run_summary.hpp"
#include "setik/sim/scenario.hpp"
#include "setik/sim/separation.hpp"

namespace setik::sim {

// What one control step produced: the recorder's input.
struct StepRecord {
  double t_s = 0.0;
  Status status = Status::Ok;
  const Eigen::VectorXd* q = nullptr;        // true joint positions [rad]
  const ControlOutput* output = nullptr;     // command and diagnostics
  Eigen::Vector3d p_B_ee = Eigen::Vector3d::Zero();  // goal point [m]
  Eigen::Vector3d p_B_target = Eigen::Vector3d::Zero();
  int waypoint_visit = 0;                    // index of the current visit
  std::span<const ObstacleInput> obstacles;  // held perception results (base frame)
  std::span<const Eigen::Vector3d> p_B_control_points;  // true positions [m]
  std::span<const double> true_distances_m;  // judge: true distance to the nearest solid
  const Separation* separation = nullptr;    // judge: arm–person separation and closest pair
  double approach_mps = 0.0;                 // judge: arm's closest point toward the person
  double solver_us = 0.0;
};

class Recorder {
 public:
  Recorder(const Scenario& scenario, const Controller& controller, bool keep_log, long expected_steps,
           RunSummary& summary);

  void record(const StepRecord& step, RunSummary& summary);
  const RunLog& log() const { return log_; }
  std::span<const double> solverTimesUs() const { return solver_us_; }

 private:
  void column(std::string_view name, std::function<double()> value, CellText text = {});

  const Controller& ctrl_;
  bool keep_log_;
  RunLog log_;
  std::vector<std::function<double()>> values_;  // one per log column
  std::vector<std::string> names_;
  std::vector<CellText> text_;                   // one per log column (empty: a number)
  StepRecord step_;                              // the step being recorded (read by values_)
  std::vector<double> perceived_m_;              // per control point, this step
  std::vector<double> solver_us_;
};

}  // namespace setik::sim
