#include "setik/sim/depth_noise.hpp"

#include <cmath>
#include <algorithm>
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
  if (config_.sigma_at_1m_m > 0.0) {
    normals_.resize(std::size_t{1} << 18);
    std::mt19937_64 table_engine(0x5e71c0de2026ULL);
    std::normal_distribution<float> n01(0.0f, 1.0f);
    for (float& x : normals_) x = n01(table_engine);
  }
}

void DepthNoiseModel::apply(DepthImage& depth, std::uint64_t seed, std::uint64_t stream,
                            std::uint64_t frame) {
  applyRows(depth, seed, stream, frame, 0, depth.height);
  applyEdges(depth);
}

namespace {
// 32-bit integer finaliser (murmur3 fmix32): a counter-based generator, vectorisable.
inline std::uint32_t fmix32(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}
}  // namespace

void DepthNoiseModel::applyRows(DepthImage& depth, std::uint64_t seed, std::uint64_t stream,
                                std::uint64_t frame, int row_begin, int row_end) const {
  // Per-frame keys from std::mt19937_64 seeded by the run's seed, the camera and the frame;
  // pixel i then draws two counter-based 32-bit hashes of (key, i): the Irwin-Hall sum of their
  // four 16-bit halves, scaled to unit variance, is Gaussian to within 1% in the body of the
  // distribution and truncated at ±3.46 σ. Every pixel's value depends only on (keys, i), so
  // any split of the rows gives the same image. The loop is branch-free (vectorised).
  std::mt19937_64 engine(mix(seed ^ mix(stream * 0x100000001b3ULL + frame)));
  const std::uint64_t keys = engine();
  const auto k1 = static_cast<std::uint32_t>(keys), k2 = static_cast<std::uint32_t>(keys >> 32);
  const std::size_t first = static_cast<std::size_t>(row_begin) * static_cast<std::size_t>(depth.width);
  const std::size_t last = static_cast<std::size_t>(row_end) * static_cast<std::size_t>(depth.width);
  const auto zmin = static_cast<float>(config_.min_range_m);
  const auto zmax = static_cast<float>(config_.max_range_m);
  const auto s1 = config_.sigma_at_1m_m > 0.0 ? static_cast<float>(config_.sigma_at_1m_m) : 0.0f;
  const bool quadratic = config_.exponent == 2.0;
  const auto ex = static_cast<float>(config_.exponent);
  const auto q = static_cast<float>(config_.quantization_m);
  const float inv_q = q > 0.0f ? 1.0f / q : 0.0f;
  constexpr float kScale = 1.7320508f / 65536.0f;  // sum of 4 U(0,1): mean 2, variance 1/3
  float* d = depth.data.data();
  if (quadratic && q > 0.0f && !normals_.empty()) {  // the common case, vectorised
    // Contiguous window of the N(0,1) table starting at a per-frame random offset: the table
    // (2^18 values) is longer than a Kinect frame, so no value repeats within a frame.
    const std::size_t mask = normals_.size() - 1;
    const std::size_t offset = static_cast<std::size_t>(keys) & mask;
    float* dd = d + first;
    std::size_t i = first;
    while (i < last) {
      const std::size_t t0 = (offset + i) & mask;
      const std::size_t n = std::min(last - i, normals_.size() - t0);  // up to the table's end
      const float* g = normals_.data() + t0;
      for (std::size_t j = 0; j < n; ++j) {
        const float z = dd[j];
        const bool in_range = (z >= zmin) & (z <= zmax);
        const float zc = in_range ? z : 1.0f;  // keeps the integer conversion in range
        const float zn = static_cast<float>(static_cast<std::int32_t>((zc + s1 * zc * zc * g[j]) * inv_q + 0.5f)) * q;
        dd[j] = (in_range & (zn >= zmin) & (zn <= zmax)) ? zn : 0.0f;
      }
      dd += n;
      i += n;
    }
    return;
  }
  for (std::size_t i = first; i < last; ++i) {
    const float z = d[i];
    // Out of the sensor's range: no return (decided before the noise, which grows with z and
    // would otherwise scatter far surfaces into the valid range). NaN fails both tests.
    const bool in_range = z >= zmin && z <= zmax;
    const auto c = static_cast<std::uint32_t>(i);
    const std::uint32_t h1 = fmix32(c * 0x9e3779b9u + k1);
    const std::uint32_t h2 = fmix32(c * 0x85ebca77u + k2);
    const auto sum = static_cast<std::int32_t>((h1 & 0xffffu) + (h1 >> 16) + (h2 & 0xffffu) + (h2 >> 16));
    const float g = static_cast<float>(sum - 131070) * kScale;
    const float zz = in_range ? z : 1.0f;
    const float sigma = quadratic ? s1 * zz * zz : s1 * std::pow(zz, ex);
    float zn = zz + sigma * g;
    if (q > 0.0f) zn = static_cast<float>(static_cast<std::int32_t>(zn * inv_q + 0.5f)) * q;
    d[i] = (in_range && zn >= zmin && zn <= zmax) ? zn : 0.0f;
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
