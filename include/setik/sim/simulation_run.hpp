#pragma once
// SimulationRun — one closed-loop run of a Scenario with all of setik in the loop:
//
//   every control period (1 / control_rate_hz):
//     if a camera's frame is due: render the world (scene + people + the arm's VISUAL
//       geometry) with its noise → SelfFilter (robot's collision geometry) →
//       DepthDistanceEvaluator per control point → fuse over cameras; the closest obstacle
//       point O_i is then HELD in the base frame until the next frame (DESIGN.md §1);
//     goal tracker → Controller::update (σ_i = ‖O_i − P_i(q)‖ recomputed every cycle)
//       → ArmSimulator integrates q̇ → one row of the log.
//
// Deterministic: the same scenario and seed give the same run, bit for bit (no global state;
// several runs may execute in parallel threads). Fault injection and sweeps (issue 5) plug in
// through RunHooks without touching the loop.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "setik/control/control_io.hpp"
#include "setik/perception/depth_distance.hpp"
#include "setik/render/image.hpp"
#include "setik/sim/run_log.hpp"
#include "setik/sim/run_summary.hpp"
#include "setik/sim/scenario.hpp"

namespace setik::sim {

// Optional callbacks at fixed points of the loop (all may be empty).
struct RunHooks {
  // Return true to drop camera `camera`'s frame number `frame` (captured at t) before
  // perception: the previous distances stay held.
  std::function<bool(int camera, std::uint64_t frame, double t_s)> drop_frame;
  // Modify the (noisy) depth frame before the self-filter (noise bursts, blocked camera...).
  std::function<void(int camera, std::uint64_t frame, double t_s, DepthImage& depth)> corrupt_depth;
  // Modify the controller input just before Controller::update (stale data, bad q...).
  std::function<void(double t_s, ControlInput& input)> before_control;
};

struct RunOptions {
  // Threads per simulated camera frame (1 or 2: the image halves are rendered in parallel;
  // see SimulatedDepthCamera). Deterministic either way. Sweeps running several runs at once
  // keep 1; on a loaded machine 2 is slower (measured: README).
  int render_threads = 1;
  bool record_log = true;            // keep the per-step log
  bool record_closest_frame = true;  // keep the filtered frame of the closest approach
  // Called now and then with the fraction done in [0, 1] (from the run's thread).
  std::function<void(double fraction)> progress;
  RunHooks hooks;
};

// The filtered depth frame at the closest measured approach, for the overlay figure.
struct ClosestFrame {
  bool valid = false;
  double t_s = 0.0;
  int camera = 0;
  DepthImage filtered;                    // self-filtered depth [m]
  MaskImage robot_mask;                   // 255 = robot pixel
  std::vector<std::string> names;         // per control point
  std::vector<Eigen::Vector2d> point_px;  // control point pixel (NaN when not projecting)
  std::vector<Eigen::Vector2d> closest_px;  // closest obstacle pixel (NaN when not found)
  std::vector<double> distance_m;         // inf when not found
  std::vector<PointDistance> results;     // that camera's perception results of the frame
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;
};

class SimulationRun {
 public:
  // Builds the robot, controller, cameras and perception; throws setik::Error on bad input.
  explicit SimulationRun(const Scenario& scenario, RunOptions options = {});
  ~SimulationRun();
  SimulationRun(const SimulationRun&) = delete;
  SimulationRun& operator=(const SimulationRun&) = delete;

  // One control period. Returns false once the scenario's duration has been simulated.
  bool step();
  // Steps until the end; returns the summary.
  const RunSummary& run();

  double time() const;             // simulated time [s] of the next step
  bool finished() const;
  const Scenario& scenario() const;
  const Eigen::VectorXd& q() const;
  const RunLog& log() const;
  const RunSummary& summary();     // up to now (finalised at the end of run())
  const ClosestFrame& closestFrame() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace setik::sim
