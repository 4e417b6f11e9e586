#include "setik/sim/depth_noise.hpp"

#include <cmath>
#include <random>

#include "setik/error.hpp"

namespace setik::sim {

namespace {
std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
}  // namespace

void DepthNoiseConfig::validate(const std::string& source, const std::string& field) const {
  auto bad = [&](const char* member, const char* why) { throw Error(source, field + "." + member, why); };
  if (!(sigma_at_1m_m >= 0.0) || !std::isfinite(sigma_at_1m_m)) bad("sigma_at_1m_m", "must be a finite number >= 0");
  if (!std::isfinite(exponent) || exponent < 0.0) bad("exponent", "must be a finite number >= 0");
  if (!(quantization_m >= 0.0) || !std::isfinite(quantization_m)) bad("quantization_m", "must be a finite number >= 0");
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) bad("min_range_m", "must be a finite number >= 0");
  if (!(max_range_m > min_range_m)) bad("max_range_m", "must be greater than min_range_m");
  if (!(edge_jump_invalid_m >= 0.0) || !std::isfinite(edge_jump_invalid_m)) bad("edge_jump_invalid_m", "must be a finite number >= 0");
}

DepthNoiseModel::DepthNoiseModel(DepthNoiseConfig config) : config_(config) {
  config_.validate("DepthNoiseModel", "noise");
}

void DepthNoiseModel::apply(DepthImage& depth, std::uint64_t seed, std::uint64_t stream,
                            std::uint64_t frame) {
  applyRows(depth, seed, stream, frame, 0, depth.height);
  applyEdges(depth);
}

void DepthNoiseModel::applyRows(DepthImage& depth, std::uint64_t seed, std::uint64_t stream,
                                std::uint64_t frame, int row_begin, int row_end) const {
  // Per-frame engine (std::mt19937_64 seeded from the run's seed, the camera and the frame);
  // it seeds a fast per-pixel splitmix64 stream. Each pixel's noise is the Irwin-Hall sum of
  // four 16-bit uniforms, scaled to unit variance: Gaussian to within 1% in the body of the
  // distribution, truncated at ±3.46 σ.
  std::mt19937_64 engine(mix(seed ^ mix(stream * 0x100000001b3ULL + frame)));
  const std::size_t first = static_cast<std::size_t>(row_begin) * static_cast<std::size_t>(depth.width);
  const std::size_t last = static_cast<std::size_t>(row_end) * static_cast<std::size_t>(depth.width);
  const std::uint64_t state = engine();  // pixel i draws splitmix64(state + (i+1)·γ)
  const auto zmin = static_cast<float>(config_.min_range_m);
  const auto zmax = static_cast<float>(config_.max_range_m);
  const bool noisy = config_.sigma_at_1m_m > 0.0;
  const auto s1 = static_cast<float>(config_.sigma_at_1m_m);
  const bool quadratic = config_.exponent == 2.0;
  const auto ex = static_cast<float>(config_.exponent);
  const auto q = static_cast<float>(config_.quantization_m);
  const float inv_q = q > 0.0f ? 1.0f / q : 0.0f;
  // sum of 4 U(0,1) has mean 2 and variance 1/3.
  constexpr float kScale = 1.7320508f / 65536.0f;
  float* d = depth.data.data();
  for (std::size_t i = first; i < last; ++i) {
    float z = d[i];
    // Out of the sensor's range: no return at all (checked before the noise, which grows
    // with z and would otherwise scatter far surfaces into the valid range).
    if (!(z >= zmin && z <= zmax)) {
      d[i] = 0.0f;
      continue;
    }
    if (noisy) {
      std::uint64_t r = state + (i + 1) * 0x9e3779b97f4a7c15ULL;  // pixel i's own stream value
      r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ULL;
      r = (r ^ (r >> 27)) * 0x94d049bb133111ebULL;
      r ^= r >> 31;
      const auto sum = static_cast<float>((r & 0xffff) + ((r >> 16) & 0xffff) + ((r >> 32) & 0xffff) + (r >> 48));
      const float g = (sum - 2.0f * 65535.0f) * kScale;
      const float sigma = quadratic ? s1 * z * z : s1 * std::pow(z, ex);
      z += sigma * g;
    }
    if (q > 0.0f) z = static_cast<float>(static_cast<std::int64_t>(z * inv_q + 0.5f)) * q;
    d[i] = (z < zmin || z > zmax) ? 0.0f : z;
  }
}

void DepthNoiseModel::applyEdges(DepthImage& depth) {
  if (config_.edge_jump_invalid_m > 0.0) {
    scratch_ = depth;  // same size after the first frame: no reallocation
    const auto jump = static_cast<float>(config_.edge_jump_invalid_m);
    const int W = depth.width, H = depth.height;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const float z = scratch_.at(u, v);
        if (z <= 0.0f) continue;
        // Invalidate the pixel on the far side of a jump (the nearer surface stays).
        bool edge = false;
        for (auto [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
          const float o = scratch_.at(uu, vv);
          if (o > 0.0f && z - o > jump) edge = true;
        }
        if (edge) depth.at(u, v) = 0.0f;
      }
  }
}

}  // namespace setik::sim
