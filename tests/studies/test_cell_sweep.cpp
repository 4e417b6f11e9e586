// The randomized cell of a sweep (`setik sweep --cell`, cell_variant.hpp). The draw is checked
// against what the variant's scenario itself says — eyes and calibration errors measured from
// the camera poses, people's speeds sampled from their scripts — not against the draw's own
// record; then short closed-loop cell sweeps of both case studies are judged on the true
// geometry (the Judge). The CMake option SETIK_LONG_CELL_SWEEPS adds 200-run cell sweeps of each
// case study.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "setik/error.hpp"
#include "setik/kinematics.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/studies/sweep.hpp"
#include "setik/studies/sweep_merge.hpp"
#include "support/sweep_runs.hpp"

namespace setik::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using test_support::caseStudy;

SweepOptions cellOptions(std::uint64_t seed) {
  SweepOptions o;
  o.seed = seed;
  o.cell.enabled = true;
  return o;
}

// Peak speeds of the feet centre and of the faster hand, sampled every 10 ms over [0, t_end].
struct SampledPeaks {
  double body = 0.0, hand = 0.0;
};
SampledPeaks samplePeaks(const Person& p, double t_end_s) {
  const double dt = 0.01;
  SampledPeaks k;
  PersonPose prev = p.poseAt(0.0);
  for (double t = dt; t <= t_end_s + 1e-9; t += dt) {
    const PersonPose q = p.poseAt(t);
    k.body = std::max(k.body, (q.position_B - prev.position_B).norm() / dt);
    k.hand = std::max({k.hand, (q.p_left_hand_B - prev.p_left_hand_B).norm() / dt,
                       (q.p_right_hand_B - prev.p_right_hand_B).norm() / dt});
    prev = q;
  }
  return k;
}

// The arm's workspace centre computed here from the scenario: the middle of the bounding box of
// the control points at q0 and the waypoints / fixed goal.
Eigen::Vector3d centreOf(const Scenario& s) {
  Kinematics kin(s.model);
  kin.update(s.q0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  for (const auto& cp : s.controller.control_points) add(kin.X_B_link(cp.link_index) * cp.p_link);
  if (s.goal.kind == GoalSpec::Kind::Waypoints)
    for (const auto& w : s.goal.waypoints_B) add(w);
  if (s.goal.kind == GoalSpec::Kind::Fixed) add(s.goal.p_B_fixed);
  return 0.5 * (lo + hi);
}

int quadrant(double x, double y) { return (x >= 0 ? 0 : 1) + (y >= 0 ? 0 : 2); }

void checkDraws(int case_study) {
  const Scenario base = caseStudy(case_study);
  const SweepOptions o = cellOptions(11);
  const CellOptions& c = o.cell;
  const Eigen::Vector3d centre = centreOf(base);
  const double base_radius = base.people[0].poseAt(0.0).position_B.norm();  // feet from B's z axis at t = 0
  constexpr int kVariants = 500;
  int two_cameras = 0, two_people = 0, believed_differs = 0, redraws = 0;
  int cam_quadrants[4] = {0, 0, 0, 0}, person_quadrants[4] = {0, 0, 0, 0};
  double max_t = 0, max_angle_deg = 0, min_latency = 1, max_latency = 0, max_body = 0, min_body = 1e9, max_hand = 0;
  for (int i = 0; i < kVariants; ++i) {
    CellDraw draw;
    const Scenario sc = makeVariant(base, o, i, nullptr, &draw);
    ASSERT_TRUE(sc.cameras.size() == 1 || sc.cameras.size() == 2) << "variant " << i;
    ASSERT_TRUE(sc.people.size() == 1 || sc.people.size() == 2) << "variant " << i;
    two_cameras += sc.cameras.size() == 2;
    two_people += sc.people.size() == 2;
    EXPECT_TRUE(sc.perception.occlusion.enabled) << "variant " << i;
    for (const auto& cam : sc.cameras) {
      // The eye, measured from the true pose.
      const Eigen::Vector3d eye = cam.X_BC.translation();
      const double d = eye.head<2>().norm();
      EXPECT_GE(d, c.camera_distance_min_m - 1e-9) << "variant " << i;
      EXPECT_LE(d, c.camera_distance_max_m + 1e-9) << "variant " << i;
      EXPECT_GE(eye.z(), c.camera_height_min_m - 1e-9) << "variant " << i;
      EXPECT_LE(eye.z(), c.camera_height_max_m + 1e-9) << "variant " << i;
      ++cam_quadrants[quadrant(eye.x(), eye.y())];
      // It looks at the workspace centre within the target jitter (per axis: a cube's half diagonal).
      const Eigen::Vector3d axis = cam.X_BC.linear().col(2), v = centre - eye;
      EXPECT_LE((v - v.dot(axis) * axis).norm(), c.camera_target_jitter_m * std::sqrt(3.0) + 1e-9) << "variant " << i;
      // The image's up is B's +z: the camera's y axis (down in the image) points downward.
      EXPECT_LT(cam.X_BC.linear().col(1).z(), 0.0);
      EXPECT_GE(cam.latency_s, c.latency_min_s);
      EXPECT_LE(cam.latency_s, c.latency_max_s);
      min_latency = std::min(min_latency, cam.latency_s);
      max_latency = std::max(max_latency, cam.latency_s);
      EXPECT_EQ(cam.profile, base.cameras[0].profile);
      EXPECT_EQ(cam.fx, base.cameras[0].fx);
      EXPECT_EQ(cam.width, base.cameras[0].width);
      // The calibration error, measured between the true and the believed pose.
      ASSERT_TRUE(cam.X_BC_believed.has_value());
      const Eigen::Isometry3d dX = cam.X_BC.inverse() * cam.believedX_BC();
      const double t = dX.translation().norm();
      const double angle_deg = Eigen::AngleAxisd(dX.linear()).angle() / kDeg;
      EXPECT_LE(t, c.calibration_translation_max_m + 1e-12) << "variant " << i;
      EXPECT_LE(angle_deg, c.calibration_rotation_max_deg + 1e-9) << "variant " << i;
      believed_differs += (t > 0 || angle_deg > 0);
      max_t = std::max(max_t, t);
      max_angle_deg = std::max(max_angle_deg, angle_deg);
      // Every camera alone passes the loader's coverage rule (checked on the first 100: each
      // check builds the camera's ray table).
      if (i < 100) {
        EXPECT_NO_THROW(requireCameraCoverage(sc, {cam}, "test"));
      }
    }
    for (const auto& cc : draw.cameras) redraws += cc.redraws;
    for (const auto& p : sc.people) {
      const SampledPeaks k = samplePeaks(p, sc.duration_s);
      // Sampling resolution: 1 %.
      EXPECT_LE(k.body, c.body_speed_max_mps * 1.01) << "variant " << i << " " << p.name();
      EXPECT_LE(k.hand, c.hand_speed_max_mps * 1.01) << "variant " << i << " " << p.name();
      max_body = std::max(max_body, k.body);
      min_body = std::min(min_body, k.body);
      max_hand = std::max(max_hand, k.hand);
      // Rotated about the base: the start lies as far from B's z axis as the base script's
      // (within the sweep's path shift), in any direction.
      const Eigen::Vector2d p0 = p.poseAt(0.0).position_B;
      EXPECT_NEAR(p0.norm(), base_radius, o.path_shift_m * std::sqrt(2.0) + 1e-9);
      ++person_quadrants[quadrant(p0.x(), p0.y())];
    }
  }
  for (int q = 0; q < 4; ++q) {
    EXPECT_GT(cam_quadrants[q], kVariants / 8) << "camera eyes in quadrant " << q;
    EXPECT_GT(person_quadrants[q], kVariants / 8) << "people's starts in quadrant " << q;
  }
  // One or two of each, each about half of the time (binomial: 500 · ½ ± 4.5 σ).
  EXPECT_NEAR(two_cameras, kVariants / 2, 50);
  EXPECT_NEAR(two_people, kVariants / 2, 50);
  // The ranges are used, not only respected.
  EXPECT_GT(max_t, 0.9 * c.calibration_translation_max_m);
  EXPECT_GT(max_angle_deg, 0.9 * c.calibration_rotation_max_deg);
  EXPECT_LT(min_latency, c.latency_min_s + 0.005);
  EXPECT_GT(max_latency, c.latency_max_s - 0.005);
  EXPECT_GE(believed_differs, 2 * kVariants / 2);
  EXPECT_LT(min_body, 0.2);
  EXPECT_GT(max_hand, 1.5);
  std::printf("[cell draw] case study %d: %d variants, %d with two cameras, %d with two people, %d poses redrawn, "
              "calibration error up to %.2f mm / %.3f deg, body peaks %.2f..%.2f m/s, hands up to %.2f m/s\n",
              case_study, kVariants, two_cameras, two_people, redraws, 1e3 * max_t, max_angle_deg, min_body, max_body,
              max_hand);
}

TEST(CellDraw, CaseStudy1DrawsLieInTheirRanges) { checkDraws(1); }
TEST(CellDraw, CaseStudy2DrawsLieInTheirRanges) { checkDraws(2); }

// A body speed drawn below what the hands allow is met exactly (sampled), and the script moves.
TEST(CellDraw, BodySpeedIsThePeakOfTheFeetWhenTheHandsAllowIt) {
  const Scenario base = caseStudy(2);  // walks up at a constant speed, hands at rest meanwhile
  SweepOptions o = cellOptions(5);
  o.cell.two_people_probability = 0.0;
  for (int i = 0; i < 20; ++i) {
    CellDraw draw;
    const Scenario sc = makeVariant(base, o, i, nullptr, &draw);
    ASSERT_EQ(sc.people.size(), 1u);
    const SampledPeaks k = samplePeaks(sc.people[0], sc.duration_s);
    if (k.hand < 0.99 * o.cell.hand_speed_max_mps) {  // the hands did not limit it
      EXPECT_NEAR(k.body, draw.people[0].body_speed_mps, 0.02 * draw.people[0].body_speed_mps) << "variant " << i;
    }
    EXPECT_GE(k.body, 0.99 * o.cell.body_speed_min_mps);
  }
}

TEST(CellDraw, DeterministicPerSeedAndIndex) {
  const Scenario base = caseStudy(1);
  const SweepOptions o = cellOptions(3);
  for (int i : {0, 7, 123}) {
    CellDraw a, b;
    const Scenario x = makeVariant(base, o, i, nullptr, &a), y = makeVariant(base, o, i, nullptr, &b);
    ASSERT_EQ(x.cameras.size(), y.cameras.size());
    for (std::size_t k = 0; k < x.cameras.size(); ++k) {
      EXPECT_TRUE(x.cameras[k].X_BC.isApprox(y.cameras[k].X_BC, 0.0));
      EXPECT_TRUE(x.cameras[k].believedX_BC().isApprox(y.cameras[k].believedX_BC(), 0.0));
      EXPECT_EQ(x.cameras[k].latency_s, y.cameras[k].latency_s);
    }
    ASSERT_EQ(x.people.size(), y.people.size());
    EXPECT_EQ(x.duration_s, y.duration_s);
    EXPECT_EQ(x.seed, y.seed);
  }
  CellDraw a, b;
  (void)makeVariant(base, o, 0, nullptr, &a);
  (void)makeVariant(base, o, 1, nullptr, &b);
  EXPECT_NE(a.cameras[0].azimuth_deg, b.cameras[0].azimuth_deg);
}

// A camera pose the loader's coverage rule refuses is drawn again; when none passes, the draw is
// an error naming the run.
TEST(CellDraw, UncoveredCameraPosesAreRedrawnOrRefused) {
  const Scenario base = caseStudy(1);
  SweepOptions o = cellOptions(9);
  o.cell.camera_distance_min_m = 5.0;  // beyond the Kinect's 4.5 m range: never covers the arm
  o.cell.camera_distance_max_m = 6.0;
  try {
    (void)makeVariant(base, o, 17);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("run 17"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("coverage"), std::string::npos) << e.what();
  }
  // Heights up to 6 m: many eyes look down too steeply to keep the arm's surroundings in view.
  o = cellOptions(9);
  o.cell.camera_height_max_m = 6.0;
  o.cell.camera_distance_min_m = 0.5;
  int redraws = 0;
  for (int i = 0; i < 40; ++i) {
    CellDraw draw;
    const Scenario sc = makeVariant(base, o, i, nullptr, &draw);
    for (std::size_t k = 0; k < sc.cameras.size(); ++k) {
      redraws += draw.cameras[k].redraws;
      EXPECT_NO_THROW(requireCameraCoverage(sc, {sc.cameras[k]}, "test"));
    }
  }
  EXPECT_GT(redraws, 0);
}

TEST(CellDraw, BadCellOptionsAreErrors) {
  SweepOptions o = cellOptions(1);
  o.cell.latency_max_s = 0.01;  // below the minimum
  EXPECT_THROW(o.validate(), Error);
  o = cellOptions(1);
  o.cell.two_cameras_probability = 1.5;
  EXPECT_THROW(o.validate(), Error);
  o = cellOptions(1);
  o.cell.body_speed_min_mps = 0.0;
  EXPECT_THROW(o.validate(), Error);
  o = cellOptions(1);
  o.every_motion_at_speed = true;  // the cell re-times the scripts itself
  EXPECT_THROW(o.validate(), Error);
  EXPECT_NO_THROW(cellOptions(1).validate());
}

// Per-run records without their measured wall time, as sweep.json text.
std::string recordsOf(SweepResult r) {
  for (auto& run : r.per_run) run.wall_time_s = 0.0;
  r.wall_time_s = 0.0;
  r.options.threads = 1;
  r.options.shard_index = 0;
  r.options.shard_count = 1;
  r.merged_from.clear();
  return r.toJson();
}

// Closed loop, short: the same records on 1 and on 2 threads, and the merge of two shards
// (written and read back as sweep.json) reproduces the one-process sweep.
TEST(CellSweep, ThreadsAndShardsGiveTheSameRecords) {
  const Scenario base = loadScenario(std::string(SETIK_TEST_DATA_DIR) + "/sweep_short.yaml");
  SweepOptions o = cellOptions(4);
  o.runs = 4;
  o.duration_s = 1.0;
  const auto [one, two] = test_support::sweepOnOneAndTwoThreads(base, o);
  EXPECT_EQ(recordsOf(one), recordsOf(two));
  for (const auto& r : one.per_run) EXPECT_TRUE(r.error.empty()) << r.error;
  std::vector<SweepResult> parts;
  for (int s = 0; s < 2; ++s) {
    SweepOptions so = o;
    so.shard_index = s;
    so.shard_count = 2;
    const SweepResult shard = runSweep(base, so);
    parts.push_back(sweepResultFromJson(shard.toJson(), "shard" + std::to_string(s)));
  }
  const SweepResult merged = mergeSweeps({parts[1], parts[0]}, {"shard1", "shard0"});
  EXPECT_EQ(recordsOf(merged), recordsOf(one));
  const std::string text = one.toJson();
  EXPECT_EQ(sweepResultFromJson(text, "one.json").toJson(), text);
  // A shard of a sweep without the cell is not part of a cell sweep.
  SweepResult other = parts[1];
  other.options.cell.enabled = false;
  EXPECT_THROW((void)mergeSweeps({parts[0], other}, {"a", "b"}), Error);
  other = parts[1];
  other.options.cell.latency_max_s = 0.09;
  EXPECT_THROW((void)mergeSweeps({parts[0], other}, {"a", "b"}), Error);
}

TEST(CellSweep, NearestRankPercentiles) {
  std::vector<double> x;
  for (int i = 100; i >= 1; --i) x.push_back(i);
  const Percentiles p = Percentiles::of(x);
  EXPECT_EQ(p.min, 1);
  EXPECT_EQ(p.p1, 1);
  EXPECT_EQ(p.p10, 10);
  EXPECT_EQ(p.p50, 50);
  EXPECT_EQ(p.p90, 90);
  EXPECT_EQ(p.p99, 99);
  EXPECT_EQ(p.max, 100);
  const Percentiles q = Percentiles::of({3.0, 1.0, 2.0});
  EXPECT_EQ(q.p50, 2.0);
  EXPECT_EQ(q.p10, 1.0);
  EXPECT_EQ(q.p90, 3.0);
}

void cellSweep(int n, int runs, double duration_s) {
  const Scenario base = caseStudy(n);
  SweepOptions o = cellOptions(2027);
  o.runs = runs;
  o.duration_s = duration_s;
  o.threads = 2;
  const SweepResult r = runSweep(base, o);
  double wall = 0;
  for (const auto& run : r.per_run) {
    EXPECT_TRUE(run.error.empty()) << "run " << run.index << ": " << run.error;
    wall += run.wall_time_s;
    if (run.violated() || run.judge.protective_breaches > 0)
      std::printf("[cell sweep] case study %d run %d (seed 2027): %ld violation steps, %ld breach steps, min "
                  "separation %.3f m, speed %.2f m/s\n",
                  n, run.index, run.judge.violations, run.judge.protective_breaches, run.judge.min_separation_m,
                  run.speed_mps);
  }
  EXPECT_EQ(r.runs, runs);
  EXPECT_EQ(r.violations, 0);
  EXPECT_EQ(r.judge.violations, 0);
  EXPECT_EQ(r.non_finite, 0);
  const CellTotals& c = r.cell;
  std::printf("[cell sweep] case study %d: %d runs x %.0f s (seed 2027), %d violating, %d with robot-caused breaches "
              "(%ld steps), %d non-finite, min separation %.3f m (p10 %.3f, median %.3f), below protective per run "
              "median %.2f / p90 %.2f / max %.2f s, stopped per run median %.2f / max %.2f s, visits %ld of %ld, "
              "%d runs with 2 cameras, %d with 2 people, %d poses redrawn, %.1f s wall (%.2f s per run on one "
              "core)\n",
              n, r.runs, duration_s, r.violations, r.breached, r.judge.protective_breaches, r.non_finite,
              c.min_separation_m.min, c.min_separation_m.p10, c.min_separation_m.p50, c.time_below_protective_s.p50,
              c.time_below_protective_s.p90, c.time_below_protective_s.max, c.time_stopped_s.p50, c.time_stopped_s.max,
              c.waypoints_reached, c.waypoints_started, c.two_camera_runs, c.two_people_runs, c.camera_redraws,
              r.wall_time_s, wall / std::max(1, r.runs));
}

// Run 284 of case study 2's 1000-run cell sweep (seed 2027): a person walks in at 1.4 m/s while
// the held arm evades the occlusion map's unknown space at up to 0.84 rad/s, with a component
// toward the person, and then stops. Braked at 3 rad/s² for every joint, the stop lasted 0.28 s
// and its end moved toward the person within 0.10 m: the judge counts violations. Braked at the
// controller's acceleration limits (the default) it does not. The judge is the reference.
TEST(CellSweepCaseStudies, AStopAtTheArmsAccelerationLimitsEndsBeforeThePerson) {
  auto runOne = [](double max_deceleration_rad_s2) {
    Scenario base = caseStudy(2);
    base.safety.supervisor.max_deceleration_rad_s2 = max_deceleration_rad_s2;
    SweepOptions o = cellOptions(2027);
    o.runs = 1000;
    o.duration_s = 15.0;
    o.threads = 1;
    o.shard_index = 284;
    o.shard_count = 1000;
    const SweepResult r = runSweep(base, o);
    EXPECT_EQ(r.per_run.size(), 1u);
    EXPECT_EQ(r.per_run.at(0).index, 284);
    EXPECT_TRUE(r.per_run.at(0).error.empty()) << r.per_run.at(0).error;
    return r.per_run.at(0).judge;
  };
  const auto former = runOne(3.0);
  EXPECT_GT(former.violations, 0);  // the test can fail: the former stop violates here
  const auto now = runOne(0.0);
  EXPECT_EQ(now.violations, 0);
  std::printf("[cell sweep] case study 2 run 284: stop at 3 rad/s² %ld violation steps, at the acceleration "
              "limits %ld (%ld breach steps, min separation %.3f m)\n",
              former.violations, now.violations, now.protective_breaches, now.min_separation_m);
}

// Short enough for `make test` (8 runs of 5 s: about 35 s each on the 2 shared cores).
TEST(CellSweepCaseStudies, CaseStudy1Short) { cellSweep(1, 8, 5.0); }
TEST(CellSweepCaseStudies, CaseStudy2Short) { cellSweep(2, 8, 5.0); }

#ifdef SETIK_LONG_SWEEPS
TEST(CellSweepCaseStudies, CaseStudy1Long) { cellSweep(1, 200, 12.0); }
TEST(CellSweepCaseStudies, CaseStudy2Long) { cellSweep(2, 200, 15.0); }
#endif

// The command line: --cell with the scenario's own speed range, or --cell-without-occlusion
// alone, is one error line and exit 2.
TEST(CellSweepCli, BadCombinationsAreErrors) {
  const std::string cli = SETIK_CLI;
  if (cli.empty()) GTEST_SKIP() << "the setik program is not built";
  const std::string sc = std::string(SETIK_TEST_DATA_DIR) + "/sweep_short.yaml";
  auto run = [&](const std::string& args, std::string& out) {
    std::FILE* p = ::popen((cli + " sweep " + sc + " --out /tmp/setik_cell_cli --quiet --no-plots " + args + " 2>&1").c_str(), "r");
    char buf[4096];
    std::size_t n;
    out.clear();
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int status = ::pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out;
  EXPECT_EQ(run("--cell --max-speed 1.0", out), 2);
  EXPECT_NE(out.find("setik: error: sweep: --max-speed"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(run("--cell-without-occlusion", out), 2);
  EXPECT_NE(out.find("only with --cell"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

}  // namespace
}  // namespace setik::sim
