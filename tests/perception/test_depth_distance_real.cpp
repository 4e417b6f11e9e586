// Depth-space distances on a real depth frame (tests/data/real_depth: five people, Kinect v1)
// with control points placed just beside a person's silhouette, where the occlusion rule
// decides: against the brute-force point cloud in which every valid pixel stands for the
// hidden half-line behind its point (support/perception_scene.hpp). Also measures how much the
// shadow-at-P's-depth rule of Flacco et al. overestimates there.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "setik/perception/camera_info.hpp"
#include "setik/perception/depth_distance.hpp"
#include "setik/perception/depth_image.hpp"
#include "support/perception_scene.hpp"
#include "support/real_depth_frame.hpp"

using namespace setik;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

using RealFrame = test_support::RealDepthFrame;

// Brute force: the nearest of the points point(u, v, d) of the valid pixels (depth d, at most
// max_depth_m) within the region (the cube of half side rho about P), or +inf when none is.
template <class PointOf>
double nearestInRegion(const CameraModel& cam, const DepthImage& depth, const Vector3d& P, double rho,
                       double max_depth_m, PointOf point) {
  double best = rho * rho;
  bool found = false;
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const double d = depth.at(u, v);
      if (!(d > 0) || d > max_depth_m) continue;
      const Vector3d e = point(u, v, d) - P;
      if (e.cwiseAbs().maxCoeff() <= rho && e.squaredNorm() <= best) best = e.squaredNorm(), found = true;
    }
  return found ? std::sqrt(best) : std::numeric_limits<double>::infinity();
}

// Flacco's rule: a point q nearer than P slides along its ray to P's depth (one deeper than
// P.z() + rho cannot reach the region).
double flaccoDistance(const CameraModel& cam, const DepthImage& depth, const Vector3d& P, double rho) {
  return nearestInRegion(cam, depth, P, rho, P.z() + rho,
                         [&](int u, int v, double d) { return cam.backproject(u, v, std::max(d, P.z())); });
}

// The plain point cloud: the nearest measured point d_o·r in the region, no occlusion rule.
double pointCloudDistance(const CameraModel& cam, const DepthImage& depth, const Vector3d& P, double rho) {
  return nearestInRegion(cam, depth, P, rho, std::numeric_limits<double>::infinity(),
                         [&](int u, int v, double d) { return cam.backproject(u, v, d); });
}

// Control points beside the people's silhouettes: on rows through the people, a pixel of a
// person (1.7-3.2 m) whose horizontal neighbour is background at least 1 m farther; P lies on
// the ray of a background pixel `offset_px` beyond the edge, at the person's depth + `behind_m`.
std::vector<Vector3d> pointsBesideSilhouettes(const RealFrame& f) {
  std::vector<Vector3d> points;
  const int offsets_px[] = {4, 30, 60, 90};
  const double behind_m[] = {0.1, 0.25, 0.4, -0.05};
  for (int v = 120; v <= 320; v += 40)
    for (int u = 1; u + 1 < f.camera.width(); ++u)
      for (int side : {1, -1}) {  // person on the left of the edge (side 1) or on its right
        const float a = f.depth.at(u, v), b = f.depth.at(u + side, v);
        if (!(a > 1.7f && a < 3.2f && b > a + 1.0f)) continue;
        for (int k : offsets_px) {
          const int up = u + side * (1 + k);
          if (!f.camera.inImage(up, v)) continue;
          for (double dz : behind_m) points.push_back(f.camera.backproject(up, v, 1.0) * (a + dz));
        }
        u += 10;  // the next edge
      }
  return points;
}

TEST(DepthDistanceRealFrame, NeverFartherThanTheHiddenSpaceBesideSilhouettes) {
  const RealFrame f;
  const double rho = 0.5;
  DepthDistanceOptions opt;
  opt.rho_m = rho;
  const DepthDistanceEvaluator eval(f.camera, opt);
  test_support::BruteForceDistance brute(f.camera, rho);
  brute.setFrame(f.depth);
  const std::vector<Vector3d> points = pointsBesideSilhouettes(f);
  ASSERT_GE(points.size(), 60u);
  int found = 0, shadows = 0, flacco_farther = 0, flacco_beyond_cloud = 0;
  double worst_diff = 0, worst_flacco_excess = 0, worst_beyond_cloud = 0;
  for (const Vector3d& P : points) {
    const PointDistance got = eval.evaluate(f.depth, Isometry3d::Identity(), P);
    const test_support::BruteForceResult want = brute.query(P);
    ASSERT_EQ(got.found, want.found) << "P " << P.transpose();
    if (!want.found) continue;
    ++found;
    shadows += got.shadow;
    EXPECT_LE(got.distance_m, want.distance_m + 1e-9) << "P " << P.transpose();
    EXPECT_NEAR(got.distance_m, want.distance_m, 1e-9) << "P " << P.transpose();
    worst_diff = std::max(worst_diff, std::abs(got.distance_m - want.distance_m));
    const double flacco = flaccoDistance(f.camera, f.depth, P, rho);
    EXPECT_GE(flacco, want.distance_m - 1e-9);  // t* is the minimum over each hidden half-line
    // Each half-line starts at its measured point: never farther than the plain point cloud.
    const double cloud = pointCloudDistance(f.camera, f.depth, P, rho);
    EXPECT_LE(got.distance_m, cloud + 1e-9);
    if (std::min(flacco, rho) > cloud + 1e-3) ++flacco_beyond_cloud;
    worst_beyond_cloud = std::max(worst_beyond_cloud, std::min(flacco, rho) - cloud);
    const double excess = std::min(flacco, rho) - want.distance_m;
    if (excess > 1e-3) ++flacco_farther;
    if (excess > worst_flacco_excess) {
      worst_flacco_excess = excess;
      std::printf("  P = (%.3f, %.3f, %.3f): t* %.4f m, reference %.4f m, shadow-at-P's-depth %.4f m\n", P.x(),
                  P.y(), P.z(), got.distance_m, want.distance_m, flacco);
    }
  }
  std::printf("real frame: %zu points beside silhouettes, %d within rho (%d shadow), worst |t* - reference| %.2g m; "
              "the shadow-at-P's-depth rule is farther than the reference for %d of them (by up to %.1f mm) and "
              "farther than the plain point cloud's nearest point for %d (by up to %.1f mm)\n",
              points.size(), found, shadows, worst_diff, flacco_farther, 1e3 * worst_flacco_excess, flacco_beyond_cloud,
              1e3 * worst_beyond_cloud);
  EXPECT_GT(found, static_cast<int>(points.size()) / 2);
  EXPECT_GT(shadows, found / 4);
  // The reason for t*: the old rule is not conservative there.
  EXPECT_GT(flacco_farther, 0);
  EXPECT_GT(worst_flacco_excess, 1e-3);
}

}  // namespace
