// OcclusionMap against brute force and analytic geometry: a camera at the base frame's origin
// (X_BC = identity, so the camera frame is the base frame: z forward, x right, y down) looking
// at a fronto-parallel wall, with occluders drawn into the frame as depth discs.
//  * soundness of "free": every voxel the map calls free has every pixel whose ray meets the
//    voxel's bounding sphere measured beyond the sphere (brute force over all pixels);
//  * usefulness: voxels well in front of the wall and inside the image are free;
//  * the arm's pixels (robot mask) hide what is behind them; out of view is not free;
//  * the memory: what walks into hidden space stays possible, grows at no less than human speed
//    (every hidden voxel within v·t of the last seen source), and not without bound (none
//    beyond the cube of the steps taken); seeing a voxel free clears it;
//  * two cameras: free in one is free; nearestUnknown and unseenFraction against a scan of
//    every voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "setik/error.hpp"
#include "setik/perception/obstacle_fusion.hpp"
#include "setik/perception/occlusion_map.hpp"
#include "setik/simd.hpp"
#include "setik/sim/simulated_camera.hpp"

using namespace setik;

namespace {

CameraModel kinect() { return CameraModel(512, 424, 366.38, 367.14, 255.65, 203.98); }

// Depth [m] of a wall z = wall_m, with discs (centre pixel, radius px, depth) drawn in front.
struct Disc {
  double u, v, r_px, depth_m;
};
DepthImage frame(const CameraModel& cam, double wall_m, const std::vector<Disc>& discs = {}) {
  DepthImage d(cam.width(), cam.height(), static_cast<float>(wall_m));
  for (const Disc& c : discs)
    for (int v = 0; v < cam.height(); ++v)
      for (int u = 0; u < cam.width(); ++u)
        if (std::hypot(u - c.u, v - c.v) <= c.r_px) d.at(u, v) = static_cast<float>(c.depth_m);
  return d;
}
MaskImage maskOf(const CameraModel& cam, const std::vector<Disc>& discs) {
  MaskImage m(cam.width(), cam.height(), 0);
  for (const Disc& c : discs)
    for (int v = 0; v < cam.height(); ++v)
      for (int u = 0; u < cam.width(); ++u)
        if (std::hypot(u - c.u, v - c.v) <= c.r_px) m.at(u, v) = 255;
  return m;
}

OcclusionMapOptions boxOptions() {
  OcclusionMapOptions o;
  o.voxel_m = 0.05;
  o.box_min_B = Eigen::Vector3d(-1.0, -0.3, 0.8);
  o.box_max_B = Eigen::Vector3d(1.0, 0.3, 1.85);  // in front of the walls (none at or beyond 1.9 m)
  return o;
}

// Distance from point c to the line through the origin along pixel (u, v)'s ray, and the
// depth (z) at the foot of the perpendicular.
double rayDistance(const CameraModel& cam, int u, int v, const Eigen::Vector3d& c, double& z_foot) {
  const Eigen::Vector3d r(cam.rayX(u, v), cam.rayY(u, v), 1.0);
  const double t = r.dot(c) / r.squaredNorm();
  z_foot = t;
  return (t * r - c).norm();
}

// Brute force: does any pixel whose ray meets the voxel's bounding sphere measure a depth at
// or before the sphere's far side (or nothing)? Pixels within three times the sphere's
// on-axis image radius of its centre's projection are tested (the image of a sphere 35° off
// axis is 1.5 times wider radially), the rest of the image cannot meet it.
bool someRayBlocked(const CameraModel& cam, const DepthImage& d, const Eigen::Vector3d& c, double a) {
  Eigen::Vector2d uv;
  if (!cam.project(c, uv)) return true;
  const int R = static_cast<int>(3.0 * cam.fx() * a / (c.z() - a)) + 3;
  for (int v = std::max(0, int(uv.y()) - R); v <= std::min(cam.height() - 1, int(uv.y()) + R); ++v)
    for (int u = std::max(0, int(uv.x()) - R); u <= std::min(cam.width() - 1, int(uv.x()) + R); ++u) {
      double z;
      if (rayDistance(cam, u, v, c, z) > a) continue;
      const float m = d.at(u, v);
      if (!(m > 0.0f) || m <= c.z() + a) return true;
    }
  return false;
}

}  // namespace

TEST(OcclusionMap, FreeOnlyWhereEveryRayThroughTheVoxelIsMeasuredBeyondIt) {
  const CameraModel cam = kinect();
  // A wall at 1.6 m and a disc nearer at 1.2 m (a person's body part): voxels behind the disc
  // and around the wall are not free.
  const DepthImage d = frame(cam, 1.6, {{300, 220, 30, 1.2}});
  OcclusionMap map(boxOptions(), 1);
  map.observe(0, cam, Eigen::Isometry3d::Identity(), d, MaskImage{}, DepthImage{}, 0.5, 4.5);
  map.update(0.0);
  const double a = 0.05 * std::sqrt(3.0) / 2.0;
  int free = 0, checked = 0;
  for (int k = 0; k < map.nz(); ++k)
    for (int j = 0; j < map.ny(); j += 2)
      for (int i = 0; i < map.nx(); i += 2) {
        const Eigen::Vector3d c = map.centre(i, j, k);
        if (map.cameraCell(0, i, j, k) != OcclusionMap::kFree) continue;
        ++free;
        ++checked;
        EXPECT_FALSE(someRayBlocked(cam, d, c, a)) << "voxel " << i << " " << j << " " << k << " at " << c.transpose();
      }
  EXPECT_GT(checked, 200);
  // Usefulness: at 0.825 m (well in front of the disc and the wall) a voxel whose image is
  // inside the frame by a margin is free; one whose image crosses the border is not.
  int outside = 0;
  for (int i = 0; i < map.nx(); ++i)
    for (int j = 0; j < map.ny(); ++j) {
      const Eigen::Vector3d c = map.centre(i, j, 0);
      Eigen::Vector2d uv;
      ASSERT_TRUE(cam.project(c, uv));
      const double r_px = 367.14 * a / (c.z() - a);
      const double m_in = 1.5 * r_px + 3, m_out = r_px;
      if (uv.x() > m_in && uv.y() > m_in && uv.x() < 511 - m_in && uv.y() < 423 - m_in) {
        EXPECT_EQ(map.cameraCell(0, i, j, 0), OcclusionMap::kFree) << c.transpose();
      }
      if (uv.x() < m_out || uv.y() < m_out || uv.x() > 511 - m_out || uv.y() > 423 - m_out) {
        EXPECT_EQ(map.cell(i, j, 0), OcclusionMap::kOutOfView) << c.transpose();
        ++outside;
      }
    }
  EXPECT_GT(outside, 0);
  EXPECT_GT(free, 0);
}

TEST(OcclusionMap, TheArmHidesWhatIsBehindItAndOutOfViewIsNotFree) {
  const CameraModel cam = kinect();
  const std::vector<Disc> arm = {{256, 204, 40, 1.0}};
  const DepthImage d = frame(cam, 1.9, arm);
  OcclusionMap map(boxOptions(), 1);
  map.observe(0, cam, Eigen::Isometry3d::Identity(), d, maskOf(cam, arm), DepthImage{}, 0.5, 4.5);
  map.update(0.0);
  // On the optical axis: in front of the arm free, behind it hidden (clear: nothing entered).
  auto at = [&](double z) {  // the voxel on the optical axis's side at depth z
    const int k = static_cast<int>(std::floor((z - 0.8) / 0.05));
    return std::make_tuple(20, 6, k);
  };
  auto [i0, j0, k0] = at(0.875);
  EXPECT_EQ(map.cell(i0, j0, k0), OcclusionMap::kFree);
  auto [i1, j1, k1] = at(1.425);
  EXPECT_EQ(map.cell(i1, j1, k1), OcclusionMap::kHidden);
  EXPECT_FALSE(map.possible(i1, j1, k1));
  EXPECT_FALSE(map.nearestUnknown(map.centre(i1, j1, k1), 0.1).found);

  // A camera pointed away (180° about y): every voxel out of view, unknown at distance 0.
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  OcclusionMap blind(boxOptions(), 1);
  blind.observe(0, cam, away, d, MaskImage{}, DepthImage{}, 0.5, 4.5);
  blind.update(0.0);
  for (int k = 0; k < blind.nz(); ++k) EXPECT_EQ(blind.cell(3, 3, k), OcclusionMap::kOutOfView);
  const OcclusionMap::Nearest n = blind.nearestUnknown(Eigen::Vector3d(0.0, 0.0, 1.2), 0.5);
  ASSERT_TRUE(n.found);
  EXPECT_EQ(n.distance_m, 0.0);
  EXPECT_DOUBLE_EQ(blind.unseenFraction(Eigen::Vector3d(0.0, 0.0, 1.2), 0.3), 1.0);
}

TEST(OcclusionMap, WhatWalksBehindTheArmStaysAndGrowsAtHumanSpeed) {
  const CameraModel cam = kinect();
  OcclusionMapOptions o = boxOptions();
  o.human_speed_mps = 1.5;
  OcclusionMap map(o, 1);
  const int nx = map.nx(), ny = map.ny(), nz = map.nz();
  const std::size_t voxels = static_cast<std::size_t>(nx) * ny * nz;
  auto id = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny + j) * nx + i; };
  std::vector<char> ever_source(voxels, 0), hand(voxels, 0);
  auto noteSources = [&](std::vector<char>& into) {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          if (map.cell(i, j, k) == OcclusionMap::kForeground || map.cell(i, j, k) == OcclusionMap::kOutOfView)
            into[id(i, j, k)] = 1;
  };
  // t = 0: the static scene, a wall at 1.9 m and the arm (a disc at 1.0 m).
  const std::vector<Disc> arm = {{256, 204, 120, 1.0}};
  const MaskImage mask = maskOf(cam, arm);
  map.observe(0, cam, Eigen::Isometry3d::Identity(), frame(cam, 1.9, arm), mask, DepthImage{}, 0.5, 4.5);
  map.update(0.0);
  noteSources(ever_source);
  // t = 1/30: a person: the body at 1.6 m and the hand at 1.5 m just right of the arm's
  // silhouette, both foreground.
  const Disc body{462, 204, 20, 1.6};
  std::vector<Disc> with_hand = {{390, 204, 12, 1.5}, body};
  with_hand.insert(with_hand.end(), arm.begin(), arm.end());
  map.observe(0, cam, Eigen::Isometry3d::Identity(), frame(cam, 1.9, with_hand), mask, DepthImage{}, 0.5, 4.5);
  map.update(1.0 / 30);
  noteSources(ever_source);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) hand[id(i, j, k)] = map.cell(i, j, k) == OcclusionMap::kForeground;
  ASSERT_GT(std::count(hand.begin(), hand.end(), 1), 0);
  // From t = 2/30 the arm, now larger, covers the hand: hidden; the body stays in view.
  const std::vector<Disc> big_arm = {{270, 204, 150, 1.0}};
  const MaskImage big_mask = maskOf(cam, big_arm);
  std::vector<Disc> arm_and_body = big_arm;
  arm_and_body.insert(arm_and_body.begin(), body);
  const DepthImage hidden = frame(cam, 1.9, arm_and_body);
  map.observe(0, cam, Eigen::Isometry3d::Identity(), hidden, big_mask, DepthImage{}, 0.5, 4.5);
  // Independent reference: breadth-first steps (26-neighbours) from the hand's voxels through
  // the voxels hidden in this frame; Chebyshev distances (voxels) to any voxel ever a source
  // and to this frame's sources.
  map.update(2.0 / 30);
  std::vector<char> now_source(voxels, 0);
  noteSources(now_source);
  // Within a person's reach: voxel centres within the reach plus a voxel's diagonal of the
  // centre of a voxel of a seen surface (Euclidean, in voxels).
  const double reach_voxels = o.person_reach_m / o.voxel_m + std::sqrt(3.0);
  auto euclid = [](int a, int b, int c) { return std::sqrt(double(a) * a + double(b) * b + double(c) * c); };
  std::vector<char> now_fg(voxels, 0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) now_fg[id(i, j, k)] = map.seenSurface(i, j, k);
  std::vector<int> bfs(voxels, -1), cheb(voxels, 1 << 20);
  std::vector<double> dist_fg(voxels, 1e9);
  std::vector<std::size_t> queue;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (hand[id(i, j, k)] && map.cell(i, j, k) == OcclusionMap::kHidden) {
          bfs[id(i, j, k)] = 0;
          queue.push_back(id(i, j, k));
        }
  ASSERT_FALSE(queue.empty());
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::size_t v = queue[q];
    const int i = static_cast<int>(v % nx), j = static_cast<int>((v / nx) % ny), k = static_cast<int>(v / (nx * ny));
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj, c = k + dk;
          if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
          const std::size_t w = id(a, b, c);
          if (bfs[w] >= 0 || map.cell(a, b, c) != OcclusionMap::kHidden) continue;
          bfs[w] = bfs[v] + 1;
          queue.push_back(w);
        }
  }
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (int c = 0; c < nz; ++c)
          for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a)
              if (ever_source[id(a, b, c)] || now_source[id(a, b, c)]) {
                const int d = std::max({std::abs(a - i), std::abs(b - j), std::abs(c - k)});
                cheb[id(i, j, k)] = std::min(cheb[id(i, j, k)], d);
                if (now_fg[id(a, b, c)]) dist_fg[id(i, j, k)] = std::min(dist_fg[id(i, j, k)], euclid(a - i, b - j, c - k));
              }
  // Steps the map owes: human speed × time, in whole voxels, never behind (1 at t = 1/30).
  double owed = 0.0;
  int steps_total = 1;
  int grew = 0;
  for (int f = 2; f <= 8; ++f) {
    const double t = f / 30.0;
    if (f > 2) {
      map.observe(0, cam, Eigen::Isometry3d::Identity(), hidden, big_mask, DepthImage{}, 0.5, 4.5);
      map.update(t);
    }
    owed += o.human_speed_mps / 30.0;
    const int steps = static_cast<int>(std::ceil(owed / o.voxel_m - 1e-9));
    owed -= steps * o.voxel_m;
    steps_total += steps;
    const double grown_voxels = o.human_speed_mps * (t - 1.0 / 30) / o.voxel_m;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t v = id(i, j, k);
          // Never behind human speed: hidden voxels the hand could have reached (within the
          // person's reach of the body, which is seen) are possible.
          if (bfs[v] >= 0 && bfs[v] <= grown_voxels && dist_fg[v] <= reach_voxels) {
            EXPECT_TRUE(map.possible(i, j, k)) << "t " << t << " at " << map.centre(i, j, k).transpose();
            grew += bfs[v] > 0;
          }
          // Not without bound: nothing beyond the steps taken from any source.
          if (cheb[v] > steps_total) {
            EXPECT_FALSE(map.possible(i, j, k)) << "t " << t << " at " << map.centre(i, j, k).transpose();
          }
        }
  }
  EXPECT_GT(grew, 0);
  // The person leaves (the body out of view... of this box: gone), the arm still hides where
  // the hand was: only hidden voxels within reach of a seen surface may still be possible
  // (none is left); the hand left with its body.
  map.observe(0, cam, Eigen::Isometry3d::Identity(), frame(cam, 1.9, big_arm), big_mask, DepthImage{}, 0.5, 4.5);
  map.update(9.0 / 30);
  int cleared = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (map.cell(i, j, k) != OcclusionMap::kHidden || !map.possible(i, j, k)) {
          cleared += bfs[id(i, j, k)] >= 0 && map.cell(i, j, k) == OcclusionMap::kHidden;
          continue;
        }
        double d = 1e9;
        for (int c = 0; c < nz; ++c)
          for (int b = 0; b < ny; ++b)
            for (int a = 0; a < nx; ++a)
              if (map.seenSurface(a, b, c)) d = std::min(d, euclid(a - i, b - j, c - k));
        EXPECT_LE(d, reach_voxels) << map.centre(i, j, k).transpose();
      }
  EXPECT_GT(cleared, 0);
  // Seen again: the arm moves away, the space is free and forgotten.
  map.observe(0, cam, Eigen::Isometry3d::Identity(), frame(cam, 1.9), MaskImage{}, DepthImage{}, 0.5, 4.5);
  map.update(10.0 / 30);
  int possible_hidden = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (map.cell(i, j, k) == OcclusionMap::kFree) {
          EXPECT_FALSE(map.possible(i, j, k));
        }
        possible_hidden += map.cell(i, j, k) == OcclusionMap::kHidden && map.possible(i, j, k);
      }
  EXPECT_EQ(possible_hidden, 0);
}

TEST(OcclusionMap, TwoCamerasFreeInOneIsFreeAndQueriesMatchAScan) {
  const CameraModel cam = kinect();
  const std::vector<Disc> arm = {{256, 204, 60, 1.0}};
  OcclusionMap map(boxOptions(), 2);
  // Camera 0 behind the arm, camera 1 with a clear view.
  map.observe(0, cam, Eigen::Isometry3d::Identity(), frame(cam, 1.9, arm), maskOf(cam, arm), DepthImage{}, 0.5, 4.5);
  map.observe(1, cam, Eigen::Isometry3d::Identity(), frame(cam, 2.5), MaskImage{}, DepthImage{}, 0.5, 4.5);
  map.update(0.0);
  int hidden_in_0 = 0;
  for (int k = 0; k < map.nz(); ++k)
    for (int j = 0; j < map.ny(); ++j)
      for (int i = 0; i < map.nx(); ++i) {
        auto seen = [](OcclusionMap::Cell c) { return c == OcclusionMap::kFree || c == OcclusionMap::kStatic; };
        const bool free_somewhere = seen(map.cameraCell(0, i, j, k)) || seen(map.cameraCell(1, i, j, k));
        EXPECT_EQ(map.cell(i, j, k) == OcclusionMap::kFree, free_somewhere);
        hidden_in_0 += map.cameraCell(0, i, j, k) == OcclusionMap::kHidden && map.cell(i, j, k) == OcclusionMap::kFree;
      }
  EXPECT_GT(hidden_in_0, 50);  // what camera 0 cannot see behind the arm, camera 1 sees free

  // Queries against a scan of every voxel (unknown: out of view, or hidden and possible).
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0, 0.0, 1.3), Eigen::Vector3d(0.35, 0.25, 1.9),
                                  Eigen::Vector3d(-0.5, 0.0, 1.0)}) {
    for (const double radius : {0.1, 0.3, 0.6}) {
      double best = 1e9;
      long total = 0, unseen = 0;
      for (int k = 0; k < map.nz(); ++k)
        for (int j = 0; j < map.ny(); ++j)
          for (int i = 0; i < map.nx(); ++i) {
            const Eigen::Vector3d c = map.centre(i, j, k);
            const OcclusionMap::Cell cell = map.cell(i, j, k);
            if (cell == OcclusionMap::kOutOfView || (cell == OcclusionMap::kHidden && map.possible(i, j, k))) {
              const Eigen::Vector3d lo = c.array() - 0.025, hi = c.array() + 0.025;
              best = std::min(best, (p.cwiseMax(lo).cwiseMin(hi) - p).norm());
            }
            if ((c - p).norm() <= radius) {
              ++total;
              unseen += cell != OcclusionMap::kFree;
            }
          }
      const OcclusionMap::Nearest n = map.nearestUnknown(p, radius);
      EXPECT_EQ(n.found, best <= radius) << p.transpose() << " r " << radius;
      if (n.found) {
        EXPECT_NEAR(n.distance_m, best, 1e-12);
        EXPECT_NEAR((n.p_B - p).norm(), n.distance_m, 1e-12);
      }
      EXPECT_DOUBLE_EQ(map.unseenFraction(p, radius), total ? double(unseen) / double(total) : 0.0);
    }
  }
}

TEST(OcclusionMap, UnknownSpaceBecomesTheObstacleWhenNearer) {
  const CameraModel cam = kinect();
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  OcclusionMap map(boxOptions(), 1);
  map.observe(0, cam, away, frame(cam, 2.0), MaskImage{}, DepthImage{}, 0.5, 4.5);
  map.update(0.0);
  std::vector<Eigen::Vector3d> p = {Eigen::Vector3d(0.0, 0.0, 1.2), Eigen::Vector3d(0.0, 0.0, 3.5)};
  std::vector<ObstacleInput> in(2);
  in[1].valid = true;
  in[1].p_B_obstacle = Eigen::Vector3d(0.0, 0.0, 3.6);
  addOcclusion(map, p, 0.5, in);
  EXPECT_TRUE(in[0].valid);  // inside out-of-view space
  EXPECT_NEAR((in[0].p_B_obstacle - p[0]).norm(), 0.0, 1e-12);
  EXPECT_EQ(in[1].p_B_obstacle, Eigen::Vector3d(0.0, 0.0, 3.6));  // beyond the box: unchanged
}

TEST(OcclusionMap, OptionsAreValidated) {
  OcclusionMapOptions o;
  o.voxel_m = 0.0;
  EXPECT_THROW(o.validate(), Error);
  o = OcclusionMapOptions{};
  o.box_max_B.x() = o.box_min_B.x();
  EXPECT_THROW(o.validate(), Error);
  o = OcclusionMapOptions{};
  o.human_speed_mps = -1;
  EXPECT_THROW(o.validate(), Error);
  EXPECT_NO_THROW(OcclusionMapOptions{}.validate());
}

namespace {

// A straightforward per-voxel reference of one camera's classification (the header's rules,
// read pixel by pixel over each voxel's footprint square, in double), fed the same frames.
struct ReferenceCamera {
  std::vector<float> static_depth;
  std::vector<OcclusionMap::Cell> cell;
  std::vector<char> surface;  // holds a foreground return's point

  void observe(const OcclusionMap& map, const CameraModel& cam, const Eigen::Isometry3d& X_BC, const DepthImage& raw,
               const MaskImage& mask, const DepthImage& virt, double min_valid_m, double max_valid_m) {
    const OcclusionMapOptions& o = map.options();
    const int w = cam.width(), h = cam.height();
    if (static_depth.empty()) static_depth.assign(static_cast<std::size_t>(w) * h, 0.0f);
    std::vector<float> md(static_cast<std::size_t>(w) * h), fgd(md.size());
    std::vector<char> raw_fg(md.size(), 0), robot(md.size(), 0);
    const float lo = static_cast<float>(min_valid_m), hi = static_cast<float>(max_valid_m);
    const float t0 = static_cast<float>(o.foreground_tolerance_m), t1 = static_cast<float>(o.foreground_tolerance_per_m);
    auto isValid = [&](float z) { return std::isfinite(z) && z > lo && z <= hi; };
    for (std::size_t p = 0; p < md.size(); ++p) {
      const float d = raw.data[p];
      const bool valid = isValid(d);
      // On a depth discontinuity of this frame: a valid 4-neighbour differs by more than the
      // tolerance at this pixel's depth.
      const int u = static_cast<int>(p % static_cast<std::size_t>(w)), v = static_cast<int>(p / static_cast<std::size_t>(w));
      bool edge = false;
      for (const auto& [du, dv] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}})
        if (valid && cam.inImage(u + du, v + dv)) {
          const float n = raw.data[cam.index(u + du, v + dv)];
          edge = edge || (isValid(n) && std::abs(d - n) > t0 + t1 * d);
        }
      robot[p] = !mask.empty() && mask.data[p] != 0;
      const float arm = virt.empty() ? 0.0f : virt.data[p];
      md[p] = valid ? d : robot[p] ? (arm > 0.0f ? arm : 0.0f) : hi;
      float& s = static_depth[p];
      const float tol = t0 + t1 * s;
      if (robot[p]) continue;
      if (!valid) s = 0.0f;
      else if (edge) continue;
      else if (s == 0.0f || d > s + tol) s = d;
      else if (d >= s - tol) s += 0.1f * (d - s);
      else raw_fg[p] = 1;
    }
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        int n = 0;
        for (int dv = -1; dv <= 1; ++dv)
          for (int du = -1; du <= 1; ++du)
            if ((du || dv) && cam.inImage(u + du, v + dv)) n += raw_fg[cam.index(u + du, v + dv)];
        fgd[cam.index(u, v)] = raw_fg[cam.index(u, v)] && n >= 2 ? md[cam.index(u, v)] : INFINITY;
      }
    cell.assign(static_cast<std::size_t>(map.nx()) * map.ny() * map.nz(), OcclusionMap::kOutOfView);
    surface.assign(cell.size(), 0);
    const double a = o.voxel_m * std::sqrt(3.0) / 2.0;
    std::size_t id = 0;
    for (int k = 0; k < map.nz(); ++k)
      for (int j = 0; j < map.ny(); ++j)
        for (int i = 0; i < map.nx(); ++i, ++id) {
          const Eigen::Vector3d x = X_BC.inverse() * map.centre(i, j, k);
          const double near = x.z() - a, far = x.z() + a + o.free_margin_m;
          Eigen::Vector2d uv;
          if (!(near > std::max(min_valid_m, 0.05)) || near > max_valid_m || !cam.project(x, uv)) continue;
          const double ru = cam.fx() * a * std::hypot(x.z(), x.x()) / (x.z() * near);
          const double rv = cam.fy() * a * std::hypot(x.z(), x.y()) / (x.z() * near);
          const int r = static_cast<int>(std::ceil(std::max(ru, rv) + 0.5)) + 1;
          const long uc = std::lround(uv.x()), vc = std::lround(uv.y());
          if (uc - r < 0 || vc - r < 0 || uc + r >= w || vc + r >= h || 2 * r + 1 >= 128) continue;
          float dmin = INFINITY, fmin = INFINITY;
          bool any_robot = false;
          for (long v = vc - r; v <= vc + r; ++v)
            for (long u = uc - r; u <= uc + r; ++u) {
              const std::size_t p = cam.index(static_cast<int>(u), static_cast<int>(v));
              dmin = std::min(dmin, md[p]);
              fmin = std::min(fmin, fgd[p]);
              any_robot = any_robot || robot[p];
            }
          OcclusionMap::Cell c = OcclusionMap::kHidden;
          if (dmin > 0.0f && far < dmin) c = OcclusionMap::kFree;
          else if (fmin <= far) c = OcclusionMap::kForeground;
          else if (!any_robot && dmin > 0.0f && near < dmin) c = OcclusionMap::kStatic;
          cell[id] = c;
        }
    // The voxels holding a foreground return's point.
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float d = fgd[cam.index(u, v)];
        if (!std::isfinite(d)) continue;
        const Eigen::Vector3d q =
            (X_BC * Eigen::Vector3d(cam.rayX(u, v) * d, cam.rayY(u, v) * d, d) - o.box_min_B) / o.voxel_m;
        const int i = static_cast<int>(std::floor(q.x())), j = static_cast<int>(std::floor(q.y())),
                  k = static_cast<int>(std::floor(q.z()));
        if (i >= 0 && j >= 0 && k >= 0 && i < map.nx() && j < map.ny() && k < map.nz())
          surface[(static_cast<std::size_t>(k) * map.ny() + j) * map.nx() + i] = 1;
      }
  }
};

}  // namespace

// The map's fast path (footprints kept per camera pose, pyramids over the blocks read, the
// memory grown only near the foreground) against the per-voxel reference above and a
// brute-force memory (Chebyshev distances, one 26-neighbour step at a time over the whole
// grid), on random camera poses, two cameras, frames with a static scene, people (foreground)
// and the arm (mask, virtual depth); the poses change between frames and repeat.
TEST(OcclusionMap, FastPathEqualsAPerVoxelReferenceOnRandomPoses) {
  const CameraModel cam(512, 424, 366.4, 367.1, 255.6, 204.0, {0.1, -0.3, 0.0, 0.0, 0.1});
  OcclusionMapOptions o;
  o.voxel_m = 0.08;
  o.box_min_B = Eigen::Vector3d(-1.0, -1.0, -0.4);
  o.box_max_B = Eigen::Vector3d(1.0, 1.0, 1.4);
  o.human_speed_mps = 4.8;  // 2 steps a frame
  o.person_reach_m = 0.16;  // 2 voxels: the reach's box leaves out much of the grid
  OcclusionMap map(o, 2);
  const int nx = map.nx(), ny = map.ny(), nz = map.nz();
  const std::size_t voxels = static_cast<std::size_t>(nx) * ny * nz;
  ReferenceCamera ref[2];
  std::vector<char> possible(voxels, 0);
  std::uint64_t seed = 12345;
  auto uniform = [&](double lo, double hi) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  auto randomPose = [&] {
    const double az = uniform(0, 2 * M_PI), dist = uniform(1.6, 3.2);
    const Eigen::Vector3d eye(dist * std::cos(az), dist * std::sin(az), uniform(0.3, 1.8));
    return sim::lookAt(eye, Eigen::Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(0.0, 0.8)));
  };
  Eigen::Isometry3d pose[2] = {randomPose(), randomPose()};
  double owed = 0.0, t = 0.0;
  // Within the reach of a foreground voxel: centres within the reach plus a voxel's diagonal.
  const double reach_voxels = o.person_reach_m / o.voxel_m + std::sqrt(3.0);
  int counts[5] = {0, 0, 0, 0, 0}, grown = 0, seen_surface = 0, shadow = 0;
  for (int f = 0; f < 12; ++f) {
    if (f % 4 == 0 && f > 0) pose[f % 8 == 0 ? 0 : 1] = randomPose();  // the others repeat
    for (int c = 0; c < 2; ++c) {
      // The static scene (a wall at 2.6 m, a table disc at 1.7 m), the arm (mask, and its
      // virtual depth, some of its pixels without a return), from frame 1 a person (discs nearer
      // than the static scene, with an isolated foreground pixel as noise).
      std::vector<Disc> scene = {{200, 260, 70, 1.7}};
      const Disc arm{250 + 10.0 * f, 200, 45 + 3.0 * f, 1.1};
      if (f > 0) {
        scene.push_back({uniform(60, 450), uniform(60, 360), uniform(15, 60), uniform(0.9, 1.5)});
        scene.push_back({uniform(60, 450), uniform(60, 360), uniform(5, 25), uniform(0.7, 1.2)});
      }
      scene.push_back(arm);
      DepthImage d = frame(cam, 2.6, scene);
      if (f > 0) d.at(400, 50) = 0.8f;
      for (int u = 0; u < 512; u += 7) d.at(u, 204) = 0.0f;  // a row of pixels without a return
      const MaskImage mask = maskOf(cam, {arm});
      DepthImage virt(512, 424, 0.0f);
      for (std::size_t p = 0; p < virt.size(); ++p)
        if (mask.data[p]) virt.data[p] = 1.05f;
      map.observe(c, cam, pose[c], d, mask, virt, 0.5, 4.5);
      ref[c].observe(map, cam, pose[c], d, mask, virt, 0.5, 4.5);
    }
    t += 1.0 / 30;
    map.update(t);
    // The reference memory.
    std::vector<OcclusionMap::Cell> fused(voxels);
    for (std::size_t v = 0; v < voxels; ++v) {
      bool free = false, fg = false, in_view = false;
      for (const ReferenceCamera& r : ref) {
        free = free || r.cell[v] == OcclusionMap::kFree || r.cell[v] == OcclusionMap::kStatic;
        fg = fg || r.cell[v] == OcclusionMap::kForeground;
        in_view = in_view || r.cell[v] != OcclusionMap::kOutOfView;
      }
      fused[v] = free ? OcclusionMap::kFree : fg ? OcclusionMap::kForeground : in_view ? OcclusionMap::kHidden
                                                                                        : OcclusionMap::kOutOfView;
    }
    int steps = 0;
    if (f > 0) owed += o.human_speed_mps / 30.0;
    if (owed > 0) {
      steps = static_cast<int>(std::ceil(owed / o.voxel_m - 1e-9));
      owed -= steps * o.voxel_m;
    }
    auto id = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny + j) * nx + i; };
    std::vector<char> grow(voxels), next(voxels);
    for (std::size_t v = 0; v < voxels; ++v)
      grow[v] = possible[v] || fused[v] == OcclusionMap::kForeground || fused[v] == OcclusionMap::kOutOfView;
    for (int s = 0; s < steps; ++s) {
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) {
            bool any = false;
            for (int dk = -1; dk <= 1; ++dk)
              for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                  const int a = i + di, b = j + dj, c = k + dk;
                  any = any || (a >= 0 && b >= 0 && c >= 0 && a < nx && b < ny && c < nz && grow[id(a, b, c)]);
                }
            next[id(i, j, k)] = any && fused[id(i, j, k)] != OcclusionMap::kFree;
          }
      grow.swap(next);
    }
    // The seen people: fused foreground holding a foreground return in some camera.
    std::vector<std::array<int, 3>> fg_voxels;
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          if (fused[id(i, j, k)] == OcclusionMap::kForeground && (ref[0].surface[id(i, j, k)] || ref[1].surface[id(i, j, k)])) {
            fg_voxels.push_back({i, j, k});
            ++seen_surface;
          }
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t v = id(i, j, k);
          bool in_reach = false;
          for (const auto& q : fg_voxels) {
            const double di = q[0] - i, dj = q[1] - j, dk = q[2] - k;
            in_reach = in_reach || std::sqrt(di * di + dj * dj + dk * dk) <= reach_voxels;
          }
          possible[v] = fused[v] == OcclusionMap::kForeground || fused[v] == OcclusionMap::kOutOfView ||
                        (fused[v] == OcclusionMap::kHidden && grow[v] && in_reach);
          grown += fused[v] == OcclusionMap::kHidden && possible[v];
          for (int c = 0; c < 2; ++c) {
            ASSERT_EQ(map.cameraCell(c, i, j, k), ref[c].cell[v])
                << "frame " << f << " camera " << c << " voxel " << i << " " << j << " " << k;
            ++counts[ref[c].cell[v]];
          }
          ASSERT_EQ(map.cell(i, j, k), fused[v]) << "frame " << f << " voxel " << i << " " << j << " " << k;
          ASSERT_EQ(map.possible(i, j, k), possible[v]) << "frame " << f << " voxel " << i << " " << j << " " << k;
          const bool surface = fused[v] == OcclusionMap::kForeground && (ref[0].surface[v] || ref[1].surface[v]);
          ASSERT_EQ(map.seenSurface(i, j, k), surface) << "frame " << f << " voxel " << i << " " << j << " " << k;
          shadow += fused[v] == OcclusionMap::kForeground && !surface;
        }
  }
  // Every class occurred, the memory held hidden space, and foreground was both a seen
  // surface and a shadow behind one.
  for (int c = 0; c < 5; ++c) EXPECT_GT(counts[c], 100) << "class " << c;
  EXPECT_GT(grown, 0);
  EXPECT_GT(seen_surface, 0);
  EXPECT_GT(shadow, 0);
}

// The simulated Kinect v2 (noise growing with depth and off the image centre, flying pixels
// mixing the two sides of every depth discontinuity, dropouts at grazing incidence) watching a
// static cell: a cabinet and a pole in front of a wall, the floor. Over 3 s nothing may become
// foreground, so nothing may seed the memory; then a person (a cylinder) walks in: foreground
// voxels appear next to the person's surface, and every one lies on a camera ray that passes the
// person (analytic geometry: the ray's distance to the person's axis).
TEST(OcclusionMap, KinectStaticEdgesAreNoForegroundAndAPersonIs) {
  sim::SimulatedCameraConfig config = sim::SimulatedCameraConfig::fromProfile(sim::CameraProfile::KinectV2);
  const Eigen::Vector3d eye_B(-2.4, -0.3, 1.3);
  config.X_BC = sim::lookAt(eye_B, Eigen::Vector3d(0.2, 0.0, 0.4));
  sim::SimulatedDepthCamera camera(config, 7, 0);
  OcclusionMap map(OcclusionMapOptions{}, 1);
  const std::vector<Plane> planes = {Plane::fromPointNormal({0, 0, -0.5}, Eigen::Vector3d::UnitZ()),
                                     Plane::fromPointNormal({1.9, 0, 0}, -Eigen::Vector3d::UnitX())};
  std::vector<Shape> shapes = {
      Shape::box({0.5, 0.6, 1.2}, Eigen::Isometry3d(Eigen::Translation3d(0.6, -0.7, 0.1))),
      Shape::cylinder(0.05, 2.0, Eigen::Isometry3d(Eigen::Translation3d(0.2, 0.9, 0.5)))};
  const MaskImage no_arm;
  const DepthImage no_virtual;
  auto observe = [&](int f) {
    camera.capture(shapes, planes, static_cast<std::uint64_t>(f));
    map.observe(0, camera.camera(), config.X_BC, camera.depth(), no_arm, no_virtual, config.noise.min_range_m,
                config.noise.max_range_m);
    map.update(f / 30.0);
  };
  auto count = [&](OcclusionMap::Cell which) {
    int n = 0;
    for (int k = 0; k < map.nz(); ++k)
      for (int j = 0; j < map.ny(); ++j)
        for (int i = 0; i < map.nx(); ++i) n += map.cell(i, j, k) == which;
    return n;
  };
  int edge_pixels = 0;  // the mixed band is there: returns off both sides' ideal depths
  for (int f = 0; f < 90; ++f) {
    observe(f);
    ASSERT_EQ(count(OcclusionMap::kForeground), 0) << "frame " << f;
    if (f == 89) {
      const DepthImage& d = camera.depth();
      const DepthImage& ideal = camera.idealDepth();
      for (std::size_t p = 0; p < d.size(); ++p) {
        const int u = static_cast<int>(p % d.width), v = static_cast<int>(p / d.width);
        if (d.data[p] <= 0.0f || u < 1 || v < 1 || u + 1 >= d.width || v + 1 >= d.height) continue;
        float lo = ideal.data[p], hi = ideal.data[p];
        for (const std::size_t q : {p - 1, p + 1, p - d.width, p + d.width})
          if (ideal.data[q] > 0.0f) lo = std::min(lo, ideal.data[q]), hi = std::max(hi, ideal.data[q]);
        edge_pixels += d.data[p] > lo + 0.1f && d.data[p] < hi - 0.1f;
      }
    }
  }
  EXPECT_GT(edge_pixels, 100);
  EXPECT_GT(count(OcclusionMap::kStatic) + count(OcclusionMap::kFree), map.nx() * map.ny() * map.nz() / 4);
  // The person: radius 0.2 m, 1.7 m tall, feet on the floor, 1.2 m to the camera's side of the
  // cabinet.
  const Eigen::Vector3d axis_B(-0.3, 0.3, 0.35);
  const double radius_m = 0.2;
  shapes.push_back(Shape::cylinder(radius_m, 1.7, Eigen::Isometry3d(Eigen::Translation3d(axis_B))));
  for (int f = 90; f < 100; ++f) observe(f);
  const double a = map.options().voxel_m * std::sqrt(3.0) / 2.0;
  int foreground = 0, next_to_person = 0;
  for (int k = 0; k < map.nz(); ++k)
    for (int j = 0; j < map.ny(); ++j)
      for (int i = 0; i < map.nx(); ++i) {
        if (map.cell(i, j, k) != OcclusionMap::kForeground) continue;
        ++foreground;
        const Eigen::Vector3d c = map.centre(i, j, k);
        // The ray eye → c against the vertical axis through axis_B (horizontal distance, the
        // cylinder being vertical): the nearest approach in the xy plane.
        const Eigen::Vector2d e = eye_B.head<2>(), dir = (c - eye_B).head<2>().normalized();
        const Eigen::Vector2d to_axis = axis_B.head<2>() - e;
        const double t = std::max(0.0, to_axis.dot(dir));
        const double miss_m = (e + t * dir - axis_B.head<2>()).norm();
        // A footprint reaches about one voxel beyond the sphere of the voxel (rounding, the
        // 2-pixel edge band, the lens), and the person's own flying pixels one more pixel.
        EXPECT_LT(miss_m, radius_m + 2 * a + 0.05) << "voxel (" << i << ", " << j << ", " << k << ")";
        const double to_surface = std::abs((c - axis_B).head<2>().norm() - radius_m);
        next_to_person += to_surface < 2 * a && std::abs(c.z() - axis_B.z()) < 0.85;
      }
  EXPECT_GT(foreground, 20);
  EXPECT_GT(next_to_person, 5);
}

// Every SIMD level the CPU supports gives the SSE2 level's map (the pixel kernels markEdges,
// classifyPixels and min4 dispatch on simdLevel()): the same frames — a static scene with
// noise within the tolerance and returns missing, not finite, negative or beyond the range;
// the arm (mask, virtual depth) growing over a person's hand; the person's body in view — give
// the same per-camera and fused cells, memory, seen surfaces and queries, frame by frame. The
// image is 509 × 421: neither a row nor the frame is a whole number of lanes, so the kernels'
// scalar tails run too.
TEST(OcclusionMap, EverySimdLevelGivesTheSse2Map) {
  const CameraModel cam(509, 421, 366.38, 367.14, 252.65, 202.48);
  const OcclusionMapOptions o = boxOptions();
  struct Frame {
    DepthImage depth, virt;
    MaskImage mask;
  };
  std::vector<Frame> frames;
  std::uint64_t seed = 4242;
  auto next = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(seed >> 32);
  };
  // A table (static from the first frame) left of the arm; from frame 1 a person: the hand just
  // right of the arm, which covers it from frame 5, and the body farther right, in view.
  const Disc table{130, 204, 60, 1.4}, hand{340, 204, 12, 1.5}, body{420, 204, 25, 1.6};
  for (int f = 0; f < 8; ++f) {
    const Disc arm{256 + 6.0 * f, 204, 50 + 4.0 * f, 1.0};
    std::vector<Disc> scene = {table};
    if (f > 0) scene.insert(scene.end(), {hand, body});
    scene.push_back(arm);  // drawn last: in front of the hand
    Frame fr{frame(cam, 1.9, scene), DepthImage(cam.width(), cam.height(), 0.0f), maskOf(cam, {arm})};
    for (std::size_t p = 0; p < fr.depth.size(); ++p) {
      if (fr.mask.data[p]) fr.virt.data[p] = 0.95f;
      const std::uint32_t r = next();
      float& d = fr.depth.data[p];
      d += 0.01f * (static_cast<float>(r % 2001) / 1000.0f - 1.0f);  // ±1 cm: within the tolerance
      if ((r >> 12) % 61 != 0) continue;
      switch ((r >> 20) % 5) {  // about one pixel in 61 without a valid return
        case 0: d = 0.0f; break;
        case 1: d = std::numeric_limits<float>::quiet_NaN(); break;
        case 2: d = std::numeric_limits<float>::infinity(); break;
        case 3: d = -d; break;
        default: d = 5.0f; break;  // beyond the range
      }
    }
    frames.push_back(std::move(fr));
  }
  struct Snapshot {  // one frame's map, as far as the public API shows it
    std::vector<std::uint8_t> camera_cell, cell, possible, surface;
    std::vector<double> queries;
  };
  const std::vector<Eigen::Vector3d> points = {Eigen::Vector3d(0.0, 0.0, 1.3), Eigen::Vector3d(0.35, 0.1, 1.5),
                                               Eigen::Vector3d(-0.45, 0.0, 1.6), Eigen::Vector3d(0.8, -0.2, 1.0)};
  auto run = [&] {
    OcclusionMap map(o, 1);
    std::vector<Snapshot> out;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      map.observe(0, cam, Eigen::Isometry3d::Identity(), frames[f].depth, frames[f].mask, frames[f].virt, 0.5, 4.5);
      map.update(static_cast<double>(f) / 30.0);
      Snapshot s;
      for (int k = 0; k < map.nz(); ++k)
        for (int j = 0; j < map.ny(); ++j)
          for (int i = 0; i < map.nx(); ++i) {
            s.camera_cell.push_back(map.cameraCell(0, i, j, k));
            s.cell.push_back(map.cell(i, j, k));
            s.possible.push_back(map.possible(i, j, k) ? 1 : 0);
            s.surface.push_back(map.seenSurface(i, j, k) ? 1 : 0);
          }
      for (const Eigen::Vector3d& p : points) {
        const OcclusionMap::Nearest n = map.nearestUnknown(p, 0.3);
        s.queries.insert(s.queries.end(), {n.found ? 1.0 : 0.0, n.distance_m, n.p_B.x(), n.p_B.y(), n.p_B.z(),
                                           map.unseenFraction(p, 0.3)});
      }
      out.push_back(std::move(s));
    }
    return out;
  };
  const SimdLevel level_before = simdLevel();
  setSimdLevel(SimdLevel::Sse2);
  const std::vector<Snapshot> sse2 = run();
  // Not a comparison of empty maps: every class occurs, the memory holds hidden space (the
  // hand behind the arm), the body is a seen surface.
  long counts[5] = {0, 0, 0, 0, 0}, possible_hidden = 0, surface = 0;
  for (const Snapshot& s : sse2)
    for (std::size_t v = 0; v < s.cell.size(); ++v) {
      ++counts[s.camera_cell[v]];
      possible_hidden += s.cell[v] == OcclusionMap::kHidden && s.possible[v];
      surface += s.surface[v];
    }
  for (int c = 0; c < 5; ++c) EXPECT_GT(counts[c], 20) << "class " << c;
  EXPECT_GT(possible_hidden, 0);
  EXPECT_GT(surface, 0);

  const OcclusionMap grid(o, 1);
  const std::size_t nx = static_cast<std::size_t>(grid.nx()), ny = static_cast<std::size_t>(grid.ny());
  for (SimdLevel level : {SimdLevel::Avx, SimdLevel::Avx512}) {
    if (level > simdSupported()) continue;
    setSimdLevel(level);
    const std::vector<Snapshot> got = run();
    EXPECT_EQ(got.size(), sse2.size());
    for (std::size_t f = 0; f < std::min(got.size(), sse2.size()); ++f) {
      auto expectSame = [&](const char* what, const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
        EXPECT_EQ(a.size(), b.size()) << what;
        std::size_t diff = 0, first = 0;
        for (std::size_t v = 0; v < std::min(a.size(), b.size()); ++v)
          if (a[v] != b[v] && diff++ == 0) first = v;
        EXPECT_EQ(diff, 0u) << what << ", " << toString(level) << ", frame " << f << ": first at voxel ("
                            << first % nx << ", " << first / nx % ny << ", " << first / (nx * ny) << "): "
                            << int(a[first]) << ", sse2 " << int(b[first]);
      };
      expectSame("camera cell", got[f].camera_cell, sse2[f].camera_cell);
      expectSame("cell", got[f].cell, sse2[f].cell);
      expectSame("possible", got[f].possible, sse2[f].possible);
      expectSame("seen surface", got[f].surface, sse2[f].surface);
      EXPECT_EQ(got[f].queries, sse2[f].queries) << toString(level) << ", frame " << f;
    }
  }
  setSimdLevel(level_before);
}
