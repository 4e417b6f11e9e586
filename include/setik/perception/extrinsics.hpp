#pragma once
// Extrinsics — the pose of a child frame (a camera C) in a parent frame (the arm base B),
// X_BC, from/to a small YAML file:
//   parent_frame: j2s7s300_link_base
//   child_frame: kinect2_ir_optical_frame
//   translation: [x, y, z]          # [m], position of the child origin in the parent frame
//   rotation: [x, y, z, w]          # unit quaternion, ROS order (|q| = 1 within 1e-3;
//                                   #  normalised on load)
//   # or instead of rotation:
//   rpy: [roll, pitch, yaw]         # [rad], ROS/URDF convention R = Rz(yaw) Ry(pitch) Rx(roll)
#include <Eigen/Geometry>
#include <string>

namespace setik {

struct Extrinsics {
  std::string parent_frame;
  std::string child_frame;
  Eigen::Isometry3d X_parent_child = Eigen::Isometry3d::Identity();
};

// Throws setik::Error naming the file, the field and the reason.
Extrinsics loadExtrinsics(const std::string& path);
// Parses YAML text; `source` names it in errors.
Extrinsics parseExtrinsics(const std::string& yaml, const std::string& source);
// Writes translation + rotation (quaternion); throws on I/O failure.
void writeExtrinsics(const std::string& path, const Extrinsics& extrinsics);
std::string formatExtrinsics(const Extrinsics& extrinsics);

// R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);

}  // namespace setik
