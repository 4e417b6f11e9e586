#include "setik/sim/simulated_camera.hpp"

#include <cmath>

#include "setik/error.hpp"

namespace setik::sim {

void SimulatedCameraConfig::validate(const std::string& source, const std::string& field) const {
  if (width <= 0 || height <= 0) throw Error(source, field + ".width", "image size must be positive");
  for (auto [v, n] : {std::pair{fx, "fx"}, {fy, "fy"}})
    if (!(v > 0.0) || !std::isfinite(v)) throw Error(source, field + "." + n, "must be a finite number > 0");
  for (auto [v, n] : {std::pair{cx, "cx"}, {cy, "cy"}})
    if (!std::isfinite(v)) throw Error(source, field + "." + n, "must be finite");
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw Error(source, field + ".rate_hz", "must be a finite number > 0");
  if (!X_BC.matrix().allFinite()) throw Error(source, field + ".pose", "must be finite");
  noise.validate(source, field + ".noise");
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitX());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

SimulatedDepthCamera::SimulatedDepthCamera(SimulatedCameraConfig config, std::uint64_t seed,
                                           std::uint64_t stream, int threads)
    : config_(std::move(config)), seed_(seed), stream_(stream), noise_(config_.noise) {
  config_.validate("SimulatedDepthCamera", config_.name);
  if (threads != 1 && threads != 2) throw Error("SimulatedDepthCamera", "threads", "must be 1 or 2");
  camera_ = std::make_unique<CameraModel>(config_.width, config_.height, config_.fx, config_.fy,
                                          config_.cx, config_.cy, config_.distortion, config_.name);
  RenderOptions options;
  options.near_clip_m = 0.05;
  options.threads = threads;  // the renderer's own 2-thread row split: bit-identical frames
  renderer_ = std::make_unique<DepthRenderer>(*camera_, options);
  depth_.resize(config_.width, config_.height, 0.0f);
}

void SimulatedDepthCamera::capture(std::span<const Shape> shapes_B, std::span<const Plane> planes_B,
                                   std::uint64_t frame) {
  renderer_->render(shapes_B, planes_B, config_.X_BC.inverse());
  depth_.data = renderer_->depth().data;  // same size every frame: no reallocation
  noise_.apply(depth_, seed_, stream_, frame);
}

}  // namespace setik::sim
