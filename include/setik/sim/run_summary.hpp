#pragma once
// RunSummary — the figures of merit of one simulation run (DIR/summary.json of `setik run`).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "setik/control/safety_diagnostics.hpp"
#include "setik/fields.hpp"

namespace setik::sim {

// Median, 99th percentile and maximum of a sample (0 for an empty sample).
struct Stats {
  double median = 0.0, p99 = 0.0, max = 0.0;
  static Stats of(std::vector<double> samples);
};

struct ControlPointSummary {
  #include "setik/sim/fields/ControlPointSummary.inc"  // members and fields() from schema/sim/run_summary.yaml
};

struct JointSummary {
  #include "setik/sim/fields/JointSummary.inc"  // members and fields() from schema/sim/run_summary.yaml
};

struct WallSummary {
  #include "setik/sim/fields/WallSummary.inc"  // members and fields() from schema/sim/run_summary.yaml
};

struct VisitSummary {
  #include "setik/sim/fields/VisitSummary.inc"  // members and fields() from schema/sim/run_summary.yaml
};

struct TaskActivity {
  #include "setik/sim/fields/TaskActivity.inc"  // members and fields() from schema/sim/run_summary.yaml
};

// The joint box's effect on one priority level (LevelDiagnostics): in how many control steps
// it got less than its whole task velocity, and how much.
struct LevelScaleSummary {
  std::string name;
  long scaled_steps = 0;        // steps with scale < 1
  long change_steps = 0;        // of those, steps on the velocity-change line (scaled_change)
  double min_scale = 1.0;
  double scale_sum = 0.0;       // Σ scale over the scaled steps (mean = scale_sum / scaled_steps)
};

// Stalls (ControlOutput::stall): steps in which an equality task had been starved for the
// controller's stall time, the first such step and the longest starvation.
struct StallSummary {
  #include "setik/sim/fields/StallSummary.inc"  // members and fields() from schema/sim/run_summary.yaml
};

// Fault handling of a run (docs/safety.md): the SafetySupervisor's states.
struct SafetySummary {
  #include "setik/sim/fields/SafetySummary.inc"  // members and fields() from schema/sim/run_summary.yaml
  // Per reason bit (safety_reason, named by safetyReasonName): the steps it held, and the stops
  // it was among the causes of (the reasons of a stop's first step); in summary.json as
  // {reason name: count} of the reasons that occurred.
  std::array<long, safety_reason::kNumSafetyReasons> reason_steps{};
  std::array<int, safety_reason::kNumSafetyReasons> stop_reasons{};

  // One control step's supervisor outcome (src/sim/safety_summary.cpp).
  void add(double t_s, double dt_s, const SafetyDiagnostics& d);
  bool last_state_stopped_ = false;    // (bookkeeping of add())
};

// The judge's verdict (judge_spec.hpp): true geometry, the judge's own thresholds.
struct JudgeSummary {
  #include "setik/sim/fields/JudgeSummary.inc"  // members and fields() from schema/sim/run_summary.yaml
};

// Coverage of the cell (perception/occlusion_map.hpp), per control point over the control
// steps: how much of the point's neighbourhood (the ball of the perception radius ρ) no camera
// saw free, and how often unknown space (out of view, or possibly occupied behind the arm or
// the scene) lay within ρ. Filled only when the occlusion map is enabled.
struct CoveragePointSummary {
  std::string name;
  long steps = 0;
  long unknown_steps = 0;            // steps with unknown space within ρ
  double unseen_sum = 0.0;           // Σ over steps of the unseen fraction of the ball
  double max_unseen_fraction = 0.0;
  double min_unknown_distance_m = 0.0;  // nearest unknown space over the run (inf: never)
};
struct CoverageSummary {
  bool enabled = false;
  double radius_m = 0.0;             // ρ
  double voxel_m = 0.0;
  double human_speed_mps = 0.0;
  std::vector<CoveragePointSummary> points;
};

struct RunSummary {
  std::string scenario;
  double duration_s = 0.0;
  double control_rate_hz = 0.0;
  double perception_rate_hz = 0.0;
  std::vector<ControlPointSummary> control_points;
  std::vector<JointSummary> joints;
  std::vector<WallSummary> walls;
  std::vector<VisitSummary> waypoints;
  std::vector<TaskActivity> tasks;
  std::vector<LevelScaleSummary> levels;
  StallSummary stall;
  Stats solver_time_us;        // Controller::update wall time per control step
  Stats perception_time_ms;    // self-filter + distances per camera frame
  Stats render_time_ms;        // simulated camera (ray casting + noise) per frame
  SafetySummary safety;        // supervisor states
  JudgeSummary judge;          // safety judged on the true geometry
  CoverageSummary coverage;    // what the cameras did not see (occlusion map)
  long non_finite_commands = 0;
  long control_steps = 0;
  long frames = 0;
  double wall_time_s = 0.0;    // of the whole run
  double closest_approach_s = 0.0;  // time of the frame saved as the overlay

  std::string toJson() const;  // pretty-printed JSON (keys as in the issue, plus extras)
};

}  // namespace setik::sim
