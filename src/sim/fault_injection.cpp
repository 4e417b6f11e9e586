#include "setik/sim/fault_injection.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>

#include "safety_yaml.hpp"
#include "setik/error.hpp"

namespace setik::sim {

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
// Deterministic per (seed, stream, camera, frame).
std::uint64_t key(std::uint64_t seed, std::uint64_t stream, int camera, std::uint64_t frame) {
  return splitmix(splitmix(splitmix(seed ^ (stream * 0x632BE59BD9B4E019ull)) + static_cast<std::uint64_t>(camera)) + frame);
}
double uniform01(std::uint64_t k) { return static_cast<double>(k >> 11) * 0x1.0p-53; }

bool inAny(const std::vector<TimeWindow>& ws, double t) {
  for (const auto& w : ws)
    if (w.contains(t)) return true;
  return false;
}

// State shared by the hooks of one installation.
struct FaultState {
  FaultSpec spec;
  std::uint64_t seed = 0;
  int num_cameras = 0;
  std::vector<DepthImage> stall_frame;     // per camera
  std::vector<char> stalled;               // per camera: a stall is running
  std::vector<double> stall_stamp;         // per camera: capture time of the re-delivered frame
  bool hits(int camera) const { return spec.camera < 0 || spec.camera == camera; }
};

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

void installFaults(const FaultSpec& faults, std::uint64_t seed, int num_cameras, RunHooks& hooks) {
  if (faults.empty()) return;
  auto st = std::make_shared<FaultState>();
  st->spec = faults;
  st->seed = seed;
  st->num_cameras = num_cameras;
  st->stall_frame.resize(static_cast<std::size_t>(num_cameras));
  st->stalled.assign(static_cast<std::size_t>(num_cameras), 0);
  st->stall_stamp.assign(static_cast<std::size_t>(num_cameras), 0.0);

  // Dropped frames.
  if (faults.drop_probability > 0 || !faults.drop_windows.empty()) {
    auto prev = hooks.drop_frame;
    hooks.drop_frame = [st, prev](int camera, std::uint64_t frame, double t) {
      if (prev && prev(camera, frame, t)) return true;
      if (!st->hits(camera)) return false;
      if (inAny(st->spec.drop_windows, t)) return true;
      return st->spec.drop_probability > 0 && uniform01(key(st->seed, 1, camera, frame)) < st->spec.drop_probability;
    };
  }

  // Frame contents: stall, noise bursts, blocked camera (in that order).
  if (!faults.stall_windows.empty() || !faults.noise_bursts.empty() || !faults.blocks.empty()) {
    auto prev = hooks.corrupt_depth;
    hooks.corrupt_depth = [st, prev](int camera, std::uint64_t frame, double t, DepthImage& depth) {
      if (prev) prev(camera, frame, t, depth);
      if (!st->hits(camera) || camera < 0 || camera >= st->num_cameras) return;
      const auto c = static_cast<std::size_t>(camera);
      if (inAny(st->spec.stall_windows, t)) {
        if (!st->stalled[c]) {  // the frame the camera will keep re-delivering
          st->stall_frame[c] = depth;
          st->stall_stamp[c] = t;
          st->stalled[c] = 1;
        } else {
          depth = st->stall_frame[c];
        }
      } else {
        st->stalled[c] = 0;
      }
      for (const auto& b : st->spec.noise_bursts) {
        if (!b.when.contains(t)) continue;
        std::mt19937_64 rng(key(st->seed, 2, camera, frame));
        std::normal_distribution<float> noise(0.0f, static_cast<float>(b.sigma_m));
        std::uniform_real_distribution<double> u01(0.0, 1.0);
        for (auto& d : depth.data) {
          if (b.invalid_fraction > 0 && u01(rng) < b.invalid_fraction) {
            d = 0.0f;
            continue;
          }
          if (d > 0.0f && std::isfinite(d)) d = std::max(0.0f, d + noise(rng));
        }
      }
      for (const auto& b : st->spec.blocks) {
        if (!b.when.contains(t)) continue;
        const double side = std::sqrt(b.coverage);
        const int w = static_cast<int>(std::lround(side * depth.width));
        const int h = static_cast<int>(std::lround(side * depth.height));
        const int u0 = (depth.width - w) / 2, v0 = (depth.height - h) / 2;
        for (int v = v0; v < v0 + h; ++v)
          for (int u = u0; u < u0 + w; ++u) depth.at(u, v) = static_cast<float>(b.depth_m);
      }
    };
  }

  // Controller input: stamps of a stalled camera, joint-state glitches.
  if (!faults.stall_windows.empty() || !faults.joint_glitches.empty()) {
    auto prev = hooks.before_control;
    hooks.before_control = [st, prev](double t, ControlInput& in) {
      if (prev) prev(t, in);
      // Every camera stalled (or the only one): the held data carries the stall frame's time.
      bool all = st->num_cameras > 0;
      double stamp = -std::numeric_limits<double>::infinity();
      for (int c = 0; c < st->num_cameras; ++c) {
        if (!st->stalled[static_cast<std::size_t>(c)] || !inAny(st->spec.stall_windows, t)) all = false;
        else stamp = std::max(stamp, st->stall_stamp[static_cast<std::size_t>(c)]);
      }
      if (all)
        for (auto& o : in.obstacles) o.stamp = std::min(o.stamp, stamp);
      for (const auto& g : st->spec.joint_glitches) {
        if (!g.when.contains(t) || g.joint >= in.q.size()) continue;
        if (g.nan) in.q[g.joint] = std::numeric_limits<double>::quiet_NaN();
        else in.q[g.joint] += g.offset_rad;
      }
    };
  }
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

SafetySpec readSafetySpec(YamlReader r) {
  SafetySpec s;
  s.enabled = r.boolean("enabled", s.enabled);
  SafetyConfig& c = s.supervisor;
  c.perception_timeout_s = r.number("perception_timeout_s", c.perception_timeout_s);
  c.max_deceleration = r.number("max_deceleration_rad_s2", c.max_deceleration);
  c.max_acceleration = r.number("max_acceleration_rad_s2", c.max_acceleration);
  c.jump_ratio = r.number("jump_ratio", c.jump_ratio);
  c.jump_abs_rad = r.number("jump_abs_rad", c.jump_abs_rad);
  c.stop_on_unknown = r.boolean("stop_on_unknown", c.stop_on_unknown);
  c.stop_inside_physical = r.boolean("stop_inside_physical", c.stop_inside_physical);
  c.check_perception = r.boolean("check_perception", c.check_perception);
  if (r.has("unknown_space")) {
    YamlReader u = r.child("unknown_space");
    UnknownSpaceOptions& o = s.unknown_space;
    o.max_lost_fraction = u.number("max_lost_fraction", o.max_lost_fraction);
    o.min_expected_pixels = u.integer("min_expected_pixels", o.min_expected_pixels);
    o.own_pixel_radius = u.integer("own_pixel_radius", o.own_pixel_radius);
    o.own_invalid_fraction = u.number("own_invalid_fraction", o.own_invalid_fraction);
    o.outside_view_is_unknown = u.boolean("outside_view_is_unknown", o.outside_view_is_unknown);
    u.finish();
    o.validate(r.file());
  }
  r.finish();
  c.validate(r.file());
  return s;
}

}  // namespace detail
}  // namespace setik::sim
