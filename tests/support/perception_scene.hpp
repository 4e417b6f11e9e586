#pragma once
// Test/benchmark support for perception: camera placement, rendering of the robot's own
// geometry, distances to primitives, and the brute-force point-cloud reference of the
// depth-space distance. Independent of the library's evaluator code.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "setik/kinematics.hpp"
#include "setik/camera.hpp"
#include "setik/render/depth_renderer.hpp"
#include "setik/render/image.hpp"
#include "setik/sim/simulated_camera.hpp"

namespace setik::test_support {

// Optical-frame camera pose X_BC at `eye` looking at `target` (the simulator's helper).
using sim::lookAt;

// A Kinect v2's depth (IR) camera, 512×424, with the intrinsics and radial distortion of a
// real unit's calibration.
inline CameraModel kinectV2Ir() {
  return CameraModel(512, 424, 366.38346288148574, 367.14380707081017, 255.64531890330468, 203.98020160452000,
                     {0.10952761399998089, -0.31461678804886056, 0.0, 0.0, 0.1});
}

inline Eigen::Isometry3d translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// q moved at random by up to ±0.6 rad per joint, kept 0.05 rad inside the model's limits.
inline Eigen::VectorXd randomPoseNear(const RobotModel& model, Eigen::VectorXd q, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  for (int j = 0; j < q.size(); ++j)
    q[j] = std::clamp(q[j] + 0.6 * U(rng), model.lowerLimits()[j] + 0.05, model.upperLimits()[j] - 0.05);
  return q;
}

// X_BC as a real calibration gets it: moved by 4 mm and turned by 0.2° about random directions.
inline Eigen::Isometry3d miscalibrated(const Eigen::Isometry3d& X_BC, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::Isometry3d X_BC_est = X_BC;
  X_BC_est.translation() += 0.004 * Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
  X_BC_est.linear() =
      X_BC.linear() * Eigen::AngleAxisd(0.2 * M_PI / 180, Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized());
  return X_BC_est;
}

// Draws the robot's visual (or collision) shapes with id = kRobotId + link index.
constexpr int kRobotId = 1000;
inline void drawRobot(DepthRenderer& r, const Kinematics& kin, const Eigen::Isometry3d& X_CB, bool visual) {
  const RobotModel& m = kin.model();
  for (int i = 0; i < m.numLinks(); ++i)
    for (const Shape& s : visual ? m.link(i).visual : m.link(i).collision)
      r.draw(s, X_CB * kin.X_B_link(i) * s.X_parent_shape, kRobotId + i);
}

// Distance from p to segment ab.
inline double distanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Distance from p to triangle abc: to its plane when p projects inside it (barycentric
// signs), else to the nearest edge.
inline double distanceToTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.squaredNorm() > 1e-30) {
    const Eigen::Vector3d q = p - n.dot(p - a) / n.squaredNorm() * n;
    const bool in = n.dot((b - a).cross(q - a)) >= 0 && n.dot((c - b).cross(q - b)) >= 0 && n.dot((a - c).cross(q - c)) >= 0;
    if (in) return (p - q).norm();
  }
  return std::min({distanceToSegment(p, a, b), distanceToSegment(p, b, c), distanceToSegment(p, c, a)});
}

// Distance from p to the shape's bounding box (a lower bound of the distance to the shape).
inline double distanceToBounds(const Shape& s, const Eigen::Vector3d& p) {
  Eigen::Vector3d lo, hi;
  s.localBounds(lo, hi);
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

// Euclidean distance from p (shape frame) to a solid primitive (0 inside), or to a mesh's
// surface (brute force over its triangles; skipped, returning `cap`, when its bounding box is
// already `cap` or farther).
inline double distanceToShape(const Shape& s, const Eigen::Vector3d& p,
                              double cap = std::numeric_limits<double>::infinity()) {
  switch (s.type) {
    case ShapeType::Box: {
      const Eigen::Vector3d q = (p.cwiseAbs() - 0.5 * s.box_size_m).cwiseMax(0.0);
      return q.norm();
    }
    case ShapeType::Sphere: return std::max(0.0, p.norm() - s.radius_m);
    case ShapeType::Cylinder: {
      const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - s.radius_m);
      const double axial = std::max(0.0, std::abs(p.z()) - 0.5 * s.length_m);
      return std::hypot(radial, axial);
    }
    case ShapeType::Capsule: {
      const double z = std::clamp(p.z(), -0.5 * s.length_m, 0.5 * s.length_m);
      return std::max(0.0, (p - Eigen::Vector3d(0, 0, z)).norm() - s.radius_m);
    }
    case ShapeType::Mesh: {
      if (distanceToBounds(s, p) >= cap) return cap;
      double best = cap;
      const auto& V = s.mesh->vertices();
      for (const auto& t : s.mesh->triangles())
        best = std::min(best, distanceToTriangle(p, V[t[0]].cast<double>(), V[t[1]].cast<double>(), V[t[2]].cast<double>()));
      return best;
    }
  }
  return 0;
}

// Distance from p_B to the robot's visual geometry (mesh surfaces: see distanceToShape), or
// `cap` when that is nearer.
inline double distanceToRobot(const Kinematics& kin, const Eigen::Vector3d& p_B, bool visual = true,
                              double cap = std::numeric_limits<double>::infinity()) {
  double best = cap;
  const RobotModel& m = kin.model();
  for (int i = 0; i < m.numLinks(); ++i)
    for (const Shape& s : visual ? m.link(i).visual : m.link(i).collision)
      best = std::min(best, distanceToShape(s, (kin.X_B_link(i) * s.X_parent_shape).inverse() * p_B, best));
  return best;
}

// Brute force: back-project EVERY valid pixel into a point cloud (camera frame), then apply
// the occlusion rule (each point q stands for the hidden half-line {s·q : s >= 1} behind it)
// and the region of surveillance point by point.
struct BruteForceResult {
  bool found = false;
  double distance_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();
};

class BruteForceDistance {
 public:
  BruteForceDistance(const CameraModel& cam, double rho, double min_valid = 0.0,
                     double max_valid = std::numeric_limits<double>::infinity(), bool any_depth = true)
      : cam_(cam), rho_(rho), min_(min_valid), max_(max_valid), any_depth_(any_depth) {}

  // Point cloud of the valid pixels: (ray, depth) — the cloud is rebuilt per frame.
  void setFrame(const DepthImage& depth) {
    cloud_.clear();
    for (int v = 0; v < cam_.height(); ++v)
      for (int u = 0; u < cam_.width(); ++u) {
        const double d = depth.at(u, v);
        if (!(d > min_ && d <= max_) || std::isnan(cam_.rayX(u, v))) continue;
        cloud_.push_back({cam_.rayX(u, v) * d, cam_.rayY(u, v) * d, d});
      }
  }
  BruteForceResult query(const Eigen::Vector3d& P) const {
    BruteForceResult r;
    double best = rho_ * rho_;
    for (const Eigen::Vector3d& q : cloud_) {
      const double d = q.z();
      if (d > P.z() + rho_) continue;
      if (!any_depth_ && d < P.z() - rho_) continue;
      // Occlusion rule: the space behind the point is hidden; its candidate is the point of
      // the half-line {s·q : s >= 1} nearest to P (clamped orthogonal projection).
      const double s = std::max(1.0, q.dot(P) / q.squaredNorm());
      const Eigen::Vector3d O = s * q;
      const Eigen::Vector3d v = O - P;
      if (v.cwiseAbs().maxCoeff() > rho_) continue;  // the cube
      const double d2 = v.squaredNorm();
      if (d2 <= best) {
        best = d2;
        r.found = true;
        r.p_C = O;
      }
    }
    if (r.found) r.distance_m = std::sqrt(best);
    return r;
  }
  std::size_t cloudSize() const { return cloud_.size(); }

 private:
  const CameraModel& cam_;
  double rho_, min_, max_;
  bool any_depth_;
  std::vector<Eigen::Vector3d> cloud_;
};

}  // namespace setik::test_support
