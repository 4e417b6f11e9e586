#include "setik/sim/simulation_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "setik/numeric.hpp"
#include "setik/online/joint_state_history.hpp"
#include "setik/sim/fault_injection.hpp"
#include "setik/sim/judge.hpp"
#include "setik/sim/overlay.hpp"
#include "setik/sim/recorder.hpp"
#include "setik/sim/simulated_depth_sensor.hpp"
#include "setik/sim/world.hpp"
#include "stopwatch.hpp"

namespace setik::sim {

namespace {

// The scenario as its controller kind runs it: the SafetySupervisor wraps the set-based
// Controller's obstacle avoidance, so servo_slowdown (its own halts are its safety, as in
// MoveIt Servo) and no_avoidance run without it; the judge and the summary see that.
Scenario scenarioForKind(Scenario sc) {
  if (!isSupervised(sc.controller_kind)) sc.safety.enabled = false;
  return sc;
}

// Joint states the perception's capture-time lookup can reach back to: the longest camera
// latency and 2 s more (a stalled camera re-delivers an older frame), at the control rate.
int historyCapacity(const Scenario& sc) {
  double latency = 0.0;
  for (const auto& cam : sc.cameras) latency = std::max(latency, cam.latency_s);
  return static_cast<int>(std::ceil((latency + 2.0) * sc.control_rate_hz)) + 2;
}
}  // namespace

online::OnlineConfig loopConfig(const Scenario& sc) {
  online::OnlineConfig c;
  c.source = sc.source;
  c.model = sc.model;
  c.urdf_path = sc.urdf_path;
  c.controller = sc.controller;
  c.controller_kind = sc.controller_kind;
  c.servo = sc.servo;
  c.safety = sc.safety;
  c.perception = sc.perception;
  c.goal = sc.goal;
  c.control_rate_hz = sc.control_rate_hz;
  return c;
}

struct SimulationRun::Impl {
  Scenario sc;
  RunOptions opt;
  double dt = 0.01;
  long step_index = 0;
  long total_steps = 0;

  RunSummary summary;
  World world;
  online::OnlineConfig config;
  // The robot side: the same objects the ROS node runs.
  online::ControlLoop loop;
  online::LivePerception perception;
  online::JointStateHistory history;  // the measured joint states, for capture-time lookups
  // The simulator side.
  std::vector<std::unique_ptr<SimulatedDepthSensor>> sensors;
  std::vector<std::unique_ptr<JointStateFault>> joint_faults;
  Eigen::VectorXd q_measured;
  Judge judge;
  Recorder recorder;

  ClosestFrame closest;
  std::vector<std::string> point_names;  // of the control points, for the overlay
  double closest_best = kInf;
  std::vector<double> perception_ms, render_ms;
  Clock::time_point wall_start;
  bool started = false, finalised = false;
  int last_progress = -1;

  Impl(const Scenario& s, RunOptions o)
      : sc(scenarioForKind(s)),
        opt(std::move(o)),
        dt(1.0 / sc.control_rate_hz),
        total_steps(static_cast<long>(std::llround(sc.duration_s * sc.control_rate_hz))),
        world(sc),
        config(loopConfig(sc)),
        loop(config, online::ControlLoopOptions{dt}),
        perception(config, static_cast<int>(sc.cameras.size())),
        history(*sc.model, historyCapacity(sc)),
        joint_faults(makeJointStateFaults(sc.faults)),
        q_measured(sc.q0),
        judge(sc, loop.controller(), summary),
        recorder(sc, loop.controller(), opt.record_log, total_steps + 1, summary) {
    for (std::size_t c = 0; c < sc.cameras.size(); ++c) {
      const SimulatedCameraConfig& cam = sc.cameras[c];
      auto sensor = std::make_unique<SimulatedDepthSensor>(cam, sc.seed, static_cast<int>(c), opt.render_threads);
      for (auto& f : makeDepthFrameFaults(sc.faults, sc.seed, static_cast<int>(c))) sensor->addFault(std::move(f));
      // What the calibration says, not where the camera is (a calibration error stays unseen).
      const Eigen::Isometry3d X_BC = applyCalibrationError(cam.believedX_BC(), sc.faults.calibration);
      const online::CameraIntrinsics intrinsics = sensor->intrinsics();
      if (opt.inputs.camera)
        opt.inputs.camera(static_cast<int>(c), intrinsics, X_BC, cam.noise.min_range_m, cam.noise.max_range_m, cam.name);
      perception.setCamera(static_cast<int>(c), intrinsics, X_BC, cam.noise.min_range_m, cam.noise.max_range_m, cam.name);
      sensors.push_back(std::move(sensor));
    }
    for (const auto& cp : sc.controller.control_points) point_names.push_back(cp.name);
    if (perception.occlusion()) {
      CoverageSummary& cov = summary.coverage;
      cov.enabled = true;
      cov.radius_m = sc.perception.rho_m;
      cov.voxel_m = sc.perception.occlusion.voxel_m;
      cov.human_speed_mps = sc.perception.occlusion.human_speed_mps;
      for (const auto& cp : sc.controller.control_points) cov.points.push_back({cp.name, 0, 0, 0.0, 0.0, kInf});
    }
    std::size_t frames = 0;  // every camera's frames over the run: no reallocation in the loop
    for (const auto& cam : sc.cameras) frames += static_cast<std::size_t>(sc.duration_s * cam.rate_hz) + 2;
    render_ms.reserve(frames);
    perception_ms.reserve(frames);
  }

  // The joint state a driver would publish at t: the World's, after the joint-state faults.
  void measureJoints(double t) {
    q_measured = world.q();
    for (const auto& f : joint_faults) f->apply(t, q_measured);
    if (opt.inputs.joint_state) opt.inputs.joint_state(t, q_measured);
    loop.setJointState(t, q_measured);  // a non-finite state is refused (and ages)
    history.push(t, q_measured);
  }

  // Each camera's frames due at t, perceived as the live node does: with the measured joint
  // state at the capture time, fused over the cameras into the loop's obstacle inputs.
  void perceive(double t) {
    const double max_hold_s = loop.options().joint_state_timeout_s;
    for (std::size_t c = 0; c < sensors.size(); ++c) {
      SimulatedDepthSensor& sensor = *sensors[c];
      if (sensor.update(world, t) == 0) continue;
      render_ms.push_back(sensor.renderMs());
      for (const DepthFrame& frame : sensor.delivered()) {
        ++summary.frames;
        if (opt.inputs.frame) opt.inputs.frame(static_cast<int>(c), frame, t);
        const auto t0 = Clock::now();
        const online::FrameOutcome outcome = perception.perceive(static_cast<int>(c), frame, history, max_hold_s);
        if (outcome != online::FrameOutcome::Perceived) continue;
        loop.setObstacles(perception.obstacles());
        perception_ms.push_back(msSince(t0));
        if (opt.record_closest_frame) checkClosest(static_cast<int>(c), t);
      }
    }
  }

  // Each control point's coverage as perception last saw it (held between frames).
  void recordCoverage() {
    if (!summary.coverage.enabled) return;
    const std::span<const double> unseen = perception.unseenFractions();
    const std::span<const OcclusionMap::Nearest> unknown_near = perception.unknownNear();
    for (std::size_t i = 0; i < unseen.size(); ++i) {
      CoveragePointSummary& c = summary.coverage.points[i];
      ++c.steps;
      c.unseen_sum += unseen[i];
      c.max_unseen_fraction = std::max(c.max_unseen_fraction, unseen[i]);
      if (unknown_near[i].found) {
        ++c.unknown_steps;
        c.min_unknown_distance_m = std::min(c.min_unknown_distance_m, unknown_near[i].distance_m);
      }
    }
  }

  void checkClosest(int c, double time) {
    const DepthCameraSensor& s = *perception.sensor(c);
    for (const PointDistance& r : s.results())
      if (r.found && r.distance_m < closest_best) {
        closest_best = r.distance_m;
        captureClosestFrame(s, c, time, point_names, closest);
        summary.closest_approach_s = time;
        break;
      }
  }

  bool step() {
    if (step_index > total_steps) return false;
    if (!started) {
      started = true;
      wall_start = Clock::now();
    }
    const double t = static_cast<double>(step_index) * dt;
    world.update(t);
    measureJoints(t);
    perceive(t);
    recordCoverage();

    const Status status = loop.step(t);
    const ControlOutput& out = loop.output();
    if (opt.inputs.step) opt.inputs.step(t, status, out);
    judge.observe(t, dt, world, out, summary);
    StepRecord rec;
    rec.t_s = t;
    rec.status = status;
    rec.q = &world.q();
    rec.output = &out;
    rec.p_B_ee = loop.goalPoint(world.arm());  // the true goal point (the loop sees the measured one)
    rec.p_B_target = loop.target();
    rec.waypoint_visit = loop.waypointVisit();
    rec.obstacles = std::span<const ObstacleInput>(loop.input().obstacles.data(), sc.controller.control_points.size());
    rec.p_B_control_points = judge.controlPoints();
    rec.true_distances_m = judge.trueDistances();
    rec.separation = &judge.separation();
    rec.approach_mps = judge.approachSpeed();
    rec.solver_us = loop.lastUpdateUs();
    recorder.record(rec, summary);
    world.stepArm(out.qdot, dt);
    ++step_index;
    ++summary.control_steps;
    if (opt.progress) {
      const int pct = static_cast<int>(100.0 * static_cast<double>(step_index) / static_cast<double>(total_steps + 1));
      if (pct != last_progress) {
        last_progress = pct;
        opt.progress(std::min(1.0, pct / 100.0));
      }
    }
    return step_index <= total_steps;
  }

  void fillStats() {
    summary.waypoints.clear();
    if (const GoalTracker* g = loop.waypoints())
      for (const auto& v : g->visits())
        summary.waypoints.push_back({.target = v.target_B,
                                     .reached_at_s = v.reached_at_s,
                                     .final_error_m = v.final_error_m,
                                     .started_at_s = v.started_at_s});
    summary.solver_time_us = Stats::of({recorder.solverTimesUs().begin(), recorder.solverTimesUs().end()});
    summary.perception_time_ms = Stats::of(perception_ms);
    summary.render_time_ms = Stats::of(render_ms);
  }

  void finalise() {
    if (finalised) return;
    finalised = true;
    summary.wall_time_s = started ? secondsSince(wall_start) : 0.0;
    fillStats();
  }
};

SimulationRun::SimulationRun(const Scenario& scenario, RunOptions options)
    : impl_(std::make_unique<Impl>(scenario, std::move(options))) {}
SimulationRun::~SimulationRun() = default;

bool SimulationRun::step() { return impl_->step(); }
const RunSummary& SimulationRun::run() {
  while (impl_->step()) {
  }
  impl_->finalise();
  return impl_->summary;
}
double SimulationRun::time() const { return static_cast<double>(impl_->step_index) * impl_->dt; }
bool SimulationRun::finished() const { return impl_->step_index > impl_->total_steps; }
const Scenario& SimulationRun::scenario() const { return impl_->sc; }
const Eigen::VectorXd& SimulationRun::q() const { return impl_->world.q(); }
const RunLog& SimulationRun::log() const { return impl_->recorder.log(); }
const RunSummary& SimulationRun::summary() {
  if (finished()) impl_->finalise();
  else impl_->fillStats();
  return impl_->summary;
}
const ClosestFrame& SimulationRun::closestFrame() const { return impl_->closest; }
const online::ControlLoop& SimulationRun::loop() const { return impl_->loop; }
const online::LivePerception& SimulationRun::perception() const { return impl_->perception; }

}  // namespace setik::sim
