#include "setik/perception/depth_distance.hpp"

#include <algorithm>
#include <cmath>

#include "setik/error.hpp"

namespace setik {

void DepthDistanceOptions::validate() const {
  if (!std::isfinite(rho_m) || rho_m <= 0) throw Error("DepthDistanceOptions", "rho_m", "must be positive and finite");
  if (!std::isfinite(min_valid_depth_m) || min_valid_depth_m < 0)
    throw Error("DepthDistanceOptions", "min_valid_depth_m", "must be >= 0 and finite");
  if (!(max_valid_depth_m > min_valid_depth_m))
    throw Error("DepthDistanceOptions", "max_valid_depth_m", "must be greater than min_valid_depth_m");
}

DepthDistanceEvaluator::DepthDistanceEvaluator(const CameraModel& camera, DepthDistanceOptions options)
    : camera_(camera), options_(options) {
  options_.validate();
}

bool DepthDistanceEvaluator::window(const Eigen::Vector3d& P, int& u0, int& u1, int& v0, int& v1) const {
  const double rho = options_.rho_m;
  // Candidates have z = max(d_o, d_p) >= d_o > min_valid (>= 0): clip S to z >= z_lo.
  const double z_lo = std::max(P.z() - rho, std::max(options_.min_valid_depth_m, 1e-9));
  const double z_hi = P.z() + rho;
  if (z_hi < z_lo) return false;
  // Normalised-coordinate bounds of the clipped cube: x/z over a box is extremal at corners.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (double z : {z_lo, z_hi})
    for (double s : {-rho, rho}) {
      x0 = std::min(x0, (P.x() + s) / z), x1 = std::max(x1, (P.x() + s) / z);
      y0 = std::min(y0, (P.y() + s) / z), y1 = std::max(y1, (P.y() + s) / z);
    }
  // Tighter: the ball of radius rho (only candidates within rho are reported), when it lies
  // entirely in front of the camera. Tangent directions from the origin in the xz / yz planes.
  if (P.z() - rho > 1e-9) {
    auto tangent = [&](double a, double& lo, double& hi) {
      const double r2 = a * a + P.z() * P.z();
      if (r2 <= rho * rho) return;
      const double th = std::atan2(a, P.z()), al = std::asin(rho / std::sqrt(r2));
      lo = std::max(lo, std::tan(th - al) - 1e-12);
      hi = std::min(hi, std::tan(th + al) + 1e-12);
    };
    tangent(P.x(), x0, x1);
    tangent(P.y(), y0, y1);
  }
  return camera_.pixelBounds(x0, x1, y0, y1, u0, u1, v0, v1);
}

PointDistance DepthDistanceEvaluator::evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC,
                                               const Eigen::Vector3d& p_B, int camera_index) const {
  if (depth.width != camera_.width() || depth.height != camera_.height() ||
      depth.size() != static_cast<std::size_t>(depth.width) * depth.height)
    throw Error("DepthDistanceEvaluator", "depth image",
                "is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) + ", the camera is " +
                    std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
  PointDistance out;
  const Eigen::Vector3d P = X_BC.inverse() * p_B;
  out.p_C_point = P;
  Eigen::Vector2d uv;
  if (camera_.project(P, uv)) {
    out.point_pixel = uv;
    out.point_projects = uv.x() > -0.5 && uv.y() > -0.5 && uv.x() < camera_.width() - 0.5 && uv.y() < camera_.height() - 0.5;
  }
  int u0, u1, v0, v1;
  if (!window(P, u0, u1, v0, v1)) return out;
  const double rho = options_.rho_m, dp = P.z();
  const double lo_valid = options_.min_valid_depth_m, hi_valid = options_.max_valid_depth_m;
  const double d_hi = dp + rho;
  const double d_lo_raw = options_.shadows_from_any_depth ? -std::numeric_limits<double>::infinity() : dp - rho;
  const int w = camera_.width();
  const double* rx = camera_.raysX();
  const double* ry = camera_.raysY();
  double best = rho * rho;
  int best_u = -1, best_v = -1;
  double best_de = 0;
  int invalid = 0, examined = 0;
  for (int v = v0; v <= v1; ++v) {
    const float* drow = depth.row(v);
    const std::size_t base = static_cast<std::size_t>(v) * w;
    for (int u = u0; u <= u1; ++u) {
      const double d = drow[u];
      const double x = rx[base + u];
      // NaN depth or ray fails every comparison below and lands in `invalid`.
      if (!(d > lo_valid && d <= hi_valid) || std::isnan(x)) {
        ++invalid;
        continue;
      }
      if (d > d_hi || d < d_lo_raw) continue;
      ++examined;
      const double de = d > dp ? d : dp;  // occlusion rule
      const double vx = x * de - P.x(), vy = ry[base + u] * de - P.y(), vz = de - dp;
      const double d2 = vx * vx + vy * vy + vz * vz;
      if (d2 < best || (d2 == best && best_u < 0)) {
        best = d2;
        best_u = u;
        best_v = v;
        best_de = de;
      }
    }
  }
  out.pixels_in_window = (u1 - u0 + 1) * (v1 - v0 + 1);
  out.pixels_invalid = invalid;
  out.pixels_examined = examined;
  if (best_u >= 0) {
    out.found = true;
    out.distance_m = std::sqrt(best);
    out.u = best_u;
    out.v = best_v;
    out.p_C_obstacle = camera_.backproject(best_u, best_v, best_de);
    out.p_B_obstacle = X_BC * out.p_C_obstacle;
    out.shadow = depth.at(best_u, best_v) < dp;
    out.camera = camera_index;
  }
  return out;
}

void DepthDistanceEvaluator::evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC,
                                      std::span<const Eigen::Vector3d> p_B, std::span<PointDistance> out,
                                      int camera_index) const {
  if (out.size() != p_B.size()) throw Error("DepthDistanceEvaluator", "out", "size differs from the points'");
  for (std::size_t i = 0; i < p_B.size(); ++i) out[i] = evaluate(depth, X_BC, p_B[i], camera_index);
}

void DepthDistanceEvaluator::evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC,
                                      const Kinematics& kin, std::span<const ControlPoint> points,
                                      std::span<PointDistance> out, int camera_index) const {
  if (out.size() != points.size()) throw Error("DepthDistanceEvaluator", "out", "size differs from the points'");
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = evaluate(depth, X_BC, kin.X_B_link(points[i].link_index) * points[i].p_link, camera_index);
}

void fuseMinimum(std::span<const PointDistance> cam, std::span<PointDistance> fused) {
  if (cam.size() != fused.size()) throw Error("fuseMinimum", "sizes", "differ");
  for (std::size_t i = 0; i < cam.size(); ++i) {
    PointDistance& f = fused[i];
    const PointDistance& c = cam[i];
    const int in_window = f.pixels_in_window + c.pixels_in_window;
    const int invalid = f.pixels_invalid + c.pixels_invalid;
    const int examined = f.pixels_examined + c.pixels_examined;
    if (c.found && (!f.found || c.distance_m < f.distance_m)) f = c;
    f.pixels_in_window = in_window;
    f.pixels_invalid = invalid;
    f.pixels_examined = examined;
  }
}

}  // namespace setik
