// The self-filter on the arm's real shape: Kinova's official j2s7s300 description (COLLADA
// meshes) is rendered as the camera's scene, and the filter, which renders the padded
// collision meshes, must remove the arm and keep what is not the arm. Truth comes from the
// renderer's labels and from brute-force point-to-triangle distances (tests/support), not
// from the filter's own geometry.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "setik/error.hpp"
#include "setik/perception/obstacle_perception.hpp"
#include "setik/perception/self_filter.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/world.hpp"
#include "support/perception_scene.hpp"

using namespace setik;
using namespace setik::test_support;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

const std::string kRobots = std::string(SETIK_SOURCE_DIR) + "/robots";

RobotModelPtr kinova() {
  UrdfLoadOptions o;
  o.package_path = {kRobots};
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(
      kRobots + "/kinova_description/urdf/j2s7s300.urdf", "j2s7s300_link_base", "j2s7s300_end_effector", o));
}

struct Counts {
  int arm = 0, arm_removed = 0, fringe = 0;
  int far = 0, far_removed = 0;                // obstacles (people, boxes) >= 2 cm from the arm
  int background = 0, background_removed = 0;  // floor and the arm's post >= 2 cm from the arm
  int background_removed_beyond_band = 0;      // ... removed though farther than `band` from the arm
  void add(const Counts& c) {
    arm += c.arm, arm_removed += c.arm_removed, fringe += c.fringe, far += c.far, far_removed += c.far_removed;
    background += c.background, background_removed += c.background_removed;
    background_removed_beyond_band += c.background_removed_beyond_band;
  }
};

// Scores a filtered frame. `gap` (2 cm, or the padding + 1 cm when that is more: the padded
// silhouette is removed with what it hides, by design) defines "far from the arm". labels: [arm_first, arm_end) is the arm, [obstacle_first,
// obstacle_end) the obstacles, the rest background (the floor and the post the arm stands on,
// whose pixels just in front of the padded base, within the tolerance, are removed by design:
// `band` = padding + tolerance + the camera pose error bounds how far from the arm they are). A non-arm pixel counts as "far"
// when its point is >= 2 cm from the arm's visual meshes and its line of sight does not pass
// within 2 cm of them (the arm's meshes padded by 2 cm, rendered); the others are the fringe
// around the arm that the filter's padding removes by design.
Counts score(const CameraModel& cam, const DepthImage& depth, const LabelImage& labels, int arm_first, int arm_end,
             int obstacle_first, int obstacle_end, const DepthImage& filtered, const Kinematics& kin, const Isometry3d& X_BC,
             double band, double gap) {
  const double kGap = gap;
  DepthRenderer grown(cam);
  grown.begin();
  for (int i = 0; i < kin.model().numLinks(); ++i)
    for (const Shape& s : kin.model().link(i).visual)
      grown.draw(s.inflated(1.0, kGap), X_BC.inverse() * kin.X_B_link(i) * s.X_parent_shape, i);
  grown.finish();
  Counts c;
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const int label = labels.at(u, v);
      if (label < 0 || !(depth.at(u, v) > 0)) continue;
      const bool removed = filtered.at(u, v) == 0.0f;
      if (label >= arm_first && label < arm_end) {
        ++c.arm;
        c.arm_removed += removed;
        continue;
      }
      const float g = grown.depth().at(u, v);
      const Vector3d p_B = X_BC * cam.backproject(u, v, depth.at(u, v));
      if ((g > 0.0f && g < depth.at(u, v)) || distanceToRobot(kin, p_B, true, kGap) < kGap) {
        ++c.fringe;
        continue;
      }
      if (label >= obstacle_first && label < obstacle_end) {
        ++c.far;
        c.far_removed += removed;
      } else {
        ++c.background;
        c.background_removed += removed;
        if (removed && distanceToRobot(kin, p_B, true, band) >= band) ++c.background_removed_beyond_band;
      }
    }
  return c;
}

TEST(SelfFilterMeshes, RemovesTheOfficialKinovaArmAndKeepsObstacles) {
  const RobotModelPtr model = kinova();
  const CameraModel cam = kinectV2Ir();
  Kinematics kin(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> noise(0, 0.0015);
  Counts total;
  SelfFilterOptions options;
  options.padding_m = 0.015;
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd q(7);
    q << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88;
    if (k > 0) q = randomPoseNear(*model, q, rng);
    kin.update(q);
    const Vector3d eye(1.5 * std::cos(1.3 * k), 1.5 * std::sin(1.3 * k), 0.8 + 0.3 * U(rng));
    const Isometry3d X_BC = lookAt(eye, {0, 0, 0.45});
    const Isometry3d X_CB = X_BC.inverse();
    // A person beside the hand (7 cm or more from the arm), a box, the floor.
    const Vector3d hand = kin.X_B_tip().translation();
    const Vector3d side = (hand - eye).cross(Vector3d::UnitZ()).normalized();
    double offset = 0.25;
    while (distanceToRobot(kin, hand + offset * side, true, 1.0) < 0.17 + 0.07) offset += 0.02;
    const std::vector<Shape> obstacles{Shape::capsule(0.17, 0.9, translation(hand + offset * side + Vector3d(0, 0, -0.2))),
                                       Shape::box({0.3, 0.3, 0.3}, translation({0.3 * U(rng), 0.7, 0.15}))};
    DepthRenderer scene(cam);
    scene.begin();
    drawRobot(scene, kin, X_CB, /*visual=*/true);
    for (std::size_t i = 0; i < obstacles.size(); ++i) scene.draw(obstacles[i], X_CB * obstacles[i].X_parent_shape, int(i));
    scene.drawPlane(Plane::fromPointNormal({0, 0, -0.01}, {0, 0, 1}).transformed(X_CB), 500);
    scene.finish();
    DepthImage depth = scene.depth();
    for (float& z : depth.data)
      if (z > 0) z = static_cast<float>(z + noise(rng));
    // The filter's camera pose is slightly wrong, as a real calibration's.
    SelfFilter filter(model, cam, miscalibrated(X_BC, rng), options);
    DepthImage out;
    filter.filter(q, depth, out);
    const Counts c = score(cam, depth, scene.labels(), kRobotId, kRobotId + model->numLinks(), 0, 2, out, kin, X_BC,
                           options.padding_m + options.tolerance_m + 0.01, std::max(0.02, options.padding_m + 0.01));
    EXPECT_GT(c.arm, 3000) << "pose " << k;
    EXPECT_GT(c.far, 5000) << "pose " << k;
    EXPECT_GE(c.arm_removed, 0.99 * c.arm) << "pose " << k;
    EXPECT_EQ(c.far_removed, 0) << "pose " << k;
    // A few rays graze the silhouette's edge, where the filter's (slightly wrong) camera pose
    // and the scorer's padded meshes disagree by a pixel.
    EXPECT_LE(c.background_removed_beyond_band, 10) << "pose " << k;
    total.add(c);
  }
  std::printf("official Kinova meshes, 4 frames, padding 1.5 cm, camera pose off by 4 mm / 0.2 deg: arm pixels removed "
              "%d/%d (%.3f%%); obstacle pixels >= 2.5 cm from the arm removed %d/%d; background %d/%d (beyond padding + "
              "tolerance + 1 cm: %d); fringe (< 2.5 cm, excluded) %d\n",
              total.arm_removed, total.arm, 100.0 * total.arm_removed / total.arm, total.far_removed, total.far,
              total.background_removed, total.background, total.background_removed_beyond_band, total.fringe);
}

TEST(SelfFilterMeshes, CaseStudyCameraSeesTheMeshesAndTheFilterRemovesThem) {
  // The scenario's World renders the arm's visual meshes (fingers included); the filter is
  // built with the scenario's own self-filter settings, as the simulator's sensor is.
  const sim::Scenario sc = sim::loadScenario(std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_1_kinova_meshes.yaml");
  ASSERT_EQ(sc.cameras.size(), 1u);
  const auto& cc = sc.cameras[0];
  const CameraModel cam(cc.width, cc.height, cc.fx, cc.fy, cc.cx, cc.cy, cc.distortion);
  sim::World world(sc);
  const SelfFilterOptions& options = sc.perception.self_filter;
  SelfFilter filter(sc.model, cam, cc.X_BC, options);
  const int arm_first = static_cast<int>(world.obstacleShapes().size());
  const int arm_end = static_cast<int>(world.renderShapes().size());  // then the planes
  const int people_first = arm_first - static_cast<int>(world.peopleShapes().size());
  Counts total;
  for (double t : {0.0, 40.0}) {  // the person far, then close to the hand
    world.update(t);
    DepthRenderer r(cam);
    r.render(world.renderShapes(), world.planes(), cc.X_BC.inverse());
    DepthImage out;
    filter.filter(world.q(), r.depth(), out);
    const Counts c = score(cam, r.depth(), r.labels(), arm_first, arm_end, people_first, arm_first, out, world.arm(), cc.X_BC,
                           options.padding_m + options.tolerance_m + 0.01, std::max(0.02, options.padding_m + 0.01));
    EXPECT_GT(c.arm, 2000) << t;
    EXPECT_GE(c.arm_removed, 0.99 * c.arm) << t;
    EXPECT_EQ(c.far_removed, 0) << t;
    EXPECT_LE(c.background_removed_beyond_band, 10) << t;  // grazing rays at the silhouette's edge
    total.add(c);
  }
  std::printf("case_study_1_kinova_meshes camera: arm pixels removed %d/%d (%.3f%%), person pixels >= 4 cm from the "
              "arm removed %d/%d, background (floor, post) %d/%d, of which beyond padding + tolerance + 1 cm: %d\n",
              total.arm_removed, total.arm, 100.0 * total.arm_removed / total.arm, total.far_removed, total.far,
              total.background_removed, total.background, total.background_removed_beyond_band);
}

TEST(SelfFilterMeshes, AChainWithoutGeometryIsRefused) {
  UrdfLoadOptions bare;
  bare.load_meshes = false;  // the official URDF's geometry is all meshes: none is left
  bare.use_ros_package_path = false;
  const std::string urdf = kRobots + "/kinova_description/urdf/j2s7s300.urdf";
  auto model = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(urdf, "j2s7s300_link_base", "j2s7s300_end_effector", bare));
  const CameraModel cam = kinectV2Ir();
  try {
    SelfFilter f(model, cam, Isometry3d::Identity());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), testing::AllOf(testing::HasSubstr(urdf), testing::HasSubstr("no collision and no visual")));
  }
  EXPECT_THROW(ObstaclePerception(model, cam, Isometry3d::Identity(), paperControlPoints(*model)), Error);
}

}  // namespace
