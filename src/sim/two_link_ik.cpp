#include "setik/sim/two_link_ik.hpp"

#include <algorithm>
#include <cmath>

namespace setik::sim {

TwoLinkSolution solveTwoLink(const Eigen::Vector3d& p_shoulder, const Eigen::Vector3d& p_target,
                             double L1, double L2, const Eigen::Vector3d& pole) {
  TwoLinkSolution out;
  Eigen::Vector3d to_target = p_target - p_shoulder;
  double d = to_target.norm();
  Eigen::Vector3d u = d > 1e-9 ? Eigen::Vector3d(to_target / d) : Eigen::Vector3d(0, 0, -1);
  const double d_min = std::abs(L1 - L2) + 1e-6;
  const double d_max = L1 + L2;
  out.reached = d >= d_min && d <= d_max;
  d = std::clamp(d, d_min, d_max);
  // Law of cosines: distance a along u to the elbow's foot, height h off the line.
  const double a = (L1 * L1 - L2 * L2 + d * d) / (2.0 * d);
  const double h = std::sqrt(std::max(0.0, L1 * L1 - a * a));
  Eigen::Vector3d w = pole - pole.dot(u) * u;
  if (w.norm() < 1e-6) {
    Eigen::Vector3d alt = std::abs(u.z()) < 0.9 ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(1, 0, 0);
    w = alt - alt.dot(u) * u;
  }
  w.normalize();
  out.p_elbow = p_shoulder + a * u + h * w;
  out.p_hand = p_shoulder + d * u;
  return out;
}

}  // namespace setik::sim
