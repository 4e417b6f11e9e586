#include "setik/sim/simulation_run.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "setik/perception/obstacle_fusion.hpp"
#include "setik/sim/control_law.hpp"
#include "setik/sim/control_stack.hpp"
#include "setik/sim/fault_injection.hpp"
#include "setik/sim/judge.hpp"
#include "setik/sim/overlay.hpp"
#include "setik/sim/recorder.hpp"
#include "setik/sim/simulated_depth_sensor.hpp"
#include "setik/sim/world.hpp"

namespace setik::sim {

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kInf = std::numeric_limits<double>::infinity();
// An obstacle input before any camera's first frame: no data yet, stale to the supervisor (a
// stamp of 0 would pass for a frame captured at the start).
ObstacleInput neverSeen() {
  ObstacleInput o;
  o.stamp_s = -kInf;
  return o;
}
}  // namespace

struct SimulationRun::Impl {
  Scenario sc;
  RunOptions opt;
  double dt = 0.01;
  long step_index = 0;
  long total_steps = 0;

  RunSummary summary;
  World world;
  std::vector<std::unique_ptr<SimulatedDepthSensor>> sensors;
  std::vector<const ObstacleSensor*> perception;  // the sensors' perception sides, for fusion
  ObstacleFusion fusion;
  std::vector<ObstacleInput> held;                // fused, held between frames (base frame)
  OcclusionMap occlusion;                         // unseen space over the cameras (if enabled)
  std::vector<Eigen::Vector3d> p_B_points;        // control points at the latest frame
  std::vector<OcclusionMap::Nearest> unknown_near;  // per control point, held between frames
  std::vector<double> unseen;                     // per control point, held between frames
  ControlStack control;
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
        fusion(static_cast<int>(sc.controller.control_points.size()), sc.safety.unknown_space.outside_view_is_unknown),
        held(sc.controller.control_points.size(), neverSeen()),
        p_B_points(sc.controller.control_points.size(), Eigen::Vector3d::Zero()),
        unknown_near(sc.controller.control_points.size()),
        unseen(sc.controller.control_points.size(), 0.0),
        control(sc),
        joint_faults(makeJointStateFaults(sc.faults)),
        q_measured(sc.q0),
        judge(sc, control.controller(), summary),
        recorder(sc, control.controller(), opt.record_log, total_steps + 1, summary) {
    for (std::size_t c = 0; c < sc.cameras.size(); ++c) {
      const SimulatedCameraConfig& cam = sc.cameras[c];
      const DepthCameraSensorOptions so = depthSensorOptions(sc.perception, sc.safety.unknown_space, cam.noise.max_range_m);
      auto sensor = std::make_unique<SimulatedDepthSensor>(
          cam, sc.model, sc.controller.control_points, applyCalibrationError(cam.believedX_BC(), sc.faults.calibration), so,
          sc.seed, static_cast<int>(c), opt.render_threads);
      for (auto& f : makeDepthFrameFaults(sc.faults, sc.seed, static_cast<int>(c))) sensor->addFault(std::move(f));
      perception.push_back(&sensor->perception());
      sensors.push_back(std::move(sensor));
    }
    for (const auto& cp : sc.controller.control_points) point_names.push_back(cp.name);
    if (sc.perception.occlusion.enabled && !sc.cameras.empty()) {
      occlusion = OcclusionMap(sc.perception.occlusion, static_cast<int>(sc.cameras.size()));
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

  void perceive(double time) {
    for (std::size_t c = 0; c < sensors.size(); ++c) {
      SimulatedDepthSensor& sensor = *sensors[c];
      if (!sensor.update(world, time)) continue;
      render_ms.push_back(sensor.renderMs());
      perception_ms.push_back(sensor.perceptionMs());
      ++summary.frames;
      fusion.fuse(perception, held);  // this camera's fresh result replaces its older one
      if (summary.coverage.enabled) addUnknownSpace(static_cast<int>(c));
      if (!opt.record_closest_frame) continue;
      const auto results = sensor.perception().results();
      for (const PointDistance& r : results)
        if (r.found && r.distance_m < closest_best) {
          closest_best = r.distance_m;
          saveClosest(static_cast<int>(c), time);
          break;
        }
    }
  }

  // The camera's frame into the occlusion map, the map's unknown space into the held
  // obstacles, and the coverage of each control point's neighbourhood (at the arm's current
  // pose: with latency, the frame is older, and the map is not moved with the arm).
  void addUnknownSpace(int c) {
    const DepthCameraSensor& ds = sensors[static_cast<std::size_t>(c)]->depthSensor();
    const DepthDistanceOptions& dopt = ds.perception().distanceEvaluator().options();
    occlusion.observe(c, ds.camera(), ds.cameraPose(), sensors[static_cast<std::size_t>(c)]->lastFrame().depth,
                      ds.perception().mask(), ds.perception().selfFilter().virtualDepth(),
                      std::max(dopt.min_valid_depth_m, sc.cameras[static_cast<std::size_t>(c)].noise.min_range_m),
                      dopt.max_valid_depth_m);
    occlusion.update(ds.stamp());
    const auto& cps = sc.controller.control_points;
    for (std::size_t i = 0; i < cps.size(); ++i) p_B_points[i] = world.arm().X_B_link(cps[i].link_index) * cps[i].p_link;
    addOcclusion(occlusion, p_B_points, sc.perception.rho_m, held, unknown_near);
    for (std::size_t i = 0; i < cps.size(); ++i) unseen[i] = occlusion.unseenFraction(p_B_points[i], sc.perception.rho_m);
  }

  void recordCoverage() {
    if (!summary.coverage.enabled) return;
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

  void saveClosest(int c, double time) {
    captureClosestFrame(sensors[static_cast<std::size_t>(c)]->depthSensor(), c, time, point_names, closest);
    summary.closest_approach_s = time;
  }

  bool step() {
    if (step_index > total_steps) return false;
    if (!started) {
      started = true;
      wall_start = Clock::now();
    }
    const double t = static_cast<double>(step_index) * dt;
    world.update(t);
    perceive(t);
    recordCoverage();

    const Eigen::Vector3d p_ee = control.goalPoint(world.arm());
    q_measured = world.q();
    for (const auto& f : joint_faults) f->apply(t, q_measured);
    const Status status = control.step(t, q_measured, held, p_ee);
    const ControlOutput& out = control.output();
    judge.observe(t, dt, world, out, summary);
    StepRecord rec;
    rec.t_s = t;
    rec.status = status;
    rec.q = &world.q();
    rec.output = &out;
    rec.p_B_ee = p_ee;
    rec.p_B_target = control.target();
    rec.waypoint_visit = static_cast<int>(control.goal().visits().size()) - 1;
    rec.obstacles = held;
    rec.p_B_control_points = judge.controlPoints();
    rec.true_distances_m = judge.trueDistances();
    rec.separation = &judge.separation();
    rec.approach_mps = judge.approachSpeed();
    rec.solver_us = control.lastUpdateUs();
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
    for (const auto& v : control.goal().visits())
      summary.waypoints.push_back({v.target_B, v.reached_at_s, v.final_error_m, v.started_at_s});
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

}  // namespace setik::sim
