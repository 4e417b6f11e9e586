// SelfFilter on synthetic frames of the Jaco2 (its VISUAL geometry is "measured"; the filter
// renders the COLLISION geometry) next to obstacles; robot/obstacle truth from the renderer's
// labels and from analytic point-to-primitive distances.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "setik/control_point.hpp"
#include "setik/error.hpp"
#include "setik/perception/depth_distance.hpp"
#include "setik/perception/self_filter.hpp"
#include "setik/simd.hpp"
#include "support/perception_scene.hpp"

using namespace setik;
using namespace setik::test_support;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {
RobotModelPtr jaco() {
  return std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(SETIK_SOURCE_DIR "/robots/j2s7s300.urdf"));
}
Eigen::VectorXd home() {
  Eigen::VectorXd q(7);
  q << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88;
  return q;
}

struct Frame {
  DepthImage depth;
  LabelImage labels;
};

// Robot (visual) + floor + a person (capsule torso, sphere head) + a box, rendered and noised.
Frame synthesize(const CameraModel& cam, const Kinematics& kin, const Isometry3d& X_BC, std::vector<Shape>& obstacles_B,
                 std::mt19937& rng, double noise_m = 0.0015) {
  DepthRenderer r(cam);
  const Isometry3d X_CB = X_BC.inverse();
  r.begin();
  drawRobot(r, kin, X_CB, /*visual=*/true);
  for (std::size_t i = 0; i < obstacles_B.size(); ++i)
    r.draw(obstacles_B[i], X_CB * obstacles_B[i].X_parent_shape, static_cast<int>(i));
  r.drawPlane(Plane::fromPointNormal({0, 0, -0.01}, {0, 0, 1}).transformed(X_CB), 500);
  r.finish();
  Frame f{r.depth(), r.labels()};
  std::normal_distribution<double> n(0, noise_m);
  for (float& z : f.depth.data)
    if (z > 0) z = static_cast<float>(z + n(rng));
  return f;
}

struct Counts {
  int robot = 0, robot_removed = 0, obstacle = 0, obstacle_removed = 0;
  int background = 0, background_removed = 0;  // the floor (label 500)
  int behind_outline = 0, behind_outline_removed = 0;  // seen within 2 cm past the robot's outline
};

// An obstacle pixel "lies 2 cm or more from the robot" when its point is >= 2 cm from the
// robot's (visual) geometry AND its line of sight does not pass within 2 cm of the robot
// before reaching it (points seen just past the robot's outline are in the filter's fringe by
// design: the collision geometry is 1 cm larger than the visual one). The second condition
// is checked with the visual geometry grown by 2 cm, rendered independently.
Counts score(const CameraModel& cam, const Frame& f, const DepthImage& filtered, const Kinematics& kin,
             const Isometry3d& X_BC, double min_gap = 0.02) {
  Counts c;
  DepthRenderer grown(cam);
  grown.begin();
  const RobotModel& m = kin.model();
  for (int i = 0; i < m.numLinks(); ++i)
    for (const Shape& s : m.link(i).visual)
      grown.draw(s.inflated(1.0, min_gap), X_BC.inverse() * kin.X_B_link(i) * s.X_parent_shape, i);
  grown.finish();
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const int label = f.labels.at(u, v);
      if (label < 0) continue;
      const bool removed = filtered.at(u, v) == 0.0f && f.depth.at(u, v) > 0.0f;
      if (label >= kRobotId) {
        ++c.robot;
        c.robot_removed += removed;
      } else {
        // Obstacle pixel: counted when >= min_gap from the robot. The floor is background:
        // its pixels in the 1 cm fringe by which the collision geometry exceeds the visual
        // geometry are removed by design (they lie behind the virtual robot).
        const Vector3d p_B = X_BC * cam.backproject(u, v, f.depth.at(u, v));
        if (distanceToRobot(kin, p_B) < min_gap) continue;
        const float g = grown.depth().at(u, v);
        if (g > 0.0f && g < f.depth.at(u, v)) {
          ++c.behind_outline;
          c.behind_outline_removed += removed;
          continue;
        }
        if (label == 500) {
          ++c.background;
          c.background_removed += removed;
          continue;
        }
        ++c.obstacle;
        c.obstacle_removed += removed;
      }
    }
  return c;
}
}  // namespace

TEST(SelfFilter, RemovesRobotKeepsObstaclesAcrossPoses) {
  const RobotModelPtr model = jaco();
  const CameraModel cam = kinectV2Ir();
  Kinematics kin(model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  Counts total;
  int frames = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::VectorXd q = k > 0 ? randomPoseNear(*model, home(), rng) : home();
    kin.update(q);
    const Vector3d eye(1.6 * std::cos(0.8 * k), 1.6 * std::sin(0.8 * k), 0.9 + 0.3 * U(rng));
    const Isometry3d X_BC = lookAt(eye, {0, 0, 0.5});
    // A person near the elbow/hand, plus a box on the floor.
    const Vector3d hand = kin.X_B_tip().translation();
    const Vector3d side = (hand - eye).cross(Vector3d::UnitZ()).normalized();
    // The person stands beside the hand, at least 7 cm from the robot's collision geometry:
    // nearer than tolerance (5 cm) + the collision margin in front of the robot an obstacle is
    // in the filter's blind band by design (see ToleranceBandAndInflation).
    double offset = 0.30;
    auto clearance = [&](double off) {
      double d = 1e9;
      for (int i = 0; i <= 20; ++i) {
        const Vector3d a = hand + off * side + Vector3d(0, 0, -0.1 - 0.45 + 0.045 * i);
        d = std::min(d, distanceToRobot(kin, a, /*visual=*/false) - 0.17);
      }
      return std::min(d, distanceToRobot(kin, hand + off * side + Vector3d(0, 0, 0.55), false) - 0.11);
    };
    while (clearance(offset) < 0.07) offset += 0.02;
    std::vector<Shape> obstacles{Shape::capsule(0.17, 0.9, translation(hand + offset * side + Vector3d(0, 0, -0.1))),
                                 Shape::sphere(0.11, translation(hand + offset * side + Vector3d(0, 0, 0.55))),
                                 Shape::box({0.3, 0.3, 0.3}, translation({0.4 * U(rng), 0.6, 0.15}))};
    const Frame f = synthesize(cam, kin, X_BC, obstacles, rng);
    // The filter gets a slightly wrong camera pose, as a real calibration.
    SelfFilter filter(model, cam, miscalibrated(X_BC, rng));
    DepthImage out;
    MaskImage mask;
    filter.filter(q, f.depth, out, &mask);
    const Counts c = score(cam, f, out, kin, X_BC);
    // Mask = removed pixels plus invalid pixels under the robot; never set outside the robot's
    // virtual silhouette.
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (f.depth.data[i] > 0 && out.data[i] == 0.0f) {
        ASSERT_EQ(mask.data[i], 255);
      }
      if (mask.data[i]) {
        ASSERT_GT(filter.virtualDepth().data[i], 0.0f);
      }
      if (out.data[i] != 0.0f) {
        ASSERT_EQ(out.data[i], f.depth.data[i]);
      }
    }
    EXPECT_GT(c.robot, 500) << "pose " << k;
    total.robot += c.robot, total.robot_removed += c.robot_removed;
    total.obstacle += c.obstacle, total.obstacle_removed += c.obstacle_removed;
    total.background += c.background, total.background_removed += c.background_removed;
    total.behind_outline += c.behind_outline, total.behind_outline_removed += c.behind_outline_removed;
    EXPECT_GT(c.obstacle, 5000) << "pose " << k;
    ++frames;
    EXPECT_GE(c.robot_removed, 0.995 * c.robot) << "pose " << k;
    EXPECT_LE(c.obstacle_removed, 0.005 * c.obstacle) << "pose " << k;
    EXPECT_LE(c.background_removed, 0.005 * c.background) << "pose " << k;
  }
  std::printf("self-filter over %d frames: robot pixels removed %d/%d (%.3f%%), obstacle pixels (>= 2 cm from the "
              "robot) removed %d/%d (%.3f%%), floor pixels removed %d/%d (%.3f%%); pixels seen within 2 cm past the robot's outline (excluded): %d, %d removed\n",
              frames, total.robot_removed, total.robot, 100.0 * total.robot_removed / total.robot,
              total.obstacle_removed, total.obstacle, 100.0 * total.obstacle_removed / total.obstacle,
              total.background_removed, total.background, 100.0 * total.background_removed / total.background,
              total.behind_outline, total.behind_outline_removed);
}

TEST(SelfFilter, RobotPartlyBehindCameraAndOutsideImage) {
  const RobotModelPtr model = jaco();
  const CameraModel cam = kinectV2Ir();
  Kinematics kin(model);
  kin.update(home());
  std::mt19937 rng(4);
  // Camera inside the arm's reach, looking down past the elbow: links cross the camera plane
  // and the image border.
  const Vector3d elbow = kin.X_B_link(model->joint(3).link_index).translation();
  const Isometry3d X_BC = lookAt(elbow + Vector3d(0.05, 0.08, 0.12), {0.0, 0.0, 0.0});
  const Vector3d hand = kin.X_B_tip().translation();
  std::vector<Shape> person{Shape::capsule(0.17, 0.9, translation(hand + Vector3d(0.0, -0.45, -0.2)))};
  const Frame f = synthesize(cam, kin, X_BC, person, rng);
  SelfFilter filter(model, cam, X_BC);
  DepthImage out = f.depth;
  filter.filter(home(), out, out);  // in place
  const Counts c = score(cam, f, out, kin, X_BC);
  EXPECT_GT(c.robot, 5000);
  EXPECT_GT(c.obstacle, 1000);
  EXPECT_GE(c.robot_removed, 0.995 * c.robot);
  EXPECT_LE(c.obstacle_removed, 0.005 * c.obstacle);
  for (float z : out.data) ASSERT_TRUE(std::isfinite(z));
}

TEST(SelfFilter, ToleranceBandAndInflation) {
  // A sphere obstacle straight in front of the hand: removed when nearer than t to the
  // (inflated) robot surface along the line of sight, kept when farther.
  const RobotModelPtr model = jaco();
  const CameraModel cam(320, 240, 250, 250, 160, 120);
  Kinematics kin(model);
  kin.update(home());
  const Vector3d hand = kin.X_B_tip().translation();
  const Vector3d eye = hand + Vector3d(1.2, 0.0, 0.0);
  const Isometry3d X_BC = lookAt(eye, hand);
  SelfFilter filter(model, cam, X_BC);
  DepthImage measured(cam.width(), cam.height(), 0.0f);
  Eigen::Vector2d uv;
  ASSERT_TRUE(cam.project(X_BC.inverse() * hand, uv));
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  filter.renderRobot(kin);
  const float dv = filter.virtualDepth().at(u, v);
  ASSERT_GT(dv, 0.5f);
  DepthImage out;
  for (double in_front : {0.03, 0.049, 0.051, 0.2}) {
    measured.at(u, v) = static_cast<float>(dv - in_front);
    filter.filter(home(), measured, out);
    EXPECT_EQ(out.at(u, v) == 0.0f, in_front < 0.05) << in_front;
  }
  // Padding grows the silhouette: a pixel just outside the collision geometry is removed
  // with 5 cm padding and kept without.
  int outside_u = u;
  while (outside_u < cam.width() - 1 && filter.virtualDepth().at(outside_u, v) > 0) ++outside_u;
  outside_u += 2;
  measured.fill(0.0f);
  const float behind = dv + 0.3f;  // background just beside the hand's silhouette
  measured.at(outside_u, v) = behind;
  filter.filter(home(), measured, out);
  EXPECT_EQ(out.at(outside_u, v), behind);
  SelfFilterOptions padded;
  padded.padding_m = 0.05;
  SelfFilter filter2(model, cam, X_BC, padded);
  filter2.filter(home(), measured, out);
  EXPECT_EQ(out.at(outside_u, v), 0.0f);
  SelfFilterOptions scaled;
  scaled.scale = 1.5;
  SelfFilter filter3(model, cam, X_BC, scaled);
  filter3.filter(home(), measured, out);
  EXPECT_EQ(out.at(outside_u, v), 0.0f);
}

TEST(SelfFilter, DistancesToAnObstacleNearTheArmMatchAnalytic) {
  // Robot + a sphere beside the hand, deeper than the control points (no shadow on the
  // closest point); after filtering, each control point's distance equals |P − C| − R within
  // the pixel-quantization bound (√2/2)·depth/f/cos θ.
  const RobotModelPtr model = jaco();
  const CameraModel cam = kinectV2Ir();
  Kinematics kin(model);
  kin.update(home());
  const std::vector<ControlPoint> cps = paperControlPoints(*model);
  const Vector3d hand = kin.X_B_link(cps[2].link_index).translation();
  const Vector3d eye(1.4, 0.9, 0.9);
  const Isometry3d X_BC = lookAt(eye, hand);
  const Vector3d view = (hand - eye).normalized();
  const Vector3d side = view.cross(Vector3d::UnitZ()).normalized();
  const Vector3d C = hand + 0.35 * side + 0.25 * view;  // beside and behind the hand
  const double R = 0.12;
  std::vector<Shape> obstacles{Shape::sphere(R, translation(C))};
  std::mt19937 rng(9);
  const Frame f = synthesize(cam, kin, X_BC, obstacles, rng, 0.0);
  SelfFilter filter(model, cam, X_BC);
  DepthImage out;
  filter.filter(home(), f.depth, out);
  // Remove the floor so that the sphere is the only obstacle.
  for (std::size_t i = 0; i < out.size(); ++i)
    if (f.labels.data[i] == 500) out.data[i] = 0.0f;
  DepthDistanceEvaluator eval(cam);
  std::vector<PointDistance> res(cps.size());
  eval.evaluate(out, X_BC, kin, cps, res);
  const Vector3d P = kin.X_B_link(cps[2].link_index) * cps[2].p_link;
  const double truth = (P - C).norm() - R;
  ASSERT_TRUE(res[2].found);
  const Vector3d S = C + R * (P - C).normalized();
  const Vector3d S_C = X_BC.inverse() * S;
  const double cos_theta = ((P - C).normalized()).dot((eye - S).normalized());
  ASSERT_GT(cos_theta, 0.2);
  const double bound = std::sqrt(0.5) * S_C.z() / cam.fx() / cos_theta + 1e-5;
  EXPECT_GE(res[2].distance_m, truth - 1e-5);
  EXPECT_LE(res[2].distance_m, truth + bound);
  EXPECT_NEAR((res[2].p_B_obstacle - C).norm(), R, 1e-4);
  std::printf("hand: distance %.5f m, analytic %.5f m, bound %.5f m\n", res[2].distance_m, truth, bound);
}

TEST(SelfFilter, BadInputs) {
  const RobotModelPtr model = jaco();
  const CameraModel cam(64, 48, 50, 50, 32, 24);
  SelfFilterOptions bad;
  bad.tolerance_m = -0.1;
  EXPECT_THROW(SelfFilter(model, cam, Isometry3d::Identity(), bad), Error);
  bad = {};
  bad.scale = 0;
  EXPECT_THROW(SelfFilter(model, cam, Isometry3d::Identity(), bad), Error);
  SelfFilter filter(model, cam, Isometry3d::Identity());
  DepthImage wrong(32, 24, 1.0f), out;
  EXPECT_THROW(filter.filter(home(), wrong, out), Error);
  DepthImage right(64, 48, 1.0f);
  EXPECT_THROW(filter.filter(Eigen::VectorXd::Zero(3), right, out), Error);
}

namespace {

// The filter's fast paths (cylinders and boxes cast several pixels at a time, the filter rule
// several pixels at a time, only the robot's rectangle visited), at every vector instruction
// set the CPU supports (setik/simd.hpp), against the straightforward
// computation over the whole image: every pixel's ray against every inflated collision shape
// with DepthRenderer::intersect, then the rule of self_filter.hpp per pixel. Random arm
// poses, random camera poses around the arm, the Kinect's lens distortion, measured depths
// drawn around the virtual ones (in front, within and beyond the tolerance, invalid: 0, NaN,
// +inf, negative).
// Exact equality of the virtual depth, the output depth and the mask.
TEST(SelfFilter, FastPathsEqualFullImageComputation) {
  const RobotModelPtr model = jaco();
  const CameraModel cam = kinectV2Ir();
  SelfFilterOptions o;
  o.padding_m = 0.03;
  o.scale = 1.05;
  std::vector<std::pair<int, Shape>> shapes;  // link, inflated collision shape
  for (int i = 0; i < model->numLinks(); ++i)
    for (const Shape& s : model->link(i).collision) shapes.emplace_back(i, s.inflated(o.scale, o.padding_m));
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> U(-1, 1);
  Kinematics kin(model);
  long robot_px = 0;
  const SimdLevel level_before = simdLevel();
  for (int k = 0; k < 10; ++k) {
    Eigen::VectorXd q = home();
    for (int j = 0; j < q.size(); ++j) q[j] += 1.2 * U(rng);
    kin.update(q);
    const Vector3d eye = Vector3d(1.6 * U(rng), 1.6 * U(rng), 0.8 + 0.6 * U(rng));
    const Isometry3d X_BC = lookAt(eye.normalized() * (1.2 + 0.8 * (U(rng) + 1)), Vector3d(0, 0, 0.4 + 0.2 * U(rng)));
    const Isometry3d X_CB = X_BC.inverse();
    // Reference virtual depth: every pixel, every shape.
    DepthImage virt(cam.width(), cam.height(), 0.0f);
    for (const auto& [link, s] : shapes) {
      const Isometry3d X_CS = X_CB * kin.X_B_link(link) * s.X_parent_shape;
      const Eigen::Matrix3d R_SC = X_CS.linear().transpose();
      const Vector3d o_S = -R_SC * X_CS.translation();
      for (int v = 0; v < cam.height(); ++v)
        for (int u = 0; u < cam.width(); ++u) {
          const double x = cam.rayX(u, v), y = cam.rayY(u, v);
          if (std::isnan(x)) continue;
          double t0, t1;
          if (!DepthRenderer::intersect(s, o_S, R_SC.col(2) + x * R_SC.col(0) + y * R_SC.col(1), t0, t1)) continue;
          const double t = t0 >= 1e-3 ? t0 : t1;  // the renderer's default near clip
          if (t < 1e-3) continue;
          const float z = static_cast<float>(t);
          if (virt.at(u, v) == 0.0f || z < virt.at(u, v)) virt.at(u, v) = z;
        }
    }
    // Measured frame: around the virtual depth where there is one, else a far background.
    DepthImage in(cam.width(), cam.height(), 0.0f);
    std::uniform_int_distribution<int> kind(0, 7);
    for (int v = 0; v < cam.height(); ++v)
      for (int u = 0; u < cam.width(); ++u) {
        const float dv = virt.at(u, v);
        const float base = dv > 0 ? dv : 3.0f;
        switch (kind(rng)) {
          case 0: in.at(u, v) = 0.0f; break;
          case 1: in.at(u, v) = std::numeric_limits<float>::quiet_NaN(); break;
          case 2: in.at(u, v) = base - static_cast<float>(o.tolerance_m); break;  // the rule's boundary
          case 3: in.at(u, v) = std::numeric_limits<float>::infinity(); break;
          case 4: in.at(u, v) = -base; break;
          default: in.at(u, v) = base + static_cast<float>(0.1 * U(rng)); break;
        }
      }
    for (SimdLevel level : {SimdLevel::Sse2, SimdLevel::Avx, SimdLevel::Avx512}) {
      if (level > simdSupported()) continue;
      setSimdLevel(level);
      SelfFilter f(model, cam, X_BC, o);
      DepthImage out;
      MaskImage mask;
      f.filter(kin, in, out, &mask);
      long diff_virt = 0, diff_out = 0, diff_mask = 0;
      int removed = 0;
      const float tol = static_cast<float>(o.tolerance_m);
      for (int v = 0; v < cam.height(); ++v)
        for (int u = 0; u < cam.width(); ++u) {
          const float dv = virt.at(u, v), m = in.at(u, v);
          const bool valid = m > 0.0f && std::isfinite(m);
          const bool robot = dv > 0.0f && !(valid && m <= dv - tol);
          const bool removes = robot && valid;
          const float want = removes ? 0.0f : m;
          removed += removes;
          robot_px += robot;
          diff_virt += f.virtualDepth().at(u, v) != dv;
          diff_out += std::memcmp(&out.at(u, v), &want, sizeof(float)) != 0;
          diff_mask += mask.at(u, v) != (robot ? 255 : 0);
        }
      EXPECT_EQ(diff_virt, 0) << "pose " << k << " " << toString(level);
      EXPECT_EQ(diff_out, 0) << "pose " << k << " " << toString(level);
      EXPECT_EQ(diff_mask, 0) << "pose " << k << " " << toString(level);
      EXPECT_EQ(f.removedCount(), removed) << "pose " << k << " " << toString(level);
    }
  }
  setSimdLevel(level_before);
  EXPECT_GT(robot_px, 20000);  // the arm is in view
}

}  // namespace
