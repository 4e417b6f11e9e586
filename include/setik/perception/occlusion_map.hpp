#pragma once
// OcclusionMap — what the cameras do NOT see, fused over cameras and remembered over time, in a
// voxel grid of the guarded cell (base frame). Unknown is not free: the depth-space distance
// (depth_distance.hpp) treats the space behind a measured obstacle as occupied, but the
// self-filter removes the arm's pixels and with them everything the arm hides; and space out
// of every camera's view is not examined at all. This map makes both explicit.
//
// Per camera frame, each voxel (centre x, half-diagonal h√3/2 =: a) is classified from the
// pixels of its footprint (the projection of its bounding sphere, covered by at most 2×2 blocks
// of a min-pyramid of the raw frame):
//   out of view  x behind the camera, its footprint not entirely inside the image, x nearer
//                than the valid range or farther than max range + a;
//   free         x_z + a + free_margin_m < the minimum depth of the footprint's pixels: their
//                raw depth (before the self-filter: the arm's surface is a measured surface
//                too), the max range for a pixel without a return (nothing within the range;
//                surfaces that return nothing are as invisible here as to the distances, and
//                a blocked or covered camera is the unknown-space monitor's rule), the arm's
//                virtual depth for an arm pixel without a return;
//   foreground   not free, and at or behind (x_z + a + free_margin_m >= its depth) a
//                footprint pixel nearer than its static depth by more than the foreground
//                tolerance: what may hold a person who is seen; a foreground pixel counts
//                when 2 of its 8 neighbours are foreground too, and a pixel on one of the
//                frame's depth discontinuities (its return and a 4-neighbour's differ by more
//                than the tolerance) is none — a time-of-flight camera mixes the two surfaces
//                there (flying pixels);
//   static       not free, no foreground and no arm pixel in the footprint, and the voxel's
//                near side in front of every pixel: the voxel holds the static scene's
//                measured surface, and a person there would be seen (foreground) — seen, as
//                free is (without it, every static surface would carry a skin of hidden
//                voxels along which the memory below would spread);
//   hidden       otherwise: behind the arm (self-filtered pixels) or behind the static scene.
// How (the results are those of the rules above, voxel by voxel; tests/perception/test_occlusion_map.cpp
// compares them with a per-voxel reference): a voxel's footprint, its pyramid level and its
// depth thresholds depend only on the camera's pose, intrinsics and valid range, so they are
// computed once per pose and kept (a static camera projects its voxels once); per frame, the
// pyramid is built only over the blocks the footprints read, its foreground and arm levels only
// near the foreground's and the arm's pixels, and each voxel in view reads its four corner
// blocks. The memory's growth is computed only within a person's reach of the foreground (plus
// the steps taken: beyond that it cannot matter). About 1.5 ms per 512×424 frame over the
// default box (bench/bench_perception.cpp, BM_OcclusionMapObserve).
// The static depth of a pixel follows the surface it sees (its first return, then the running
// mean of returns within the tolerance; a farther return replaces it; a return on a depth
// discontinuity leaves it as it is), so the scene at the
// first frame is taken as static (the assumption the unknown-space monitor makes too: the
// camera sees its normal scene when perception starts).
//
// Fused over the cameras' latest frames, per voxel: FREE if any camera sees it free (or
// static); else a
// SOURCE (may hold a person now) if a camera has it as foreground or no camera has it in
// view; else HIDDEN. Then the occlusion memory, at the frame's time t (human speed v, since the
// previous update Δt; a person's reach L): the voxels that MAY BE OCCUPIED are
//   M(t) = S(t) ∪ (H(t) ∩ near(P(t), L) ∩ grow(M(t−Δt) ∪ S(t), v·Δt))
// where grow takes ceil(v·Δt / voxel) one-voxel steps through space not seen free at t
// — what is seen walking into hidden space stays possible there, and the possible region
// grows at human speed through hidden space, until it is seen again (free); hidden space
// that nothing could have reached stays clear. And hidden space is possible only within a
// person's reach L of a person seen now, P(t): the foreground voxels that hold a foreground
// return's point (the seen surface, not the shadow behind it): a hand hidden
// behind the arm belongs to a body that is seen; when the body leaves, the hand left with it.
// The assumptions: no person fits ENTIRELY in hidden space farther than L from every seen
// person's surface — true of the space behind an arm; not of a person standing wholly in
// another's shadow from every camera (a cell where people may line up so needs a second
// camera), nor of a hiding place in the box that could hold a whole person (a cabinet, a wall:
// it must be seen by a camera or left out of the box) — and nobody reaches into hidden space
// from out of view (out-of-view space itself is unknown, and the loader refuses cameras that
// leave the arm's surroundings unseen). near(P, L): the voxels whose centre lies within L
// plus a voxel's diagonal of the centre of a voxel of P (the exact Euclidean distance
// transform: any point of the one within L of any point of the other); the growth's steps
// are cubes of whole voxels (ceil(v·Δt / voxel)), an over-approximation of the ball, so
// conservative; the growth owed is carried, so it is never behind v·t.
// Outside the box nothing is modelled: the box is the guarded cell, which people enter through
// space some camera sees or through space no camera sees (a source).
//
// Queries (base frame): the nearest point of a voxel that is out of view or may be occupied
// through the memory (foreground sources are left to the depth-space distance, which has them
// exactly), and the unseen fraction of a ball. No heap allocation after construction.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "setik/camera.hpp"
#include "setik/fields.hpp"
#include "setik/render/image.hpp"

namespace setik {

struct OcclusionMapOptions {
  #include "setik/perception/fields/OcclusionMapOptions.inc"  // members and fields() from schema/perception/occlusion_map.yaml
  Eigen::Vector3d box_min_B = Eigen::Vector3d(-1.5, -1.5, -0.5);  // the guarded cell [m, B]
  Eigen::Vector3d box_max_B = Eigen::Vector3d(1.5, 1.5, 1.5);     // (YAML: box: {min, max})

  // Throws setik::Error(source, field_prefix + "<field>", reason).
  void validate(const std::string& source = "OcclusionMapOptions", const std::string& field_prefix = "occlusion.") const;
};

class OcclusionMap {
 public:
  // What a camera's latest frame says of a voxel, and what the fused map holds.
  enum Cell : std::uint8_t { kOutOfView = 0, kFree = 1, kHidden = 2, kForeground = 3, kStatic = 4 };

  OcclusionMap() = default;
  OcclusionMap(OcclusionMapOptions options, int cameras);

  // One camera's frame: `raw` depth [m] before the self-filter, the self-filter's robot mask
  // (255 = the arm's pixel; may be empty: no arm) and virtual depth image (the inflated arm's
  // depth, SelfFilter::virtualDepth; may be empty), valid depths in (min_valid_m, max_valid_m].
  // X_BC: the camera pose perception uses. Throws setik::Error on size mismatches.
  void observe(int camera, const CameraModel& camera_model, const Eigen::Isometry3d& X_BC, const DepthImage& raw,
               const MaskImage& robot_mask, const DepthImage& virtual_depth, double min_valid_m,
               double max_valid_m);
  // Fuse the cameras' latest frames and advance the memory to t_s (cameras never observed count
  // as seeing nothing).
  void update(double t_s);

  struct Nearest {
    bool found = false;
    double distance_m = 0.0;
    Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // nearest point of the nearest voxel [m, B]
  };
  // The nearest point, within radius_m of p_B, of a voxel that is out of every camera's view
  // or may be occupied through the memory (distance to the voxel's cube, so never more than
  // the distance to any point inside it).
  Nearest nearestUnknown(const Eigen::Vector3d& p_B, double radius_m) const;
  // Of the voxels whose centre lies within radius_m of p_B (inside the box), the fraction not
  // seen free now; 0 when none.
  double unseenFraction(const Eigen::Vector3d& p_B, double radius_m) const;

  // Grid and state, for tests and overlays.
  const OcclusionMapOptions& options() const { return options_; }
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  Eigen::Vector3d centre(int i, int j, int k) const;
  Cell cell(int i, int j, int k) const { return static_cast<Cell>(fused_[index(i, j, k)]); }
  bool possible(int i, int j, int k) const { return possible_[index(i, j, k)] != 0; }
  // Foreground that holds a foreground return's point (a seen person's surface) in some
  // camera's latest frame, as of the last update().
  bool seenSurface(int i, int j, int k) const { return seen_[index(i, j, k)] != 0 && fused_[index(i, j, k)] == kForeground; }
  Cell cameraCell(int camera, int i, int j, int k) const;

 private:
  // A voxel in a camera's view as its pose and intrinsics place it (computed once per pose):
  // the four corner blocks of its footprint in the pyramid's level `level` (top-left at pixel
  // (u0, v0), the others `offset` pixels right/down; the footprint's side is offset + 2^level), and the depth thresholds of its tests as floats
  // equivalent to the double comparisons (dmin >= free_from ⇔ x_z + a + margin < dmin, fg <=
  // foreground_to ⇔ fg <= x_z + a + margin, dmin >= static_from ⇔ x_z − a < dmin).
  struct VoxelFootprint {
    std::uint32_t voxel;
    std::uint16_t u0, v0;
    float free_from, foreground_to, static_from;
    std::uint8_t level, offset;
  };
  // What the footprints were computed for: a change re-projects every voxel.
  struct ProjectionKey {
    Eigen::Matrix4d X_BC = Eigen::Matrix4d::Zero();
    double fx = 0, fy = 0, cx = 0, cy = 0, min_valid_m = 0, max_valid_m = 0;
    int width = 0, height = 0;
    std::vector<double> distortion;
    bool valid = false;
  };
  struct PixelRect {
    int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive; empty when u1 < u0
    void add(int u_lo, int u_hi, int v_lo, int v_hi) {
      if (u1 < u0) {
        u0 = u_lo, u1 = u_hi, v0 = v_lo, v1 = v_hi;
      } else {
        u0 = std::min(u0, u_lo), u1 = std::max(u1, u_hi), v0 = std::min(v0, v_lo), v1 = std::max(v1, v_hi);
      }
    }
  };
  struct CameraState {
    std::vector<std::uint8_t> cell;          // per voxel, from the latest frame
    std::vector<float> static_depth;         // per pixel: farthest valid return [m], 0 = none yet
    std::vector<std::vector<float>> min_depth;   // pyramid: min depth, 0 = a pixel unmeasured
    std::vector<std::vector<float>> fg_depth;       // pyramid: nearest foreground pixel (inf: none)
    std::vector<std::uint8_t> surface;              // per voxel: holds a foreground return's point
    std::vector<std::uint8_t> raw_fg;               // per pixel, before the support test
    std::vector<std::uint8_t> edge;                 // per pixel: a depth discontinuity of this frame
    std::vector<std::vector<std::uint8_t>> any_robot;  // pyramid: any arm pixel
    std::vector<VoxelFootprint> footprints;  // the voxels in view, in voxel order
    std::vector<PixelRect> needed;           // per pyramid level: the block origins read
    ProjectionKey key;
    bool observed = false;
  };
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i;
  }
  void project(CameraState& cs, const CameraModel& camera_model, const Eigen::Isometry3d& X_BC, double min_valid_m,
               double max_valid_m);
  void buildPyramids(CameraState& cs, int width, const PixelRect& fg_box, const PixelRect& robot_box);
  void dilateOnce(std::vector<std::uint8_t>& grid, const int lo[3], const int hi[3]);
  void withinReach(const int lo[3], const int hi[3]);

  bool voxelRange(const Eigen::Vector3d& p, double radius_m, int lo[3], int hi[3]) const;

  OcclusionMapOptions options_;
  int n_[3] = {0, 0, 0};
  std::vector<CameraState> cams_;
  std::vector<std::uint8_t> fused_;      // Cell per voxel
  std::vector<std::uint8_t> possible_;   // memory: may be occupied (1)
  std::vector<std::uint8_t> scratch_, reach_, dilated_;  // dilated_: a dilation's other buffer
  std::vector<std::uint8_t> seen_;       // a seen person's surface may lie in the voxel (1)
  int reach_steps_ = 0;        // the reach's bound in whole voxels (the box R's margin)
  float reach2_voxels_ = 0.0f;  // (reach / voxel + √3)², squared voxel units
  std::vector<float> reach_d2_, line_in_, line_out_;  // the distance transform's buffers
  std::vector<double> line_z_;
  std::vector<int> line_v_;
  bool updated_ = false;
  double t_last_s_ = 0.0;
  double growth_owed_m_ = 0.0;
};

}  // namespace setik
