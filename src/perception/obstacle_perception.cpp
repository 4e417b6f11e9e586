#include "setik/perception/obstacle_perception.hpp"

#include <chrono>

#include "setik/error.hpp"

namespace setik {

ObstaclePerception::ObstaclePerception(RobotModelPtr model, const CameraModel& camera, const Eigen::Isometry3d& X_BC,
                                       std::vector<ControlPoint> points, ObstaclePerceptionOptions options,
                                       int camera_index)
    : kin_(model), X_BC_(X_BC), points_(std::move(points)), filter_(model, camera, X_BC, options.filter),
      evaluator_(camera, options.distance, options.outliers), camera_index_(camera_index),
      filtered_(camera.width(), camera.height(), 0.0f), mask_(camera.width(), camera.height(), 0),
      tiles_(camera.width(), camera.height()),
      results_(points_.size()) {
  for (const ControlPoint& p : points_)
    if (p.link_index < 0 || p.link_index >= model->numLinks())
      throw Error("ObstaclePerception", "control point '" + p.name + "'", "link index out of range");
}

void ObstaclePerception::setCameraPose(const Eigen::Isometry3d& X_BC) {
  X_BC_ = X_BC;
  filter_.setCameraPose(X_BC);
}

template <class Depth>
std::span<const PointDistance> ObstaclePerception::processAt(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                             const Depth& depth) {
  if (q.size() != kin_.model().dof())
    throw Error("ObstaclePerception", "q", "has " + std::to_string(q.size()) + " values, the robot has " +
                                               std::to_string(kin_.model().dof()) + " joints");
  kin_.update(q);
  return processWith(kin_, depth);
}

template <class Depth>
std::span<const PointDistance> ObstaclePerception::processWith(const Kinematics& kin, const Depth& depth) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  filter_.filter(kin, depth, filtered_, &mask_);
  const auto t1 = Clock::now();
  evaluator_.evaluate(filtered_, X_BC_, kin, points_, results_, camera_index_, &tiles_);
  const auto t2 = Clock::now();
  filter_ms_ = std::chrono::duration<double, std::milli>(t1 - t0).count();
  distance_ms_ = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return results_;
}

std::span<const PointDistance> ObstaclePerception::process(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           const DepthImage& depth) {
  return processAt(q, depth);
}
std::span<const PointDistance> ObstaclePerception::process(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           DepthView depth) {
  return processAt(q, depth);
}
std::span<const PointDistance> ObstaclePerception::process(const Kinematics& kin, const DepthImage& depth) {
  return processWith(kin, depth);
}
std::span<const PointDistance> ObstaclePerception::process(const Kinematics& kin, DepthView depth) {
  return processWith(kin, depth);
}

}  // namespace setik
