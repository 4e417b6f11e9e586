// Scenario files: the shipped case studies load with the paper's hierarchies; every kind of
// bad input is a setik::Error naming the file, the key path and the reason.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "support/bad_input.hpp"

using namespace setik;
using namespace setik::sim;
using test_support::replaced;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kSource = SETIK_SOURCE_DIR;

std::string minimal() {
  return "duration_s: 2\n"
         "robot:\n"
         "  urdf: " + kSource + "/robots/j2s7s300.urdf\n"
         "  q0: [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]\n"
         "controller:\n"
         "  hierarchy:\n"
         "    - name: limits\n"
         "      tasks:\n"
         "        - {type: joint_limit, joints: [j2s7s300_joint_4]}\n"
         "    - name: obstacles\n"
         "      tasks:\n"
         "        - {type: obstacle, safety_distance_m: 0.35}\n"
         "    - name: ee\n"
         "      tasks:\n"
         "        - {type: position}\n"
         "goal: {position: [0.3, 0.3, 0.5]}\n"
         "cameras:\n"
         "  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}\n"
         "people:\n"
         "  - name: p\n"
         "    timeline:\n"
         "      - {t: 0, position: [1.5, 0]}\n"
         "      - {t: 2, position: [1.0, 0]}\n";
}

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("setik_scenario_test_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The error message of loading `text` as a scenario file.
std::string errorOf(const TempDir& dir, const std::string& text, const std::string& name = "s.yaml") {
  const std::string path = dir.write(name, text);
  return test_support::errorOf([&] { loadScenario(path); });
}

// A bad edit of the minimal scenario (`from` replaced by `to`) and what its error must say.
struct BadEdit {
  std::string from, to, message;
};
void expectEditErrors(const TempDir& dir, const std::vector<BadEdit>& edits) {
  for (const BadEdit& e : edits)
    EXPECT_THAT(errorOf(dir, replaced(minimal(), e.from, e.to)), HasSubstr(e.message)) << e.from << " -> " << e.to;
}

// A bad section appended to the minimal scenario and what its error must say.
struct BadSection {
  std::string yaml, message;
};
void expectSectionErrors(const TempDir& dir, const std::vector<BadSection>& sections) {
  for (const BadSection& e : sections)
    EXPECT_THAT(errorOf(dir, minimal() + e.yaml), HasSubstr(e.message)) << e.yaml;
}

}  // namespace

TEST(ScenarioLoader, ShippedCaseStudiesHaveThePapersHierarchies) {
  const Scenario c1 = loadScenario(kSource + "/scenarios/case_study_1.yaml");
  ASSERT_EQ(c1.controller.levels.size(), 3u);
  EXPECT_EQ(c1.controller.levels[0].tasks.size(), 3u);  // joints 2, 4, 6
  EXPECT_EQ(c1.controller.levels[1].tasks.size(), 3u);  // three control points
  EXPECT_EQ(c1.controller.levels[2].tasks.size(), 1u);  // end-effector position
  for (const auto& t : c1.controller.levels[1].tasks) {
    const auto& ob = std::get<ObstacleTaskConfig>(t);
    EXPECT_DOUBLE_EQ(ob.safety_distance_m, 0.35);
  }
  EXPECT_EQ(c1.goal.kind, GoalSpec::Kind::Waypoints);
  EXPECT_EQ(c1.goal.waypoints_B.front(), Eigen::Vector3d(-0.5, 0.4, 0.7));
  EXPECT_EQ(c1.goal.waypoints_B.back(), Eigen::Vector3d(0.5, 0.4, 0.7));
  Eigen::VectorXd home(7);
  home << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88;
  EXPECT_EQ(c1.q0, home);
  EXPECT_EQ(c1.cameras.size(), 1u);
  EXPECT_EQ(c1.cameras[0].width, 512);
  EXPECT_DOUBLE_EQ(c1.cameras[0].fx, 366.38);
  EXPECT_EQ(c1.people.size(), 1u);

  const Scenario c2 = loadScenario(kSource + "/scenarios/case_study_2.yaml");
  ASSERT_EQ(c2.controller.levels.size(), 4u);
  EXPECT_EQ(c2.controller.levels[1].tasks.size(), 6u);  // six walls
  EXPECT_EQ(c2.goal.kind, GoalSpec::Kind::Hold);
}

TEST(ScenarioLoader, AcceptsTheMinimalScenario) {
  TempDir dir;
  const Scenario s = loadScenario(dir.write("ok.yaml", minimal()));
  EXPECT_EQ(s.name, "ok");
  EXPECT_EQ(s.controller.control_points.size(), 3u);  // the paper's by default
  EXPECT_DOUBLE_EQ(s.cameras[0].rate_hz, 30.0);
}

TEST(ScenarioLoader, MissingRequiredKey) {
  TempDir dir;
  const std::string e = errorOf(dir, replaced(minimal(), "duration_s: 2\n", ""));
  EXPECT_THAT(e, HasSubstr("s.yaml"));
  EXPECT_THAT(e, HasSubstr("duration_s"));
  EXPECT_THAT(e, HasSubstr("missing"));
  EXPECT_THAT(errorOf(dir, replaced(minimal(), "  q0: [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]\n", "")),
              HasSubstr("robot.q0: missing"));
}

TEST(ScenarioLoader, WrongTypes) {
  TempDir dir;
  expectEditErrors(dir, {
      {"duration_s: 2", "duration_s: soon", "duration_s: expected a number, got 'soon'"},
      {"q0: [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]", "q0: [1, 2]", "robot.q0: expected 7 numbers, got 2"},
      {"{t: 2, position: [1.0, 0]}", "{t: two, position: [1.0, 0]}", "people[0].timeline[1].t: expected a number"},
      {"hierarchy:", "hierarchy: 3\n  old_hierarchy:", "controller.hierarchy: expected a list"},
  });
}

TEST(ScenarioLoader, UnknownKeysAreErrors) {
  TempDir dir;
  expectEditErrors(dir, {
      {"duration_s: 2", "duration_s: 2\nseeed: 3", "seeed: unknown key"},
      {"{type: obstacle, safety_distance_m: 0.35}", "{type: obstacle, safety_distnce_m: 0.35}",
       "controller.hierarchy[1].tasks[0].safety_distnce_m: unknown key"},
      {"{t: 2, position: [1.0, 0]}", "{t: 2, positon: [1.0, 0]}", "people[0].timeline[1].positon: unknown key"},
      {"{type: position}", "{type: teleport}", "unknown task type 'teleport'"},
  });
}

TEST(ScenarioLoader, BadValuesNameTheKey) {
  TempDir dir;
  expectEditErrors(dir, {
      {"{t: 2, position: [1.0, 0]}", "{t: 1, position: [1.0, 0]}\n      - {t: 0.5}",
       "people[0].timeline[2].t: keyframes must be in time order"},
      {"joints: [j2s7s300_joint_4]", "joints: [elbow]", "controller.hierarchy[0].tasks[0].joints: no joint 'elbow'"},
      {"duration_s: 2", "duration_s: -1", "duration_s: must be"},
  });
  // Thresholds validated by the controller config (σ_m < σ_s): named by file and task.
  EXPECT_THAT(errorOf(dir, replaced(minimal(), "{type: obstacle, safety_distance_m: 0.35}",
                                   "{type: obstacle, safety_distance_m: 0.35, physical_distance_m: 0.5}")),
              HasSubstr("s.yaml"));
  // Obstacle tasks without a camera.
  std::string no_cam = minimal();
  no_cam = replaced(no_cam, "cameras:\n  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}\n", "");
  EXPECT_THAT(errorOf(dir, no_cam), HasSubstr("cameras: the hierarchy has obstacle tasks but no camera"));
}

TEST(ScenarioLoader, NotYamlAndBrokenYaml) {
  TempDir dir;
  const std::string bin = dir.write("binary.yaml", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  EXPECT_THAT(test_support::errorOf([&] { loadScenario(bin); }), HasSubstr("binary.yaml: is a binary file, not YAML"));
  EXPECT_THAT(errorOf(dir, "duration_s: [1, 2\nrobot: {", "broken.yaml"), HasSubstr("broken.yaml: not valid YAML: line"));
  EXPECT_THAT(errorOf(dir, "just some text\n", "text.yaml"), HasSubstr("text.yaml: is not a YAML mapping"));
  EXPECT_THAT(errorOf(dir, "", "empty.yaml"), HasSubstr("empty.yaml: is not a YAML mapping"));
  EXPECT_THAT(test_support::errorOf([&] { loadScenario((dir.path() / "nope.yaml").string()); }),
              HasSubstr("nope.yaml: file not found"));
}

TEST(ScenarioLoader, MissingReferencedFiles) {
  TempDir dir;
  expectEditErrors(dir, {
      {kSource + "/robots/j2s7s300.urdf", "robots/missing.urdf",
       "robot.urdf: file not found: " + (dir.path() / "robots/missing.urdf").string()},
      {"  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}",
       "  - {camera_info: kinect_ir.yaml, pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}}",
       "cameras[0].camera_info: file not found"},
      {"  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}", "  - {extrinsics: x_bc.yaml}",
       "cameras[0].extrinsics: file not found"},
  });
  // A name that resolves to a directory (an empty one resolves to the scenario's own).
  expectEditErrors(dir, {
      {kSource + "/robots/j2s7s300.urdf", "\"\"",
       "robot.urdf: not a regular file: " + dir.path().lexically_normal().string()},
      {kSource + "/robots/j2s7s300.urdf", kSource + "/robots", "robot.urdf: not a regular file"},
      {"  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}", "  - {extrinsics: ., intrinsics: {width: 64, height: 48}}",
       "cameras[0].extrinsics: not a regular file"},
  });
}

TEST(ScenarioLoader, CameraInfoAndExtrinsicsFilesRelativeToTheScenario) {
  TempDir dir;
  dir.write("info.yaml",
            "image_width: 640\nimage_height: 480\ncamera_name: test\n"
            "camera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, 0, 501, 240, 0, 0, 1]}\n"
            "distortion_model: plumb_bob\n"
            "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n");
  dir.write("x.yaml", "parent_frame: base\nchild_frame: cam\ntranslation: [2, 0, 1]\nrotation: [-0.5, -0.5, 0.5, 0.5]\n");  // looking along -x, at the arm
  const std::string path = dir.write(
      "s.yaml", replaced(minimal(), "  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}",
                        "  - {camera_info: info.yaml, extrinsics: x.yaml, rate_hz: 15}"));
  const Scenario s = loadScenario(path);
  EXPECT_EQ(s.cameras[0].width, 640);
  EXPECT_DOUBLE_EQ(s.cameras[0].fy, 501.0);
  EXPECT_DOUBLE_EQ(s.cameras[0].rate_hz, 15.0);
  EXPECT_TRUE(s.cameras[0].X_BC.translation().isApprox(Eigen::Vector3d(2, 0, 1)));
}

TEST(ScenarioLoader, WalksAtTheGivenSpeedAndLaterKeysMustFollowTheWalk) {
  TempDir dir;
  const std::string walk = replaced(minimal(), "      - {t: 2, position: [1.0, 0]}\n",
                                   "      - {t: 2, walk: {path: [[1.5, 1.0], [0.5, 1.0]], speed_mps: 0.5}}\n");
  const Scenario s = loadScenario(dir.write("walk.yaml", walk));
  const Person& p = s.people.at(0);
  EXPECT_NEAR((p.poseAt(1.0).position_B - Eigen::Vector2d(1.5, 0.0)).norm(), 0.0, 1e-12);  // waits
  EXPECT_NEAR((p.poseAt(3.0).position_B - Eigen::Vector2d(1.5, 0.5)).norm(), 0.0, 1e-12);  // 0.5 m/s
  EXPECT_NEAR((p.poseAt(5.0).position_B - Eigen::Vector2d(1.0, 1.0)).norm(), 0.0, 1e-12);  // 2nd leg
  EXPECT_NEAR((p.poseAt(9.0).position_B - Eigen::Vector2d(0.5, 1.0)).norm(), 0.0, 1e-12);  // ends at 6 s
  EXPECT_THAT(errorOf(dir, walk + "      - {t: 5, position: [0, 0]}\n"),
              HasSubstr("people[0].timeline[2].t: keyframes must be in time order"));
}

// Likely unit mistakes: refused when certainly wrong, otherwise a warning on the Scenario that
// names the file, the field and the likely cause.
TEST(ScenarioLoader, ShippedScenariosAndTheMinimalOneHaveNoWarnings) {
  for (const char* f : {"case_study_1.yaml", "case_study_2.yaml", "walk_past.yaml", "case_study_1_along_links.yaml"})
    EXPECT_TRUE(loadScenario(kSource + "/scenarios/" + f).warnings.empty()) << f;
  TempDir dir;
  EXPECT_TRUE(loadScenario(dir.write("ok.yaml", minimal())).warnings.empty());
}

TEST(ScenarioLoader, JointAnglesInDegreesAreRefusedSlightlyOutsideTheLimitsWarned) {
  TempDir dir;
  const std::string home = "q0: [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]";
  // Home in degrees: joint 2 (limits [0.82, 5.46] rad) at 163 "rad".
  const std::string degrees = replaced(minimal(), home, "q0: [270, 163, 0, 43, 265, 257, 280]");
  EXPECT_THAT(errorOf(dir, degrees), HasSubstr("s.yaml: robot.q0[1]: joint j2s7s300_joint_2 starts at 163 rad"));
  EXPECT_THAT(errorOf(dir, degrees), HasSubstr("degrees given as radians? 163° = 2.845 rad"));
  // Joint 2 just below its lower limit: a warning, the run can still start.
  const Scenario s = loadScenario(dir.write("low.yaml", replaced(minimal(), home, "q0: [4.71, 0.7, 0.0, 0.75, 4.62, 4.48, 4.88]")));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_THAT(s.warnings[0], HasSubstr("low.yaml: robot.q0[1]: joint j2s7s300_joint_2 starts at 0.7 rad, outside its limits [0.8203, 5.463] rad"));
  // A continuous joint (joint 1) far beyond a turn: a warning naming degrees.
  const Scenario c = loadScenario(dir.write("cont.yaml", replaced(minimal(), home, "q0: [270, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]")));
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_THAT(c.warnings[0], HasSubstr("robot.q0[0]: joint j2s7s300_joint_1 starts at 270 rad, beyond ±4π (degrees given"));
}

TEST(ScenarioLoader, RollPitchYawBeyondATurnIsRefused) {
  TempDir dir;
  const std::string obj = minimal() + "scene:\n  objects:\n    - {type: sphere, radius: 0.1, position: [1, 0, 0], rpy: [0, 90, 0]}\n";
  EXPECT_THAT(errorOf(dir, obj), HasSubstr("s.yaml: scene.objects[0].rpy: component 1 = 90"));
  EXPECT_THAT(errorOf(dir, obj), HasSubstr("beyond ±2π: angles are in radians (degrees given? 90"));
  const std::string cam = replaced(minimal(), "  - pose: {eye: [2, 0, 1], target: [0, 0, 0.5]}",
                                  "  - pose: {translation: [2, 0, 1], rpy: [-90, 0, 90]}");
  EXPECT_THAT(errorOf(dir, cam), HasSubstr("cameras[0].pose.rpy: component 0 = -90"));
  // 2π itself is a turn, not a mistake.
  EXPECT_NO_THROW(loadScenario(dir.write("s.yaml", replaced(obj, "rpy: [0, 90, 0]", "rpy: [0, 6.2831853, 0]"))));
}

TEST(ScenarioLoader, ObstacleSafetyDistanceBeyondThePerceptionRadius) {
  TempDir dir;
  // 35 (cm?) against rho_m 0.5: refused.
  const std::string cm = replaced(minimal(), "safety_distance_m: 0.35", "safety_distance_m: 35");
  EXPECT_THAT(errorOf(dir, cm), HasSubstr("s.yaml: controller.hierarchy[1] (level 'obstacles').safety_distance_m: 35 m"));
  EXPECT_THAT(errorOf(dir, cm), HasSubstr("not below the perception radius perception.rho_m = 0.5 m"));
  // 0.48 + ε 0.05 > 0.5: activates late, a warning.
  const Scenario s = loadScenario(dir.write("late.yaml", replaced(minimal(), "safety_distance_m: 0.35", "safety_distance_m: 0.48")));
  ASSERT_EQ(s.warnings.size(), 1u);  // once, not per control point
  EXPECT_THAT(s.warnings[0], HasSubstr("late.yaml: controller.hierarchy[1] (level 'obstacles').safety_distance_m: "));
  EXPECT_THAT(s.warnings[0], HasSubstr("activation distance safety_distance_m + epsilon_m = 0.53 m is beyond the perception radius"));
  // A larger rho_m makes it fine.
  EXPECT_TRUE(loadScenario(dir.write("ok.yaml", replaced(minimal(), "safety_distance_m: 0.35", "safety_distance_m: 0.48") +
                                                    "perception: {rho_m: 0.8}\n"))
                  .warnings.empty());
}

TEST(ScenarioLoader, PeopleFasterThanWalkingAreWarnedFasterThanSprintingRefused) {
  TempDir dir;
  const std::string key = "      - {t: 2, position: [1.0, 0]}\n";
  const Scenario fast = loadScenario(
      dir.write("kmh.yaml", replaced(minimal(), key, "      - {t: 2, walk: {path: [[1.5, 2.0]], speed_mps: 5}}\n")));
  ASSERT_EQ(fast.warnings.size(), 1u);
  EXPECT_THAT(fast.warnings[0], HasSubstr("kmh.yaml: people[0].timeline[1].walk.speed_mps: 5 m/s is faster than people walk"));
  EXPECT_THAT(fast.warnings[0], HasSubstr("km/h given as m/s?"));
  EXPECT_THAT(errorOf(dir, replaced(minimal(), key, "      - {t: 2, walk: {path: [[1.5, 2.0]], speed_mps: 40}}\n")),
              HasSubstr("people[0].timeline[1].walk.speed_mps: 40 m/s is faster than any person runs"));
  // Keyframes 1 m apart 0.1 s apart (t in tenths of a second?): 10 m/s, a warning.
  const Scenario jump = loadScenario(dir.write("t.yaml", replaced(minimal(), key, "      - {t: 0.1, position: [0.5, 0]}\n")));
  ASSERT_EQ(jump.warnings.size(), 1u);
  EXPECT_THAT(jump.warnings[0], HasSubstr("t.yaml: people[0].timeline[1].position: the person moves at 10 m/s"));
  EXPECT_THAT(jump.warnings[0], HasSubstr("from people[0].timeline[0], faster than people walk"));
  // A step keyframe is a deliberate jump.
  EXPECT_TRUE(loadScenario(dir.write("step.yaml", replaced(minimal(), key, "      - {t: 0.1, position: [0.5, 0], ease: step}\n")))
                  .warnings.empty());
}

TEST(ScenarioLoader, PerceptionOutlierRejection) {
  TempDir dir;
  // On by default, with the library's defaults; every field can be set.
  const Scenario d = loadScenario(dir.write("d.yaml", minimal()));
  EXPECT_TRUE(d.perception.outliers.enabled);
  EXPECT_EQ(d.perception.outliers.min_neighbours, OutlierRejectionOptions{}.min_neighbours);
  const Scenario s = loadScenario(dir.write(
      "s.yaml", minimal() + "perception: {outliers: {enabled: false, window_radius_px: 2, min_neighbours: 5, "
                            "depth_tolerance_m: 0.01, depth_tolerance_per_m: 0.02}}\n"));
  EXPECT_FALSE(s.perception.outliers.enabled);
  EXPECT_EQ(s.perception.outliers.window_radius_px, 2);
  EXPECT_EQ(s.perception.outliers.min_neighbours, 5);
  EXPECT_DOUBLE_EQ(s.perception.outliers.depth_tolerance_m, 0.01);
  EXPECT_DOUBLE_EQ(s.perception.outliers.depth_tolerance_per_m, 0.02);
  const DepthCameraSensorOptions so = depthSensorOptions(s.perception, {}, 0.5, 4.5);
  EXPECT_FALSE(so.perception.outliers.enabled);
  EXPECT_EQ(so.perception.outliers.window_radius_px, 2);
  EXPECT_DOUBLE_EQ(so.perception.distance.min_valid_depth_m, 0.5);
  EXPECT_DOUBLE_EQ(so.perception.distance.max_valid_depth_m, 4.5);
  // Errors name the file, the key and the reason.
  expectSectionErrors(dir, {
      {"perception: {outliers: {min_neighbours: 9}}\n",
       "s.yaml: perception.outliers.min_neighbours: must be between 1 and 8"},
      {"perception: {outliers: {window_radius_px: 0}}\n",
       "s.yaml: perception.outliers.window_radius_px: must be 1, 2 or 3"},
      {"perception: {outliers: {depth_tolerance_m: -1}}\n",
       "s.yaml: perception.outliers.depth_tolerance_m: must be >= 0"},
      {"perception: {outliers: {min_neighbors: 2}}\n", "min_neighbors"},
  });
}

TEST(ScenarioLoader, PerceptionOcclusionMap) {
  TempDir dir;
  // Off by default; every field can be set.
  EXPECT_FALSE(loadScenario(dir.write("d.yaml", minimal())).perception.occlusion.enabled);
  const Scenario s = loadScenario(dir.write(
      "s.yaml", minimal() + "perception: {occlusion: {enabled: true, voxel_m: 0.04, human_speed_mps: 1.6, "
                            "person_reach_m: 0.7, free_margin_m: 0.01, foreground_tolerance_m: 0.06, "
                            "foreground_tolerance_per_m: 0.03, box: {min: [-1, -1, -0.4], max: [1, 1, 1.2]}}}\n"));
  const OcclusionMapOptions& o = s.perception.occlusion;
  EXPECT_TRUE(o.enabled);
  EXPECT_DOUBLE_EQ(o.voxel_m, 0.04);
  EXPECT_DOUBLE_EQ(o.human_speed_mps, 1.6);
  EXPECT_DOUBLE_EQ(o.person_reach_m, 0.7);
  EXPECT_DOUBLE_EQ(o.free_margin_m, 0.01);
  EXPECT_DOUBLE_EQ(o.foreground_tolerance_m, 0.06);
  EXPECT_DOUBLE_EQ(o.foreground_tolerance_per_m, 0.03);
  EXPECT_EQ(o.box_max_B, Eigen::Vector3d(1, 1, 1.2));
  // Errors name the file, the key and the reason.
  expectSectionErrors(dir, {
      {"perception: {occlusion: {voxel_m: 0}}\n", "s.yaml: perception.occlusion.voxel_m: must be within [0.005, 1] m"},
      {"perception: {occlusion: {person_reach_m: -0.1}}\n",
       "s.yaml: perception.occlusion.person_reach_m: must be finite and >= 0"},
      {"perception: {occlusion: {box: {min: [0, 0, 0], max: [1, -1, 1]}}}\n",
       "s.yaml: perception.occlusion.box: max must exceed min"},
      {"perception: {occlusion: {reach_m: 1}}\n", "perception.occlusion.reach_m: unknown key"},
  });
}
