#include "setik/sim/simulated_camera.hpp"

#include <cmath>
#include <cstring>
#include <thread>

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
  if (threads == 1 || config_.height < 2) {
    renderer_ = std::make_unique<DepthRenderer>(*camera_, options);
  } else {
    // Pixel (u, v) of the lower half's camera (cy − h0) has exactly the ray of pixel (u, v + h0).
    split_row_ = config_.height / 2;
    const int heights[2] = {split_row_, config_.height - split_row_};
    const double cys[2] = {config_.cy, config_.cy - split_row_};
    for (int h = 0; h < 2; ++h) {
      half_camera_[h] = std::make_unique<CameraModel>(config_.width, heights[h], config_.fx, config_.fy,
                                                      config_.cx, cys[h], config_.distortion, config_.name);
      half_renderer_[h] = std::make_unique<DepthRenderer>(*half_camera_[h], options);
    }
  }
  depth_.resize(config_.width, config_.height, 0.0f);
}

void SimulatedDepthCamera::capture(std::span<const Shape> shapes_B, std::span<const Plane> planes_B,
                                   std::uint64_t frame) {
  const Eigen::Isometry3d X_CB = config_.X_BC.inverse();
  assembled_ = false;
  if (renderer_) {
    renderer_->render(shapes_B, planes_B, X_CB);
    depth_.data = renderer_->depth().data;  // same size every frame: no reallocation
    noise_.apply(depth_, seed_, stream_, frame);
    return;
  }
  auto half = [&](int h) {
    half_renderer_[h]->render(shapes_B, planes_B, X_CB);
    const DepthImage& d = half_renderer_[h]->depth();
    std::memcpy(depth_.data.data() + static_cast<std::size_t>(h ? split_row_ : 0) * depth_.width, d.data.data(),
                d.data.size() * sizeof(float));
    noise_.applyRows(depth_, seed_, stream_, frame, h ? split_row_ : 0, h ? depth_.height : split_row_);
  };
  std::thread lower(half, 1);
  half(0);
  lower.join();
  noise_.applyEdges(depth_);
}

const DepthImage& SimulatedDepthCamera::idealDepth() const {
  if (renderer_) return renderer_->depth();
  labels();
  return ideal_;
}

const LabelImage& SimulatedDepthCamera::labels() const {
  if (renderer_) return renderer_->labels();
  if (!assembled_) {
    ideal_.resize(config_.width, config_.height);
    labels_.resize(config_.width, config_.height);
    for (int h = 0; h < 2; ++h) {
      const std::size_t offset = static_cast<std::size_t>(h ? split_row_ : 0) * config_.width;
      const auto& d = half_renderer_[h]->depth().data;
      const auto& l = half_renderer_[h]->labels().data;
      std::copy(d.begin(), d.end(), ideal_.data.begin() + static_cast<std::ptrdiff_t>(offset));
      std::copy(l.begin(), l.end(), labels_.data.begin() + static_cast<std::ptrdiff_t>(offset));
    }
    assembled_ = true;
  }
  return labels_;
}

}  // namespace setik::sim
