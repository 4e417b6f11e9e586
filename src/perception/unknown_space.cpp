#include "setik/perception/unknown_space.hpp"

#include <cmath>
#include <string>

#include "setik/error.hpp"

namespace setik {

void UnknownSpaceOptions::validate(const std::string& source) const {
  auto fraction = [&](double v, const char* field) {
    if (!(v >= 0.0 && v <= 1.0)) throw Error(source, std::string("unknown_space.") + field, "must be within [0, 1]");
  };
  fraction(max_lost_fraction, "max_lost_fraction");
  if (min_expected_pixels < 0) throw Error(source, "unknown_space.min_expected_pixels", "must be >= 0");
  fraction(own_invalid_fraction, "own_invalid_fraction");
  if (own_pixel_radius < 0 || own_pixel_radius > 50)
    throw Error(source, "unknown_space.own_pixel_radius", "must be within [0, 50] pixels");
}

UnknownSpaceMonitor::UnknownSpaceMonitor(int cameras, int points, UnknownSpaceOptions options)
    : cameras_(cameras), points_(points), options_(options) {
  options_.validate();
  if (cameras < 0 || points < 0) throw Error("UnknownSpaceMonitor", "size", "must be >= 0");
  vis_.assign(static_cast<std::size_t>(cameras * points), PointVisibility{});
  assessed_.assign(static_cast<std::size_t>(cameras), 0);
  baseline_.resize(static_cast<std::size_t>(cameras));
}

void UnknownSpaceMonitor::assess(int camera, const DepthDistanceEvaluator& ev, const DepthImage& raw,
                                 const DepthImage& filtered, const Eigen::Isometry3d& X_BC, const Kinematics& kin,
                                 std::span<const ControlPoint> points) {
  if (camera < 0 || camera >= cameras_) throw Error("UnknownSpaceMonitor", "camera", "index out of range");
  if (static_cast<int>(points.size()) != points_)
    throw Error("UnknownSpaceMonitor", "points", "count differs from the monitor's");
  const CameraModel& cam = ev.camera();
  if (raw.width != cam.width() || raw.height != cam.height())
    throw Error("UnknownSpaceMonitor", "depth", "image size differs from the camera's");
  const double lo = ev.options().min_valid_depth_m, hi = ev.options().max_valid_depth_m;
  if (filtered.width != raw.width || filtered.height != raw.height)
    throw Error("UnknownSpaceMonitor", "filtered", "image size differs from the raw frame's");
  auto invalidIn = [&](const DepthImage& img, int u, int v) {
    const double d = img.at(u, v);
    return !(std::isfinite(d) && d > lo && d <= hi);
  };
  auto invalid = [&](int u, int v) { return invalidIn(raw, u, v); };
  const Eigen::Isometry3d X_CB = X_BC.inverse();
  auto& base = baseline_[static_cast<std::size_t>(camera)];
  if (!assessed_[static_cast<std::size_t>(camera)]) {  // the first frame is the baseline
    base.assign(raw.data.size(), 0);
    for (int v = 0; v < raw.height; ++v)
      for (int u = 0; u < raw.width; ++u) base[static_cast<std::size_t>(v) * raw.width + u] = invalidIn(filtered, u, v) ? 0 : 1;
  }
  assessed_[static_cast<std::size_t>(camera)] = 1;
  for (int i = 0; i < points_; ++i) {
    const ControlPoint& cp = points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d p_C = X_CB * (kin.X_B_link(cp.link_index) * cp.p_link);
    PointVisibility& pv = vis_[static_cast<std::size_t>(camera * points_ + i)];
    pv = PointVisibility{};
    Eigen::Vector2d uv;
    pv.in_view = p_C.z() > 0 && cam.project(p_C, uv) && cam.inImage(static_cast<int>(std::floor(uv.x())),
                                                                  static_cast<int>(std::floor(uv.y())));
    if (!pv.in_view) continue;
    int u0, u1, v0, v1;
    if (ev.window(p_C, u0, u1, v0, v1))
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) {
          ++pv.window_pixels;
          const bool bad = invalid(u, v);
          pv.invalid_pixels += bad ? 1 : 0;
          if (base[static_cast<std::size_t>(v) * raw.width + u]) {
            ++pv.expected_pixels;
            pv.lost_pixels += bad ? 1 : 0;
          }
        }
    const int pu = static_cast<int>(std::floor(uv.x())), pvv = static_cast<int>(std::floor(uv.y()));
    const int r = options_.own_pixel_radius;
    for (int v = pvv - r; v <= pvv + r; ++v)
      for (int u = pu - r; u <= pu + r; ++u) {
        if (!cam.inImage(u, v)) continue;
        ++pv.own_pixels;
        pv.own_invalid += invalid(u, v) ? 1 : 0;
      }
    const bool window_unknown =
        pv.expected_pixels >= options_.min_expected_pixels && pv.lostFraction() > options_.max_lost_fraction;
    const bool own_unknown =
        pv.own_pixels == 0 || static_cast<double>(pv.own_invalid) > options_.own_invalid_fraction * pv.own_pixels;
    pv.unknown = window_unknown || own_unknown;
  }
}

bool UnknownSpaceMonitor::unknown(int point) const {
  bool any_view = false;
  for (int c = 0; c < cameras_; ++c) {
    if (!assessed_[static_cast<std::size_t>(c)]) continue;
    const PointVisibility& pv = visibility(c, point);
    if (!pv.in_view) continue;
    any_view = true;
    if (!pv.unknown) return false;  // one camera sees it: known
  }
  return any_view ? true : options_.outside_view_is_unknown;
}

}  // namespace setik
