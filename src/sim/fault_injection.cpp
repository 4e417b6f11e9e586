#include "setik/sim/fault_injection.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include "fault_yaml.hpp"
#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik::sim {

namespace {

// Deterministic per (seed, stream, camera, frame).
std::uint64_t key(std::uint64_t seed, std::uint64_t stream, int camera, std::uint64_t frame) {
  return splitmix64(splitmix64(splitmix64(seed ^ (stream * 0x632BE59BD9B4E019ull)) + static_cast<std::uint64_t>(camera)) + frame);
}
double uniform01(std::uint64_t k) { return static_cast<double>(k >> 11) * 0x1.0p-53; }

bool inAny(const std::vector<TimeWindow>& ws, double t) {
  for (const auto& w : ws)
    if (w.contains(t)) return true;
  return false;
}

}  // namespace

bool FaultSpec::empty() const {
  return drop_probability == 0.0 && drop_windows.empty() && stall_windows.empty() && noise_bursts.empty() &&
         blocks.empty() && joint_glitches.empty() && !calibration.any();
}

void FaultSpec::validate(const std::string& source, int num_cameras, int dof) const {
  auto fail = [&](const std::string& field, const std::string& reason) {
    throw Error(source, "faults." + field, reason);
  };
  if (camera < -1 || camera >= num_cameras)
    fail("camera", "must be -1 (every camera) or a camera index < " + std::to_string(num_cameras));
  if (!(drop_probability >= 0.0 && drop_probability <= 1.0)) fail("drop_frames.probability", "must be within [0, 1]");
  auto window = [&](const TimeWindow& w, const std::string& field) {
    if (!std::isfinite(w.t0_s) || !std::isfinite(w.t1_s) || w.t0_s < 0 || w.t1_s <= w.t0_s)
      fail(field, "a window is [t0, t1] with 0 <= t0 < t1 (finite, seconds)");
  };
  for (std::size_t i = 0; i < drop_windows.size(); ++i) window(drop_windows[i], "drop_frames.windows[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < stall_windows.size(); ++i) window(stall_windows[i], "stall_camera[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < noise_bursts.size(); ++i) {
    const std::string f = "noise_bursts[" + std::to_string(i) + "]";
    window(noise_bursts[i].when, f + ".t");
    if (!(noise_bursts[i].sigma_m >= 0 && noise_bursts[i].sigma_m < 10)) fail(f + ".sigma_m", "must be within [0, 10) m");
    if (!(noise_bursts[i].invalid_fraction >= 0 && noise_bursts[i].invalid_fraction <= 1))
      fail(f + ".invalid_fraction", "must be within [0, 1]");
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const std::string f = "block_camera[" + std::to_string(i) + "]";
    window(blocks[i].when, f + ".t");
    if (!(blocks[i].depth_m >= 0 && blocks[i].depth_m < 100)) fail(f + ".depth_m", "must be within [0, 100) m");
    if (!(blocks[i].coverage > 0 && blocks[i].coverage <= 1)) fail(f + ".coverage", "must be within (0, 1]");
  }
  for (std::size_t i = 0; i < joint_glitches.size(); ++i) {
    const std::string f = "joint_state[" + std::to_string(i) + "]";
    window(joint_glitches[i].when, f + ".t");
    if (joint_glitches[i].joint < 0 || joint_glitches[i].joint >= dof)
      fail(f + ".joint", "must be a joint index in [0, " + std::to_string(dof) + ")");
    if (!std::isfinite(joint_glitches[i].offset_rad)) fail(f + ".offset_rad", "must be finite");
  }
  if (!calibration.translation_m.allFinite() || calibration.translation_m.norm() > 10)
    fail("calibration_error.translation_m", "must be finite, at most 10 m");
  if (!calibration.rotation_deg.allFinite() || calibration.rotation_deg.norm() > 180)
    fail("calibration_error.rotation_deg", "must be finite, at most 180 deg");
}

Eigen::Isometry3d applyCalibrationError(const Eigen::Isometry3d& X_BC, const CalibrationError& e) {
  Eigen::Isometry3d dX = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d rv = e.rotation_deg * (std::numbers::pi / 180.0);
  if (rv.norm() > 0) dX.linear() = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  dX.translation() = e.translation_m;
  return X_BC * dX;
}


namespace {

// Frames lost: inside a drop window, or at random with the drop probability.
class DropFault : public DepthFrameFault {
 public:
  DropFault(const FaultSpec& f, std::uint64_t seed, int camera)
      : windows_(f.drop_windows), probability_(f.drop_probability), seed_(seed), camera_(camera) {}
  bool drops(std::uint64_t frame, double t_s) override {
    if (inAny(windows_, t_s)) return true;
    return probability_ > 0 && uniform01(key(seed_, 1, camera_, frame)) < probability_;
  }

 private:
  std::vector<TimeWindow> windows_;
  double probability_;
  std::uint64_t seed_;
  int camera_;
};

// Inside a stall window the camera keeps re-delivering the frame it captured when the stall
// began: its content and its capture time.
class StallFault : public DepthFrameFault {
 public:
  explicit StallFault(const FaultSpec& f) : windows_(f.stall_windows) {}
  void apply(DepthFrame& frame, double t_s) override {
    if (!inAny(windows_, t_s)) {
      stalled_ = false;
      return;
    }
    if (!stalled_) {
      held_ = frame.depth;
      held_capture_s_ = frame.capture_time_s;
      stalled_ = true;
      return;
    }
    frame.depth = held_;
    frame.capture_time_s = held_capture_s_;
  }

 private:
  std::vector<TimeWindow> windows_;
  bool stalled_ = false;
  DepthImage held_;
  double held_capture_s_ = 0.0;
};

// Extra Gaussian depth noise on valid pixels and a fraction of pixels without a return.
class NoiseBurstFault : public DepthFrameFault {
 public:
  NoiseBurstFault(const NoiseBurst& b, std::uint64_t seed, int camera) : burst_(b), seed_(seed), camera_(camera) {}
  void apply(DepthFrame& frame, double t_s) override {
    if (!burst_.when.contains(t_s)) return;
    std::mt19937_64 rng(key(seed_, 2, camera_, frame.sequence));
    std::normal_distribution<float> noise(0.0f, static_cast<float>(burst_.sigma_m));
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (auto& d : frame.depth.data) {
      if (burst_.invalid_fraction > 0 && u01(rng) < burst_.invalid_fraction) {
        d = 0.0f;
        continue;
      }
      if (d > 0.0f && std::isfinite(d)) d = std::max(0.0f, d + noise(rng));
    }
  }

 private:
  NoiseBurst burst_;
  std::uint64_t seed_;
  int camera_;
};

// The central part of the image reads a fixed depth (0: no return).
class BlockFault : public DepthFrameFault {
 public:
  explicit BlockFault(const CameraBlock& b) : block_(b) {}
  void apply(DepthFrame& frame, double t_s) override {
    if (!block_.when.contains(t_s)) return;
    DepthImage& depth = frame.depth;
    const double side = std::sqrt(block_.coverage);
    const int w = static_cast<int>(std::lround(side * depth.width));
    const int h = static_cast<int>(std::lround(side * depth.height));
    const int u0 = (depth.width - w) / 2, v0 = (depth.height - h) / 2;
    for (int v = v0; v < v0 + h; ++v)
      for (int u = u0; u < u0 + w; ++u) depth.at(u, v) = static_cast<float>(block_.depth_m);
  }

 private:
  CameraBlock block_;
};

// An offset on one joint's measurement, or NaN, inside a window.
class JointGlitchFault : public JointStateFault {
 public:
  explicit JointGlitchFault(const JointStateGlitch& g) : glitch_(g) {}
  void apply(double t_s, Eigen::Ref<Eigen::VectorXd> q) override {
    if (!glitch_.when.contains(t_s) || glitch_.joint >= q.size()) return;
    if (glitch_.nan) q[glitch_.joint] = std::numeric_limits<double>::quiet_NaN();
    else q[glitch_.joint] += glitch_.offset_rad;
  }

 private:
  JointStateGlitch glitch_;
};

}  // namespace

std::vector<std::shared_ptr<DepthFrameFault>> makeDepthFrameFaults(const FaultSpec& f, std::uint64_t seed,
                                                                  int camera) {
  std::vector<std::shared_ptr<DepthFrameFault>> out;
  if (f.camera >= 0 && f.camera != camera) return out;
  if (f.drop_probability > 0 || !f.drop_windows.empty()) out.push_back(std::make_shared<DropFault>(f, seed, camera));
  if (!f.stall_windows.empty()) out.push_back(std::make_shared<StallFault>(f));
  for (const auto& b : f.noise_bursts) out.push_back(std::make_shared<NoiseBurstFault>(b, seed, camera));
  for (const auto& b : f.blocks) out.push_back(std::make_shared<BlockFault>(b));
  return out;
}

std::vector<std::unique_ptr<JointStateFault>> makeJointStateFaults(const FaultSpec& f) {
  std::vector<std::unique_ptr<JointStateFault>> out;
  for (const auto& g : f.joint_glitches) out.push_back(std::make_unique<JointGlitchFault>(g));
  return out;
}

// ------------------------------------------------------------------ YAML
namespace detail {

namespace {
TimeWindow readWindow(const YAML::Node& n, const std::string& file, const std::string& path) {
  const auto v = YamlReader::toNumbers(n, file, path, 2);
  return {v[0], v[1]};
}
std::vector<TimeWindow> readWindows(YamlReader& r, const std::string& key) {
  std::vector<TimeWindow> out;
  const auto items = r.sequence(key);
  for (std::size_t i = 0; i < items.size(); ++i) out.push_back(readWindow(items[i], r.file(), r.itemPath(key, i)));
  return out;
}
// A list of items under `key`, each with a time window `t: [t0, t1]` and its own keys.
template <class Item, class Fill>
void readTimedItems(YamlReader& r, const std::string& key, std::vector<Item>& out, Fill fill) {
  if (!r.has(key)) return;
  const auto items = r.sequence(key);
  for (std::size_t i = 0; i < items.size(); ++i) {
    YamlReader b(items[i], r.file(), r.itemPath(key, i));
    Item item;
    item.when = readWindow(b.node("t"), r.file(), b.keyPath("t"));
    fill(b, item);
    b.finish();
    out.push_back(item);
  }
}
}  // namespace

FaultSpec readFaultSpec(YamlReader r) {
  FaultSpec f;
  f.camera = r.integer("camera", -1);
  if (r.has("drop_frames")) {
    YamlReader d = r.child("drop_frames");
    f.drop_probability = d.number("probability", 0.0);
    if (d.has("windows")) f.drop_windows = readWindows(d, "windows");
    d.finish();
  }
  if (r.has("stall_camera")) f.stall_windows = readWindows(r, "stall_camera");
  readTimedItems(r, "noise_bursts", f.noise_bursts, [](YamlReader& b, NoiseBurst& nb) {
    nb.sigma_m = b.number("sigma_m", nb.sigma_m);
    nb.invalid_fraction = b.number("invalid_fraction", nb.invalid_fraction);
  });
  readTimedItems(r, "block_camera", f.blocks, [](YamlReader& b, CameraBlock& cb) {
    cb.depth_m = b.number("depth_m", cb.depth_m);
    cb.coverage = b.number("coverage", cb.coverage);
  });
  readTimedItems(r, "joint_state", f.joint_glitches, [](YamlReader& b, JointStateGlitch& g) {
    g.joint = b.integer("joint", 0);
    g.offset_rad = b.number("offset_rad", 0.0);
    g.nan = b.boolean("nan", false);
    if (!g.nan && g.offset_rad == 0.0) b.fail("offset_rad", "give offset_rad (non-zero) or nan: true");
  });
  if (r.has("calibration_error")) {
    YamlReader c = r.child("calibration_error");
    f.calibration.translation_m = c.vec3("translation_m", Eigen::Vector3d::Zero());
    f.calibration.rotation_deg = c.vec3("rotation_deg", Eigen::Vector3d::Zero());
    c.finish();
  }
  r.finish();
  return f;
}


}  // namespace detail
}  // namespace setik::sim
