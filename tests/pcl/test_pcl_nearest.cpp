// The depth-space distances against PCL's kd-tree (pcl::KdTreeFLANN, exact) on the plain point
// cloud of the same self-filtered frame, on a real frame (five people, with the arm composed in)
// and on the simulated Kinect v2 frame of a person beside the hand.
//
// What holds between the two (P = the control point in the camera frame, d_p = its depth):
//  * The depth-space candidate of a pixel at or behind P's depth (d_o >= d_p) is the pixel's
//    own cloud point. So with no occluder in front of P — no valid pixel with d_o < d_p whose
//    ray passes within ρ of P at P's depth, found here by scanning every pixel — the two
//    searches see the same points within ρ: equal distances (float cloud: within 1 mm).
//  * Otherwise the depth-space distance also counts the space hidden behind the occluders:
//    each pixel stands for the nearest point to P of its ray's hidden part, from its measured
//    depth on, which holds the pixel's own cloud point, so it is at most PCL's (+ 1e-6).
// The organized and octree searches must agree with the kd-tree (all three are exact).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "../../bench/pcl_peers.hpp"
#include "setik/perception/obstacle_perception.hpp"
#include "support/kinect_person_scene.hpp"
#include "support/real_depth_scene.hpp"

using namespace setik;
using namespace setik::test_support;
using bench::PclNearestPoint;
using bench::PclQuery;
using bench::PclSearch;

namespace {

struct FrameCase {
  const char* name;
  RobotModelPtr model;
  const CameraModel& camera;
  Eigen::Isometry3d X_BC;
  Eigen::VectorXd q;
  const DepthImage& depth;
};

// Is there a valid pixel in front of P (d_o < d_p) whose ray passes within rho of P at P's depth?
bool occludedInFront(const CameraModel& cam, const DepthImage& depth, const Eigen::Vector3d& P, double rho) {
  if (P.z() <= 0) return false;
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      const double d = depth.at(u, v);
      if (!(d > 0) || d >= P.z() || std::isnan(cam.rayX(u, v))) continue;
      if ((Eigen::Vector3d(cam.rayX(u, v), cam.rayY(u, v), 1.0) * P.z() - P).norm() <= rho) return true;
    }
  return false;
}

struct Tally {
  int unoccluded_found = 0, occluded_found = 0;
  void add(const Tally& o) {
    unoccluded_found += o.unoccluded_found;
    occluded_found += o.occluded_found;
  }
};

Tally compare(const FrameCase& f, double rho) {
  std::vector<ControlPoint> points = spreadControlPoints(f.model, 16);
  for (const ControlPoint& cp : paperControlPoints(*f.model)) points.push_back(cp);
  ObstaclePerceptionOptions o;
  o.filter.padding_m = 0.03;
  o.distance.rho_m = rho;
  ObstaclePerception ours(f.model, f.camera, f.X_BC, points, o);
  const auto res = ours.process(f.q, f.depth);
  const DepthImage& filtered = ours.filtered();
  PclNearestPoint kd(f.camera, PclSearch::KdTree, PclQuery::Nearest, rho);
  PclNearestPoint organized(f.camera, PclSearch::Organized, PclQuery::Radius, rho);
  PclNearestPoint octree(f.camera, PclSearch::Octree, PclQuery::Nearest, rho);
  const bool organized_applies = !f.camera.hasDistortion();
  kd.setFrame(filtered);
  if (organized_applies) organized.setFrame(filtered);
  octree.setFrame(filtered);
  EXPECT_GT(kd.cloudSize(), 10000u) << f.name;

  Tally t;
  std::printf("%s, rho = %.1f m, %zu cloud points (self-filtered)\n", f.name, rho, kd.cloudSize());
  std::printf("  %-12s %6s %9s %9s %9s %9s %9s  %s\n", "point", "d_p", "ours", "pcl_kd", "pcl_org", "pcl_oct",
              "kd-ours", "occluder in front / ours is shadow");
  const auto show = [](bool found, double d) { return found ? d : -1.0; };
  const Eigen::Isometry3d X_CB = f.X_BC.inverse();
  Kinematics kin(f.model);
  kin.update(f.q);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d P = X_CB * (kin.X_B_link(points[i].link_index) * points[i].p_link);
    const auto k = kd.query(P), g = organized.query(P), c = octree.query(P);
    const PointDistance& d = res[i];
    const bool occluded = occludedInFront(f.camera, filtered, P, rho);
    std::printf("  %-12s %6.3f %9.4f %9.4f %9.4f %9.4f %9.4f  %s / %s\n", points[i].name.c_str(), P.z(),
                show(d.found, d.distance_m), show(k.found, k.distance_m), show(g.found, g.distance_m),
                show(c.found, c.distance_m), d.found && k.found ? k.distance_m - d.distance_m : 0.0,
                occluded ? "yes" : "no", d.shadow ? "yes" : "no");
    SCOPED_TRACE(std::string(f.name) + ", " + points[i].name);
    // The three PCL searches of the same cloud (the organized one needs a pinhole camera:
    // it fits a projection matrix to the cloud).
    EXPECT_EQ(c.found, k.found);
    if (k.found && c.found) {
      EXPECT_NEAR(c.distance_m, k.distance_m, 1e-6);
    }
    if (organized_applies) {
      EXPECT_EQ(g.found, k.found);
      if (k.found && g.found) {
        EXPECT_NEAR(g.distance_m, k.distance_m, 1e-6);
      }
    }
    if (!occluded) {
      EXPECT_EQ(d.found, k.found);
      if (d.found && k.found) {
        EXPECT_NEAR(d.distance_m, k.distance_m, 1e-3);
      }
      if (k.found) ++t.unoccluded_found;
    } else if (k.found) {
      // An occluder in front: ours counts the hidden part of every pixel's ray, which holds
      // the pixel's measured point, so it is never farther than the nearest cloud point.
      ++t.occluded_found;
      EXPECT_TRUE(d.found);
      EXPECT_LE(d.distance_m, k.distance_m + 1e-6);
    }
  }
  std::printf("  obstacle within rho: %d points with no occluder in front, %d with one\n", t.unoccluded_found,
              t.occluded_found);
  return t;
}

TEST(PclNearest, RealFrameDepthSpaceAgreesWithKdTree) {
  const RealDepthScene s;
  EXPECT_GT(s.arm_pixels, 3000);
  const FrameCase f{"real frame (five people + arm)", s.model, s.camera, s.X_BC, s.q, s.depth};
  Tally t;
  for (double rho : {0.5, 0.8}) t.add(compare(f, rho));
  // Both cases must occur, or the checks above would be vacuous.
  EXPECT_GT(t.unoccluded_found, 0);
  EXPECT_GT(t.occluded_found, 0);
}

TEST(PclNearest, SimulatedFrameDepthSpaceAgreesWithKdTree) {
  const KinectPersonScene s(false);
  Tally t;
  for (int c = 0; c < 2; ++c) {
    const FrameCase f{c == 0 ? "simulated frame, camera 1" : "simulated frame, camera 2", s.model, s.camera,
                      c == 0 ? s.X_BC : s.X_BC2, s.q, c == 0 ? s.depth : s.depth2};
    t.add(compare(f, 0.5));
  }
  EXPECT_GT(t.unoccluded_found, 0);
  EXPECT_GT(t.occluded_found, 0);
}

}  // namespace
