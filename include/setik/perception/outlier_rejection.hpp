#pragma once
// Outlier rejection of depth pixels: a measured pixel is SUPPORTED when at least
// `min_neighbours` of the other pixels of its (2·window_radius_px + 1)² window (clipped to the
// image) are measured at a similar depth, |d_n − d| <= depth_tolerance_m + depth_tolerance_per_m·d.
// Unsupported pixels — isolated phantom returns (flying pixels, multipath, speckle) — are
// rejected: the depth-space distances ignore them, so one phantom pixel cannot stop the arm.
// Real objects a few pixels wide keep their pixels: with the defaults (3×3, 2 neighbours) a
// strip 2 pixels wide or more survives whole, corners included, and so does a 1-pixel line
// except its two ends; a single pixel or a 2×1 / 1×2 pair is rejected.
// The test reads only the (self-filtered) depth image, never modifies it, and is exact: the
// distances ask it only for the pixels that would otherwise decide a result (the result is
// that of the frame with every unsupported pixel removed first), so it costs a few pixel
// tests per control point instead of a pass over the frame. rejectOutliers() applies it to
// a whole frame (overlays, tools, tests). No heap allocation.
#include <cmath>
#include <cstdint>
#include <string>

#include "setik/render/image.hpp"
#include "setik/fields.hpp"

namespace setik {

struct OutlierRejectionOptions {
  #include "setik/perception/fields/OutlierRejectionOptions.inc"  // members and fields() from schema/perception/outlier_rejection.yaml

  // Throws setik::Error(source, field_prefix + field, reason), e.g. source a scenario file and
  // field_prefix "perception.outliers.".
  void validate(const std::string& source = "OutlierRejectionOptions", const std::string& field_prefix = "") const;
};

class OutlierRejection {
 public:
  explicit OutlierRejection(OutlierRejectionOptions options = {});
  const OutlierRejectionOptions& options() const { return options_; }

  // Whether the measured pixel (u, v) of depth d = depth.at(u, v) (> 0) is supported. The
  // image is w × h row-major (stride w).
  bool supported(const float* depth, int w, int h, int u, int v) const {
    const float d = depth[static_cast<std::size_t>(v) * w + u];
    const float tol = tol_m_ + tol_per_m_ * d;
    const int r = options_.window_radius_px;
    const int ua = u - r < 0 ? 0 : u - r, ub = u + r >= w ? w - 1 : u + r;
    const int va = v - r < 0 ? 0 : v - r, vb = v + r >= h ? h - 1 : v + r;
    int n = -1;  // the pixel itself is counted below
    for (int y = va; y <= vb; ++y) {
      const float* row = depth + static_cast<std::size_t>(y) * w;
      for (int x = ua; x <= ub; ++x) n += row[x] > 0.0f && std::abs(row[x] - d) <= tol;
    }
    return n >= options_.min_neighbours;
  }
  bool supported(const DepthImage& depth, int u, int v) const {
    return supported(depth.data.data(), depth.width, depth.height, u, v);
  }

 private:
  OutlierRejectionOptions options_;
  float tol_m_, tol_per_m_;
};

// Copies `in` into `out` (resized if needed; may not alias) with every measured but
// unsupported pixel set to 0; `rejected` (optional, resized if needed) = 255 there, else 0.
// Returns the number of rejected pixels. A whole-frame pass: not for the per-cycle path.
int rejectOutliers(const OutlierRejection& rejection, const DepthImage& in, DepthImage& out,
                   MaskImage* rejected = nullptr);

}  // namespace setik
