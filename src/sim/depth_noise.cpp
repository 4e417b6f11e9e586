#include "setik/sim/depth_noise.hpp"

#include <cmath>
#include <algorithm>
#include <numbers>
#include <random>

#include "setik/error.hpp"
#include "setik/camera.hpp"
#include "setik/numeric.hpp"

namespace setik::sim {


void DepthNoiseConfig::validate(const std::string& source, const std::string& field) const {
  auto bad = [&](const char* member, const char* why) { throw Error(source, field + "." + member, why); };
  if (!(sigma_at_1m_m >= 0.0) || !std::isfinite(sigma_at_1m_m)) bad("sigma_at_1m_m", "must be a finite number >= 0");
  if (!std::isfinite(exponent) || exponent < 0.0) bad("exponent", "must be a finite number >= 0");
  if (!(quantization_m >= 0.0) || !std::isfinite(quantization_m)) bad("quantization_m", "must be a finite number >= 0");
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) bad("min_range_m", "must be a finite number >= 0");
  if (!(max_range_m > min_range_m)) bad("max_range_m", "must be greater than min_range_m");
  if (!(edge_jump_invalid_m >= 0.0) || !std::isfinite(edge_jump_invalid_m)) bad("edge_jump_invalid_m", "must be a finite number >= 0");
  tof.validate(source, field + ".tof");
}

bool ToFEffectsConfig::enabled() const {
  return radial_gain > 0.0 || incidence_exponent > 0.0 || grazing_start_deg < 90.0 || dark_amplitude > 0.0 ||
         (flying_jump_m > 0.0 && flying_fraction > 0.0) || multipath_gain > 0.0;
}

void ToFEffectsConfig::validate(const std::string& source, const std::string& field) const {
  auto bad = [&](const char* member, const char* why) { throw Error(source, field + "." + member, why); };
  auto nonneg = [&](double v, const char* member) {
    if (!(v >= 0.0) || !std::isfinite(v)) bad(member, "must be a finite number >= 0");
  };
  nonneg(radial_gain, "radial_gain");
  if (!(incidence_exponent >= 0.0 && incidence_exponent <= 2.0)) bad("incidence_exponent", "must be in [0, 2]");
  if (!(grazing_start_deg > 0.0 && grazing_start_deg <= 90.0)) bad("grazing_start_deg", "must be in (0, 90] degrees");
  if (!(grazing_full_deg >= grazing_start_deg && grazing_full_deg <= 90.0))
    bad("grazing_full_deg", "must be in [grazing_start_deg, 90] degrees");
  if (incidence_exponent > 0.0 && grazing_full_deg >= 90.0)
    bad("grazing_full_deg",
        "must be < 90 degrees when incidence_exponent > 0: the incidence noise factor (cos θ)^-k is capped at "
        "grazing_full_deg and unbounded at 90 degrees");
  nonneg(dark_amplitude, "dark_amplitude");
  if (!(reference_reflectivity > 0.0 && reference_reflectivity <= 1.0)) bad("reference_reflectivity", "must be in (0, 1]");
  if (!(default_reflectivity > 0.0 && default_reflectivity <= 1.0)) bad("default_reflectivity", "must be in (0, 1]");
  nonneg(flying_jump_m, "flying_jump_m");
  if (!(flying_fraction >= 0.0 && flying_fraction <= 1.0)) bad("flying_fraction", "must be in [0, 1]");
  nonneg(multipath_gain, "multipath_gain");
  if (multipath_radius_px < 1 || multipath_radius_px > 64) bad("multipath_radius_px", "must be in [1, 64] pixels");
  nonneg(multipath_max_m, "multipath_max_m");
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
  std::mt19937_64 engine(splitmix64(seed ^ splitmix64(stream * 0x100000001b3ULL + frame)));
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

void DepthNoiseModel::cacheCamera(const CameraModel& camera) {
  if (cached_camera_ == &camera && ray_x_.size() == static_cast<std::size_t>(camera.width()) * camera.height()) return;
  cached_camera_ = &camera;
  const int W = camera.width(), H = camera.height();
  const std::size_t n = static_cast<std::size_t>(W) * H;
  ray_x_.resize(n);
  ray_y_.resize(n);
  radial_.resize(n);
  const double half_diag2 = 0.25 * (static_cast<double>(W) * W + static_cast<double>(H) * H);
  const double g = config_.tof.radial_gain;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const double rx = camera.rayX(u, v), ry = camera.rayY(u, v);
      ray_x_[i] = std::isfinite(rx) ? static_cast<float>(rx) : 0.0f;
      ray_y_[i] = std::isfinite(ry) ? static_cast<float>(ry) : 0.0f;
      const double du = u - camera.cx(), dv = v - camera.cy();
      radial_[i] = static_cast<float>(1.0 + g * (du * du + dv * dv) / half_diag2);
    }
}

void DepthNoiseModel::applyToF(const DepthImage& ideal, const LabelImage& labels, std::span<const float> reflectivity,
                               const CameraModel& camera, DepthImage& out, std::uint64_t seed, std::uint64_t stream,
                               std::uint64_t frame) {
  const int W = ideal.width, H = ideal.height;
  if (W != camera.width() || H != camera.height() || labels.width != W || labels.height != H)
    throw Error("DepthNoiseModel::applyToF", "ideal", "depth, labels and camera must have the same size");
  if (&out == &ideal) throw Error("DepthNoiseModel::applyToF", "out", "must not alias the ideal depth");
  cacheCamera(camera);
  if (out.width != W || out.height != H) out.resize(W, H, 0.0f);
  const ToFEffectsConfig& c = config_.tof;
  std::mt19937_64 engine(splitmix64(seed ^ splitmix64(stream * 0x100000001b3ULL + frame)));
  const std::uint64_t keys = engine();
  const auto k1 = static_cast<std::uint32_t>(keys), k2 = static_cast<std::uint32_t>(keys >> 32);
  const std::size_t mask = normals_.empty() ? 0 : normals_.size() - 1;
  const std::size_t offset = static_cast<std::size_t>(keys) & mask;

  const auto zmin = static_cast<float>(config_.min_range_m), zmax = static_cast<float>(config_.max_range_m);
  const auto s1 = static_cast<float>(config_.sigma_at_1m_m);
  const auto ex = static_cast<float>(config_.exponent);
  const auto q = static_cast<float>(config_.quantization_m);
  const float inv_q = q > 0.0f ? 1.0f / q : 0.0f;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const bool grazing = c.grazing_start_deg < 90.0;
  const auto cos_start = static_cast<float>(std::cos(c.grazing_start_deg * kDeg));
  const auto cos_full = static_cast<float>(std::cos(c.grazing_full_deg * kDeg));
  // Incidence factor (cos θ)^-k with θ capped at grazing_full_deg (cos_full > 0 when k > 0).
  const auto inc_k = static_cast<float>(c.incidence_exponent);
  const bool inc_sqrt = c.incidence_exponent == 0.5, inc_linear = c.incidence_exponent == 1.0;
  // p(θ) = (θ − start)/(full − start), linearised in cos θ (within a few % over 70°–90°).
  const float inv_graze = cos_start > cos_full ? 1.0f / (cos_start - cos_full) : 1e9f;
  const auto dark = static_cast<float>(c.dark_amplitude);
  const auto rho_ref = static_cast<float>(c.reference_reflectivity);
  const auto rho_default = static_cast<float>(c.default_reflectivity);
  const bool flying = c.flying_jump_m > 0.0 && c.flying_fraction > 0.0;
  const auto fly_jump = static_cast<float>(c.flying_jump_m);
  const auto fly_p = static_cast<std::uint32_t>(c.flying_fraction * 65535.0);
  // Multipath: the neighbours R px away are on one continuous surface when their depths
  // differ from the pixel's by less than this per pixel of distance.
  const float continuous = c.flying_jump_m > 0.0 ? fly_jump : 0.1f;
  const auto mp_gain = static_cast<float>(c.multipath_gain);
  const auto mp_max = static_cast<float>(c.multipath_max_m);
  const int R = c.multipath_radius_px;
  const float* z_in = ideal.data.data();
  const std::int32_t* lab = labels.data.data();
  float* z_out = out.data.data();

  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const float z = z_in[i];
      if (!(z >= zmin && z <= zmax)) {  // out of range or no surface (NaN fails too)
        z_out[i] = 0.0f;
        continue;
      }
      // Neighbours on the same surface (the same render label: a primitive cannot hide part
      // of itself) give the tangents, one side each way, the right/lower one first; the
      // largest jump to a valid neighbour on ANOTHER surface marks a silhouette edge.
      float jump_to = 0.0f, jump = 0.0f;
      auto neighbour = [&](int du, int dv, float& zn) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= W || vv >= H) return false;
        const std::size_t j = static_cast<std::size_t>(vv) * W + uu;
        zn = z_in[j];
        if (!(zn > 0.0f)) return false;
        if (lab[j] == lab[i]) return true;
        const float d = std::abs(zn - z);
        if (d > jump) {
          jump = d;
          jump_to = zn;
        }
        return false;
      };
      float zr = 0, zl = 0, zd = 0, zu = 0;
      const bool r_ok = neighbour(1, 0, zr), l_ok = neighbour(-1, 0, zl);
      const bool d_ok = neighbour(0, 1, zd), u_ok = neighbour(0, -1, zu);
      float cos_theta = 1.0f;
      if ((r_ok || l_ok) && (d_ok || u_ok)) {
        const std::size_t iu = r_ok ? i + 1 : i - 1, iv = d_ok ? i + W : i - W;
        const float zu_n = r_ok ? zr : zl, zv_n = d_ok ? zd : zu;
        const float px = ray_x_[i] * z, py = ray_y_[i] * z;
        const float ax = ray_x_[iu] * zu_n - px, ay = ray_y_[iu] * zu_n - py, az = zu_n - z;
        const float bx = ray_x_[iv] * zv_n - px, by = ray_y_[iv] * zv_n - py, bz = zv_n - z;
        const float nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
        const float nn = std::sqrt(nx * nx + ny * ny + nz * nz) * std::sqrt(px * px + py * py + z * z);
        if (nn > 0.0f) cos_theta = std::min(1.0f, std::abs(nx * px + ny * py + nz * z) / nn);
      }
      float zt = z;
      if (mp_gain > 0.0f && u >= R && v >= R && u + R < W && v + R < H) {
        const float a = z_in[i - R], b = z_in[i + R], e = z_in[i - static_cast<std::size_t>(R) * W],
                    f = z_in[i + static_cast<std::size_t>(R) * W];
        const float lo = z - continuous * R, hi = z + continuous * R;
        const bool same = a > lo && a < hi && b > lo && b < hi && e > lo && e < hi && f > lo && f < hi;
        const float excess = z - 0.25f * (a + b + e + f);
        if (same && excess > 0.0f) zt += std::min(mp_max, mp_gain * excess);
      }
      const auto ci = static_cast<std::uint32_t>(i);
      const std::uint32_t h1 = fmix32(ci * 0x9e3779b9u + k1);
      const std::uint32_t h2 = fmix32(ci * 0x85ebca77u + k2);
      if (flying && jump > fly_jump && (h1 & 0xffffu) < fly_p)
        zt += (jump_to - z) * (static_cast<float>(h2 & 0xffffu) * (1.0f / 65536.0f));
      const std::int32_t l = lab[i];
      float rho = (l >= 0 && static_cast<std::size_t>(l) < reflectivity.size()) ? reflectivity[static_cast<std::size_t>(l)] : -1.0f;
      if (!(rho > 0.0f && rho <= 1.0f)) rho = rho_default;
      float zn = zt;
      if (s1 > 0.0f) {
        const float sz = ex == 2.0f ? z * z : (ex == 1.0f ? z : std::pow(z, ex));
        float incidence = 1.0f;
        if (inc_k > 0.0f) {
          const float cc = std::max(cos_theta, cos_full);
          incidence = inc_sqrt ? 1.0f / std::sqrt(cc) : (inc_linear ? 1.0f / cc : std::pow(cc, -inc_k));
        }
        const float sigma = s1 * sz * radial_[i] * incidence * std::sqrt(rho_ref / rho);
        zn += sigma * normals_[(offset + i) & mask];
      }
      if (q > 0.0f) zn = static_cast<float>(static_cast<std::int32_t>(zn * inv_q + 0.5f)) * q;
      // Dropouts: the larger of the grazing and the dark-surface probabilities.
      float p_drop = 0.0f;
      if (grazing) p_drop = std::clamp((cos_start - cos_theta) * inv_graze, 0.0f, 1.0f);
      if (dark > 0.0f) {
        const float amplitude = rho * cos_theta / (z * z);
        p_drop = std::max(p_drop, std::clamp(2.0f - amplitude / dark, 0.0f, 1.0f));
      }
      const bool dropped = static_cast<float>(h2 >> 16) * (1.0f / 65536.0f) < p_drop;
      z_out[i] = (!dropped && zn >= zmin && zn <= zmax) ? zn : 0.0f;
    }
  applyEdges(out);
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
