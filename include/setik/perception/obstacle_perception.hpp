#pragma once
// ObstaclePerception — one camera's per-frame pipeline: self-filter the depth frame at the
// robot's joint positions, reject unsupported (isolated) pixels of what remains
// (outlier_rejection.hpp; filtered() keeps them, the distances ignore them), then the
// depth-space minimum distance of every control point.
// All buffers are sized at construction; process() does not allocate.
// Several cameras: one ObstaclePerception each, then fuseMinimum() over their results().
#include <span>
#include <vector>

#include "setik/control_point.hpp"
#include "setik/fields.hpp"
#include "setik/kinematics.hpp"
#include "setik/perception/depth_distance.hpp"
#include "setik/perception/self_filter.hpp"

namespace setik {

struct ObstaclePerceptionOptions {
  #include "setik/perception/fields/ObstaclePerceptionOptions.inc"  // members and fields() from schema/perception/obstacle_perception.yaml
};

class ObstaclePerception {
 public:
  ObstaclePerception(RobotModelPtr model, const CameraModel& camera, const Eigen::Isometry3d& X_BC,
                     std::vector<ControlPoint> points, ObstaclePerceptionOptions options = {},
                     int camera_index = 0);

  // Filter `depth` [m] at joint positions q, then evaluate every control point.
  std::span<const PointDistance> process(const Eigen::Ref<const Eigen::VectorXd>& q, const DepthImage& depth);
  // Same with kinematics already updated to the frame's q.
  std::span<const PointDistance> process(const Kinematics& kinematics, const DepthImage& depth);
  // The same two from a view of depth pixels [m] owned elsewhere (no copy of the frame is made
  // before the self-filter writes its output into filtered()).
  std::span<const PointDistance> process(const Eigen::Ref<const Eigen::VectorXd>& q, DepthView depth);
  std::span<const PointDistance> process(const Kinematics& kinematics, DepthView depth);

  void setCameraPose(const Eigen::Isometry3d& X_BC);
  const Eigen::Isometry3d& cameraPose() const { return X_BC_; }
  std::span<const PointDistance> results() const { return results_; }
  const std::vector<ControlPoint>& controlPoints() const { return points_; }
  const DepthImage& filtered() const { return filtered_; }
  const MaskImage& mask() const { return mask_; }
  const CameraModel& camera() const { return evaluator_.camera(); }
  const SelfFilter& selfFilter() const { return filter_; }
  const DepthDistanceEvaluator& distanceEvaluator() const { return evaluator_; }
  // Wall-clock time of the last process() [ms]: self-filter and distances.
  double filterMs() const { return filter_ms_; }
  double distanceMs() const { return distance_ms_; }

 private:
  template <class Depth>
  std::span<const PointDistance> processAt(const Eigen::Ref<const Eigen::VectorXd>& q, const Depth& depth);
  template <class Depth>
  std::span<const PointDistance> processWith(const Kinematics& kinematics, const Depth& depth);

  Kinematics kin_;
  Eigen::Isometry3d X_BC_;
  std::vector<ControlPoint> points_;
  SelfFilter filter_;
  DepthDistanceEvaluator evaluator_;
  int camera_index_;
  DepthImage filtered_;
  MaskImage mask_;
  DepthTiles tiles_;  // the distances' per-frame summary of filtered_
  std::vector<PointDistance> results_;
  double filter_ms_ = 0, distance_ms_ = 0;
};

}  // namespace setik
