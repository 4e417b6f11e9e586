// The per-frame perception path makes no heap allocation once constructed: operator new and
// malloc & co. are counted around renderer, self-filter, distances and ObstaclePerception::process,
// and around the occlusion map (observe, update, queries; also when the camera pose changes).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "setik/control_point.hpp"
#include "setik/perception/obstacle_perception.hpp"
#include "setik/perception/occlusion_map.hpp"
#include "support/perception_scene.hpp"

#include "support/allocation_hooks.hpp"

using namespace setik;
using namespace setik::test_support;

// What both tests run on: the Jaco² at a fixed pose on the floor plane, a distorted Kinect-like
// camera, its renderer and the perception, constructed before the counting starts.
class PerceptionAllocation : public testing::Test {
 protected:
  void SetUp() override {
#if !SETIK_NOALLOC_HOOKS
    GTEST_SKIP() << "allocation hooks are off under AddressSanitizer";
#endif
  }

  const RobotModelPtr model =
      std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(SETIK_SOURCE_DIR "/robots/j2s7s300.urdf"));
  const CameraModel cam{512, 424, 366.4, 367.1, 255.6, 204.0, {0.1, -0.3, 0.0, 0.0, 0.1}};
  Eigen::VectorXd q = (Eigen::VectorXd(7) << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88).finished();
  const Eigen::Isometry3d X_BC = lookAt({1.4, 0.9, 0.9}, {0, 0, 0.45});
  const std::vector<Plane> planes{Plane::fromPointNormal({0, 0, 0}, {0, 0, 1})};
  DepthRenderer renderer{cam};
  ObstaclePerception perception{model, cam, X_BC, paperControlPoints(*model)};
};

TEST_F(PerceptionAllocation, PerFramePathDoesNotAllocate) {
  std::vector<Shape> world{Shape::capsule(0.18, 0.8, translation({-0.2, 0.5, 0.5})), Shape::sphere(0.1, translation({0.3, 0.3, 0.6})),
                           Shape::box({0.3, 0.3, 0.3}, translation({0.5, -0.4, 0.15})),
                           Shape::cylinder(0.1, 0.4, translation({0.0, -0.5, 0.2}))};
  renderer.render(world, planes, X_BC.inverse());
  DepthImage frame = renderer.depth();
  perception.process(q, frame);  // warm-up
  const long before = g_allocations.load();
  g_counting = true;
  for (int i = 0; i < 5; ++i) {
    world[0].X_parent_shape.translation().x() += 0.01;
    q[1] += 0.01;
    renderer.render(world, planes, X_BC.inverse());
    std::copy(renderer.depth().data.begin(), renderer.depth().data.end(), frame.data.begin());
    const auto r = perception.process(q, frame);
    if (r.size() != 3u) ADD_FAILURE() << "expected 3 control points";
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter works.
  const long mark = g_allocations.load();
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(10);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load() - mark, 2);
}

TEST_F(PerceptionAllocation, OcclusionMapPerFramePathDoesNotAllocate) {
  const Eigen::Isometry3d X_BC2 = lookAt({1.5, 1.0, 1.0}, {0, 0, 0.45});
  std::vector<Shape> world{Shape::capsule(0.18, 0.8, translation({-0.2, 0.5, 0.5}))};
  OcclusionMap map(OcclusionMapOptions{}, 1);
  renderer.render({}, planes, X_BC.inverse());  // the static scene, then a person walks in
  DepthImage frame = renderer.depth();
  perception.process(q, frame);
  map.observe(0, cam, X_BC, frame, perception.mask(), perception.selfFilter().virtualDepth(), 0.5, 4.5);
  map.update(0.0);
  const long before = g_allocations.load();
  g_counting = true;
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    world[0].X_parent_shape.translation().x() += 0.02;
    renderer.render(world, planes, X_BC.inverse());
    std::copy(renderer.depth().data.begin(), renderer.depth().data.end(), frame.data.begin());
    perception.process(q, frame);
    map.observe(0, cam, i == 2 ? X_BC2 : X_BC, frame, perception.mask(), perception.selfFilter().virtualDepth(), 0.5,
                4.5);
    map.update((i + 1) / 30.0);
    const Eigen::Vector3d p(0.1 * i, 0.2, 0.5);
    sum += map.nearestUnknown(p, 0.5).distance_m + map.unseenFraction(p, 0.5);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GE(sum, 0.0);
}
