#pragma once
// Two-link inverse kinematics for a simulated person's arm: shoulder S, elbow E, hand H with
// segment lengths L1 = |SE| and L2 = |EH|. The elbow bends toward a "pole" direction.
#include <Eigen/Core>

namespace setik::sim {

struct TwoLinkSolution {
  Eigen::Vector3d p_elbow = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d p_hand = Eigen::Vector3d::Zero();   // [m]; equals the target when reachable
  bool reached = false;  // false when the target was beyond L1 + L2 (arm stretched toward it)
};

// Place the elbow so that the hand reaches p_target from p_shoulder; when the target is out of
// reach the arm points straight at it; when it is closer than |L1 - L2| the hand stops at that
// distance. `pole` (any non-zero vector) picks the bending plane; falls back to another axis
// when it is parallel to the shoulder-target line. All points in one frame [m].
TwoLinkSolution solveTwoLink(const Eigen::Vector3d& p_shoulder, const Eigen::Vector3d& p_target,
                             double upper_length_m, double lower_length_m,
                             const Eigen::Vector3d& pole);

}  // namespace setik::sim
