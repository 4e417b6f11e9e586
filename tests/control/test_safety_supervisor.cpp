// SafetySupervisor: fault handling around the Controller (docs/safety.md).
// References are independent of the supervisor: a bare Controller fed the same input (for the
// unchanged command), the configured bounds (deceleration, acceleration, velocity limits) and
// the joint position limits of the URDF, checked on a simple integrator q += q̇·dt.
#include <gtest/gtest.h>

#include <functional>

#include <cmath>
#include <limits>

#include "control_fixtures.hpp"
#include "setik/control/controller.hpp"
#include "setik/control/paper_hierarchies.hpp"
#include "setik/control/safety_supervisor.hpp"
#include "setik/tasks/joint_limit_task.hpp"
#include "setik/error.hpp"
#include "support/bad_input.hpp"

namespace setik {
namespace {

constexpr double kDt = 0.01;  // 100 Hz
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.dot(b) / (a.norm() * b.norm());
}

// Case study 1 hierarchy without the controller's own acceleration bound (the supervisor's
// ramps are under test, and the bare reference must not depend on the command history the
// supervisor changed), end effector sent far from Home so that the arm moves fast.
ControllerConfig rigConfig(const RobotModel& model) {
  ControllerConfig c = paperCaseStudy1(model);
  c.acceleration_time_s = 0.0;
  return c;
}

struct Rig {
  RobotModelPtr model = testing::jaco();
  Controller ctrl{model, rigConfig(*model)};
  Controller reference{model, rigConfig(*model)};  // bare controller, same input
  SafetyConfig cfg;
  SafetySupervisor safety{ctrl, cfg};
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  ControlOutput ref_out = reference.makeOutput();
  Eigen::VectorXd q = testing::jacoHome();
  double t = 0.0;
  int goal = ctrl.taskIndex("ee_position");

  // The rig's controller has no acceleration bound, so the stop's deceleration is set.
  static SafetyConfig withDeceleration() {
    SafetyConfig c;
    c.max_deceleration_rad_s2 = 3.0;
    return c;
  }
  explicit Rig(SafetyConfig c = withDeceleration()) : cfg(c), safety(ctrl, c) {
    in.goals[static_cast<std::size_t>(goal)].desired = Eigen::Vector3d(0.5, 0.4, 0.7);
  }
  // One cycle; `fresh` = a new frame arrived this cycle (stamps = t).
  Status step(bool fresh = true, bool integrate = true) {
    in.time_s = t;
    in.q = q;
    if (fresh)
      for (auto& o : in.obstacles) o.stamp_s = t;
    reference.update(in, ref_out);  // every cycle: its goal shaping follows the same clock
    const Status s = safety.update(ctrl, in, out);
    if (integrate) q += out.qdot * kDt;
    t += kDt;
    return s;
  }
};

TEST(SafetySupervisor, NormalCyclesPassTheControllerCommandUnchanged) {
  Rig r;
  for (int k = 0; k < 100; ++k) {
    r.in.time_s = r.t;
    r.in.q = r.q;
    for (auto& o : r.in.obstacles) o.stamp_s = r.t;
    ASSERT_EQ(r.reference.update(r.in, r.ref_out), Status::Ok);
    ASSERT_EQ(r.safety.update(r.ctrl, r.in, r.out), Status::Ok);
    EXPECT_EQ(r.out.safety.state, SafetyState::Normal);
    EXPECT_EQ(r.out.safety.reasons, safety_reason::kNone);
    ASSERT_TRUE(r.out.qdot.isApprox(r.ref_out.qdot, 1e-12) || r.out.qdot.norm() < 1e-15);
    r.q += r.out.qdot * kDt;
    r.t += kDt;
  }
  EXPECT_GT(r.out.qdot.norm(), 0.1);  // it really moves (else the test would prove nothing)
}

// Perception stops: bounded-deceleration stop along the last direction, hold, then resume.
TEST(SafetySupervisor, StalePerceptionStopsWithBoundedDecelerationHoldsAndResumes) {
  Rig r;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(r.step(), Status::Ok);
  const Eigen::VectorXd v0 = r.out.qdot;
  const double m0 = v0.lpNorm<Eigen::Infinity>();
  ASSERT_GT(m0, 0.15);  // the goal is approached at its shaped speed (0.2 m/s)
  const double t_last_frame = r.t - kDt;

  // No more frames.
  Eigen::VectorXd prev = v0;
  double t_stale = -1, t_zero = -1;
  for (int k = 0; k < 100; ++k) {
    const double now = r.t;
    const Status s = r.step(/*fresh=*/false);
    const double age = now - t_last_frame;
    if (age <= r.cfg.perception_timeout_s + 1e-9) {
      EXPECT_EQ(s, Status::Ok) << "age " << age;
    } else {
      EXPECT_EQ(s, Status::PerceptionStale) << "age " << age;
      EXPECT_TRUE(r.out.safety.reasons & safety_reason::kPerceptionStale);
      if (t_stale < 0) t_stale = now;
      // every joint decelerates at most at the bound, the direction is that of the last command
      for (int j = 0; j < 7; ++j) {
        EXPECT_LE(std::abs(r.out.qdot[j]), std::abs(prev[j]) + 1e-12);
        EXPECT_LE(std::abs(prev[j] - r.out.qdot[j]), r.cfg.max_deceleration_rad_s2 * kDt + 1e-9);
      }
      if (r.out.qdot.norm() > 0) { EXPECT_NEAR(cosine(r.out.qdot, prev), 1.0, 1e-12); }
      if (r.out.qdot.norm() == 0 && t_zero < 0) t_zero = now;
    }
    prev = r.out.qdot;
  }
  ASSERT_GT(t_stale, 0);
  ASSERT_GT(t_zero, 0);
  // from the last command's speed to 0 at max_deceleration_rad_s2 (one cycle of rounding)
  EXPECT_LE(t_zero - t_stale, m0 / r.cfg.max_deceleration_rad_s2 + kDt + 1e-9);
  EXPECT_GE(t_zero - t_stale, m0 / r.cfg.max_deceleration_rad_s2 - 2 * kDt);
  EXPECT_EQ(r.out.safety.state, SafetyState::Holding);
  EXPECT_EQ(r.out.qdot.norm(), 0.0);
  EXPECT_GT(r.out.safety.perception_age_s, 0.9);

  // Frames return: resume with the speed envelope growing at ≤ max_acceleration_rad_s2.
  double prev_peak = 0.0;
  bool normal = false;
  for (int k = 0; k < 200 && !normal; ++k) {
    r.in.time_s = r.t;
    r.in.q = r.q;
    for (auto& o : r.in.obstacles) o.stamp_s = r.t;
    ASSERT_EQ(r.reference.update(r.in, r.ref_out), Status::Ok);
    ASSERT_EQ(r.safety.update(r.ctrl, r.in, r.out), Status::Ok);
    const double peak = r.out.qdot.lpNorm<Eigen::Infinity>();
    EXPECT_LE(peak, prev_peak + r.cfg.max_acceleration_rad_s2 * kDt + 1e-9);
    if (r.out.qdot.norm() > 0) { EXPECT_NEAR(cosine(r.out.qdot, r.ref_out.qdot), 1.0, 1e-9); }  // uniform scale
    normal = r.out.safety.state == SafetyState::Normal;
    prev_peak = peak;
    r.q += r.out.qdot * kDt;
    r.t += kDt;
  }
  EXPECT_TRUE(normal);
  EXPECT_TRUE(r.out.qdot.isApprox(r.ref_out.qdot, 1e-12));
}

TEST(SafetySupervisor, FramesOlderThanTheTimeoutAreStale) {
  Rig r;
  for (int k = 0; k < 20; ++k) ASSERT_EQ(r.step(), Status::Ok);
  // frames keep arriving but carry an old capture time
  for (int k = 0; k < 5; ++k) {
    r.in.time_s = r.t;
    r.in.q = r.q;
    for (auto& o : r.in.obstacles) o.stamp_s = r.t - 0.15;
    EXPECT_EQ(r.safety.update(r.ctrl, r.in, r.out), Status::PerceptionStale);
    EXPECT_NEAR(r.out.safety.perception_age_s, 0.15, 1e-12);
    r.t += kDt;
  }
  // a stamp from the future (clock trouble) is not trusted either
  r.in.time_s = r.t;
  for (auto& o : r.in.obstacles) o.stamp_s = r.t + 0.5;
  EXPECT_EQ(r.safety.update(r.ctrl, r.in, r.out), Status::PerceptionStale);
}

TEST(SafetySupervisor, BeforeTheFirstObstacleDataTheArmWaitsThenStartsAsAtTimeZero) {
  constexpr double kNever = -std::numeric_limits<double>::infinity();
  for (int resets = 0; resets < 2; ++resets) {
    Rig r;
    for (auto& o : r.in.obstacles) o.stamp_s = kNever;  // no camera's first frame yet
    const Eigen::VectorXd q0 = r.q;
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(r.step(false), Status::PerceptionStale);
      EXPECT_EQ(r.out.safety.state, SafetyState::Waiting);
      EXPECT_EQ(r.out.safety.reasons, safety_reason::kPerceptionStale);
      EXPECT_EQ(r.out.qdot.norm(), 0.0);
    }
    EXPECT_EQ(r.q, q0);
    // The first frame: the bare controller's command from the same state, unscaled (no resume
    // ramp: the arm has not moved yet, as at t = 0).
    EXPECT_EQ(r.step(), Status::Ok);
    EXPECT_EQ(r.out.safety.state, SafetyState::Normal);
    EXPECT_GT(r.out.qdot.lpNorm<Eigen::Infinity>(), r.cfg.max_acceleration_rad_s2 * kDt);  // above the ramp's first step
    EXPECT_EQ(r.out.qdot, r.ref_out.qdot);
    // After the first motion, data that stops again is a stale fault, not a wait, and the
    // arm comes back on the resume ramp.
    for (int k = 0; k < 10; ++k) r.step();
    r.t += 0.2;
    EXPECT_EQ(r.step(false), Status::PerceptionStale);
    EXPECT_TRUE(r.out.safety.state == SafetyState::Stopping || r.out.safety.state == SafetyState::Holding);
    if (resets == 1) {  // reset() (re-homed arm): waiting again until data arrives
      r.safety.reset();
      r.q = q0;
      for (auto& o : r.in.obstacles) o.stamp_s = kNever;
      EXPECT_EQ(r.step(false), Status::PerceptionStale);
      EXPECT_EQ(r.out.safety.state, SafetyState::Waiting);
      EXPECT_EQ(r.step(), Status::Ok);
      EXPECT_EQ(r.out.qdot, r.ref_out.qdot);
    } else {
      for (int k = 0; k < 300 && r.out.qdot.norm() > 0; ++k) r.step(false);
      EXPECT_EQ(r.step(), Status::Ok);
      EXPECT_EQ(r.out.safety.state, SafetyState::Resuming);
      EXPECT_LE(r.out.qdot.lpNorm<Eigen::Infinity>(), r.cfg.max_acceleration_rad_s2 * kDt + 1e-9);
    }
  }
}

TEST(SafetySupervisor, OldDataOrAnotherFaultAtTheStartIsNoWait) {
  {  // frames arrive but are older than the timeout: a stale camera, not a start-up wait
    Rig r;
    for (auto& o : r.in.obstacles) o.stamp_s = -1.0;
    EXPECT_EQ(r.step(false), Status::PerceptionStale);
    EXPECT_EQ(r.out.safety.state, SafetyState::Holding);
  }
  {  // an operator stop while waiting
    Rig r;
    for (auto& o : r.in.obstacles) o.stamp_s = -std::numeric_limits<double>::infinity();
    r.safety.requestStop(true);
    EXPECT_EQ(r.step(false), Status::PerceptionStale);
    EXPECT_EQ(r.out.safety.state, SafetyState::Holding);
    EXPECT_TRUE(r.out.safety.reasons & safety_reason::kStopRequested);
  }
}

TEST(SafetySupervisor, UnknownSurroundingsOfAControlPointStopTheArm) {
  Rig r;
  for (int k = 0; k < 50; ++k) ASSERT_EQ(r.step(), Status::Ok);
  const Eigen::VectorXd v0 = r.out.qdot;
  r.in.obstacles[1].unknown = true;  // e.g. the wrist's window is mostly invalid
  int cycles = 0;
  Eigen::VectorXd prev = v0;
  while (r.out.qdot.norm() > 0 && cycles < 100) {
    EXPECT_EQ(r.step(), Status::Stopping);
    EXPECT_TRUE(r.out.safety.reasons & safety_reason::kObstacleUnknown);
    EXPECT_EQ(r.out.safety.unknown_points, 1);
    EXPECT_EQ(r.out.safety.first_unknown_point, 1);
    for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(prev[j] - r.out.qdot[j]), r.cfg.max_deceleration_rad_s2 * kDt + 1e-9);
    prev = r.out.qdot;
    ++cycles;
  }
  EXPECT_LE(cycles, static_cast<int>(std::ceil(v0.lpNorm<Eigen::Infinity>() / (r.cfg.max_deceleration_rad_s2 * kDt))) + 1);
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(r.step(), Status::Stopping);
    EXPECT_EQ(r.out.safety.state, SafetyState::Holding);
    EXPECT_EQ(r.out.qdot.norm(), 0.0);
  }
  r.in.obstacles[1].unknown = false;
  EXPECT_EQ(r.step(), Status::Ok);
  EXPECT_EQ(r.out.safety.state, SafetyState::Resuming);
  EXPECT_GT(r.out.qdot.norm(), 0.0);
}

namespace {
// Case study 1's hierarchy (σ_m = 0.2 m) driving the end effector toward p2; from cycle 30 an
// obstacle point is placed by `place` (given the hand's position); returns the statuses.
struct InsideRun {
  std::vector<Status> status;
  std::vector<std::uint32_t> reasons;
  std::vector<double> hand_distance_m;  // ‖O − P_hand‖ after each cycle
  Eigen::VectorXd last_qdot;
};
InsideRun runInside(const std::function<Eigen::Vector3d(const Eigen::Vector3d&, int)>& place, bool hold_joints) {
  RobotModelPtr model = testing::jaco();
  PaperHierarchyOptions po;
  ControllerConfig cfg = paperCaseStudy1(*model, po);
  for (auto& level : cfg.levels)
    for (auto& t : level.tasks)
      if (auto* ob = std::get_if<ObstacleTaskConfig>(&t)) ob->physical_distance_m = 0.2;
  if (hold_joints) {  // a posture above everything: nothing below it may move the arm
    PostureTaskConfig hold;
    hold.q_desired = testing::jacoHome();
    cfg.levels.insert(cfg.levels.begin(), LevelConfig{"hold", {hold}});
  }
  Controller ctrl(model, cfg);
  SafetySupervisor safety(ctrl);
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  in.goals[static_cast<std::size_t>(ctrl.taskIndex("ee_position"))].desired = Eigen::Vector3d(0.5, 0.4, 0.7);
  Eigen::VectorXd q = testing::jacoHome();
  Kinematics kin(model);
  const ControlPoint& hand = cfg.control_points[2];
  InsideRun run;
  for (int k = 0; k < 60; ++k) {
    in.time_s = k * kDt;
    in.q = q;
    for (auto& o : in.obstacles) o.stamp_s = in.time_s;
    kin.update(q);
    if (k >= 30) {
      in.obstacles[2].valid = true;
      in.obstacles[2].p_B_obstacle = place(kin.X_B_link(hand.link_index) * hand.p_link, k);
    }
    run.status.push_back(safety.update(ctrl, in, out));
    run.reasons.push_back(out.safety.reasons);
    q += out.qdot * kDt;
    kin.update(q);
    run.hand_distance_m.push_back((in.obstacles[2].p_B_obstacle - kin.X_B_link(hand.link_index) * hand.p_link).norm());
  }
  run.last_qdot = out.qdot;
  return run;
}
// runInside with a point fixed in space 10 cm above the hand where it is at cycle 30.
InsideRun runInsideFixedPoint(bool hold_joints) {
  Eigen::Vector3d fixed = Eigen::Vector3d::Zero();
  return runInside(
      [&](const Eigen::Vector3d& p_hand, int k) -> Eigen::Vector3d {
        if (k == 30) fixed = p_hand + Eigen::Vector3d(0, 0, 0.10);
        return fixed;
      },
      hold_joints);
}
}  // namespace

TEST(SafetySupervisor, AnObstacleAtContactDistanceStopsTheArm) {
  // 1 cm from the hand, whatever the arm does (a blocked camera reads like this: everything in
  // the shadow of a surface at the lens).
  const InsideRun r = runInside([](const Eigen::Vector3d& p_hand, int) -> Eigen::Vector3d { return p_hand + Eigen::Vector3d(0, 0, 0.01); },
                                false);
  for (int k = 30; k < 60; ++k) {
    EXPECT_EQ(r.status[static_cast<std::size_t>(k)], Status::Stopping) << k;
    EXPECT_TRUE(r.reasons[static_cast<std::size_t>(k)] & safety_reason::kObstacleInside) << k;
  }
  EXPECT_EQ(r.last_qdot.norm(), 0.0);  // 30 cycles at its acceleration limits stop any Jaco joint
}

TEST(SafetySupervisor, InsideThePhysicalDistanceTheArmKeepsEvading) {
  // A point fixed in space 10 cm from the hand (σ_m = 20 cm): the controller moves the hand
  // away and the supervisor lets it — stopping would take the evasion away.
  const InsideRun r = runInsideFixedPoint(/*hold_joints=*/false);
  for (int k = 30; k < 60; ++k) {
    EXPECT_EQ(r.status[static_cast<std::size_t>(k)], Status::Ok) << k;
    EXPECT_FALSE(r.reasons[static_cast<std::size_t>(k)] & safety_reason::kObstacleInside) << k;
  }
  EXPECT_GT(r.hand_distance_m.back(), 0.12);  // it did move away (at K (σ_s − σ) ≈ 0.25 m/s at first)
}

TEST(SafetySupervisor, InsideThePhysicalDistanceWithoutEvasionTheArmStops) {
  // The same point, but a higher-priority posture holds every joint: the command cannot move
  // the hand away, so evading cannot keep the distance — stop.
  const InsideRun r = runInsideFixedPoint(/*hold_joints=*/true);
  for (int k = 31; k < 60; ++k) EXPECT_TRUE(r.reasons[static_cast<std::size_t>(k)] & safety_reason::kObstacleInside) << k;
  EXPECT_EQ(r.last_qdot.norm(), 0.0);
}

TEST(SafetySupervisor, ANonFiniteObstaclePointIsNeverUsed) {
  Rig r;
  for (int k = 0; k < 30; ++k) ASSERT_EQ(r.step(), Status::Ok);
  r.in.obstacles[0].valid = true;
  r.in.obstacles[0].p_B_obstacle = Eigen::Vector3d(kNaN, 0, 0);
  for (int k = 0; k < 50; ++k) {
    EXPECT_EQ(r.step(), Status::Stopping);
    EXPECT_TRUE(r.out.qdot.allFinite());
    EXPECT_TRUE(r.out.safety.reasons & safety_reason::kObstacleNonFinite);
  }
  EXPECT_EQ(r.out.qdot.norm(), 0.0);
}

TEST(SafetySupervisor, NonFiniteJointStateIsRefused) {
  for (double bad : {kNaN, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    Rig r;
    for (int k = 0; k < 30; ++k) ASSERT_EQ(r.step(), Status::Ok);
    const Eigen::VectorXd q_good = r.q;
    r.q[3] = bad;
    EXPECT_EQ(r.step(true, false), Status::InvalidInput);
    EXPECT_EQ(r.out.qdot.norm(), 0.0);
    EXPECT_EQ(r.out.safety.state, SafetyState::Refused);
    EXPECT_TRUE(r.out.safety.reasons & safety_reason::kStateNonFinite);
    // time NaN too
    r.q = q_good;
    r.in.q = r.q;
    r.in.time_s = kNaN;
    EXPECT_EQ(r.safety.update(r.ctrl, r.in, r.out), Status::InvalidInput);
    EXPECT_EQ(r.out.qdot.norm(), 0.0);
    // measured velocity with NaN
    r.in.time_s = r.t;
    r.in.has_qdot_measured = true;
    r.in.qdot_measured.setConstant(kNaN);
    EXPECT_EQ(r.safety.update(r.ctrl, r.in, r.out), Status::InvalidInput);
    r.in.has_qdot_measured = false;
    // the next good state is accepted and the arm ramps up from rest
    EXPECT_EQ(r.step(), Status::Ok);
    EXPECT_EQ(r.out.safety.state, SafetyState::Resuming);
    EXPECT_LE(r.out.qdot.lpNorm<Eigen::Infinity>(), r.cfg.max_acceleration_rad_s2 * kDt + 1e-9);
  }
}

TEST(SafetySupervisor, JointStateJumpsBeyondTheVelocityLimitsAreRefused) {
  Rig r;
  for (int k = 0; k < 30; ++k) ASSERT_EQ(r.step(), Status::Ok);
  const Eigen::VectorXd vmax = r.ctrl.velocityLimits();
  // allowed per cycle: jump_ratio·q̇max·dt + jump_abs
  const double allowed = r.cfg.jump_ratio * vmax[1] * kDt + r.cfg.jump_abs_rad;
  const Eigen::VectorXd q_good = r.q;
  r.q[1] += 1.2 * allowed;  // a glitch on joint 2
  EXPECT_EQ(r.step(true, false), Status::StateJump);
  EXPECT_EQ(r.out.qdot.norm(), 0.0);
  EXPECT_TRUE(r.out.safety.reasons & safety_reason::kStateJump);
  EXPECT_EQ(r.out.safety.worst_joint_jump, 1);
  // ratio = |Δq|/allowed with Δq = this cycle's own motion + the glitch
  EXPECT_GT(r.out.safety.jump_ratio, 1.2 - vmax[1] * kDt / allowed);
  EXPECT_LT(r.out.safety.jump_ratio, 1.2 + vmax[1] * kDt / allowed);
  // back to the real state one cycle later: accepted (measured against the last ACCEPTED
  // state, with the allowance of the two cycles elapsed)
  r.q = q_good;
  EXPECT_EQ(r.step(), Status::Ok);
  // a motion just within the allowance is accepted
  r.q[1] += 0.9 * allowed;
  EXPECT_EQ(r.step(), Status::Ok);
  // a continuous joint (joint 1) wrapping by 2π is not a jump
  r.q[0] += 2.0 * M_PI;
  EXPECT_EQ(r.step(), Status::Ok);
  // a limited joint (joint 4) moving by 2π is
  r.q[3] += 2.0 * M_PI;
  EXPECT_EQ(r.step(true, false), Status::StateJump);
  EXPECT_EQ(r.out.safety.worst_joint_jump, 3);
}

// By default a stop brakes each joint at the controller's acceleration limit, as hard as the
// commands may accelerate it. The reference: the URDF's velocity limits over ControllerConfig's
// documented acceleration time.
TEST(SafetySupervisor, ADefaultStopBrakesAtTheControllersAccelerationLimits) {
  RobotModelPtr model = testing::jaco();
  ControllerConfig cfg = paperCaseStudy1(*model);
  cfg.acceleration_time_s = 0.1;
  Controller ctrl(model, cfg);
  SafetySupervisor safety(ctrl);
  Eigen::VectorXd a_ref(7);  // [rad/s²]
  for (int j = 0; j < 7; ++j) a_ref[j] = model->joints()[static_cast<std::size_t>(j)].velocity / 0.1;
  ASSERT_EQ(safety.stopDeceleration().size(), 7);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(safety.stopDeceleration()[j], a_ref[j], 1e-12);

  // Driven toward a far goal, then stopped: the stop lasts as long as its most loaded joint
  // needs at that limit, max_j |v_j| / a_j (one cycle of rounding either way).
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  in.goals[static_cast<std::size_t>(ctrl.taskIndex("ee_position"))].desired = Eigen::Vector3d(0.5, 0.4, 0.7);
  Eigen::VectorXd q = testing::jacoHome();
  double t = 0, t_stop = 0;
  int stop = 0;
  for (int k = 0; k < 200; ++k) {
    in.time_s = t;
    in.q = q;
    for (auto& o : in.obstacles) o.stamp_s = t;
    if (k == 100)
      for (int j = 0; j < 7; ++j)
        t_stop = std::max(t_stop, std::abs(out.qdot[j]) / a_ref[j]);
    const Eigen::VectorXd prev = out.qdot;
    safety.requestStop(k >= 100);
    safety.update(ctrl, in, out);
    if (k >= 100 && out.qdot.norm() > 0) {
      ++stop;
      EXPECT_NEAR(cosine(out.qdot, prev), 1.0, 1e-12);  // the direction is kept
    }
    if (k >= 100)  // no joint slows by more than its limit in a cycle
      for (int j = 0; j < 7; ++j)
        EXPECT_LE(std::abs(prev[j] - out.qdot[j]), a_ref[j] * kDt + 1e-9);
    q += out.qdot * kDt;
    t += kDt;
  }
  ASSERT_GT(t_stop, 3 * kDt);  // the arm was moving
  EXPECT_GE(stop, t_stop / kDt - 1);
  EXPECT_LE(stop, t_stop / kDt + 1);
  EXPECT_EQ(out.qdot.norm(), 0.0);

  // Without an acceleration limit in the controller, a default stop is immediate.
  cfg.acceleration_time_s = 0.0;
  Controller free_ctrl(model, cfg);
  SafetySupervisor free_safety(free_ctrl);
  EXPECT_TRUE(std::isinf(free_safety.stopDeceleration().minCoeff()));
}

// A joint without an acceleration limit (+inf) among joints with one: the others' bounds keep
// it moving while the arm stops, and it must still not cross its position limit.
TEST(SafetySupervisor, AJointWithoutABoundStopsShortOfItsLimit) {
  RobotModelPtr model = testing::jaco();
  ControllerConfig cfg;
  cfg.control_points = {};
  PostureTaskConfig posture;
  posture.gain_per_s = 50.0;  // every joint at its velocity limit
  posture.q_desired = testing::jacoHome();
  posture.q_desired[1] = model->upperLimits()[1] + 1.0;  // beyond joint 2's upper limit
  // The continuous joints move too, toward targets they do not reach within the run: the
  // 7-row posture task has no redundancy, so the saturation in the null space keeps its
  // direction and scales it as a whole, and a joint that reached its target (and overshot it
  // under its acceleration bound) or a position limit would leave no scale that keeps it.
  for (int j = 0; j < 7; ++j)
    if (j != 1 && !std::isfinite(model->upperLimits()[j])) posture.q_desired[j] += 10.0;
  cfg.levels.push_back({"posture", {posture}});
  cfg.acceleration_limits = Eigen::VectorXd::Constant(7, 0.5);  // a long stop: ~1.5 s from 0.84 rad/s
  cfg.acceleration_limits[1] = std::numeric_limits<double>::infinity();
  cfg.solver.damping = false;  // the far targets' large reference would be damped to a crawl
  Controller ctrl(model, cfg);
  SafetySupervisor safety(ctrl);  // default: the controller's limits
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  Eigen::VectorXd q = testing::jacoHome();
  q[1] = model->upperLimits()[1] - 0.3;
  double t = 0, q_max = q[1], room = 0, t_bounded = 0, v2 = 0;
  bool stop = false;
  for (int k = 0; k < 600; ++k) {
    in.time_s = t;
    in.q = q;
    if (!stop && q[1] >= model->upperLimits()[1] - 0.01) {  // about 1.5 cycles from the limit
      stop = true;
      room = model->upperLimits()[1] - q[1];
      v2 = out.qdot[1];
      for (int j = 0; j < 7; ++j)
        if (j != 1) t_bounded = std::max(t_bounded, std::abs(out.qdot[j]) / 0.5);
    }
    safety.requestStop(stop);
    safety.update(ctrl, in, out);
    q += out.qdot * kDt;
    q_max = std::max(q_max, q[1]);
    t += kDt;
  }
  ASSERT_TRUE(stop) << "joint 2 came to " << model->upperLimits()[1] - q_max << " rad of its limit";
  // Not trivial: along the bounded joints' stop, joint 2 would have travelled past its limit.
  EXPECT_GT(v2 * t_bounded / 2, 5 * room);
  EXPECT_LE(q_max, model->upperLimits()[1]);
  EXPECT_EQ(out.qdot.norm(), 0.0);
}

// While stopping along the last direction, no joint is carried across its position limit.
TEST(SafetySupervisor, StopNeverCrossesAJointLimit) {
  RobotModelPtr model = testing::jaco();
  ControllerConfig cfg;
  cfg.control_points = {};
  PostureTaskConfig posture;
  posture.gain_per_s = 50.0;                         // drives every joint at its velocity limit
  posture.q_desired = testing::jacoHome();
  posture.q_desired[1] = model->upperLimits()[1] + 1.0;  // beyond joint 2's upper limit
  cfg.levels.push_back({"posture", {posture}});
  cfg.acceleration_time_s = 0.0;  // at the velocity limit from the first cycle
  Controller ctrl(model, cfg);
  SafetyConfig sc;
  sc.max_deceleration_rad_s2 = 0.2;                   // a long stop: ≥ 0.2 rad/s needs ≥ 0.1 rad
  SafetySupervisor safety(ctrl, sc);
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  Eigen::VectorXd q = testing::jacoHome();
  q[1] = model->upperLimits()[1] - 0.08;       // 0.08 rad from the limit
  double t = 0;
  bool stopped = false;
  double v_at_stop = 0;
  for (int k = 0; k < 300; ++k) {
    in.time_s = t;
    in.q = q;
    if (k < 2) safety.requestStop(false);
    else safety.requestStop(true);             // operator stop at 20 ms
    const Status s = safety.update(ctrl, in, out);
    if (k >= 2) { EXPECT_EQ(s, Status::Stopping); }
    if (k == 1) v_at_stop = out.qdot[1];
    q += out.qdot * kDt;
    ASSERT_LE(q[1], model->upperLimits()[1]) << "cycle " << k;
    t += kDt;
    stopped = out.qdot.norm() == 0;
  }
  EXPECT_TRUE(stopped);
  // not trivial: at max_deceleration_rad_s2 the stop would have needed more room than there was
  EXPECT_GT(v_at_stop * v_at_stop / (2 * sc.max_deceleration_rad_s2), 0.08);
  EXPECT_GT(q[1], model->upperLimits()[1] - 0.02);  // and it did travel up to the limit
}

// With a joint-limit task, a stop ends inside the task's valid set, so that an actuator that
// follows its command with a first-order lag (20 ms, integrated here) stops short of the
// position limit too: the joint driven toward its limit, the stop requested 0.15 rad from it.
TEST(SafetySupervisor, StopWithALaggingActuatorEndsInsideTheLimitTask) {
  RobotModelPtr model = testing::jaco();
  ControllerConfig cfg;
  cfg.control_points = {};
  JointLimitTaskConfig limit;
  limit.joint_index = 5;  // joint 6
  limit.safety_margin_rad = 0.05;
  limit.epsilon_rad = 0.05;
  PostureTaskConfig posture;
  posture.gain_per_s = 50.0;
  posture.q_desired = testing::jacoHome();
  posture.q_desired[5] = model->upperLimits()[5] + 1.0;
  cfg.levels.push_back({"limits", {limit}});
  cfg.levels.push_back({"posture", {posture}});
  cfg.acceleration_time_s = 0.0;
  Controller ctrl(model, cfg);
  SafetyConfig sc;
  sc.max_deceleration_rad_s2 = 0.2;  // a long stop, as in StopNeverCrossesAJointLimit
  SafetySupervisor safety(ctrl, sc);
  ControlInput in = ctrl.makeInput();
  ControlOutput out = ctrl.makeOutput();
  Eigen::VectorXd q = testing::jacoHome(), v = Eigen::VectorXd::Zero(q.size());
  const double upper = model->upperLimits()[5], tau = 0.02;
  q[5] = upper - 0.5;
  double t = 0, v_at_stop = 0, q_max = q[5];
  bool stop = false;
  for (int k = 0; k < 400; ++k) {
    in.time_s = t;
    in.q = q;
    if (!stop && q[5] >= upper - 0.15) {
      stop = true;
      v_at_stop = v[5];
    }
    safety.requestStop(stop);
    safety.update(ctrl, in, out);
    // First-order lag, exact over the cycle: the joint's speed → the command, time constant tau.
    v += (out.qdot - v) * (1.0 - std::exp(-kDt / tau));
    q += v * kDt;
    q_max = std::max(q_max, q[5]);
    t += kDt;
  }
  ASSERT_TRUE(stop);
  // Not trivial: at the bounded deceleration the stop from that speed would need more room
  // than the 0.10 rad left to the safety threshold.
  EXPECT_GT(v_at_stop * v_at_stop / (2 * sc.max_deceleration_rad_s2), 0.10);
  EXPECT_LT(q_max, upper);                                   // the position limit, lag included
  EXPECT_GT(q_max, upper - limit.safety_margin_rad - 0.02);  // and it went up to the threshold
}

// A safety task a higher one drives past its safety threshold is a stop: the wrist's and the
// hand's obstacle tasks at two levels, two obstacles closing in on them from opposite sides
// until no posture keeps both at 0.35 m. The hand's task (lower level) is the one pushed; the
// check is on the task values (their thresholds), not on the supervisor's own bookkeeping.
// With only the hand's obstacle the same approach is evaded without a stop.
TEST(SafetySupervisor, ASafetyTaskPushedPastItsThresholdByAHigherOneStops) {
  for (bool squeeze : {true, false}) {
    RobotModelPtr model = testing::jaco();
    ControllerConfig cfg;
    cfg.control_points = paperControlPoints(*model);
    ObstacleTaskConfig wrist, hand;
    wrist.control_point = "j2s7s300_joint_6";
    hand.control_point = "j2s7s300_joint_7";
    cfg.levels.push_back({"wrist", {wrist}});
    cfg.levels.push_back({"hand", {hand}});
    cfg.levels.push_back({"ee", {PositionTaskConfig{}}});
    Controller ctrl(model, cfg);
    SafetySupervisor safety(ctrl, SafetyConfig{});
    ControlInput in = ctrl.makeInput();
    ControlOutput out = ctrl.makeOutput();
    const int t_wrist = ctrl.taskIndex("obstacle_j2s7s300_joint_6"), t_hand = ctrl.taskIndex("obstacle_j2s7s300_joint_7");
    const double sigma_s = ctrl.task(t_hand).thresholds().safety_lower;
    Kinematics kin(model);
    Eigen::VectorXd q = testing::jacoHome();
    kin.update(q);
    auto cpAt = [&](int c) { return Eigen::Vector3d(kin.X_B_link(cfg.control_points[c].link_index) * cfg.control_points[c].p_link); };
    in.goals[static_cast<std::size_t>(ctrl.taskIndex("ee_position"))].desired = kin.X_B_tip().translation();
    const Eigen::Vector3d dir = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d a0 = cpAt(1) + 0.6 * dir, b0 = cpAt(2) - 0.6 * dir;  // 0.6 m out, closing at 0.15 m/s
    bool pushed_stop = false;
    for (int k = 0; k < 400 && !pushed_stop; ++k) {
      const double t = k * kDt;
      kin.update(q);
      in.q = q;
      in.time_s = t;
      const double travel_m = std::min(0.15 * t, 0.6);
      in.obstacles[1] = {a0 - travel_m * dir, squeeze, t};
      in.obstacles[2] = {b0 + travel_m * dir, true, t};
      in.obstacles[0] = {Eigen::Vector3d::Zero(), false, t};
      safety.update(ctrl, in, out);
      if (out.safety.reasons & safety_reason::kSafetyTaskPushed) {
        pushed_stop = true;
        EXPECT_EQ(out.safety.pushed_task, t_hand);
        // measured independently: the hand's true distance is below its safety threshold
        EXPECT_LT((in.obstacles[2].p_B_obstacle - cpAt(2)).norm(), sigma_s);
        EXPECT_GT(out.tasks[static_cast<std::size_t>(t_wrist)].value, out.tasks[static_cast<std::size_t>(t_hand)].value);
      }
      q += out.qdot * kDt;
    }
    EXPECT_EQ(pushed_stop, squeeze) << (squeeze ? "squeezed" : "hand only");
  }
}

TEST(SafetySupervisor, ConfigValidationNamesTheField) {
  SafetyConfig c;
  c.perception_timeout_s = 0;
  const std::string e = test_support::errorOf([&] { c.validate("my.yaml"); });
  EXPECT_NE(e.find("my.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("perception_timeout_s"), std::string::npos) << e;
  c = {};
  c.max_deceleration_rad_s2 = kNaN;
  EXPECT_THROW(c.validate(), Error);
  c.max_deceleration_rad_s2 = -1.0;
  EXPECT_THROW(c.validate(), Error);
  c.max_deceleration_rad_s2 = 0.0;  // the controller's acceleration limits
  EXPECT_NO_THROW(c.validate());
  c = {};
  c.jump_ratio = 0.5;
  EXPECT_THROW(c.validate(), Error);
  EXPECT_EQ(reasonsToString(safety_reason::kPerceptionStale | safety_reason::kStateJump),
            "perception_stale|state_jump");
  EXPECT_EQ(reasonsToString(0), "none");
}

}  // namespace
}  // namespace setik
