// The live-cell components of setik/online/: the joint-state history (against the analytic
// trajectory it samples), the online configuration (the scenario files' sections, strict),
// the control loop (stale state, operator stop, goals, twist and jog teleoperation checked
// against finite differences of the arm's motion) and the perception (the self-filter uses
// the joint state at the frame's capture time, checked against rendering the arm there).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <type_traits>

#include "control_fixtures.hpp"
#include "setik/error.hpp"
#include "setik/fields.hpp"
#include "setik/online/control_loop.hpp"
#include "setik/online/joint_state_history.hpp"
#include "setik/online/live_perception.hpp"
#include "setik/online/online_config.hpp"
#include "setik/online/section_yaml.hpp"
#include "setik/render/depth_renderer.hpp"
#include "support/perception_scene.hpp"

using namespace setik;
using namespace setik::online;
namespace fs = std::filesystem;

namespace {

const std::string kScenario = std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_1.yaml";

// q(t) of a smooth made-up motion (continuous joint 0 crosses the ±π wrap).
Eigen::VectorXd trajectory(double t) {
  Eigen::VectorXd q = setik::testing::jacoHome();
  for (int j = 0; j < 7; ++j) q[j] += 0.3 * std::sin(1.3 * t + j);
  return q;
}

// Case study 1's hierarchy without the obstacle level (no camera needed) and a given goal.
OnlineConfig configWithGoal(const std::string& goal_yaml, const std::string& extra = "") {
  const std::string yaml = R"(
control_rate_hz: 100
controller:
  solver: bounded
  control_points: paper
  hierarchy:
    - name: joint_limits
      tasks:
        - {type: joint_limit, joints: [j2s7s300_joint_2, j2s7s300_joint_4, j2s7s300_joint_6],
           safety_margin_rad: 0.05, epsilon_rad: 0.05}
    - name: end_effector
      tasks:
        - {type: position, name: ee_position, gain_per_s: 1.0}
)" + extra + goal_yaml + "\nsafety: {perception_timeout_s: 0.1}\n";
  return onlineConfigFromYaml(yaml, "test.yaml", ".", setik::testing::jaco());
}

Eigen::Vector3d tipPosition(const Eigen::VectorXd& q) {
  Kinematics kin(setik::testing::jaco());
  kin.update(q);
  return kin.X_B_tip().translation();
}

// Runs the loop with an ideal arm (q += q̇ dt) for `steps` cycles from t0, fresh state and
// fresh (empty) perception every cycle; returns the final q.
Eigen::VectorXd runArm(ControlLoop& loop, Eigen::VectorXd q, double& t, int steps) {
  for (int k = 0; k < steps; ++k) {
    loop.setJointState(t, q);
    std::vector<ObstacleInput> obstacles(loop.controller().numControlPoints());
    for (auto& o : obstacles) o.stamp_s = t;
    loop.setObstacles(obstacles);
    loop.step(t);
    q += loop.output().qdot * 0.01;
    t += 0.01;
  }
  return q;
}

}  // namespace

TEST(JointStateHistory, InterpolatesBetweenSamplesAndWrapsContinuousJoints) {
  const RobotModelPtr model = setik::testing::jaco();
  JointStateHistory h(*model, 64);
  Eigen::VectorXd q(7);
  EXPECT_EQ(h.sample(0.0, q), HistoryLookup::Empty);
  for (int k = 0; k < 100; ++k) {
    Eigen::VectorXd s = trajectory(0.01 * k);
    s[0] = std::remainder(s[0] + 1.6 * k * 0.01 * 10, 2 * std::numbers::pi);  // a wrapped continuous joint
    ASSERT_TRUE(h.push(0.01 * k, s));
  }
  EXPECT_EQ(h.size(), 64);  // a ring: the oldest were dropped
  EXPECT_DOUBLE_EQ(h.oldestTime(), 0.36);
  EXPECT_DOUBLE_EQ(h.newestTime(), 0.99);
  ASSERT_EQ(h.sample(0.555, q), HistoryLookup::Interpolated);
  const Eigen::VectorXd a = trajectory(0.55), b = trajectory(0.56);
  for (int j = 1; j < 7; ++j) EXPECT_NEAR(q[j], 0.5 * (a[j] + b[j]), 1e-12) << j;
  // Joint 0 turns ~0.16 rad per sample and was reported wrapped into (−π, π]: the result is
  // the midpoint of the unwrapped angles, modulo 2π.
  const double unwrapped = 0.5 * (a[0] + 16.0 * 0.55 + b[0] + 16.0 * 0.56);
  EXPECT_NEAR(std::remainder(q[0] - unwrapped, 2 * std::numbers::pi), 0.0, 1e-9);
  // Linear interpolation of a smooth motion: within the second-order error bound.
  for (double t = 0.4; t < 0.98; t += 0.0037) {
    ASSERT_EQ(h.sample(t, q), HistoryLookup::Interpolated);
    const Eigen::VectorXd truth = trajectory(t);
    for (int j = 1; j < 7; ++j) EXPECT_NEAR(q[j], truth[j], 0.3 * 1.69 * 0.01 * 0.01 / 8 + 1e-12) << t;
  }
  EXPECT_EQ(h.sample(0.2, q), HistoryLookup::TooOld);
  EXPECT_EQ(h.sample(1.0, q, 0.005), HistoryLookup::TooNew);
  q.setZero();
  EXPECT_EQ(h.sample(1.0, q, 0.02), HistoryLookup::Held);
  EXPECT_EQ(q[3], trajectory(0.99)[3]);
  EXPECT_FALSE(h.push(0.5, trajectory(0.5)));  // older than the newest
  Eigen::VectorXd bad = trajectory(1.0);
  bad[2] = NAN;
  EXPECT_FALSE(h.push(1.0, bad));
  EXPECT_FALSE(h.push(1.0, Eigen::VectorXd::Zero(3)));
}

// A lookup decided by stamps: states stamped after the horizon are ignored, as if not received
// yet, so the same lookup on a history that holds later states gives the same answer. The
// reference is the lookup on a history that never held them.
TEST(JointStateHistory, StatesAfterTheHorizonAreIgnored) {
  const RobotModelPtr model = setik::testing::jaco();
  const std::vector<double> stamps = {0.00, 0.01, 0.02, 0.03, 0.40, 0.41, 0.42};  // a gap after 0.03
  JointStateHistory full(*model, 16);
  for (double t : stamps) ASSERT_TRUE(full.push(t, trajectory(t)));
  Eigen::VectorXd q(7), ref(7);
  for (double t : {0.005, 0.025, 0.03, 0.035, 0.045, 0.1, 0.405})
    for (double horizon : {0.004, 0.015, 0.03, 0.2, 0.405, 0.41, 1.0})
      for (double hold : {0.0, 0.02}) {
        JointStateHistory partial(*model, 16);  // the states a node had by the horizon
        for (double s : stamps)
          if (s <= horizon) partial.push(s, trajectory(s));
        q.setConstant(7.0), ref.setConstant(7.0);
        const HistoryLookup r = full.sample(t, q, hold, horizon);
        const HistoryLookup e = partial.sample(t, ref, hold);
        ASSERT_EQ(r, e) << "t " << t << " horizon " << horizon << " hold " << hold;
        EXPECT_EQ(q, ref) << "t " << t << " horizon " << horizon;
      }
  // Without a horizon the gap is interpolated across; with the live lookup's horizon it is not.
  EXPECT_EQ(full.sample(0.2, q, 0.02), HistoryLookup::Interpolated);
  EXPECT_EQ(full.sample(0.2, q, 0.02, 0.2 + 0.02 + LivePerception::kStateWaitS), HistoryLookup::TooNew);
  EXPECT_FALSE(LivePerception::lookup(full, 0.2, 0.02, q));
  EXPECT_TRUE(LivePerception::lookup(full, 0.035, 0.02, q));  // the state at 0.40 is beyond 0.155: held
  EXPECT_EQ(q, trajectory(0.03));
}

TEST(OnlineConfig, ReadsAScenarioFileAsIs) {
  const OnlineConfig c = loadOnlineConfig(kScenario);
  EXPECT_EQ(c.model->dof(), 7);
  EXPECT_EQ(c.controller.levels.size(), 3u);
  ASSERT_TRUE(c.goal.has_value());
  EXPECT_EQ(c.goal->waypoints_B.size(), 2u);
  EXPECT_EQ(c.goal->laps, 3);
  EXPECT_DOUBLE_EQ(c.perception.self_filter.padding_m, 0.03);
  EXPECT_DOUBLE_EQ(c.control_rate_hz, 100.0);
  EXPECT_TRUE(c.safety.enabled);
  // Every shipped scenario serves as a configuration (the ignored keys follow the scenario format).
  for (const char* f : {"/scenarios/case_study_2.yaml", "/tests/data/ros_case_study_1_short.yaml"})
    EXPECT_NO_THROW(loadOnlineConfig(std::string(SETIK_SOURCE_DIR) + f)) << f;
}

TEST(OnlineConfig, TyposAndBadSectionsAreErrorsNamingTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      onlineConfigFromYaml(yaml, "x.yaml", ".", setik::testing::jaco());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string ctrl = "controller: {hierarchy: [{name: ee, tasks: [{type: position}]}]}\n";
  EXPECT_NE(message(ctrl + "safty: {}\n").find("safty"), std::string::npos);
  EXPECT_NE(message(ctrl + "perception: {rho_m: -1}\n").find("perception.rho_m"), std::string::npos);
  EXPECT_NE(message(ctrl + "goal: {task: nope, hold: true}\n").find("goal.task"), std::string::npos);
  EXPECT_NE(message(ctrl + "safety: {perception_timeout_s: 0}\n").find("perception_timeout_s"), std::string::npos);
  EXPECT_NE(message("goal: {hold: true}\n").find("controller"), std::string::npos);
  EXPECT_EQ(message(ctrl + "cameras: [{bogus: 1}]\npeople: 3\njudge: {}\n"), "no error");  // simulation-only: ignored
}

TEST(SafetySection, ReadsEveryKeyOfTheSupervisorsListIntoItsMember) {
  // The `safety:` section's reader (readSafetySpec, for scenarios and online configurations
  // alike), given every key of SafetyConfig that YAML has, each a valid value other than its
  // default, accepts them all (no unknown key, validate() passes) and returns each value in
  // its own member.
  SafetyConfig written;  // the values of the text
  std::string text;
  int keys = 0;
  forEachYamlField<SafetyConfig>([&](const auto& f) {
    using M = std::remove_cvref_t<decltype(written.*(f.member))>;
    const std::string key(f.yamlKey());
    M& v = written.*(f.member);
    if constexpr (std::is_same_v<M, bool>) {
      v = !v;
      text += key + ": " + (v ? "true" : "false") + "\n";
    } else if constexpr (std::is_integral_v<M>) {
      v = static_cast<M>(v + 1);
      text += key + ": " + std::to_string(v) + "\n";
    } else {
      static_assert(std::is_floating_point_v<M>, "a SafetyConfig field of another type: give it a value here");
      if (!std::isfinite(v)) ADD_FAILURE() << key << ": the default " << v << " has no finite value to double";
      v = v == 0 ? 0.1 : 2 * v;
      char number[32];
      std::snprintf(number, sizeof number, "%.17g", v);
      text += key + ": " + number + "\n";
    }
    ++keys;
  });
  ASSERT_GT(keys, 0);

  SafetySpec s;
  ASSERT_NO_THROW(s = setik::detail::readSafetySpec(setik::detail::YamlReader(
                      setik::detail::parseYamlText(text, "test.yaml"), "test.yaml", "safety")))
      << text;
  forEachYamlField<SafetyConfig>([&](const auto& f) {
    using M = std::remove_cvref_t<decltype(written.*(f.member))>;
    const M& got = s.supervisor.*(f.member);
    const M& want = written.*(f.member);
    if constexpr (std::is_floating_point_v<M>) {
      EXPECT_DOUBLE_EQ(got, want) << "safety." << f.yamlKey() << " in\n" << text;
    } else {
      EXPECT_EQ(got, want) << "safety." << f.yamlKey() << " in\n" << text;
    }
  });
}

TEST(ControlLoop, NoCommandFromAStaleJointState) {
  ControlLoop loop(configWithGoal("goal: {position: [0.3, -0.2, 0.5]}\n"));
  EXPECT_EQ(loop.step(0.0), Status::StateStale);  // nothing received yet
  EXPECT_TRUE(loop.output().qdot.isZero());
  double t = 0.0;
  Eigen::VectorXd q = runArm(loop, setik::testing::jacoHome(), t, 50);
  ASSERT_EQ(loop.output().status, Status::Ok);
  const double speed = loop.output().qdot.lpNorm<Eigen::Infinity>();
  ASSERT_GT(speed, 0.02);  // it moves (the goal is approached at its shaped speed)
  // The state stops arriving: fine for two control periods (the default timeout), then zero.
  const double last = t - 0.01;
  EXPECT_EQ(loop.step(last + 0.015), Status::Ok);
  EXPECT_EQ(loop.step(last + 0.020), Status::Ok);
  EXPECT_EQ(loop.step(last + 0.0201), Status::StateStale);
  EXPECT_TRUE(loop.output().qdot.isZero());
  EXPECT_EQ(loop.output().safety.state, SafetyState::Refused);
  EXPECT_TRUE(loop.output().safety.reasons & safety_reason::kStateStale);
  EXPECT_EQ(loop.step(last + 1.0), Status::StateStale);
  // A state from the future (a clock offset) is not current either.
  loop.setJointState(last + 2.0, q);
  EXPECT_EQ(loop.step(last + 1.5), Status::StateStale);
  // It comes back: the command ramps up from rest at ≤ max_acceleration_rad_s2.
  t = last + 3.0;
  loop.setJointState(t, q);
  std::vector<ObstacleInput> obstacles(3);
  for (auto& o : obstacles) o.stamp_s = t;
  loop.setObstacles(obstacles);
  EXPECT_EQ(loop.step(t), Status::Ok);
  EXPECT_LE(loop.output().qdot.lpNorm<Eigen::Infinity>(), 1.0 * 0.1 + 1e-12);  // dt clamped to 0.1 s
}

TEST(ControlLoop, PerceptionIsStaleUntilTheFirstFrame) {
  // Case study 1's hierarchy has obstacle tasks: no motion before perception has delivered,
  // even at t = 0 of the caller's clock.
  ControlLoop loop(loadOnlineConfig(kScenario));
  loop.setJointState(0.0, setik::testing::jacoHome());
  EXPECT_EQ(loop.step(0.0), Status::PerceptionStale);
  EXPECT_TRUE(loop.output().qdot.isZero());
  std::vector<ObstacleInput> obstacles(3);
  for (auto& o : obstacles) o.stamp_s = 0.005;
  loop.setObstacles(obstacles);
  loop.setJointState(0.01, setik::testing::jacoHome());
  EXPECT_EQ(loop.step(0.01), Status::Ok);
}

TEST(ControlLoop, OperatorStopIsImmediateAndHeld) {
  ControlLoop loop(configWithGoal("goal: {position: [0.3, -0.2, 0.5]}\n"));
  double t = 0.0;
  Eigen::VectorXd q = runArm(loop, setik::testing::jacoHome(), t, 1);
  for (int k = 0; k < 100 && loop.output().qdot.norm() <= 0.05; ++k) q = runArm(loop, q, t, 1);  // up to speed
  ASSERT_GT(loop.output().qdot.norm(), 0.05);
  loop.requestStop(true);
  q = runArm(loop, q, t, 20);
  EXPECT_TRUE(loop.output().qdot.isZero());
  EXPECT_EQ(loop.output().status, Status::Stopping);
  EXPECT_TRUE(loop.output().safety.reasons & safety_reason::kStopRequested);
  loop.requestStop(false);
  q = runArm(loop, q, t, 1);
  EXPECT_GT(loop.output().qdot.norm(), 0.0);
  EXPECT_LE(loop.output().qdot.lpNorm<Eigen::Infinity>(), 1.0 * 0.01 + 1e-12);
}

TEST(ControlLoop, WaypointsFromTheConfigurationAreVisited) {
  ControlLoop loop(configWithGoal(
      "goal: {waypoints: {points: [[0.3, -0.2, 0.5], [0.25, -0.25, 0.55]], tolerance_m: 0.005, dwell_s: 0.2}}\n"));
  double t = 0.0;
  const Eigen::VectorXd q = runArm(loop, setik::testing::jacoHome(), t, 1500);
  ASSERT_NE(loop.waypoints(), nullptr);
  ASSERT_EQ(loop.waypoints()->visits().size(), 2u);
  for (const auto& v : loop.waypoints()->visits()) EXPECT_TRUE(v.reached_at_s.has_value());
  EXPECT_LT((tipPosition(q) - Eigen::Vector3d(0.25, -0.25, 0.55)).norm(), 0.005);
  EXPECT_EQ(loop.goalSource(), GoalSource::Configured);
}

TEST(ControlLoop, TwistMovesTheEndEffectorAtTheCommandedVelocityThenStopsAfterTheTimeout) {
  ControlLoop loop(configWithGoal(""));  // no goal section: hold the initial position
  double t = 0.0;
  Eigen::VectorXd q = runArm(loop, setik::testing::jacoHome(), t, 100);
  const Eigen::Vector3d p0 = tipPosition(q);
  EXPECT_LT((p0 - tipPosition(setik::testing::jacoHome())).norm(), 1e-9);  // held still
  const Eigen::Vector3d v(0.05, -0.02, 0.03);  // [m/s]
  for (int k = 0; k < 150; ++k) {  // 1.5 s of 100 Hz twists
    loop.setTwist(t, v, Eigen::Vector3d::Zero());
    q = runArm(loop, q, t, 1);
  }
  EXPECT_EQ(loop.goalSource(), GoalSource::Twist);
  // Velocity of the end effector over the last 0.5 s by finite differences of its position.
  const Eigen::Vector3d pa = tipPosition(q);
  for (int k = 0; k < 50; ++k) {
    loop.setTwist(t, v, Eigen::Vector3d::Zero());
    q = runArm(loop, q, t, 1);
  }
  const Eigen::Vector3d measured = (tipPosition(q) - pa) / 0.5;
  EXPECT_LT((measured - v).norm(), 0.02 * v.norm()) << measured.transpose();
  // No more twists: the arm stops within the 0.1 s timeout (plus the gain's settling).
  const Eigen::Vector3d at_last = tipPosition(q);
  q = runArm(loop, q, t, 10);   // within the timeout: still moving
  EXPECT_GT((tipPosition(q) - at_last).norm(), 0.5 * 0.1 * v.norm());
  q = runArm(loop, q, t, 2);
  const Eigen::Vector3d at_stop = tipPosition(q);
  q = runArm(loop, q, t, 300);
  EXPECT_LT((tipPosition(q) - at_stop).norm(), 0.002);
}

TEST(ControlLoop, JointJogIsFollowedUnderTheHierarchy) {
  // With a posture task below the end effector, a jog is followed joint by joint.
  ControlLoop loop(configWithGoal("", "    - name: posture\n      tasks: [{type: posture}]\n"));
  double t = 0.0;
  Eigen::VectorXd q = runArm(loop, setik::testing::jacoHome(), t, 20);
  Eigen::VectorXd jog = Eigen::VectorXd::Zero(7);
  jog << 0.1, 0.0, -0.05, 0.0, 0.1, 0.0, 0.2;  // joints 2, 4, 6 (limited) stay
  // The goals ramp up at the shaped acceleration; then the joints move at the jog's rates:
  // measured over the second half second by finite differences.
  Eigen::VectorXd q_a = q;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(loop.setJointJog(t, jog));
    q = runArm(loop, q, t, 1);
    if (k == 49) q_a = q;
  }
  EXPECT_EQ(loop.goalSource(), GoalSource::JointJog);
  EXPECT_LT(((q - q_a) / 0.5 - jog).lpNorm<Eigen::Infinity>(), 0.01) << ((q - q_a) / 0.5).transpose();
  EXPECT_FALSE(loop.setJointJog(t, Eigen::VectorXd::Zero(3)));  // wrong size: refused
}

// The arm seen by a Kinect-sized camera from the side at q_a, the frame perceived when the arm
// has moved on to q_b.
struct MovedArmScene {
  Eigen::VectorXd q_a = setik::testing::jacoHome(), q_b = movedOn(q_a);
  CameraIntrinsics in{512, 424, 366.38, 367.14, 255.65, 203.98, {}};
  Eigen::Isometry3d X_BC = sim::lookAt({2.1, 0.6, 1.1}, {-0.1, 0.55, 0.45});
  DepthRenderer renderer{CameraModel(in.width, in.height, in.fx, in.fy, in.cx, in.cy)};
  Kinematics kin;
  explicit MovedArmScene(const RobotModelPtr& model) : kin(model) { kin.update(q_a); }
  // Begins a frame with the arm (at q_a) in it.
  void beginWithArm() {
    renderer.begin();
    test_support::drawRobot(renderer, kin, X_BC.inverse(), /*visual=*/true);
  }
  static Eigen::VectorXd movedOn(Eigen::VectorXd q) {
    q[0] += 0.35;
    q[1] -= 0.3;
    return q;
  }
};

TEST(LivePerception, TheSelfFilterUsesTheJointStateAtCaptureTime) {
  // The camera saw the arm at q_a; by the time the frame is perceived the arm is at q_b.
  // Perceived at q_a the arm is filtered out and nothing is near the control points; at q_b
  // (what "the newest joint state" would give) the arm's own pixels read as obstacles.
  const OnlineConfig config = loadOnlineConfig(kScenario);
  const RobotModelPtr model = config.model;
  MovedArmScene scene(model);
  scene.beginWithArm();
  scene.renderer.finish();
  DepthFrame frame;
  frame.depth = scene.renderer.depth();
  frame.capture_time_s = 1.005;

  JointStateHistory history(*model);
  ASSERT_TRUE(history.push(0.99, scene.q_a));
  ASSERT_TRUE(history.push(1.02, scene.q_a));  // the arm was at q_a around the capture time
  ASSERT_TRUE(history.push(1.30, scene.q_b));  // and at q_b when the frame is perceived

  LivePerception perception(config, 1);
  EXPECT_EQ(perception.perceive(0, frame, history, 0.0), FrameOutcome::NoCamera);
  EXPECT_TRUE(perception.setCamera(0, scene.in, scene.X_BC, 0.5, 4.5));
  EXPECT_FALSE(perception.setCamera(0, scene.in, scene.X_BC, 0.5, 4.5));  // unchanged: not rebuilt
  EXPECT_TRUE(perception.setCamera(0, scene.in, scene.X_BC, 0.4, 4.5));   // another range: rebuilt
  EXPECT_THROW(perception.setCamera(0, scene.in, scene.X_BC, 4.5, 0.5), Error);
  EXPECT_TRUE(perception.setCamera(0, scene.in, scene.X_BC, 0.5, 4.5));
  ASSERT_EQ(perception.perceive(0, frame, history, 0.0), FrameOutcome::Perceived);
  EXPECT_TRUE(perception.lastCaptureState().isApprox(scene.q_a, 1e-12));
  for (const ObstacleInput& o : perception.obstacles()) {
    EXPECT_FALSE(o.valid);  // only the arm is in the image, and it was filtered out
    EXPECT_DOUBLE_EQ(o.stamp_s, 1.005);
  }
  // The same frame taken as if at the newest state: the arm's pixels become obstacles.
  LivePerception wrong(config, 1);
  wrong.setCamera(0, scene.in, scene.X_BC, 0.5, 4.5);
  frame.capture_time_s = 1.30;
  ASSERT_EQ(wrong.perceive(0, frame, history, 0.0), FrameOutcome::Perceived);
  int found = 0;
  for (const ObstacleInput& o : wrong.obstacles()) found += o.valid;
  EXPECT_GE(found, 1);
  // Outside the history: no joint state for it.
  frame.capture_time_s = 0.5;
  EXPECT_EQ(perception.perceive(0, frame, history, 0.0), FrameOutcome::NoJointState);
  frame.capture_time_s = 1.35;
  EXPECT_EQ(perception.perceive(0, frame, history, 0.02), FrameOutcome::NoJointState);
  EXPECT_EQ(perception.perceive(0, frame, history, 0.1), FrameOutcome::Perceived);
  DepthFrame small;
  small.depth.resize(10, 10);
  small.capture_time_s = 1.35;
  EXPECT_EQ(perception.perceive(0, small, history, 0.1), FrameOutcome::WrongSize);
}

// The occlusion map's unknown space is queried where the control points are at the newest joint
// state (the arm has moved on since the capture), while the frame is filtered at the capture
// time's: the answers are the map's own nearest-unknown queries at the newest pose.
TEST(LivePerception, TheOcclusionMapIsQueriedWhereTheArmIsNow) {
  OnlineConfig config = loadOnlineConfig(kScenario);
  config.perception.occlusion.enabled = true;
  const RobotModelPtr model = config.model;
  MovedArmScene scene(model);
  // The map takes the first frame as the static scene: the arm alone; then a head-sized sphere
  // appears between the camera and the arm, and the space behind it, up to a person's reach,
  // may hold a person — some of it near the arm.
  DepthFrame empty, frame;
  // A wall behind the arm: the static scene every pixel sees.
  const Plane wall_C =
      Plane::fromPointNormal({-1.0, 0.0, 0.0}, Eigen::Vector3d::UnitX()).transformed(scene.X_BC.inverse());
  scene.beginWithArm();
  scene.renderer.drawPlane(wall_C, 2);
  scene.renderer.finish();
  empty.depth = scene.renderer.depth();
  empty.capture_time_s = 1.0;
  scene.beginWithArm();
  scene.renderer.draw(Shape::sphere(0.15), scene.X_BC.inverse() * Eigen::Translation3d(0.8, 0.55, 0.75), 1);
  scene.renderer.drawPlane(wall_C, 2);
  scene.renderer.finish();
  frame.depth = scene.renderer.depth();
  frame.capture_time_s = 1.005;
  JointStateHistory history(*model);
  ASSERT_TRUE(history.push(0.99, scene.q_a));
  ASSERT_TRUE(history.push(1.02, scene.q_a));
  ASSERT_TRUE(history.push(1.10, scene.q_b));  // the newest: where the arm is when the frame is perceived

  LivePerception perception(config, 1);
  perception.setCamera(0, scene.in, scene.X_BC, 0.5, 4.5);
  ASSERT_EQ(perception.perceive(0, empty, history, 0.0), FrameOutcome::Perceived);
  ASSERT_EQ(perception.perceive(0, frame, history, 0.0), FrameOutcome::Perceived);
  EXPECT_TRUE(perception.lastCaptureState().isApprox(scene.q_a, 1e-12));  // filtered at the capture time
  const OcclusionMap* map = perception.occlusion();
  ASSERT_NE(map, nullptr);
  Kinematics now(model), then(model);
  now.update(scene.q_b);
  then.update(scene.q_a);
  const double rho = config.perception.rho_m;
  int differ = 0, found = 0;
  const auto& cps = config.controller.control_points;
  ASSERT_EQ(perception.unknownNear().size(), cps.size());
  for (std::size_t i = 0; i < cps.size(); ++i) {
    const Eigen::Vector3d p_now = now.X_B_link(cps[i].link_index) * cps[i].p_link;
    const Eigen::Vector3d p_then = then.X_B_link(cps[i].link_index) * cps[i].p_link;
    const OcclusionMap::Nearest expect = map->nearestUnknown(p_now, rho);
    const OcclusionMap::Nearest old = map->nearestUnknown(p_then, rho);
    const OcclusionMap::Nearest got = perception.unknownNear()[i];
    ASSERT_EQ(got.found, expect.found) << i;
    found += got.found;
    if (got.found) {
      EXPECT_NEAR(got.distance_m, expect.distance_m, 1e-12) << i;
    }
    EXPECT_NEAR(perception.unseenFractions()[i], map->unseenFraction(p_now, rho), 1e-12) << i;
    differ += old.found != expect.found || (old.found && std::abs(old.distance_m - expect.distance_m) > 1e-3);
  }
  EXPECT_GE(found, 1);   // the arm's own shadow in the camera's view is unknown space
  EXPECT_GE(differ, 1);  // and a query at the capture time's pose would have answered otherwise
}
