#pragma once
// DepthDistanceEvaluator — minimum distance from control points to the obstacles seen in a
// (self-filtered) depth image, in depth space (Flacco et al. 2015; paper Section III;
// docs/design.md §3). No point cloud is built: each control point visits only its window.
//
// Definitions (camera frame C; r(u,v) = the pixel's unit-depth ray, so the pixel's point at
// depth d is d·r(u,v); distortion is exact through r):
//  * P = X_CB p_B, its depth d_p = P.z.
//  * A pixel is VALID when its depth d_o is finite, > min_valid_depth_m and <= max_valid_depth_m
//    (0 and NaN are invalid). Invalid pixels are skipped (counted in pixels_invalid).
//  * Occlusion rule: the space behind a measured pixel is unknown and taken as occupied, so
//    the pixel stands for the whole hidden part of its ray, the half-line {t·r : t >= d_o}.
//    Its candidate point is the point of that half-line nearest to P:
//      O = t*·r,  t* = max(d_o, rᵀP / ‖r‖²)
//    (rᵀP/‖r‖² is the foot of the perpendicular from P to the ray's line). This departs from
//    Flacco et al., whose candidate is max(d_o, d_p)·r — the shadow point at P's depth — and
//    which is not conservative: beside an occluder the hidden ray passes nearer to P at a
//    depth between d_o and d_p (or, for d_o just beyond d_p, beyond d_o). A pixel is a
//    shadow candidate (PointDistance::shadow) when t* > d_o.
//  * Region of surveillance S: the cube of side 2ρ centred at P, axis-aligned in C. Examined
//    pixels: those inside the pixel bounding box of S's projection (S clipped to z > 0) whose
//    measured depth satisfies d_o <= d_p + ρ (a candidate within ρ of P has depth t* <= d_p + ρ
//    and t* >= d_o). With shadows_from_any_depth = false the raw d_o must also be >= d_p − ρ
//    (the literal reading: an occluder nearer than d_p − ρ is then ignored — unsafe for a
//    camera blocked close up, hence not the default).
//  * Result: the candidate in S nearest to P; `found` when its distance <= ρ (candidates in
//    the cube's corners beyond ρ are not reported). The window is further restricted to the
//    projection of the ball of radius ρ, which changes nothing in the result.
//  * P behind the camera or outside the image: the part of S in front of the camera is still
//    searched with the same rule. If S lies entirely behind the camera nothing is examined
//    (found = false, pixels_in_window = 0).
//  * All-invalid frames / unknown pixels: invalid pixels contribute nothing, so an all-invalid
//    frame yields found = false with pixels_invalid == pixels_in_window. This is NOT evidence
//    of free space: callers decide (see pixels_valid / pixels_invalid). A camera blocked close
//    up by a measured surface (d_o < d_p) casts its shadow over P: distance ≈ 0.
// Speed (the result is that of the plain double-precision scan): a float pass over the window
// (4, 8 or 16 pixels at a time: SSE2, AVX, AVX-512, setik/simd.hpp) finds the few pixels that
// may be within its rounding-error bound of the best so far, which are then evaluated in
// double. The window is visited in bands of DepthTiles::kHeight rows from P's band outwards,
// tile by tile (DepthTiles::kWidth columns): a tile whose rays all pass farther from P than
// the best so far is only counted. Given a DepthTiles (the many-point overloads), a tile is also
// summarized once per frame (valid pixels, smallest and largest depth), so that tiles are
// counted whole, and tiles whose depths put every candidate farther than the best (or outside
// the depth window) are not scanned. No heap allocation in evaluate().
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "setik/control_point.hpp"
#include "setik/fields.hpp"
#include "setik/kinematics.hpp"
#include "setik/camera.hpp"
#include "setik/perception/depth_tiles.hpp"
#include "setik/perception/outlier_rejection.hpp"
#include "setik/render/image.hpp"

namespace setik {

struct DepthDistanceOptions {
  #include "setik/perception/fields/DepthDistanceOptions.inc"  // members and fields() from schema/perception/depth_distance.yaml

  void validate() const;               // throws setik::Error("DepthDistanceOptions", field, reason)
};

struct PointDistance {
  bool found = false;                  // an obstacle point within rho_m
  double distance_m = std::numeric_limits<double>::infinity();
  Eigen::Vector3d p_C_obstacle = Eigen::Vector3d::Zero();  // closest point O, camera frame [m]
  Eigen::Vector3d p_B_obstacle = Eigen::Vector3d::Zero();  // the same in the base frame [m]
  int u = -1, v = -1;                  // O's pixel
  bool shadow = false;                 // O is a shadow point (its pixel's d_o < d_p)
  int camera = -1;                     // index of the camera that saw O (fused results)
  // The control point itself.
  Eigen::Vector3d p_C_point = Eigen::Vector3d::Zero();
  bool point_projects = false;         // d_p > 0 and its projection lies inside the image
  Eigen::Vector2d point_pixel = Eigen::Vector2d::Zero();
  // Diagnostics of the examined window (summed over cameras when fused).
  int pixels_in_window = 0;            // pixels of the window
  int pixels_invalid = 0;              // of those, invalid (0, NaN, out of range)
  int pixels_examined = 0;             // valid pixels in the depth window
  // Candidates ignored as unsupported outliers (outlier_rejection.hpp). Only the pixels that
  // would have been the nearest so far are tested, so this is not the window's outlier count.
  int pixels_rejected = 0;
  int pixels_valid() const { return pixels_in_window - pixels_invalid; }
};

class DepthDistanceEvaluator {
 public:
  // Keeps its own copy of the camera model (at most 8192 pixels wide, else setik::Error).
  // Without `outliers`, every valid pixel counts.
  explicit DepthDistanceEvaluator(const CameraModel& camera, DepthDistanceOptions options = {});
  // With outlier rejection (when outliers.enabled): the result is that of the image with
  // every unsupported pixel removed.
  DepthDistanceEvaluator(const CameraModel& camera, DepthDistanceOptions options, OutlierRejectionOptions outliers);

  // One point p_B [m, base frame]; X_BC = camera pose in the base frame.
  // Throws setik::Error if the depth image's size differs from the camera's.
  PointDistance evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC, const Eigen::Vector3d& p_B,
                         int camera_index = 0) const;
  // Many points; out.size() must equal p_B.size(). With `tiles` (sized for the camera; its
  // previous content is discarded) the points share one summary of the image: the same results,
  // faster when the windows cover much of the image.
  void evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC, std::span<const Eigen::Vector3d> p_B,
                std::span<PointDistance> out, int camera_index = 0, DepthTiles* tiles = nullptr) const;
  // Control points of a robot whose kinematics are up to date.
  void evaluate(const DepthImage& depth, const Eigen::Isometry3d& X_BC, const Kinematics& kinematics,
                std::span<const ControlPoint> points, std::span<PointDistance> out, int camera_index = 0,
                DepthTiles* tiles = nullptr) const;

  const CameraModel& camera() const { return camera_; }
  const DepthDistanceOptions& options() const { return options_; }
  // The outlier test in use, or nullptr.
  const OutlierRejection* outlierRejection() const { return outliers_.options().enabled ? &outliers_ : nullptr; }

  // The examined pixel window of a control point at p_C (inclusive bounds); false if empty.
  bool window(const Eigen::Vector3d& p_C, int& u0, int& u1, int& v0, int& v1) const;

 private:
  // A cone around the unit axis a that holds every ray of one tile (half-angle h, with a margin
  // for rounding): the distance from P to any point of those rays is >= dist(P, cone), which
  // is |P|·sin(∠(P, a) − h), |P| beyond 90° and 0 inside. a = 0: no bound (lowerBound() = 0).
  struct TileCone {
    double ax = 0, ay = 0, az = 0, cos_h = 0, sin_h = 1;
    double lowerBound(const Eigen::Vector3d& P, double P2) const;
  };
  static TileCone fitCone(const CameraModel& camera, int u0, int v0, int cols, int rows);
  void checkSize(const DepthImage& depth) const;
  void beginTiles(DepthTiles* tiles) const;  // checks the size, forgets the last frame
  PointDistance evaluatePoint(const DepthImage& depth, const Eigen::Isometry3d& X_BC, const Eigen::Vector3d& p_B,
                              int camera_index, DepthTiles* tiles) const;
  // Squared distance from P to the hidden half-line of pixel i at depth d (double, exact rule).
  double candidate(std::size_t i, double d, const Eigen::Vector3d& P, double& t) const;

  CameraModel camera_;
  DepthDistanceOptions options_;
  OutlierRejection outliers_;
  std::vector<float> ray_xf_, ray_yf_;  // the camera's rays in float, for the pruning pass
  double max_ray_ = 1.0;                 // max(1, |x|, |y|) over the rays (float error bound)
  int tiles_x_ = 0;
  std::size_t tileIndex(int tx, int ty) const { return static_cast<std::size_t>(ty) * tiles_x_ + tx; }
  std::vector<TileCone> cones_;               // per tile, row-major
  std::vector<std::uint8_t> tile_rays_finite_;  // per tile: 1 when all its rays are finite
};

// Several cameras: keep, per point, the nearer of `camera_result` and `fused` (found beats
// not found); window counts are summed. Sizes must match.
void fuseMinimum(std::span<const PointDistance> camera_result, std::span<PointDistance> fused);

}  // namespace setik
