#pragma once
// SelfFilter — removes the robot from a depth image, as the realtime_urdf_filter ROS package
// does: the robot's COLLISION geometry, inflated (scale about each shape's centre, then
// padding on every surface), is rendered from the camera into a virtual depth image d_v; a
// measured pixel d_m is the robot's, and is removed (set to 0), when d_v > 0 and
// d_m > d_v − tolerance. This removes the robot and everything hidden behind it.
// Note the blind band: an obstacle less than `tolerance` in front of the inflated robot
// surface (along the line of sight) is removed too.
// Geometry partly behind the camera or outside the image is handled by the renderer (near
// clip, per-pixel rays). No heap allocation per frame.
// A chain with no collision geometry at all is filtered with its visual geometry; a chain with
// neither is refused at construction (setik::Error naming the model), since nothing would be
// removed.
// Meshes are inflated at construction (TriangleMesh::inflated): scaled about their bounding
// box's centre, then every vertex moved out so that each face moves out by at least the
// padding — the padded surface covers every point within `padding_m` of a face, as a padded
// primitive does, except at the few very sharp vertices where the move is capped (5 × padding).
// Unlike realtime_urdf_filter, which scales meshes about their origin on the GPU, this keeps
// the padding a distance in metres on every surface.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "setik/fields.hpp"
#include "setik/kinematics.hpp"
#include "setik/camera.hpp"
#include "setik/render/depth_renderer.hpp"

namespace setik {

struct SelfFilterOptions {
  #include "setik/perception/fields/SelfFilterOptions.inc"  // members and fields() from schema/perception/self_filter.yaml

  // Throws setik::Error(source, field_prefix + field, reason) on non-finite or negative values.
  void validate(const std::string& source = "SelfFilterOptions", const std::string& field_prefix = "") const;
};

class SelfFilter {
 public:
  // X_BC: camera pose in the robot base frame.
  SelfFilter(RobotModelPtr model, const CameraModel& camera, const Eigen::Isometry3d& X_BC,
             SelfFilterOptions options = {});

  void setCameraPose(const Eigen::Isometry3d& X_BC) { X_CB_ = X_BC.inverse(); }

  // Filter `depth_in` [m] for joint positions q (size dof). depth_out may be the same object
  // as depth_in (in place); it is resized only if its size differs. mask (optional): 255 =
  // robot pixel (inside the virtual robot's silhouette and removed or already invalid).
  // Throws setik::Error when sizes differ from the camera's or q has the wrong size.
  void filter(const Eigen::Ref<const Eigen::VectorXd>& q, const DepthImage& depth_in, DepthImage& depth_out,
              MaskImage* mask = nullptr);
  // Same with forward kinematics already computed.
  void filter(const Kinematics& kinematics, const DepthImage& depth_in, DepthImage& depth_out,
              MaskImage* mask = nullptr);
  // Same from a view of pixels owned elsewhere (depth_out must not alias them).
  void filter(const Kinematics& kinematics, DepthView depth_in, DepthImage& depth_out, MaskImage* mask = nullptr);
  // Render only (the virtual depth image of the inflated robot), e.g. for overlays.
  void renderRobot(const Kinematics& kinematics);

  const DepthImage& virtualDepth() const { return renderer_.depth(); }
  const CameraModel& camera() const { return renderer_.camera(); }
  const SelfFilterOptions& options() const { return options_; }
  int removedCount() const { return removed_; }

 private:
  struct LinkShape {
    int link;
    Shape shape;  // inflated, pose in the link frame
  };
  RobotModelPtr model_;
  Kinematics kin_;
  SelfFilterOptions options_;
  Eigen::Isometry3d X_CB_;
  std::vector<LinkShape> shapes_;
  DepthRenderer renderer_;
  int removed_ = 0;
};

}  // namespace setik
