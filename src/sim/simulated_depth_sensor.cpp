#include "setik/sim/simulated_depth_sensor.hpp"

#include <chrono>
#include <cmath>
#include <utility>

#include "setik/error.hpp"
#include "setik/sim/world.hpp"
#include "stopwatch.hpp"

namespace setik::sim {

SimulatedDepthSensor::SimulatedDepthSensor(const SimulatedCameraConfig& cam, std::uint64_t seed, int index,
                                           int render_threads)
    : name_(cam.name),
      camera_(cam, seed, static_cast<std::uint64_t>(index), render_threads),
      latency_s_(cam.latency_s),
      rate_hz_(cam.rate_hz) {
  const int W = camera_.camera().width(), H = camera_.camera().height();
  // Frames in flight: those captured within the latency, plus the one being captured.
  pending_.resize(static_cast<std::size_t>(std::ceil(cam.latency_s * cam.rate_hz)) + 2);
  pending_due_s_.resize(pending_.size());
  delivered_.resize(pending_.size());
  for (auto& f : pending_) f.depth.resize(W, H, 0.0f);
  for (auto& f : delivered_) f.depth.resize(W, H, 0.0f);
}

online::CameraIntrinsics SimulatedDepthSensor::intrinsics() const {
  const CameraModel& m = camera_.camera();
  return {m.width(), m.height(), m.fx(), m.fy(), m.cx(), m.cy(), m.distortion()};
}

int SimulatedDepthSensor::update(World& world, double t_s) {
  constexpr double kEps = 1e-9;
  delivered_count_ = 0;
  if (t_s + kEps >= next_frame_s_) {
    const std::uint64_t sequence = frames_++;
    next_frame_s_ = static_cast<double>(frames_) / rate_hz_;
    bool dropped = false;
    for (const auto& f : faults_) dropped = dropped || f->drops(sequence, t_s);
    if (!dropped) {
      const auto t0 = Clock::now();
      camera_.capture(world.renderShapes(), world.planes(), sequence, world.renderReflectivity());
      if (pending_count_ == pending_.size()) throw Error("SimulatedDepthSensor", "latency_s", "more frames in flight than expected");
      const std::size_t slot = (pending_head_ + pending_count_) % pending_.size();
      DepthFrame& f = pending_[slot];
      pending_due_s_[slot] = t_s + latency_s_;
      f.depth.data = camera_.depth().data;  // same size every frame: no reallocation
      f.capture_time_s = t_s;
      f.sequence = sequence;
      for (const auto& fault : faults_) fault->apply(f, t_s);
      ++pending_count_;
      render_ms_ = msSince(t0);
    }
  }
  while (pending_count_ > 0 && pending_due_s_[pending_head_] <= t_s + kEps) {
    std::swap(delivered_[delivered_count_++], pending_[pending_head_]);  // buffers swap: no allocation
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
  }
  return static_cast<int>(delivered_count_);
}

}  // namespace setik::sim
