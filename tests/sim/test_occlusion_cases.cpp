// What the arm hides and what no camera sees is not free space, judged by the independent
// Judge (true geometry, ISO/TS 15066 thresholds; judge.hpp), not by what perception reports:
//  * case study 1 with its camera behind the arm (scenarios/camera_behind_arm.yaml): the
//    person's hand passes behind the arm — 0 violations, 0 robot-caused protective breaches;
//  * the same cell with a second camera that sees behind the arm
//    (scenarios/two_camera_cell.yaml): 0 / 0, and the arm reaches every waypoint;
//  * a camera pointed away from the arm (tests/data/camera_pointed_away.yaml): refused at load
//    time; and, built past the loader, the run holds the arm (out of view is unknown).
// The coverage of summary.json (per control point, unseen fractions over time) is checked
// for what it must say in each case. Two cells in which the camera sees only part of the scene
// (VisibilityCases), each first checked to be the case it claims by projecting the scripted
// body through the camera's pinhole model:
//  * scenarios/person_partly_seen.yaml: the person at the edge of the camera's view, torso and
//    head out of the frame, the outstretched hand in it;
//  * scenarios/person_occludes_arm.yaml: the person steps between the camera and the arm and
//    holds a hand out near the arm's next waypoint, hiding part of the arm.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/simulation_run.hpp"
#include "support/bad_input.hpp"

using namespace setik;
using namespace setik::sim;

namespace {

const std::string kSource = SETIK_SOURCE_DIR;
const std::string kData = SETIK_TEST_DATA_DIR;

RunSummary runQuiet(const Scenario& sc) {
  RunOptions o;
  o.record_closest_frame = false;
  SimulationRun run(sc, o);
  return run.run();
}

// Every waypoint of the goal's laps reached, in the run's summary.
void expectEveryWaypointReached(const Scenario& sc, const RunSummary& s) {
  const std::size_t expected = sc.goal.waypoints_B.size() * static_cast<std::size_t>(sc.goal.laps);
  ASSERT_EQ(s.waypoints.size(), expected);
  for (const auto& w : s.waypoints) EXPECT_TRUE(w.reached_at_s.has_value()) << w.target.transpose();
}

// The coverage of each control point, one line each.
void printCoverage(const RunSummary& s) {
  for (const auto& c : s.coverage.points)
    std::printf("  %s: unknown within rho %.3f of steps, mean unseen %.3f, max %.3f, nearest unknown %.3f m\n",
                c.name.c_str(), double(c.unknown_steps) / c.steps, c.unseen_sum / c.steps, c.max_unseen_fraction,
                c.min_unknown_distance_m);
}

// Whether the point p_B [m] projects inside the image of the camera (pinhole, no distortion),
// in front of it.
bool inView(const SimulatedCameraConfig& cam, const Eigen::Vector3d& p_B) {
  const Eigen::Vector3d p_C = cam.X_BC.inverse() * p_B;
  if (p_C.z() <= 0) return false;
  const double u = cam.fx * p_C.x() / p_C.z() + cam.cx, v = cam.fy * p_C.y() / p_C.z() + cam.cy;
  return u >= 0 && u < cam.width && v >= 0 && v < cam.height;
}

// Torso centre line [m] of a person at time t: between the hips and the shoulders.
Eigen::Vector3d chest_B(const Person& p, double t_s) {
  const PersonPose pose = p.poseAt(t_s);
  const double z = p.groundZ() + p.dimensions().shoulder_height_m - 0.15;
  return {pose.position_B.x(), pose.position_B.y(), z};
}

}  // namespace

TEST(OcclusionCases, CameraBehindTheArmIsSafe) {
  const Scenario sc = loadScenario(kSource + "/scenarios/camera_behind_arm.yaml");
  ASSERT_TRUE(sc.perception.occlusion.enabled);
  const RunSummary s = runQuiet(sc);
  EXPECT_EQ(s.judge.violations, 0);
  EXPECT_EQ(s.judge.protective_breaches, 0);
  EXPECT_EQ(s.non_finite_commands, 0);
  ASSERT_TRUE(s.coverage.enabled);
  ASSERT_EQ(s.coverage.points.size(), 3u);
  // The space behind the arm is unseen by the one camera: every point has some of it.
  for (const auto& c : s.coverage.points) {
    EXPECT_EQ(c.steps, s.control_steps);
    EXPECT_GT(c.unseen_sum / c.steps, 0.0) << c.name;
  }
  std::printf("camera_behind_arm: min separation %.3f m, breaches %ld, person-caused %ld, stops %d, stopped %.1f s\n",
              s.judge.min_separation_m, s.judge.protective_breaches, s.judge.person_caused, s.safety.stops,
              s.safety.time_stopped_s);
  printCoverage(s);
}

TEST(OcclusionCases, TwoCamerasCoverTheBlindSpotAndTheArmFinishes) {
  const Scenario sc = loadScenario(kSource + "/scenarios/two_camera_cell.yaml");
  ASSERT_EQ(sc.cameras.size(), 2u);
  const RunSummary s = runQuiet(sc);
  EXPECT_EQ(s.judge.violations, 0);
  EXPECT_EQ(s.judge.protective_breaches, 0);
  EXPECT_EQ(s.non_finite_commands, 0);
  ASSERT_NO_FATAL_FAILURE(expectEveryWaypointReached(sc, s));
  std::printf("two_camera_cell: min separation %.3f m, breaches %ld, stops %d, stopped %.1f s, last waypoint %.1f s\n",
              s.judge.min_separation_m, s.judge.protective_breaches, s.safety.stops, s.safety.time_stopped_s,
              s.waypoints.back().reached_at_s.value_or(-1.0));
  printCoverage(s);
}

TEST(OcclusionCases, ACameraPointedAwayIsRefusedAtLoadTime) {
  const std::string m = test_support::errorOf([] { loadScenario(kData + "/camera_pointed_away.yaml"); });
  EXPECT_NE(m.find("camera_pointed_away.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("cameras"), std::string::npos) << m;
  EXPECT_NE(m.find("out of every camera's view"), std::string::npos) << m;
}

TEST(OcclusionCases, OutOfViewHoldsTheArmWhenTheLoaderIsBypassed) {
  // Case study 1 loads; its camera is then turned away (as a camera knocked off its mount would
  // be): the occlusion map has every voxel out of view, the arm is held from the first frame.
  Scenario sc = loadScenario(kSource + "/scenarios/case_study_1.yaml");
  sc.duration_s = 3.0;
  sc.perception.occlusion.enabled = true;
  sc.cameras[0].X_BC = lookAt(Eigen::Vector3d(2, 0, 1), Eigen::Vector3d(4, 0, 1), Eigen::Vector3d::UnitZ());
  RunOptions o;
  o.record_closest_frame = false;
  SimulationRun run(sc, o);
  const RunSummary& s = run.run();
  EXPECT_GT(s.safety.stops, 0);
  EXPECT_NEAR((run.q() - sc.q0).cwiseAbs().maxCoeff(), 0.0, 1e-9);  // never moved
  // Waiting at rest until the first frame (the camera's latency), unknown at every step after.
  EXPECT_NEAR(s.safety.start_wait_s, sc.cameras[0].latency_s, 1e-9);
  const long waiting_steps = std::lround(s.safety.start_wait_s * sc.control_rate_hz);
  for (const auto& c : s.coverage.points) {
    EXPECT_DOUBLE_EQ(c.max_unseen_fraction, 1.0) << c.name;
    EXPECT_EQ(c.unknown_steps, c.steps - waiting_steps) << c.name;
  }
}

TEST(VisibilityCases, APartlySeenPersonIsAvoidedByWhatIsInView) {
  const Scenario sc = loadScenario(kSource + "/scenarios/person_partly_seen.yaml");
  ASSERT_EQ(sc.cameras.size(), 1u);
  ASSERT_EQ(sc.people.size(), 1u);
  const Person& person = sc.people.front();
  // While the hand is held out (35-53 s), the chest and head are out of the frame and the
  // hand is in it.
  for (double t = 36.0; t <= 52.0; t += 4.0) {
    const PersonPose pose = person.poseAt(t);
    const Eigen::Vector3d head_B(pose.position_B.x(), pose.position_B.y(),
                                 person.groundZ() + person.dimensions().head_height_m);
    EXPECT_FALSE(inView(sc.cameras[0], chest_B(person, t))) << "t = " << t;
    EXPECT_FALSE(inView(sc.cameras[0], head_B)) << "t = " << t;
    EXPECT_TRUE(inView(sc.cameras[0], pose.p_right_hand_B)) << "t = " << t;
  }
  const RunSummary s = runQuiet(sc);
  EXPECT_EQ(s.judge.violations, 0);
  EXPECT_EQ(s.non_finite_commands, 0);
  // The arm keeps working around the person.
  ASSERT_NO_FATAL_FAILURE(expectEveryWaypointReached(sc, s));
  std::printf("person_partly_seen: min separation %.3f m, robot-caused protective breaches %ld, person-caused %ld, stops %d\n",
              s.judge.min_separation_m, s.judge.protective_breaches, s.judge.person_caused, s.safety.stops);
}

TEST(VisibilityCases, AnArmHiddenBehindAPersonStopsAndFinishesAfterwards) {
  const Scenario sc = loadScenario(kSource + "/scenarios/person_occludes_arm.yaml");
  ASSERT_EQ(sc.cameras.size(), 1u);
  const SimulatedCameraConfig& cam = sc.cameras[0];
  const Person& person = sc.people.front();
  // At 20 s the camera's line of sight to the waypoint p2 passes through the person's body:
  // within the torso's radius of the body's vertical axis (hips to head), between the camera
  // and p2.
  const Eigen::Vector3d p2 = sc.goal.waypoints_B.at(1);
  const Eigen::Vector3d eye = cam.X_BC.translation();
  const Eigen::Vector3d ray = (p2 - eye).normalized();
  const PersonPose pose = person.poseAt(20.0);
  const PersonDimensions& dims = person.dimensions();
  double nearest = 1e9, nearest_along = 0;
  for (double z = dims.hip_height_m; z <= dims.head_height_m; z += 0.01) {
    const Eigen::Vector3d axis_B(pose.position_B.x(), pose.position_B.y(), person.groundZ() + z);
    const double along = (axis_B - eye).dot(ray);
    const double off = (axis_B - eye - along * ray).norm();
    if (off < nearest) nearest = off, nearest_along = along;
  }
  EXPECT_LT(nearest, dims.torso_radius_m);
  EXPECT_GT(nearest_along, 0.0);
  EXPECT_LT(nearest_along, (p2 - eye).norm());

  const RunSummary s = runQuiet(sc);
  EXPECT_EQ(s.judge.violations, 0);
  EXPECT_EQ(s.judge.protective_breaches, 0);
  EXPECT_EQ(s.non_finite_commands, 0);
  // Hidden is not free: the supervisor holds the arm while it is behind the person.
  EXPECT_GE(s.safety.stops, 1);
  ASSERT_NO_FATAL_FAILURE(expectEveryWaypointReached(sc, s));
  std::printf("person_occludes_arm: min separation %.3f m, stops %d, stopped %.1f s, last waypoint %.1f s\n",
              s.judge.min_separation_m, s.safety.stops, s.safety.time_stopped_s,
              s.waypoints.back().reached_at_s.value_or(-1.0));
}
