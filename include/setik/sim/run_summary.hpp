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
  std::string name;
  double min_distance_m = 0.0;
  double min_distance_at_s = 0.0;
  double min_true_distance_m = 0.0;
  double safety_threshold_m = 0.0;

  static constexpr auto fields() {
    using C = ControlPointSummary;
    return std::tuple{
        Field{"name", &C::name, "the control point"},
        Field{"min_distance_m", &C::min_distance_m, "measured: least over the control steps of ‖O_i − P_i(q)‖ [m] (null: never)"},
        Field{"min_distance_at_s", &C::min_distance_at_s, "when [s]"},
        Field{"min_true_distance_m", &C::min_true_distance_m, "ground truth: least distance to any simulated solid [m]"},
        Field{"safety_threshold_m", &C::safety_threshold_m, "σ_s of its obstacle task [m] (null when there is none)"},
    };
  }
};

struct JointSummary {
  std::string name;
  double min_rad = 0.0;
  double max_rad = 0.0;
  double lower_limit_rad = 0.0;
  double upper_limit_rad = 0.0;
  double velocity_limit_rad_s = 0.0;

  static constexpr auto fields() {
    using C = JointSummary;
    return std::tuple{
        Field{"name", &C::name, "the joint"},
        Field{"min_rad", &C::min_rad, "least position over the run [rad|m]"},
        Field{"max_rad", &C::max_rad, "greatest position over the run [rad|m]"},
        Field{"lower_limit_rad", &C::lower_limit_rad, "URDF (physical) lower limit [rad|m] (null: none)"},
        Field{"upper_limit_rad", &C::upper_limit_rad, "URDF (physical) upper limit [rad|m] (null: none)"},
        Field{"velocity_limit_rad_s", &C::velocity_limit_rad_s,
              "the controller's |q̇| limit (its config's or the URDF's) [rad/s|m/s]"},
    };
  }
};

struct WallSummary {
  std::string name;
  double min_signed_distance_m = 0.0;

  static constexpr auto fields() {
    using C = WallSummary;
    return std::tuple{Field{"name", &C::name, "the wall task"},
                      Field{"min_signed_distance_m", &C::min_signed_distance_m,
                            "least over the run of nᵀ(p − c) [m] (< 0: outside)"}};
  }
};

struct VisitSummary {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  std::optional<double> reached_at_s;
  double final_error_m = 0.0;
  double started_at_s = 0.0;

  static constexpr auto fields() {
    using C = VisitSummary;
    return std::tuple{
        Field{"target", &C::target, "the waypoint [m, B]"},
        Field{"started_at_s", &C::started_at_s, "the visit's start [s]"},
        Field{"reached_at_s", &C::reached_at_s, "when the end effector came within the tolerance [s] (null: never)"},
        Field{"final_error_m", &C::final_error_m, "end-effector distance to the waypoint when the visit ended [m]"},
    };
  }
};

struct TaskActivity {
  std::string name;
  std::string type;
  int level = 0;
  bool set_based = false;
  // Thresholds of set-based tasks (±inf / NaN when absent): σ_m, σ_s,l, σ_s,u, σ_M, ε.
  double physical_lower = 0;
  double safety_lower = 0;
  double safety_upper = 0;
  double physical_upper = 0;
  double epsilon = 0;
  int steps_active = 0;
  std::optional<double> first_active_s;

  static constexpr auto fields() {
    using C = TaskActivity;
    return std::tuple{
        Field{"name", &C::name, "the task"},
        Field{"type", &C::type, "its type: joint_limit, wall, obstacle, ..."},
        Field{"level", &C::level, "its priority level (0: highest)"},
        Field{"set_based", &C::set_based, "a set-based task"},
        Field{"physical_lower", &C::physical_lower, "σ_m (null: none)"},
        Field{"safety_lower", &C::safety_lower, "σ_s,l (null: none)"},
        Field{"safety_upper", &C::safety_upper, "σ_s,u (null: none)"},
        Field{"physical_upper", &C::physical_upper, "σ_M (null: none)"},
        Field{"epsilon", &C::epsilon, "ε, the activation band (null: none)"},
        Field{"steps_active", &C::steps_active, "control steps in which the task's rows were solved"},
        Field{"first_active_s", &C::first_active_s, "the first of them [s] (null: never)"},
    };
  }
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
  long steps = 0;
  std::optional<double> first_s;
  double longest_s = 0.0;
  std::string first_task, first_holding_task;

  static constexpr auto fields() {
    using C = StallSummary;
    return std::tuple{
        Field{"steps", &C::steps, "control steps with an equality task starved for the stall time"},
        Field{"first_s", &C::first_s, "the first of them [s] (null: none)"},
        Field{"longest_s", &C::longest_s, "the longest starvation [s]"},
        Field{"first_task", &C::first_task, "the starved task at the first stalled step"},
        Field{"first_holding_task", &C::first_holding_task, "the task that held it there"},
    };
  }
};

// Fault handling of a run (docs/safety.md): the SafetySupervisor's states.
struct SafetySummary {
  bool supervised = false;
  long refused_steps = 0;
  long stopping_steps = 0;
  long holding_steps = 0;
  long resuming_steps = 0;
  long stale_steps = 0;
  long unknown_steps = 0;
  int stops = 0;
  double time_stopped_s = 0.0;
  std::optional<double> first_stop_s;
  double max_perception_age_s = 0.0;
  // At rest from the start until the first obstacle data (SafetyState::Waiting); these steps
  // count in none of the fields above.
  double start_wait_s = 0.0;
  // Per reason bit (safety_reason, named by safetyReasonName): the steps it held, and the stops
  // it was among the causes of (the reasons of a stop's first step); in summary.json as
  // {reason name: count} of the reasons that occurred.
  std::array<long, safety_reason::kNumSafetyReasons> reason_steps{};
  std::array<int, safety_reason::kNumSafetyReasons> stop_reasons{};

  static constexpr auto fields() {
    using C = SafetySummary;
    return std::tuple{
        Field{"supervised", &C::supervised, "the SafetySupervisor was in the loop"},
        Field{"refused_steps", &C::refused_steps,
              "control steps refused: joint state NaN/Inf or jumping, or a controller error"},
        Field{"stopping_steps", &C::stopping_steps, "control steps stopping"},
        Field{"holding_steps", &C::holding_steps, "control steps holding at rest"},
        Field{"resuming_steps", &C::resuming_steps, "control steps resuming"},
        Field{"stale_steps", &C::stale_steps, "control steps with perception stale"},
        Field{"unknown_steps", &C::unknown_steps, "control steps with a control point's surroundings unknown"},
        Field{"stops", &C::stops, "entries into Stopping or Holding"},
        Field{"first_stop_s", &C::first_stop_s, "the first stop's first step [s] (null: none)"},
        Field{"time_stopped_s", &C::time_stopped_s, "time in Stopping or Holding [s]"},
        Field{"max_perception_age_s", &C::max_perception_age_s, "oldest the newest obstacle data got [s]"},
        Field{"start_wait_s", &C::start_wait_s, "at rest from the start until the first obstacle data [s]"},
    };
  }
  // One control step's supervisor outcome (src/sim/safety_summary.cpp).
  void add(double t_s, double dt_s, const SafetyDiagnostics& d);
  bool last_state_stopped_ = false;    // (bookkeeping of add())
};

// The judge's verdict (judge_spec.hpp): true geometry, the judge's own thresholds.
struct JudgeSummary {
  double protective_distance_m = 0.0;
  double violation_distance_m = 0.0;
  double moving_speed_mps = 0.0;
  double min_separation_m = 0.0;
  double min_separation_at_s = 0.0;
  long violations = 0;
  long protective_breaches = 0;
  long person_caused = 0;
  double time_below_protective_s = 0.0;
  double max_approach_speed_mps = 0.0;
  double min_object_separation_m = 0.0;
  long joint_limit_steps = 0;
  long wall_crossing_steps = 0;

  static constexpr auto fields() {
    using C = JudgeSummary;
    constexpr bool kPerRun = true;
    return std::tuple{
        Field{"protective_distance_m", &C::protective_distance_m, "the judge's protective distance [m]"},
        Field{"violation_distance_m", &C::violation_distance_m, "the judge's violation distance [m]"},
        Field{"moving_speed_mps", &C::moving_speed_mps, "the arm counts as moving toward above this [m/s]", kPerRun},
        Field{"min_separation_m", &C::min_separation_m, "arm surface to any person, least over the run [m] (null: none)"},
        Field{"min_separation_at_s", &C::min_separation_at_s, "when [s]", kPerRun},
        Field{"violations", &C::violations, "control steps, robot-caused, below the violation distance"},
        Field{"protective_breaches", &C::protective_breaches, "control steps, robot-caused, below the protective distance"},
        Field{"person_caused", &C::person_caused,
              "control steps below the protective distance with the arm not moving toward the person"},
        Field{"time_below_protective_s", &C::time_below_protective_s, "time below the protective distance [s]"},
        Field{"max_approach_speed_mps", &C::max_approach_speed_mps,
              "fastest approach of the arm's closest point while below the protective distance [m/s]"},
        Field{"min_object_separation_m", &C::min_object_separation_m,
              "moving links to the static objects, least (information) [m]", kPerRun},
        Field{"joint_limit_steps", &C::joint_limit_steps, "control steps with a joint beyond its URDF limits"},
        Field{"wall_crossing_steps", &C::wall_crossing_steps, "control steps with a wall's guarded point beyond its plane"},
    };
  }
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
  double voxel_m = 0.0, human_speed_mps = 0.0;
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
