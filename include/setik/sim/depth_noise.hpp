#pragma once
// DepthNoiseModel — what a time-of-flight depth camera (Kinect v2) does to a perfect depth:
// Gaussian noise whose standard deviation grows with distance, σ(z) = σ_1m · z^exponent
// (1.5 mm at 1 m, quadratic, by default), millimetre quantization, and invalid pixels (0)
// outside the sensor's range. Deterministic: frame k of a run with seed s always gets the
// same noise (std::mt19937_64 seeded from s, the camera index and k picks the frame's window
// of a fixed table of 2^18 Gaussian samples — longer than a frame, so no pixel of a frame
// shares a sample; for exponents other than 2 a counter-based Irwin-Hall approximation).
#include <cstdint>
#include <string>
#include <vector>

#include "setik/render/image.hpp"

namespace setik::sim {

struct DepthNoiseConfig {
  double sigma_at_1m_m = 0.0015;  // σ at 1 m [m]; 0 disables the noise
  double exponent = 2.0;          // σ(z) = σ_1m · z^exponent
  double quantization_m = 0.001;  // depth step [m]; 0 disables quantization
  double min_range_m = 0.5;       // nearer → invalid (0)
  double max_range_m = 4.5;       // farther → invalid (0)
  // Pixels whose depth differs from a 4-neighbour by more than this are invalid (the "flying
  // pixels" at silhouette edges of real ToF cameras); 0 disables.
  double edge_jump_invalid_m = 0.0;

  void validate(const std::string& source, const std::string& field) const;
};

class DepthNoiseModel {
 public:
  explicit DepthNoiseModel(DepthNoiseConfig config);

  const DepthNoiseConfig& config() const { return config_; }
  // In place: noise, quantization, range and edge rules on `depth` [m]. No allocation after
  // the first call for an image size.
  void apply(DepthImage& depth, std::uint64_t seed, std::uint64_t stream, std::uint64_t frame);
  // Noise, quantization and range on rows [row_begin, row_end) only; the result of every pixel
  // is the same as with apply() on the whole image (so halves may run in parallel threads).
  // The edge rule is not applied (call applyEdges() on the whole image afterwards).
  void applyRows(DepthImage& depth, std::uint64_t seed, std::uint64_t stream, std::uint64_t frame,
                 int row_begin, int row_end) const;
  void applyEdges(DepthImage& depth);

 private:
  DepthNoiseConfig config_;
  std::vector<float> normals_;  // 2^18 N(0,1) samples (quadratic noise fast path)
  DepthImage scratch_;
};

}  // namespace setik::sim
