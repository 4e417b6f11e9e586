#include "setik/perception/depth_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "distance_kernel.hpp"
#include "baseline_ops.hpp"
#include "setik/error.hpp"
#include "setik/simd.hpp"

namespace setik {

namespace {
using perception_detail::DepthBounds;
using perception_detail::DistanceKernels;
using perception_detail::PixelCounts;
using perception_detail::ScanRect;

// The widest loops of `level` this build has.
DistanceKernels distanceKernels([[maybe_unused]] SimdLevel level) {
  namespace pd = perception_detail;
#if defined(SETIK_X86_DISPATCH)
  if (level == SimdLevel::Avx512) return pd::distanceKernelsAvx512();
  if (level == SimdLevel::Avx) return pd::distanceKernelsAvx();
#endif
  return pd::distanceKernelsOf<pd::BaselineOps>();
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

// The widest camera: DepthTiles::kWidth · kMaxTilesX pixels (the per-band actions live on the stack).
constexpr int kMaxTilesX = 512;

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
  constexpr int kTW = DepthTiles::kWidth, kTH = DepthTiles::kHeight;
  tiles_x_ = (w + kTW - 1) / kTW;
  if (tiles_x_ > kMaxTilesX)
    throw Error("DepthDistanceEvaluator", "camera", "is " + std::to_string(w) + " pixels wide, at most " +
                                                        std::to_string(kMaxTilesX * kTW) + " are supported");
  const int tiles_y = (h + kTH - 1) / kTH;
  cones_.resize(static_cast<std::size_t>(tiles_x_) * tiles_y);
  tile_rays_finite_.resize(cones_.size());
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const int u = tx * kTW, v = ty * kTH, cols = std::min(kTW, w - u), rows = std::min(kTH, h - v);
      const std::size_t t = tileIndex(tx, ty);
      cones_[t] = fitCone(camera_, u, v, cols, rows);
      bool finite = true;  // then the kernels need not read the rays to tell valid pixels
      for (int y = v; y < v + rows; ++y)
        for (int x = u; x < u + cols; ++x) finite = finite && !std::isnan(camera_.rayX(x, y));
      tile_rays_finite_[t] = finite;
    }
}

// The cone around the normalized sum of the tile's unit rays, through its widest ray. A tile
// without a finite ray, or whose rays spread 90° or more, gets no bound.
DepthDistanceEvaluator::TileCone DepthDistanceEvaluator::fitCone(const CameraModel& cam, int u0, int v0, int cols,
                                                                 int rows) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v = v0; v < v0 + rows; ++v)
    for (int u = u0; u < u0 + cols; ++u)
      if (!std::isnan(cam.rayX(u, v))) sum += Eigen::Vector3d(cam.rayX(u, v), cam.rayY(u, v), 1.0).normalized();
  TileCone c;
  if (!(sum.norm() > 0)) return c;
  const Eigen::Vector3d a = sum.normalized();
  double cos_h = 1;
  for (int v = v0; v < v0 + rows; ++v)
    for (int u = u0; u < u0 + cols; ++u)
      if (!std::isnan(cam.rayX(u, v)))
        cos_h = std::min(cos_h, a.dot(Eigen::Vector3d(cam.rayX(u, v), cam.rayY(u, v), 1.0).normalized()));
  if (!(cos_h > 1e-6)) return c;
  c.sin_h = std::min(1.0, std::sqrt(std::max(0.0, 1.0 - cos_h * cos_h)) + 1e-9);
  c.cos_h = std::sqrt(1.0 - c.sin_h * c.sin_h);
  c.ax = a.x(), c.ay = a.y(), c.az = a.z();
  return c;
}

// With c = |P| cos θ and s = |P| sin θ (θ = ∠(P, a)): |P| sin(θ − h) = s cos h − c sin h and
// |P| cos(θ − h) = c cos h + s sin h (<= 0: the apex is the nearest point of the cone).
double DepthDistanceEvaluator::TileCone::lowerBound(const Eigen::Vector3d& P, double P2) const {
  const double c = ax * P.x() + ay * P.y() + az * P.z();
  const double s = std::sqrt(std::max(0.0, P2 - c * c));
  if (c * cos_h + s * sin_h <= 0) return std::sqrt(P2);
  const double lb = s * cos_h - c * sin_h;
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

void DepthDistanceEvaluator::checkSize(const DepthImage& depth) const {
  if (depth.width != camera_.width() || depth.height != camera_.height() ||
      depth.size() != static_cast<std::size_t>(depth.width) * depth.height)
    throw Error("DepthDistanceEvaluator", "depth image",
                "is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) + ", the camera is " +
                    std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
}

PointDistance DepthDistanceEvaluator::evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC,
                                               const Eigen::Vector3d& p_B, int camera_index) const {
  checkSize(depth);
  return evaluatePoint(depth, X_BC, p_B, camera_index, nullptr);
}

PointDistance DepthDistanceEvaluator::evaluatePoint(const DepthImage& depth, const Eigen::Isometry3d& X_BC,
                                                    const Eigen::Vector3d& p_B, int camera_index,
                                                    DepthTiles* tiles) const {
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
  // Count-only pass over [ua, ub] of rows [va, vb]; all_rays: their rays are all finite.
  auto count = [&](int va, int vb, int ua, int ub, bool all_rays) {
    const std::size_t base = static_cast<std::size_t>(va) * w;
    const PixelCounts c =
        kernels.count(d0 + base, all_rays ? nullptr : ray_xf_.data() + base, w, vb - va + 1, bounds, ua, ub);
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
  // Full pass over [ua, ub] of rows [va, vb], counted as well: squared distances in float
  // (distance_kernel.hpp), the few pixels within slack of the best go through consider().
  struct ConsiderContext {
    decltype(consider)& exact;
    const double& best;
    float slack;
    int va;
  } ctx{consider, best, slack, 0};
  auto scan = [&](int va, int vb, int ua, int ub) {
    const std::size_t base = static_cast<std::size_t>(va) * w;
    ctx.va = va;
    const ScanRect rect{d0 + base,
                        ray_xf_.data() + base,
                        ray_yf_.data() + base,
                        static_cast<std::size_t>(w),
                        vb - va + 1,
                        Px,
                        Py,
                        Pz,
                        [](void* c, int u, int r) {
                          auto& x = *static_cast<ConsiderContext*>(c);
                          x.exact(u, x.va + r);
                          return static_cast<float>(x.best) + x.slack;
                        },
                        &ctx};
    const PixelCounts c = kernels.scan(rect, bounds, ua, ub, static_cast<float>(best) + slack);
    invalid += c.invalid;
    examined += c.examined;
  };

  // What a tile's part of the window needs: nothing more (its counts are added whole), a
  // count of its pixels, or a scan. A tile is scanned unless a lower bound of its candidates'
  // distances exceeds the best so far: its cone's, and with a summary, d_min − d_p (a
  // candidate lies at depth t* >= d_o >= d_min, and r has unit z).
  constexpr int kTW = DepthTiles::kWidth, kTH = DepthTiles::kHeight;
  enum Action : std::uint8_t { kDone, kCount, kScan };
  auto beyondBest = [&](double lb) {
    lb = lb * (1.0 - 1e-12) - 1e-12;
    return lb > 0 && lb * lb > best;
  };
  // This frame's summaries of the band's tiles [tx0, tx1], each run of missing ones at once.
  auto summarize = [&](int ty, int tx0, int tx1) {
    const int tv = ty * kTH, rows = std::min(kTH, h - tv);
    for (int tx = tx0; tx <= tx1; ++tx) {
      if (tiles->current(tiles->at(tx, ty))) continue;
      int last = tx;
      bool finite = tile_rays_finite_[tileIndex(tx, ty)];
      while (last < tx1 && !tiles->current(tiles->at(last + 1, ty)))
        finite = finite && tile_rays_finite_[tileIndex(++last, ty)];
      const int tu = tx * kTW, cols = std::min((last + 1) * kTW, w) - tu;
      const std::size_t base = static_cast<std::size_t>(tv) * w + tu;
      kernels.summarize(d0 + base, finite ? nullptr : ray_xf_.data() + base, w, cols, rows, bounds, &tiles->at(tx, ty));
      for (int k = tx; k <= last; ++k) tiles->markCurrent(tiles->at(k, ty));
      tx = last + 1;  // current already (or past tx1)
    }
  };
  // A tile's part [ua, ub] × [va, vb] of the window; counts added whole go to (inv, exam).
  auto classify = [&](int tx, int ty, int ua, int ub, int va, int vb, int& inv, int& exam) -> Action {
    const std::size_t t = tileIndex(tx, ty);
    if (!tiles) return beyondBest(cones_[t].lowerBound(P, P2)) ? kCount : kScan;
    const DepthTiles::Summary& sum = tiles->at(tx, ty);
    const int n = (ub - ua + 1) * (vb - va + 1);
    if (sum.valid == 0) {
      inv += n;
      return kDone;
    }
    const bool none_in = sum.d_min > d_hi || sum.d_max < d_lo_raw;
    if (!none_in && !beyondBest(static_cast<double>(sum.d_min) - dp) && !beyondBest(cones_[t].lowerBound(P, P2)))
      return kScan;
    // Counted whole when the tile's part has known counts: all its pixels valid, or the
    // whole tile in the window; and none or all of its valid pixels in the depth window.
    const int tile_px = std::min(kTW, w - tx * kTW) * std::min(kTH, h - ty * kTH);
    const bool all_valid = sum.valid == tile_px, whole = n == tile_px;
    const bool all_in = sum.d_min >= d_lo_raw && sum.d_max <= d_hi;
    if (!(all_valid || whole) || !(none_in || all_in)) return kCount;
    inv += all_valid ? 0 : tile_px - sum.valid;
    exam += none_in ? 0 : (all_valid ? n : sum.valid);
    return kDone;
  };
  // One band of tile rows, [va, vb] of the window: its tiles' actions, merged into runs of
  // adjacent tiles with the same action, each run counted or scanned at once.
  struct Run {
    int ua, ub;
    Action action;
    bool all_rays;  // every ray of its tiles is finite
  };
  std::array<Run, kMaxTilesX> runs;
  const int tx0 = u0 / kTW, tx1 = u1 / kTW;
  auto band = [&](int ty) {
    const int va = std::max(v0, ty * kTH), vb = std::min(v1, ty * kTH + kTH - 1);
    if (tiles) summarize(ty, tx0, tx1);
    int n_runs = 0, inv = 0, exam = 0;
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int ua = std::max(u0, tx * kTW), ub = std::min(u1, tx * kTW + kTW - 1);
      const Action a = classify(tx, ty, ua, ub, va, vb, inv, exam);
      if (a == kDone) continue;
      const bool all_rays = tile_rays_finite_[tileIndex(tx, ty)];
      if (n_runs > 0 && runs[n_runs - 1].action == a && runs[n_runs - 1].ub + 1 == ua) {
        runs[n_runs - 1].ub = ub;
        runs[n_runs - 1].all_rays = runs[n_runs - 1].all_rays && all_rays;
      } else {
        runs[n_runs++] = {ua, ub, a, all_rays};
      }
    }
    invalid += inv, examined += exam;
    for (int k = 0; k < n_runs; ++k) {
      if (runs[k].action == kScan) scan(va, vb, runs[k].ua, runs[k].ub);
      else count(va, vb, runs[k].ua, runs[k].ub, runs[k].all_rays);
    }
  };
  // Bands from P's own band outwards, so that the best distance falls early.
  const int vc = out.point_projects ? std::clamp(static_cast<int>(std::lround(uv.y())), v0, v1) : (v0 + v1) / 2;
  const int ty0 = v0 / kTH, ty1 = v1 / kTH, tyc = vc / kTH;
  band(tyc);
  for (int k = 1; tyc + k <= ty1 || tyc - k >= ty0; ++k) {
    if (tyc + k <= ty1) band(tyc + k);
    if (tyc - k >= ty0) band(tyc - k);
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
                                      int camera_index, DepthTiles* tiles) const {
  if (out.size() != p_B.size()) throw Error("DepthDistanceEvaluator", "out", "size differs from the points'");
  checkSize(depth);
  beginTiles(tiles);
  for (std::size_t i = 0; i < p_B.size(); ++i) out[i] = evaluatePoint(depth, X_BC, p_B[i], camera_index, tiles);
}

void DepthDistanceEvaluator::evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC,
                                      const Kinematics& kin, std::span<const ControlPoint> points,
                                      std::span<PointDistance> out, int camera_index, DepthTiles* tiles) const {
  if (out.size() != points.size()) throw Error("DepthDistanceEvaluator", "out", "size differs from the points'");
  checkSize(depth);
  beginTiles(tiles);
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = evaluatePoint(depth, X_BC, kin.X_B_link(points[i].link_index) * points[i].p_link, camera_index, tiles);
}

void DepthDistanceEvaluator::beginTiles(DepthTiles* tiles) const {
  if (!tiles) return;
  if (tiles->imageWidth() != camera_.width() || tiles->imageHeight() != camera_.height())
    throw Error("DepthDistanceEvaluator", "tiles",
                "are sized for " + std::to_string(tiles->imageWidth()) + "x" + std::to_string(tiles->imageHeight()) +
                    ", the camera is " + std::to_string(camera_.width()) + "x" + std::to_string(camera_.height()));
  tiles->beginFrame();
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
