#pragma once
// UnknownSpaceMonitor — tells, per control point and depth frame, whether the camera could see
// the point's surroundings at all (policy in docs/safety.md). The depth-space distance
// (depth_distance.hpp) skips invalid pixels, so a frame that is all invalid — a camera blocked
// close up (a Kinect reads 0 below its 0.5 m minimum range), a covered lens, a dead sensor —
// would otherwise read as "nothing within ρ", i.e. free space. Unknown is never free:
//   a point is UNKNOWN in a camera when it lies in view (in front of the camera, its pixel in
//   the image) and either
//     * own pixel: more than own_invalid_fraction of the (2r+1)² pixels around P's pixel have
//       no valid depth in the RAW frame. P lies on the arm, so a working camera measures there
//       (the arm, or whatever is in front of it); no return means the camera cannot see P —
//       blocked close up (a Kinect reads 0 below its 0.5 m minimum range), covered, or P out
//       of range; or
//     * lost returns: of the pixels of P's region of surveillance (the window the distance
//       evaluator examines) that returned a valid depth in the camera's BASELINE (its first
//       assessed frame after the self-filter: the static scene without the robot), more
//       than max_lost_fraction return nothing now
//       (at least min_expected_pixels of them are needed to judge). Pixels that never return
//       (sky, depth beyond the range) do not count: a far empty background is not a fault.
//   Raw frame = before the self-filter: pixels the filter removes (the robot) are measured,
//   hence known; only pixels without a measurement are unknown.
//   Fused over cameras: a point is unknown when it is unknown in EVERY camera that has it in
//   view; a point no camera has in view is unknown only with outside_view_is_unknown.
// The SafetySupervisor stops the arm while any control point is unknown (ObstacleInput::unknown).
// No heap allocation in assess() after each camera's first frame (the baseline).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "setik/control_point.hpp"
#include "setik/kinematics.hpp"
#include "setik/perception/depth_distance.hpp"
#include "setik/render/image.hpp"
#include "setik/fields.hpp"

namespace setik {

struct UnknownSpaceOptions {
  #include "setik/perception/fields/UnknownSpaceOptions.inc"  // members and fields() from schema/perception/unknown_space.yaml

  // Throws setik::Error(source, "unknown_space.<field>", reason).
  void validate(const std::string& source = "UnknownSpaceOptions") const;
};

struct PointVisibility {
  bool in_view = false;       // d_p > 0 and P's pixel inside the image
  int window_pixels = 0;      // pixels of the region of surveillance's window
  int invalid_pixels = 0;     // of those, without valid depth in the raw frame
  int expected_pixels = 0;    // of those, valid in the baseline
  int lost_pixels = 0;        // of those, invalid now
  int own_pixels = 0;         // pixels around P's own pixel (inside the image)
  int own_invalid = 0;        // of those, invalid
  bool unknown = false;
  double lostFraction() const { return expected_pixels ? double(lost_pixels) / expected_pixels : 0.0; }
};

class UnknownSpaceMonitor {
 public:
  UnknownSpaceMonitor() = default;
  UnknownSpaceMonitor(int cameras, int points, UnknownSpaceOptions options = {});

  // One camera's new RAW frame (before the self-filter) and the same frame self-filtered
  // (used only for the baseline, at the camera's first call). `evaluator` gives the camera
  // model, the window and the validity range; X_BC = the camera pose perception uses;
  // kinematics up to date. points.size() must equal the monitor's point count.
  void assess(int camera, const DepthDistanceEvaluator& evaluator, const DepthImage& raw,
              const DepthImage& filtered, const Eigen::Isometry3d& X_BC, const Kinematics& kinematics,
              std::span<const ControlPoint> points);
  // Fused over the cameras' latest assessments (cameras never assessed do not count).
  bool unknown(int point) const;
  const PointVisibility& visibility(int camera, int point) const {
    return vis_[static_cast<std::size_t>(camera * points_ + point)];
  }
  const UnknownSpaceOptions& options() const { return options_; }

 private:
  int cameras_ = 0, points_ = 0;
  UnknownSpaceOptions options_;
  std::vector<PointVisibility> vis_;  // camera-major
  std::vector<char> assessed_;        // per camera
  std::vector<std::vector<unsigned char>> baseline_;  // per camera, per pixel: valid at first
};

}  // namespace setik
