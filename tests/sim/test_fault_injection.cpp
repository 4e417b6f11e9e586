// Fault injection in closed-loop simulation: short runs of case study 1 (the arm
// travelling from Home toward p1, nobody near) with each fault of the scenario `faults:`
// section, read back from the run's log and summary. The references are physical and
// independent of the supervisor's code: the deceleration bound a_j of each joint (the URDF's
// velocity limit over the controller's acceleration time; every commanded joint speed falls by
// ≤ a_j·dt per cycle), the stop's duration and travel it allows (T = max_j v_j/a_j, v_j·T/2
// plus the arm's lag), the joint limits, finiteness, and the truth geometry that
// SimulationRun measures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "setik/control/safety_diagnostics.hpp"
#include "setik/control/status.hpp"
#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/simulation_run.hpp"
#include "support/bad_input.hpp"

namespace setik::sim {
namespace {

const std::string kCase1 = std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_1.yaml";
constexpr double kFaultStart = 2.0, kFaultEnd = 3.0;

struct Result {
  RunSummary summary;
  RunLog log;
  Scenario scenario;
  int col(const std::string& name) const {
    const int c = log.column(name);
    EXPECT_GE(c, 0) << name;
    return c;
  }
  double at(std::size_t row, const std::string& name) const { return log.at(row, col(name)); }
  double peakSpeed(std::size_t row) const {  // max |commanded q̇_j| [rad/s]
    double m = 0;
    for (const auto& j : scenario.model->joints()) m = std::max(m, std::abs(at(row, "qdot_" + j.name)));
    return m;
  }
};

Result runCase1(const std::function<void(Scenario&)>& modify, double duration = 5.0) {
  Scenario sc = loadScenario(kCase1);
  sc.duration_s = duration;
  modify(sc);
  RunOptions opt;
  opt.record_closest_frame = false;
  SimulationRun run(sc, opt);
  Result r;
  r.summary = run.run();
  r.log = run.log();
  r.scenario = sc;
  return r;
}

// "reason@first time" for every reason bit seen, and the time stopped in total.
std::string reasonsSeen(const Result& r) {
  std::uint32_t seen = 0;
  std::string out;
  double stopped_s = 0;
  for (std::size_t k = 0; k < r.log.numRows(); ++k) {
    const auto bits = static_cast<std::uint32_t>(r.at(k, "safety_reasons"));
    for (int b = 0; b < 32; ++b)
      if ((bits & (1u << b)) && !(seen & (1u << b))) {
        seen |= 1u << b;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s@%.2fs ", reasonsToString(1u << b).c_str(), r.at(k, "t_s"));
        out += buf;
      }
    const int st = static_cast<int>(r.at(k, "safety_state"));
    if (st == int(SafetyState::Stopping) || st == int(SafetyState::Holding)) stopped_s += 0.01;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "stopped %.2f s", stopped_s);
  return out + buf;
}

void expectSafe(const Result& r) {
  EXPECT_EQ(r.summary.judge.violations, 0);
  EXPECT_EQ(r.summary.judge.joint_limit_steps, 0);
  EXPECT_EQ(r.summary.non_finite_commands, 0);
  for (const auto& j : r.summary.joints) {
    EXPECT_GE(j.min_rad, j.lower_limit_rad) << j.name;
    EXPECT_LE(j.max_rad, j.upper_limit_rad) << j.name;
  }
  for (std::size_t k = 0; k < r.log.numRows(); ++k)
    for (const auto& j : r.scenario.model->joints()) ASSERT_TRUE(std::isfinite(r.at(k, "qdot_" + j.name)));
}

struct StopFigures {
  double t_detect = -1, t_zero = -1, t_resume = -1;
  double v0 = 0;          // peak commanded joint speed just before the stop [rad/s]
  double ee_travel = 0;   // end-effector travel from detection until at rest [m]
  double max_joint_travel_ratio = 0;  // joint travel / (v·(T/2 + 2dt + lag)) — must be ≤ 1
};

// A faulty frame reaches perception the camera's latency after its capture (kinect_v2: 50 ms).
double captureToUse(const Result& r) { return r.scenario.cameras.at(0).latency_s; }

// Checks the stop after kFaultStart against the deceleration bound and returns its figures.
StopFigures checkStop(const Result& r, const char* label, double max_latency_s, bool expect_resume = true) {
  StopFigures f;
  const double dt = 1.0 / r.scenario.control_rate_hz;
  const double lag = r.scenario.arm.velocity_lag_s;
  const auto& joints = r.scenario.model->joints();
  // The default stop: each joint at the controller's acceleration limit, its velocity limit
  // over acceleration_time_s (the scenario sets neither limit).
  EXPECT_EQ(r.scenario.safety.supervisor.max_deceleration_rad_s2, 0.0);
  EXPECT_EQ(r.scenario.controller.velocity_limits.size() + r.scenario.controller.acceleration_limits.size(), 0u);
  Eigen::VectorXd a(static_cast<int>(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i)
    a[static_cast<int>(i)] = joints[i].velocity / r.scenario.controller.acceleration_time_s;
  std::size_t k_detect = 0, k_zero = 0;
  for (std::size_t k = 1; k < r.log.numRows(); ++k) {
    const double t = r.at(k, "t_s");
    const int state = static_cast<int>(r.at(k, "safety_state"));
    const bool stopping = state == int(SafetyState::Stopping) || state == int(SafetyState::Holding);
    if (t < kFaultStart) {
      EXPECT_FALSE(stopping) << label << " stopped before the fault, t = " << t;
      continue;
    }
    if (stopping && f.t_detect < 0) {
      f.t_detect = t;
      k_detect = k;
      f.v0 = r.peakSpeed(k - 1);
    }
    if (f.t_detect >= 0 && f.t_zero < 0) {
      // bounded deceleration, joint by joint, direction kept
      for (std::size_t i = 0; i < joints.size(); ++i) {
        const auto& j = joints[i];
        const double prev = r.at(k - 1, "qdot_" + j.name), now = r.at(k, "qdot_" + j.name);
        EXPECT_LE(std::abs(prev - now), a[static_cast<int>(i)] * dt + 1e-9) << label << " " << j.name << " t = " << t;
        EXPECT_GE(prev * now, 0.0) << label << " direction flipped, " << j.name;
      }
      if (r.peakSpeed(k) == 0.0) {
        f.t_zero = t;
        k_zero = k;
      }
    }
    if (f.t_zero >= 0 && t < kFaultEnd) {
      EXPECT_EQ(r.peakSpeed(k), 0.0) << label << " not held at t = " << t;
    }
    if (t >= kFaultEnd && f.t_resume < 0 && state == int(SafetyState::Resuming)) f.t_resume = t;
  }
  EXPECT_GE(f.t_detect, kFaultStart) << label;
  EXPECT_LE(f.t_detect, kFaultStart + max_latency_s) << label;
  EXPECT_GT(f.v0, 0.1) << label << ": the arm was not moving, the test would prove nothing";
  EXPECT_GT(f.t_zero, 0) << label;
  // The stop's duration: the joint slowest to stop at its bound decides (uniform scale).
  double t_stop = 0;
  for (std::size_t i = 0; i < joints.size(); ++i)
    t_stop = std::max(t_stop, std::abs(r.at(k_detect - 1, "qdot_" + joints[i].name)) / a[static_cast<int>(i)]);
  EXPECT_LE(f.t_zero - f.t_detect, t_stop + dt + 1e-9) << label;
  // Travel while stopping (true q, until the lagging arm is at rest: +10 lag constants).
  const std::size_t k_rest = std::min(r.log.numRows() - 1, k_zero + static_cast<std::size_t>(10 * lag / dt) + 1);
  Eigen::Vector3d e0(r.at(k_detect, "ee_x"), r.at(k_detect, "ee_y"), r.at(k_detect, "ee_z"));
  Eigen::Vector3d e1(r.at(k_rest, "ee_x"), r.at(k_rest, "ee_y"), r.at(k_rest, "ee_z"));
  f.ee_travel = (e1 - e0).norm();
  for (const auto& j : joints) {
    // speed at the onset: the command and the lagging arm's own (from its positions)
    const double v_cmd = std::abs(r.at(k_detect - 1, "qdot_" + j.name));
    const double v_arm = std::abs(r.at(k_detect, "q_" + j.name) - r.at(k_detect - 1, "q_" + j.name)) / dt;
    const double v = std::max(v_cmd, v_arm);
    const double travel = std::abs(r.at(k_rest, "q_" + j.name) - r.at(k_detect, "q_" + j.name));
    // uniform scaling: every joint reaches zero together after t_stop, so joint j travels
    // v_j·t_stop/2, plus the rounding and the lag
    const double bound = v * (t_stop / 2 + 2 * dt + lag) + 1e-4;
    if (travel / bound > 1.0)
      std::printf("  %s: v_cmd %.4f v_arm %.4f travel %.5f bound %.5f\n", j.name.c_str(), v_cmd, v_arm, travel, bound);
    f.max_joint_travel_ratio = std::max(f.max_joint_travel_ratio, travel / bound);
  }
  EXPECT_LE(f.max_joint_travel_ratio, 1.0) << label;
  if (expect_resume) {
    EXPECT_GE(f.t_resume, kFaultEnd) << label << " did not resume";
    EXPECT_LE(f.t_resume, kFaultEnd + 0.1) << label;
    EXPECT_GT(r.peakSpeed(r.log.numRows() - 1), 0.1) << label << " not moving again at the end";
  }
  std::printf("[fault] %-22s detected %+.3f s after onset, v0 %.3f rad/s, zero after %.3f s, EE travel %.4f m, "
              "joint travel ≤ %.2f of bound, resumed %+.3f s after the fault\n",
              label, f.t_detect - kFaultStart, f.v0, f.t_zero - f.t_detect, f.ee_travel, f.max_joint_travel_ratio,
              f.t_resume - kFaultEnd);
  return f;
}

// How the supervisor learns of a fault: the camera's frames go stale (after the perception
// timeout, 0.1 s past the last frame, which is at most one frame period old at onset), or the
// next frame shows it once it is perceived (one frame period, then the capture-to-use latency).
enum class Detection { Stale, InFrame };

// Case study 1 with `fault` injected from kFaultStart to kFaultEnd: safe by the judge, and the
// arm stops within the detection's latency (plus one control period of rounding), holds and
// resumes (checkStop).
Result expectStopAndResume(const std::function<void(Scenario&)>& fault, const char* label, Detection detection) {
  Result r = runCase1(fault);
  expectSafe(r);
  const double latency_s = detection == Detection::Stale ? 0.1 + 1.0 / 30 : 1.0 / 30 + captureToUse(r);
  checkStop(r, label, latency_s + 0.011);
  return r;
}

TEST(FaultInjection, WithoutFaultsTheArmNeverStops) {
  const Result r = runCase1([](Scenario&) {});
  expectSafe(r);
  EXPECT_EQ(r.summary.safety.stops, 0);
  EXPECT_EQ(r.summary.safety.stale_steps, 0);
  EXPECT_EQ(r.summary.safety.unknown_steps, 0);
  EXPECT_GT(r.peakSpeed(static_cast<std::size_t>(kFaultStart * 100)), 0.1);  // moving at the fault time
}

TEST(FaultInjection, TheArmWaitsAtRestForTheFirstFrame) {
  // The camera's first frame is captured at t = 0 and delivered after its latency: until then
  // no control step may move the arm, and the wait is no stop.
  for (double latency : {0.05, 0.06}) {  // a timeout of 0.1 s allows latency + 1/30 s < 0.1 s
    const Result r = runCase1([&](Scenario& sc) { sc.cameras[0].latency_s = latency; }, 1.0);
    expectSafe(r);
    const double first_s = std::ceil(latency / 0.01 - 1e-9) * 0.01;  // the first step at or after delivery
    std::size_t k = 0;
    for (; k < r.log.numRows() && r.at(k, "t_s") < first_s - 1e-9; ++k) {
      EXPECT_EQ(r.peakSpeed(k), 0.0) << "t = " << r.at(k, "t_s");
      for (int j = 0; j < r.scenario.model->dof(); ++j)
        EXPECT_EQ(r.at(k, "q_" + r.scenario.model->joint(j).name), r.scenario.q0[j]) << "t = " << r.at(k, "t_s");
    }
    ASSERT_LT(k, r.log.numRows());
    EXPECT_GT(r.peakSpeed(k), 0.0) << "the arm starts with the first frame, t = " << r.at(k, "t_s");
    EXPECT_NEAR(r.summary.safety.start_wait_s, first_s, 1e-9) << latency;
    EXPECT_EQ(r.summary.safety.stops, 0);
    EXPECT_EQ(r.summary.safety.stale_steps, 0);
  }
}

TEST(FaultInjection, DroppedFramesStopHoldAndResume) {
  const Result r = expectStopAndResume([](Scenario& sc) { sc.faults.drop_windows = {{kFaultStart, kFaultEnd}}; },
                                       "dropped frames", Detection::Stale);
  EXPECT_GT(r.summary.safety.stale_steps, 0);
  EXPECT_GT(r.summary.safety.max_perception_age_s, 0.9);
}

TEST(FaultInjection, StalledCameraStopsHoldsAndResumes) {
  const Result r = expectStopAndResume([](Scenario& sc) { sc.faults.stall_windows = {{kFaultStart, kFaultEnd}}; },
                                       "stalled camera", Detection::Stale);
  EXPECT_GT(r.summary.safety.stale_steps, 0);
}

TEST(FaultInjection, BlockedCameraWithoutReturnsIsUnknownSpaceAndStops) {
  const Result r = expectStopAndResume([](Scenario& sc) { sc.faults.blocks = {{{kFaultStart, kFaultEnd}, 0.0, 1.0}}; },
                                       "blocked (no return)", Detection::InFrame);
  EXPECT_GT(r.summary.safety.unknown_steps, 0);
}

TEST(FaultInjection, BlockedCameraByAMeasuredSurfaceStops) {
  // a surface 0.6 m in front of the lens over the whole image: every control point lies in
  // its shadow (distance ≈ 0 < σ_m)
  expectStopAndResume([](Scenario& sc) { sc.faults.blocks = {{{kFaultStart, kFaultEnd}, 0.6, 1.0}}; },
                      "blocked (surface 0.6 m)", Detection::InFrame);
}

TEST(FaultInjection, NoiseBurstWithMostPixelsInvalidStops) {
  expectStopAndResume([](Scenario& sc) { sc.faults.noise_bursts = {{{kFaultStart, kFaultEnd}, 0.02, 0.8}}; },
                      "noise burst 80% invalid", Detection::InFrame);
}

TEST(FaultInjection, NoiseBurstOfDepthNoiseStaysSafe) {
  const Result r = runCase1([](Scenario& sc) { sc.faults.noise_bursts = {{{kFaultStart, kFaultEnd}, 0.05, 0.05}}; });
  expectSafe(r);
  std::printf("[fault] noise burst 5 cm / 5%% invalid: %d stops (%s)\n", r.summary.safety.stops,
              reasonsSeen(r).c_str());
}

// A jump in the measured joint state is refused by the supervisor (zero command that cycle).
// A non-finite state never reaches the controller: the control loop refuses it as the live node
// does, and computes the cycle from the previous state while that is at most
// joint_state_timeout_s (two periods) old; a longer run of bad states stops the arm
// (StateStale, zero command) until a good state arrives, then ramps up from rest.
TEST(FaultInjection, JointStateGlitchesAreRefusedNotPropagated) {
  const Result r = runCase1([](Scenario& sc) {
    sc.faults.joint_glitches = {{{2.0, 2.005}, 1, 0.3, false}, {{2.5, 2.505}, 3, 0.0, true}, {{3.0, 3.045}, 2, 0.0, true}};
  });
  expectSafe(r);
  bool jump = false, nan = false, stale = false;
  int stale_steps = 0;
  for (std::size_t k = 0; k < r.log.numRows(); ++k) {
    const double t = r.at(k, "t_s");
    const int status = static_cast<int>(r.at(k, "status"));
    if (std::abs(t - 2.0) < 1e-6) {
      EXPECT_EQ(status, int(Status::StateJump));
      EXPECT_EQ(r.peakSpeed(k), 0.0);
      EXPECT_TRUE(static_cast<unsigned>(r.at(k, "safety_reasons")) & safety_reason::kStateJump);
      jump = true;
    } else if (std::abs(t - 2.01) < 1e-6 || std::abs(t - 3.05) < 1e-6) {
      EXPECT_EQ(status, int(Status::Ok)) << "t = " << t;  // the next true state is accepted
      EXPECT_EQ(static_cast<int>(r.at(k, "safety_state")), int(SafetyState::Resuming)) << "t = " << t;
      EXPECT_LE(r.peakSpeed(k), r.scenario.safety.supervisor.max_acceleration_rad_s2 * 0.01 + 1e-9);
    } else if (std::abs(t - 2.5) < 1e-6 || std::abs(t - 3.0) < 1e-6) {
      // The bad state is refused; the previous one (0.01 s old) still drives the arm.
      EXPECT_EQ(status, int(Status::Ok)) << "t = " << t;
      EXPECT_GT(r.peakSpeed(k), 0.0) << "t = " << t;
      EXPECT_NEAR(r.peakSpeed(k), r.peakSpeed(k - 1), r.scenario.safety.supervisor.max_acceleration_rad_s2 * 0.01 + 1e-9);
      nan = true;
    } else if (std::abs(t - 3.01) < 1e-6) {
      // The previous state is exactly the timeout old: either still used or refused.
      if (status == int(Status::StateStale)) ++stale_steps;
      else EXPECT_EQ(status, int(Status::Ok));
    } else if (t > 3.015 && t < 3.045) {
      EXPECT_EQ(status, int(Status::StateStale)) << "t = " << t;  // no state for longer than the timeout
      EXPECT_EQ(r.peakSpeed(k), 0.0) << "t = " << t;
      stale = true;
      ++stale_steps;
    } else if (t < captureToUse(r) - 1e-9) {  // before the first frame
      EXPECT_EQ(static_cast<int>(r.at(k, "safety_state")), int(SafetyState::Waiting)) << "t = " << t;
    } else {
      EXPECT_EQ(status, int(Status::Ok)) << "t = " << t;
    }
  }
  EXPECT_TRUE(jump && nan && stale);
  EXPECT_GE(stale_steps, 3);
  EXPECT_LE(stale_steps, 4);
  EXPECT_EQ(r.summary.safety.refused_steps, 1 + stale_steps);
}

TEST(FaultInjection, RandomFrameDropsAreDeterministicAndSafe) {
  auto mod = [](Scenario& sc) { sc.faults.drop_probability = 0.4; };
  const Result a = runCase1(mod, 4.0), b = runCase1(mod, 4.0);
  expectSafe(a);
  ASSERT_EQ(a.log.numRows(), b.log.numRows());
  for (std::size_t k = 0; k < a.log.numRows(); ++k)
    for (int c = 0; c < a.log.numColumns(); ++c) {
      if (a.log.columns()[static_cast<std::size_t>(c)] == "solver_us") continue;  // wall time
      const double x = a.log.at(k, c), y = b.log.at(k, c);
      ASSERT_TRUE((std::isnan(x) && std::isnan(y)) || x == y) << a.log.columns()[static_cast<std::size_t>(c)];
    }
  EXPECT_LT(a.summary.frames, static_cast<long>(4.0 * 30 * 0.8));  // frames were dropped
  std::printf("[fault] 40%% random drops over 4 s: %ld frames, %d stops, %ld stale steps\n", a.summary.frames,
              a.summary.safety.stops, a.summary.safety.stale_steps);
}

TEST(FaultInjection, CalibrationErrorStaysSafe) {
  for (const auto& [t_m, r_deg] : {std::pair{0.005, 0.25}, std::pair{0.01, 0.5}, std::pair{0.02, 1.0}, std::pair{0.05, 3.0}, std::pair{0.10, 5.0}}) {
    const Result r = runCase1([t_m = t_m, r_deg = r_deg](Scenario& sc) {  // clang 14: bindings are not captured
      sc.faults.calibration.translation_m = Eigen::Vector3d(t_m, 0, 0);
      sc.faults.calibration.rotation_deg = Eigen::Vector3d(0, r_deg, 0);
    });
    expectSafe(r);
    // up to 1 cm / 0.5°, inside the self-filter's 3 cm padding: the arm works normally;
    // beyond it, the arm sees its own edges as obstacles inside σ_m and stops (safe, not useful)
    if (t_m <= 0.01) {
      EXPECT_EQ(r.summary.safety.stops, 0) << t_m;
    }
    std::printf("[fault] calibration error %.3f m / %.2f deg: %d stops (%s), min perceived %.3f m (true %.3f m) at the hand\n",
                t_m, r_deg, r.summary.safety.stops, reasonsSeen(r).c_str(), r.summary.control_points[2].min_distance_m,
                r.summary.control_points[2].min_true_distance_m);
  }
}

TEST(FaultInjection, ScenarioFaultsSectionIsParsedStrictly) {
  std::string text;
  {
    std::FILE* f = std::fopen(kCase1.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
  }
  const std::string dir = std::string(SETIK_SOURCE_DIR) + "/scenarios";
  const Scenario sc = loadScenarioFromString(text + R"(
safety: {perception_timeout_s: 0.2, max_deceleration_rad_s2: 2.0, unknown_space: {max_lost_fraction: 0.6}}
faults:
  drop_frames: {probability: 0.1, windows: [[1, 2]]}
  stall_camera: [[3, 4]]
  noise_bursts: [{t: [5, 6], sigma_m: 0.01, invalid_fraction: 0.2}]
  block_camera: [{t: [7, 8], depth_m: 0.3, coverage: 0.5}]
  joint_state: [{t: [9, 9.01], joint: 2, offset_rad: 0.5}, {t: [10, 10.01], nan: true}]
  calibration_error: {translation_m: [0.01, 0, 0], rotation_deg: [0, 0, 2]}
)", "inline.yaml", dir);
  EXPECT_DOUBLE_EQ(sc.safety.supervisor.perception_timeout_s, 0.2);
  EXPECT_DOUBLE_EQ(sc.safety.supervisor.max_deceleration_rad_s2, 2.0);
  EXPECT_DOUBLE_EQ(sc.safety.unknown_space.max_lost_fraction, 0.6);
  EXPECT_DOUBLE_EQ(sc.faults.drop_probability, 0.1);
  ASSERT_EQ(sc.faults.drop_windows.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.faults.stall_windows[0].t1_s, 4.0);
  EXPECT_DOUBLE_EQ(sc.faults.noise_bursts[0].invalid_fraction, 0.2);
  EXPECT_DOUBLE_EQ(sc.faults.blocks[0].coverage, 0.5);
  EXPECT_EQ(sc.faults.joint_glitches[0].joint, 2);
  EXPECT_TRUE(sc.faults.joint_glitches[1].nan);
  EXPECT_DOUBLE_EQ(sc.faults.calibration.rotation_deg.z(), 2.0);

  auto expectError = [&](const std::string& extra, const std::string& needle) {
    SCOPED_TRACE(extra);
    const std::string e = test_support::errorOf([&] { loadScenarioFromString(text + extra, "inline.yaml", dir); });
    EXPECT_NE(e.find(needle), std::string::npos) << e;
    EXPECT_NE(e.find("inline.yaml"), std::string::npos) << e;
  };
  expectError("faults: {drop_frames: {probability: 2}}\n", "faults.drop_frames.probability");
  expectError("faults: {dropframes: {probability: 0.1}}\n", "dropframes");
  expectError("faults: {stall_camera: [[4, 3]]}\n", "faults.stall_camera[0]");
  expectError("faults: {joint_state: [{t: [1, 2], joint: 9, offset_rad: 0.1}]}\n", "faults.joint_state[0].joint");
  expectError("faults: {block_camera: [{t: [1, 2], coverage: 0}]}\n", "coverage");
  expectError("safety: {max_deceleration_rad_s2: -1}\n", "max_deceleration_rad_s2");
  expectError("faults: {camera: 3}\n", "faults.camera");
}

}  // namespace
}  // namespace setik::sim
