#include "setik/perception/depth_distance.hpp"

#include <algorithm>
#include <cmath>

#include "distance_kernel.hpp"
#include "baseline_ops.hpp"
#include "setik/error.hpp"
#include "setik/simd.hpp"

namespace setik {

namespace {
using perception_detail::DepthBounds;
using perception_detail::RowCounts;
using perception_detail::ScanRow;

struct DistanceKernels {
  RowCounts (*count)(const float*, const float*, const DepthBounds&, int, int);
  RowCounts (*scan)(const ScanRow&, const DepthBounds&, int, int, float);
};

// The widest loops of `level` this build has.
DistanceKernels distanceKernels([[maybe_unused]] SimdLevel level) {
  namespace pd = perception_detail;
#if defined(SETIK_X86_DISPATCH)
  if (level == SimdLevel::Avx512) return {pd::countRunAvx512, pd::scanRunAvx512};
  if (level == SimdLevel::Avx) return {pd::countRunAvx, pd::scanRunAvx};
#endif
  return {pd::countRun<pd::BaselineOps>, pd::scanRun<pd::BaselineOps>};
}
}  // namespace

void DepthDistanceOptions::validate() const {
  if (!std::isfinite(rho_m) || rho_m <= 0) throw Error("DepthDistanceOptions", "rho_m", "must be positive and finite");
  if (!std::isfinite(min_valid_depth_m) || min_valid_depth_m < 0)
    throw Error("DepthDistanceOptions", "min_valid_depth_m", "must be >= 0 and finite");
  if (!(max_valid_depth_m > min_valid_depth_m))
    throw Error("DepthDistanceOptions", "max_valid_depth_m", "must be greater than min_valid_depth_m");
}

namespace {
// The largest float <= x and the smallest float >= x.
float floatBelow(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float floatAbove(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

OutlierRejectionOptions noOutlierRejection() {
  OutlierRejectionOptions o;
  o.enabled = false;
  return o;
}
}  // namespace

DepthDistanceEvaluator::DepthDistanceEvaluator(const CameraModel& camera, DepthDistanceOptions options)
    : DepthDistanceEvaluator(camera, options, noOutlierRejection()) {}

DepthDistanceEvaluator::DepthDistanceEvaluator(const CameraModel& camera, DepthDistanceOptions options,
                                               OutlierRejectionOptions outliers)
    : camera_(camera), options_(options), outliers_(outliers) {
  options_.validate();
  const int w = camera_.width(), h = camera_.height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  ray_xf_.resize(n);
  ray_yf_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ray_xf_[i] = static_cast<float>(camera_.raysX()[i]);
    ray_yf_[i] = static_cast<float>(camera_.raysY()[i]);
    if (!std::isnan(ray_xf_[i]))
      max_ray_ = std::max({max_ray_, std::abs(camera_.raysX()[i]), std::abs(camera_.raysY()[i])});
  }
  // Per row, the longest run of finite rays when it holds all of them (else an empty run).
  finite_rays_.assign(h, {0, -1});
  for (int v = 0; v < h; ++v) {
    const double* x = camera_.raysX() + static_cast<std::size_t>(v) * w;
    int a = 0, b = w - 1;
    while (a < w && std::isnan(x[a])) ++a;
    while (b >= a && std::isnan(x[b])) --b;
    bool inside_finite = true;
    for (int u = a; u <= b; ++u) inside_finite = inside_finite && !std::isnan(x[u]);
    if (inside_finite) finite_rays_[v] = {a, b};
  }
  row_planes_.resize(h);
  col_planes_.resize(w);
  for (int v = 0; v < h; ++v) row_planes_[v] = fitRays(camera_, 0, v, 1, 0, w);
  for (int u = 0; u < w; ++u) col_planes_[u] = fitRays(camera_, u, 0, 0, 1, h);
}

// The plane through the centre and the first and last finite rays of the pixel line
// (u0 + k·du, v0 + k·dv), k < n, and the largest angle of its rays to that plane (plus a
// margin for rounding). A line with fewer than two finite rays gets dev = 90° (no pruning).
DepthDistanceEvaluator::RayPlane DepthDistanceEvaluator::fitRays(const CameraModel& cam, int u0, int v0, int du,
                                                                 int dv, int n) {
  auto ray = [&](int k) { return Eigen::Vector3d(cam.rayX(u0 + k * du, v0 + k * dv), cam.rayY(u0 + k * du, v0 + k * dv), 1.0); };
  int first = 0, last = n - 1;
  while (first < n && std::isnan(ray(first).x())) ++first;
  while (last > first && std::isnan(ray(last).x())) --last;
  RayPlane p;
  p.cos_dev = 0, p.sin_dev = 1;
  if (last <= first) return p;
  const Eigen::Vector3d nrm = ray(first).cross(ray(last));
  if (!(nrm.norm() > 0)) return p;
  const Eigen::Vector3d un = nrm.normalized();
  double sin_dev = 0;
  for (int k = first; k <= last; ++k) {
    const Eigen::Vector3d r = ray(k);
    if (!std::isnan(r.x())) sin_dev = std::max(sin_dev, std::abs(un.dot(r)) / r.norm());
  }
  sin_dev = std::min(1.0, sin_dev + 1e-9);
  p.nx = un.x(), p.ny = un.y(), p.nz = un.z();
  p.sin_dev = sin_dev;
  p.cos_dev = std::sqrt(1.0 - sin_dev * sin_dev);
  return p;
}

// |P|·sin(θ − dev) with sin θ = dist(P, plane)/|P|, 0 when θ <= dev.
double DepthDistanceEvaluator::RayPlane::lowerBound(const Eigen::Vector3d& P, double P2) const {
  const double a = std::abs(nx * P.x() + ny * P.y() + nz * P.z());
  const double lb = a * cos_dev - std::sqrt(std::max(0.0, P2 - a * a)) * sin_dev;
  return lb > 0 ? lb : 0.0;
}

double DepthDistanceEvaluator::candidate(std::size_t i, double d, const Eigen::Vector3d& P, double& t) const {
  const double x = camera_.raysX()[i], y = camera_.raysY()[i];
  // Occlusion rule: the nearest point to P of the hidden part [d, inf) of the ray.
  const double t_line = (x * P.x() + y * P.y() + P.z()) / (x * x + y * y + 1.0);
  t = d > t_line ? d : t_line;
  const double vx = x * t - P.x(), vy = y * t - P.y(), vz = t - P.z();
  return vx * vx + vy * vy + vz * vz;
}

bool DepthDistanceEvaluator::window(const Eigen::Vector3d& P, int& u0, int& u1, int& v0, int& v1) const {
  const double rho = options_.rho_m;
  // Candidates have z >= d_o > min_valid (>= 0) and lie within rho of P: clip S to z >= z_lo.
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
  const double rho = options_.rho_m, dp = P.z(), P2 = P.squaredNorm();
  const int w = camera_.width(), h = camera_.height();
  // Depth tests in float with the bounds rounded so that they keep exactly the pixels the
  // tests in double keep: for a float d, d > x ⟺ d > below(x) and d <= x ⟺ d <= below(x)
  // (below = the largest float <= x), d >= x ⟺ d >= above(x).
  const float lo_valid = floatBelow(options_.min_valid_depth_m), hi_valid = floatBelow(options_.max_valid_depth_m);
  const float d_hi = floatBelow(dp + rho);
  const float d_lo_raw =
      options_.shadows_from_any_depth ? -std::numeric_limits<float>::infinity() : floatAbove(dp - rho);
  // The float pass finds every pixel whose squared distance may be within `slack` of the
  // best (a bound of its float rounding errors); those are evaluated in double
  // (candidate()), so the result is the double one.
  const float Px = static_cast<float>(P.x()), Py = static_cast<float>(P.y()), Pz = static_cast<float>(P.z());
  const double delta = 16.0 * std::numeric_limits<float>::epsilon() * max_ray_ * (P.cwiseAbs().sum() + 2.0 * rho);
  const float slack = static_cast<float>(2.0 * std::sqrt(3.0) * rho * delta + 3.0 * delta * delta +
                                         4.0 * std::numeric_limits<float>::epsilon() * rho * rho);
  const OutlierRejection* outliers = outlierRejection();
  const float* const d0 = depth.data.data();
  double best = rho * rho;
  int best_u = -1, best_v = -1;
  double best_t = 0;
  int invalid = 0, examined = 0, rejected = 0;

  const DepthBounds bounds{lo_valid, hi_valid, d_hi, d_lo_raw};
  const DistanceKernels kernels = distanceKernels(simdLevel());
  // Count-only pass over [ua, ub] of row v.
  auto count = [&](int v, int ua, int ub) {
    const std::size_t base = static_cast<std::size_t>(v) * w;
    const bool all_rays = ua >= finite_rays_[v].first && ub <= finite_rays_[v].second;
    const RowCounts c = kernels.count(d0 + base, all_rays ? nullptr : ray_xf_.data() + base, bounds, ua, ub);
    invalid += c.invalid;
    examined += c.examined;
  };
  // Slow path of a pixel the float pass could not exclude.
  auto consider = [&](int u, int v) {
    const std::size_t i = static_cast<std::size_t>(v) * w + u;
    double t;
    const double d2 = candidate(i, d0[i], P, t);
    const bool better = d2 < best || (d2 == best && (best_u < 0 || v < best_v || (v == best_v && u < best_u)));
    if (!better) return;
    if (outliers && !outliers->supported(d0, w, h, u, v)) {
      ++rejected;
      return;
    }
    best = d2, best_u = u, best_v = v, best_t = t;
  };
  // Full pass over [ua, ub] of row v, counted as well: squared distances in float
  // (distance_kernel.hpp), the few pixels within slack of the best go through consider().
  struct ConsiderContext {
    decltype(consider)& exact;
    const double& best;
    float slack;
    int v;
  } ctx{consider, best, slack, 0};
  auto scan = [&](int v, int ua, int ub) {
    const std::size_t base = static_cast<std::size_t>(v) * w;
    ctx.v = v;
    const ScanRow row{d0 + base,
                      ray_xf_.data() + base,
                      ray_yf_.data() + base,
                      Px,
                      Py,
                      Pz,
                      [](void* c, int u) {
                        auto& x = *static_cast<ConsiderContext*>(c);
                        x.exact(u, x.v);
                        return static_cast<float>(x.best) + x.slack;
                      },
                      &ctx};
    const RowCounts c = kernels.scan(row, bounds, ua, ub, static_cast<float>(best) + slack);
    invalid += c.invalid;
    examined += c.examined;
  };

  // Rows from P's own row outwards, so that the best distance falls early; a row or column
  // whose rays all pass farther from P than the best is only counted.
  const int vc = out.point_projects ? std::clamp(static_cast<int>(std::lround(uv.y())), v0, v1) : (v0 + v1) / 2;
  int ua = u0, ub = u1;
  auto pruned = [&](const RayPlane& pl) {
    const double lb = pl.lowerBound(P, P2) * (1.0 - 1e-12) - 1e-12;
    return lb > 0 && lb * lb > best;
  };
  auto row = [&](int v) {
    if (pruned(row_planes_[v])) return (void)count(v, u0, u1);
    while (ua <= ub && pruned(col_planes_[ua])) ++ua;
    while (ub >= ua && pruned(col_planes_[ub])) --ub;
    if (ua > ub) return (void)count(v, u0, u1);
    if (ua > u0) count(v, u0, ua - 1);
    scan(v, ua, ub);
    if (ub < u1) count(v, ub + 1, u1);
  };
  row(vc);
  for (int k = 1; vc + k <= v1 || vc - k >= v0; ++k) {
    if (vc + k <= v1) row(vc + k);
    if (vc - k >= v0) row(vc - k);
  }
  out.pixels_in_window = (u1 - u0 + 1) * (v1 - v0 + 1);
  out.pixels_invalid = invalid;
  out.pixels_examined = examined;
  out.pixels_rejected = rejected;
  if (best_u >= 0) {
    out.found = true;
    out.distance_m = std::sqrt(best);
    out.u = best_u;
    out.v = best_v;
    out.p_C_obstacle = camera_.backproject(best_u, best_v, best_t);
    out.p_B_obstacle = X_BC * out.p_C_obstacle;
    out.shadow = best_t > depth.at(best_u, best_v);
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
    const int rejected = f.pixels_rejected + c.pixels_rejected;
    if (c.found && (!f.found || c.distance_m < f.distance_m)) f = c;
    f.pixels_in_window = in_window;
    f.pixels_invalid = invalid;
    f.pixels_examined = examined;
    f.pixels_rejected = rejected;
  }
}

}  // namespace setik
