#include "setik/perception/occlusion_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "setik/error.hpp"

namespace setik {

namespace {
// Footprint squares up to 2^(kLevels−1+1) pixels wide are covered by 4 squares of the sparse
// table's top level; a wider footprint (a voxel closer than about 0.25 m to a Kinect) counts as
// out of view.
constexpr int kLevels = 7;
constexpr float kNoForeground = std::numeric_limits<float>::infinity();

// Float thresholds equivalent to comparing a float f (promoted) with a double x: f > x ⇔
// f >= floatAbove(x) (the smallest float above x), f <= x ⇔ f <= floatAtOrBelow(x).
float floatAbove(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) <= x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}
float floatAtOrBelow(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

// out[x] = min of the four inputs at x, for x in [0, n). The depths hold no NaN and no −0
// (measured depths are > 0, the rest 0, the range or +inf), so the SIMD minimum equals
// std::min's.
void min4(const float* a, const float* b, const float* c, const float* d, float* out, int n) {
  int x = 0;
#if defined(__SSE2__)
  for (; x + 4 <= n; x += 4)
    _mm_storeu_ps(out + x, _mm_min_ps(_mm_min_ps(_mm_loadu_ps(a + x), _mm_loadu_ps(b + x)),
                                      _mm_min_ps(_mm_loadu_ps(c + x), _mm_loadu_ps(d + x))));
#endif
  for (; x < n; ++x) out[x] = std::min(std::min(a[x], b[x]), std::min(c[x], d[x]));
}

// One axis of a one-voxel dilation of a 0/1 grid, for the axes whose lines cross rows of `len`
// contiguous voxels `stride` apart (y within a z slice, z across slices): out row r = the OR of
// rows r − 1, r, r + 1 (within 0 … n − 1).
void dilateRows(const std::uint8_t* in, std::uint8_t* out, int n, int len, std::size_t stride) {
  const std::size_t L = static_cast<std::size_t>(len);
  for (int r = 0; r < n; ++r) {
    const std::uint8_t* m = in + static_cast<std::size_t>(r) * stride;
    const std::uint8_t* a = r > 0 ? m - stride : m;
    const std::uint8_t* b = r + 1 < n ? m + stride : m;
    std::uint8_t* o = out + static_cast<std::size_t>(r) * stride;
    for (std::size_t x = 0; x < L; ++x) o[x] = a[x] | m[x] | b[x];
  }
}
// edge[p] = 1 where pixel p's return and a 4-neighbour's (both valid: in (lo, hi]) differ by
// more than the foreground tolerance at p's depth, tol0 + tol1·d (0 elsewhere).
void markEdges(const float* d, std::uint8_t* edge, int w, int h, float lo, float hi, float tol0, float tol1) {
  auto valid = [&](float z) { return z > lo && z <= hi; };  // false for NaN
  auto scalar = [&](int u, int v) {
    const std::size_t p = static_cast<std::size_t>(v) * w + u;
    const float z = d[p];
    bool e = false;
    if (valid(z)) {
      const float tol = tol0 + tol1 * z;
      auto differs = [&](std::size_t q) { return valid(d[q]) && std::abs(z - d[q]) > tol; };
      e = (u > 0 && differs(p - 1)) || (u + 1 < w && differs(p + 1)) || (v > 0 && differs(p - w)) ||
          (v + 1 < h && differs(p + w));
    }
    edge[p] = e ? 1 : 0;
  };
  for (int v = 0; v < h; ++v) {
    int u = 0;
#if defined(__SSE2__)
    if (v > 0 && v + 1 < h) {
      const __m128 vlo = _mm_set1_ps(lo), vhi = _mm_set1_ps(hi), vt0 = _mm_set1_ps(tol0), vt1 = _mm_set1_ps(tol1);
      const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
      const __m128i one8 = _mm_set1_epi8(1);
      auto ok = [&](__m128 z) { return _mm_and_ps(_mm_cmpgt_ps(z, vlo), _mm_cmple_ps(z, vhi)); };
      scalar(0, v);
      u = 1;
      for (; u + 5 <= w; u += 4) {
        const float* c = d + static_cast<std::size_t>(v) * w + u;
        const __m128 z = _mm_loadu_ps(c);
        const __m128 tol = _mm_add_ps(vt0, _mm_mul_ps(vt1, z));
        __m128 e = _mm_setzero_ps();
        for (const float* n : {c - 1, c + 1, c - w, c + w}) {
          const __m128 zn = _mm_loadu_ps(n);
          e = _mm_or_ps(e, _mm_and_ps(ok(zn), _mm_cmpgt_ps(_mm_and_ps(_mm_sub_ps(z, zn), abs_mask), tol)));
        }
        e = _mm_and_ps(e, ok(z));
        const __m128i w16 = _mm_packs_epi32(_mm_castps_si128(e), _mm_castps_si128(e));
        const std::int32_t four = _mm_cvtsi128_si32(_mm_and_si128(_mm_packs_epi16(w16, w16), one8));
        std::memcpy(edge + static_cast<std::size_t>(v) * w + u, &four, 4);
      }
    }
#endif
    for (; u < w; ++u) scalar(u, v);
  }
}
// The squared distance transform of one line (Felzenszwalb and Huttenlocher's lower envelope
// of parabolas): out[q] = min over p of (q − p)² + f[p], over the samples p with finite f (out
// = +inf when none). The inputs and outputs are whole numbers below 2^24 (exact in float); the
// parabolas' intersections are kept in double. v, z: scratch of n and n + 1 entries.
void squaredDistanceLine(const float* f, float* out, int n, int* v, double* z) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  constexpr double dinf = std::numeric_limits<double>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < inf)) continue;
    const double fq = static_cast<double>(f[q]) + static_cast<double>(q) * q;
    double s = -dinf;
    while (k >= 0) {
      const int p = v[k];
      s = (fq - (static_cast<double>(f[p]) + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -dinf : s;
    z[k + 1] = dinf;
  }
  if (k < 0) {
    std::fill(out, out + n, inf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < static_cast<double>(q)) ++j;
    const float d = static_cast<float>(q - v[j]);
    out[q] = d * d + f[v[j]];
  }
}
}  // namespace

void OcclusionMapOptions::validate(const std::string& source, const std::string& field_prefix) const {
  auto fail = [&](const char* field, const std::string& reason) { throw Error(source, field_prefix + field, reason); };
  if (!(std::isfinite(voxel_m) && voxel_m >= 0.005 && voxel_m <= 1.0)) fail("voxel_m", "must be within [0.005, 1] m");
  if (!box_min_B.allFinite() || !box_max_B.allFinite() || !(box_max_B.array() > box_min_B.array()).all())
    fail("box", "max must exceed min on every axis (finite, metres, base frame)");
  const Eigen::Vector3d n = ((box_max_B - box_min_B) / voxel_m).array().ceil();
  if (n.prod() > 8.0e6) fail("voxel_m", "the box holds more than 8 million voxels (coarser voxels or a smaller box)");
  if (!(std::isfinite(human_speed_mps) && human_speed_mps >= 0)) fail("human_speed_mps", "must be finite and >= 0");
  if (!(std::isfinite(person_reach_m) && person_reach_m >= 0)) fail("person_reach_m", "must be finite and >= 0");
  if (!(std::isfinite(free_margin_m) && free_margin_m >= 0)) fail("free_margin_m", "must be finite and >= 0");
  if (!(std::isfinite(foreground_tolerance_m) && foreground_tolerance_m >= 0))
    fail("foreground_tolerance_m", "must be finite and >= 0");
  if (!(std::isfinite(foreground_tolerance_per_m) && foreground_tolerance_per_m >= 0))
    fail("foreground_tolerance_per_m", "must be finite and >= 0");
}

OcclusionMap::OcclusionMap(OcclusionMapOptions options, int cameras) : options_(std::move(options)) {
  options_.validate();
  if (cameras < 0) throw Error("OcclusionMap", "cameras", "must be >= 0");
  for (int a = 0; a < 3; ++a)
    n_[a] = std::max(1, static_cast<int>(std::ceil((options_.box_max_B[a] - options_.box_min_B[a]) / options_.voxel_m - 1e-9)));
  const std::size_t voxels = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  cams_.resize(static_cast<std::size_t>(cameras));
  for (CameraState& cs : cams_) {
    cs.cell.assign(voxels, kOutOfView);
    cs.surface.assign(voxels, 0);
    cs.footprints.reserve(voxels);  // a change of pose re-projects without allocating
    cs.needed.assign(kLevels, PixelRect{});
  }
  fused_.assign(voxels, kOutOfView);
  possible_.assign(voxels, 0);
  scratch_.assign(voxels, 0);
  reach_.assign(voxels, 0);
  dilated_.assign(voxels, 0);
  seen_.assign(voxels, 0);
  // A person's part anywhere in a foreground voxel, a point it reaches anywhere in a hidden
  // voxel: their centres lie within the reach plus a voxel's diagonal.
  const double reach_voxels = options_.person_reach_m / options_.voxel_m + std::sqrt(3.0);
  reach_steps_ = static_cast<int>(std::floor(reach_voxels + 1e-9));
  reach2_voxels_ = static_cast<float>(reach_voxels * reach_voxels * (1.0 + 1e-6));
  const int longest = std::max({n_[0], n_[1], n_[2]});
  line_in_.assign(static_cast<std::size_t>(longest), 0.0f);
  line_out_.assign(static_cast<std::size_t>(longest), 0.0f);
  line_v_.assign(static_cast<std::size_t>(longest), 0);
  line_z_.assign(static_cast<std::size_t>(longest) + 1, 0.0);
  reach_d2_.assign(voxels, 0.0f);
}

Eigen::Vector3d OcclusionMap::centre(int i, int j, int k) const {
  return options_.box_min_B + options_.voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
}

OcclusionMap::Cell OcclusionMap::cameraCell(int camera, int i, int j, int k) const {
  return static_cast<Cell>(cams_.at(static_cast<std::size_t>(camera)).cell[index(i, j, k)]);
}

// Sparse tables over squares: level l at (u, v) holds the min depth (the OR of foreground) of
// the 2^l × 2^l pixels from (u, v); level l is valid for u <= w − 2^l, v <= h − 2^l. Only the
// block origins the voxels' footprints read are computed (cs.needed, which includes what the
// level above reads of this one), and of the foreground and arm levels only those of the
// footprints that meet the foreground's and the arm's bounding boxes (fg_box, robot_box, at
// level 0); the rest of a level is stale and never read.
void OcclusionMap::buildPyramids(CameraState& cs, int w, const PixelRect& fg_box, const PixelRect& robot_box) {
  // The corner blocks of a footprint of level l (side < 2^(l+1)) that meets a box [u0, u1]
  // have origins within [u0 − 2^(l+1) + 2, u1 + 2^l − 1] (the same in v).
  PixelRect fg_rect[kLevels], rb_rect[kLevels];
  auto near = [](const PixelRect& needed, const PixelRect& box, int l) {
    PixelRect r;
    if (box.u1 < box.u0 || needed.u1 < needed.u0) return r;
    const int below = (2 << l) - 2, above = (1 << l) - 1;
    r.u0 = std::max(needed.u0, box.u0 - below), r.u1 = std::min(needed.u1, box.u1 + above);
    r.v0 = std::max(needed.v0, box.v0 - below), r.v1 = std::min(needed.v1, box.v1 + above);
    if (r.u1 < r.u0 || r.v1 < r.v0) r = PixelRect{};
    return r;
  };
  for (int l = 1; l < kLevels; ++l) {
    fg_rect[l] = near(cs.needed[static_cast<std::size_t>(l)], fg_box, l);
    rb_rect[l] = near(cs.needed[static_cast<std::size_t>(l)], robot_box, l);
  }
  for (int l = kLevels - 1; l >= 2; --l) {  // level l reads level l − 1 at +0 and +2^(l−1)
    const int hs = 1 << (l - 1);
    for (PixelRect* rect : {fg_rect, rb_rect})
      if (rect[l].u1 >= rect[l].u0) rect[l - 1].add(rect[l].u0, rect[l].u1 + hs, rect[l].v0, rect[l].v1 + hs);
  }
  for (int l = 1; l < kLevels; ++l) {
    const std::size_t s = static_cast<std::size_t>(1) << (l - 1), sw = s * static_cast<std::size_t>(w);
    const float* md = cs.min_depth[static_cast<std::size_t>(l - 1)].data();
    const float* fg = cs.fg_depth[static_cast<std::size_t>(l - 1)].data();
    const std::uint8_t* rb = cs.any_robot[static_cast<std::size_t>(l - 1)].data();
    float* mo = cs.min_depth[static_cast<std::size_t>(l)].data();
    float* fo = cs.fg_depth[static_cast<std::size_t>(l)].data();
    std::uint8_t* ro = cs.any_robot[static_cast<std::size_t>(l)].data();
    const PixelRect& r = cs.needed[static_cast<std::size_t>(l)];
    for (int v = r.v0; v <= r.v1; ++v) {
      const std::size_t a = static_cast<std::size_t>(v) * w + static_cast<std::size_t>(r.u0);
      min4(md + a, md + a + s, md + a + sw, md + a + sw + s, mo + a, r.u1 - r.u0 + 1);
    }
    const PixelRect& f = fg_rect[l];
    for (int v = f.v0; v <= f.v1; ++v) {
      const std::size_t a = static_cast<std::size_t>(v) * w + static_cast<std::size_t>(f.u0);
      min4(fg + a, fg + a + s, fg + a + sw, fg + a + sw + s, fo + a, f.u1 - f.u0 + 1);
    }
    const PixelRect& b = rb_rect[l];
    for (int v = b.v0; v <= b.v1; ++v) {
      const std::size_t a = static_cast<std::size_t>(v) * w + static_cast<std::size_t>(b.u0);
      for (int x = 0; x <= b.u1 - b.u0; ++x) ro[a + x] = rb[a + x] | rb[a + x + s] | rb[a + x + sw] | rb[a + x + sw + s];
    }
  }
}

// The voxels' footprints for this camera pose and model (kept while they do not change: a
// static camera projects its voxels once). A voxel is in view when its near side is within
// the valid range and the square of its bounding sphere's image lies inside the image and is
// covered by the pyramid's levels.
void OcclusionMap::project(CameraState& cs, const CameraModel& cam, const Eigen::Isometry3d& X_BC, double min_valid_m,
                           double max_valid_m) {
  ProjectionKey& key = cs.key;
  if (key.valid && key.X_BC == X_BC.matrix() && key.fx == cam.fx() && key.fy == cam.fy() && key.cx == cam.cx() &&
      key.cy == cam.cy() && key.width == cam.width() && key.height == cam.height() &&
      key.min_valid_m == min_valid_m && key.max_valid_m == max_valid_m && key.distortion == cam.distortion())
    return;
  key.X_BC = X_BC.matrix();
  key.fx = cam.fx(), key.fy = cam.fy(), key.cx = cam.cx(), key.cy = cam.cy();
  key.width = cam.width(), key.height = cam.height();
  key.min_valid_m = min_valid_m, key.max_valid_m = max_valid_m;
  key.distortion.assign(cam.distortion().begin(), cam.distortion().end());
  key.valid = true;
  cs.footprints.clear();
  std::fill(cs.needed.begin(), cs.needed.end(), PixelRect{});
  const int w = cam.width(), h = cam.height();
  if (w > 65536 || h > 65536) throw Error("OcclusionMap", "camera", "images wider or taller than 65536 pixels");
  const Eigen::Isometry3d X_CB = X_BC.inverse();
  const double a = options_.voxel_m * std::sqrt(3.0) / 2.0;
  const double margin = options_.free_margin_m;
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j)
      for (int i = 0; i < n_[0]; ++i) {
        const Eigen::Vector3d x = X_CB * centre(i, j, k);
        const double near = x.z() - a;
        if (!(near > std::max(min_valid_m, 0.05)) || near > max_valid_m) continue;
        Eigen::Vector2d uv;
        if (!cam.project(x, uv)) continue;
        // The sphere's image: for |δ| <= a, |(x+δx)/(z+δz) − x/z| <= a·sqrt(z² + x²) / (z·(z − a))
        // (Cauchy–Schwarz), the same in y; +0.5 for rounding the centre to its pixel, +1 for a
        // lens's distortion (Kinect-like lenses bend a 40-pixel footprint by far less).
        const double ru = cam.fx() * a * std::sqrt(x.z() * x.z() + x.x() * x.x()) / (x.z() * near);
        const double rv = cam.fy() * a * std::sqrt(x.z() * x.z() + x.y() * x.y()) / (x.z() * near);
        const int r = static_cast<int>(std::ceil(std::max(ru, rv) + 0.5)) + 1;
        const long uc = std::lround(uv.x()), vc = std::lround(uv.y());
        const long u0 = uc - r, u1 = uc + r, v0 = vc - r, v1 = vc + r;
        if (u0 < 0 || v0 < 0 || u1 >= w || v1 >= h) continue;  // partly outside the image
        const int side = 2 * r + 1;
        int l = 0;
        while ((2 << l) <= side) ++l;  // 2^l <= side < 2^(l+1)
        if (l >= kLevels) continue;    // too near the camera to be measured
        const int s = 1 << l;
        VoxelFootprint f;
        f.voxel = static_cast<std::uint32_t>(index(i, j, k));
        f.u0 = static_cast<std::uint16_t>(u0);
        f.v0 = static_cast<std::uint16_t>(v0);
        f.level = static_cast<std::uint8_t>(l);
        f.offset = static_cast<std::uint8_t>(side - s);
        const double far = x.z() + a + margin;
        f.free_from = floatAbove(far);
        f.foreground_to = floatAtOrBelow(far);
        f.static_from = floatAbove(near);
        cs.footprints.push_back(f);
        cs.needed[static_cast<std::size_t>(l)].add(static_cast<int>(u0), static_cast<int>(u1) - s + 1,
                                                   static_cast<int>(v0), static_cast<int>(v1) - s + 1);
      }
  for (int l = kLevels - 1; l >= 1; --l) {  // level l reads level l − 1 at +0 and +2^(l−1)
    const PixelRect r = cs.needed[static_cast<std::size_t>(l)];
    if (r.u1 < r.u0) continue;
    const int hs = 1 << (l - 1);
    cs.needed[static_cast<std::size_t>(l - 1)].add(r.u0, r.u1 + hs, r.v0, r.v1 + hs);
  }
}

void OcclusionMap::observe(int camera, const CameraModel& cam, const Eigen::Isometry3d& X_BC, const DepthImage& raw,
                           const MaskImage& mask, const DepthImage& virtual_depth, double min_valid_m,
                           double max_valid_m) {
  if (camera < 0 || camera >= static_cast<int>(cams_.size()))
    throw Error("OcclusionMap", "camera", "index out of range");
  const int w = cam.width(), h = cam.height();
  if (raw.width != w || raw.height != h || raw.size() != static_cast<std::size_t>(w) * h)
    throw Error("OcclusionMap", "depth", "image size differs from the camera's");
  const bool has_mask = !mask.empty();
  if (has_mask && (mask.width != w || mask.height != h))
    throw Error("OcclusionMap", "robot mask", "size differs from the camera's");
  const bool has_virtual = !virtual_depth.empty();
  if (has_virtual && (virtual_depth.width != w || virtual_depth.height != h))
    throw Error("OcclusionMap", "virtual depth", "size differs from the camera's");
  CameraState& cs = cams_[static_cast<std::size_t>(camera)];
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  if (cs.static_depth.size() != pixels) {  // first frame of this camera: size the buffers once
    cs.static_depth.assign(pixels, 0.0f);
    cs.min_depth.assign(kLevels, std::vector<float>(pixels, 0.0f));
    cs.fg_depth.assign(kLevels, std::vector<float>(pixels, kNoForeground));
    cs.raw_fg.assign(pixels, 0);
    cs.edge.assign(pixels, 0);
    cs.any_robot.assign(kLevels, std::vector<std::uint8_t>(pixels, 0));
  }
  // Level 0: each pixel's measured depth (0 = none) and whether it is foreground. The static
  // depth follows the surface a pixel sees: its first return, then a running mean of the
  // returns within the tolerance (noise: a running max would drift up by the extremes of the
  // noise, and the next ordinary return would look nearer), and jumps to a return farther by
  // more (what stood in front has gone). A return nearer by more is foreground. Except along
  // this frame's depth discontinuities (a return that differs from a 4-neighbour's by more
  // than the tolerance): there a time-of-flight pixel mixes the two surfaces (a flying pixel,
  // anywhere between the near and the far depth), so its return neither moves the static
  // depth (a mixed return farther than the near surface would push it back, and the near
  // surface's ordinary returns would then look nearer for good) nor counts as foreground (a
  // mixed return nearer than the far surface is no person). What is lost: a person's
  // silhouette pixels, and a person thinner than three pixels (the distances, which see every
  // return, still have them).
  float* md = cs.min_depth[0].data();
  float* st = cs.static_depth.data();
  std::uint8_t* raw_fg = cs.raw_fg.data();
  std::uint8_t* rb0 = cs.any_robot[0].data();
  const float* depth = raw.data.data();
  const std::uint8_t* robot_px = has_mask ? mask.data.data() : nullptr;
  const float* arm_depth = has_virtual ? virtual_depth.data.data() : nullptr;
  const float lo = static_cast<float>(min_valid_m), hi = static_cast<float>(max_valid_m);
  const float tol0 = static_cast<float>(options_.foreground_tolerance_m),
              tol1 = static_cast<float>(options_.foreground_tolerance_per_m);
  std::uint8_t* const edge = cs.edge.data();
  markEdges(depth, edge, w, h, lo, hi, tol0, tol1);
  // Branch-free (the rule above evaluated for every case, and selected), four pixels at a
  // time where SSE2 is there; the same float operations as the scalar loop, so the same
  // results.
  std::size_t p0 = 0;
#if defined(__SSE2__)
  {
    const __m128 vlo = _mm_set1_ps(lo), vhi = _mm_set1_ps(hi), vt0 = _mm_set1_ps(tol0), vt1 = _mm_set1_ps(tol1);
    const __m128 zero = _mm_setzero_ps(), tenth = _mm_set1_ps(0.1f),
                 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    const __m128i one8 = _mm_set1_epi8(1);
    auto select = [](__m128 m, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); };
    // Four 0/−1 lanes to four bytes 0/1.
    auto bytes = [&](__m128 m) {
      const __m128i w16 = _mm_packs_epi32(_mm_castps_si128(m), _mm_castps_si128(m));
      return _mm_cvtsi128_si32(_mm_and_si128(_mm_packs_epi16(w16, w16), one8));
    };
    for (; p0 + 4 <= pixels; p0 += 4) {
      const __m128 d = _mm_loadu_ps(depth + p0);
      const __m128 valid = _mm_and_ps(_mm_cmplt_ps(_mm_and_ps(d, abs_mask), inf),
                                      _mm_and_ps(_mm_cmpgt_ps(d, vlo), _mm_cmple_ps(d, vhi)));
      // Four bytes to four 0/−1 lanes (−1 where the byte is not 0).
      auto lanes = [](const std::uint8_t* bytes4) {
        std::int32_t four;
        std::memcpy(&four, bytes4, 4);
        const __m128i b = _mm_cvtsi32_si128(four);
        const __m128i w32 = _mm_unpacklo_epi16(_mm_unpacklo_epi8(b, _mm_setzero_si128()), _mm_setzero_si128());
        return _mm_castsi128_ps(_mm_xor_si128(_mm_cmpeq_epi32(w32, _mm_setzero_si128()), _mm_set1_epi32(-1)));
      };
      const __m128 robot = robot_px ? lanes(robot_px + p0) : zero;
      const __m128 mixed = lanes(edge + p0);
      const __m128 s = _mm_loadu_ps(st + p0);
      const __m128 tol = _mm_add_ps(vt0, _mm_mul_ps(vt1, s));
      const __m128 arm = arm_depth ? _mm_loadu_ps(arm_depth + p0) : zero;
      const __m128 arm_or_0 = select(_mm_cmpgt_ps(arm, zero), arm, zero);
      _mm_storeu_ps(md + p0, select(valid, d, select(robot, arm_or_0, vhi)));
      const __m128 jump = _mm_or_ps(_mm_cmpeq_ps(s, zero), _mm_cmpgt_ps(d, _mm_add_ps(s, tol)));
      const __m128 within = _mm_cmpge_ps(d, _mm_sub_ps(s, tol));
      const __m128 mean = _mm_add_ps(s, _mm_mul_ps(tenth, _mm_sub_ps(d, s)));
      _mm_storeu_ps(st + p0, select(robot, s, select(valid, select(mixed, s, select(jump, d, select(within, mean, s))), zero)));
      const __m128 fg = _mm_andnot_ps(_mm_or_ps(robot, mixed), _mm_andnot_ps(jump, _mm_andnot_ps(within, valid)));
      const std::int32_t rb4 = bytes(robot), fg4 = bytes(fg);
      std::memcpy(rb0 + p0, &rb4, 4);
      std::memcpy(raw_fg + p0, &fg4, 4);
    }
  }
#endif
  for (std::size_t p = p0; p < pixels; ++p) {
    const float d = depth[p];
    const bool valid = std::isfinite(d) && d > lo && d <= hi;
    const bool robot = robot_px && robot_px[p] != 0;
    const float s = st[p];
    const float tol = tol0 + tol1 * s;
    // A ray without a return is free up to the range (nothing in front returned either; what
    // stood there has gone: the static depth is forgotten); a robot pixel without a return
    // is free up to the arm's (inflated) surface. Surfaces that return nothing (black
    // clothing at a distance) are invisible here as they are to the distances; a camera
    // blocked or covered is the unknown-space monitor's (own pixel, lost returns).
    const float arm = arm_depth ? arm_depth[p] : 0.0f;
    md[p] = valid ? d : robot ? (arm > 0.0f ? arm : 0.0f) : hi;
    rb0[p] = robot ? 1 : 0;
    const bool jump = s == 0.0f || d > s + tol;  // the first return, or a farther surface
    const bool within = d >= s - tol;            // the same surface: the running mean
    const float mean = s + 0.1f * (d - s);
    const bool mixed = edge[p] != 0;
    st[p] = robot ? s : !valid ? 0.0f : mixed ? s : jump ? d : within ? mean : s;
    raw_fg[p] = !robot && !mixed && valid && !jump && !within ? 1 : 0;  // nearer by more: foreground
  }
  // Bounding boxes of the raw foreground and of the arm's pixels.
  PixelRect raw_fg_box, robot_box;
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* rf = raw_fg + static_cast<std::size_t>(v) * w;
    const std::uint8_t* rr = rb0 + static_cast<std::size_t>(v) * w;
    std::uint8_t any_fg = 0, any_rb = 0;
    for (int u = 0; u < w; ++u) any_fg |= rf[u], any_rb |= rr[u];
    if (any_fg) {
      int u0 = 0, u1 = w - 1;
      while (!rf[u0]) ++u0;
      while (!rf[u1]) --u1;
      raw_fg_box.add(u0, u1, v, v);
    }
    if (any_rb) {
      int u0 = 0, u1 = w - 1;
      while (!rr[u0]) ++u0;
      while (!rr[u1]) --u1;
      robot_box.add(u0, u1, v, v);
    }
  }
  // A person is many pixels: a foreground pixel counts when at least 2 of its 8 neighbours
  // are foreground too (an isolated one is noise, as for the distances' outlier rejection).
  float* fg = cs.fg_depth[0].data();
  std::fill(cs.fg_depth[0].begin(), cs.fg_depth[0].end(), kNoForeground);
  PixelRect fg_box;
  for (int v = raw_fg_box.v0; v <= raw_fg_box.v1; ++v)
    for (int u = raw_fg_box.u0; u <= raw_fg_box.u1; ++u) {
      const std::size_t p = static_cast<std::size_t>(v) * w + u;
      if (!raw_fg[p]) continue;
      int n = 0;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if ((du || dv) && uu >= 0 && vv >= 0 && uu < w && vv < h) n += raw_fg[static_cast<std::size_t>(vv) * w + uu];
        }
      if (n >= 2) {
        fg[p] = md[p];
        fg_box.add(u, u, v, v);
      }
    }
  project(cs, cam, X_BC, min_valid_m, max_valid_m);
  buildPyramids(cs, w, fg_box, robot_box);
  cs.observed = true;

  // Voxels: the min depth, the nearest foreground and any arm pixel over each footprint (its
  // four corner blocks); a footprint that misses the foreground's (the arm's) bounding box
  // has none.
  std::fill(cs.cell.begin(), cs.cell.end(), static_cast<std::uint8_t>(kOutOfView));
  const std::size_t row = static_cast<std::size_t>(w);
  std::uint8_t* const cell = cs.cell.data();
  const float* mdp[kLevels];
  const float* fgp[kLevels];
  const std::uint8_t* rbp[kLevels];
  for (int l = 0; l < kLevels; ++l) {
    mdp[l] = cs.min_depth[static_cast<std::size_t>(l)].data();
    fgp[l] = cs.fg_depth[static_cast<std::size_t>(l)].data();
    rbp[l] = cs.any_robot[static_cast<std::size_t>(l)].data();
  }
  auto meets = [](const PixelRect& r, int u0, int v0, int side) {
    return r.u1 >= r.u0 && u0 <= r.u1 && u0 + side - 1 >= r.u0 && v0 <= r.v1 && v0 + side - 1 >= r.v0;
  };
  for (const VoxelFootprint& f : cs.footprints) {
    const std::size_t l = f.level;
    const float* mdl = mdp[l];
    const std::size_t q00 = static_cast<std::size_t>(f.v0) * row + f.u0, q10 = q00 + f.offset,
                      q01 = q00 + f.offset * row, q11 = q01 + f.offset;
    const float dmin = std::min(std::min(mdl[q00], mdl[q10]), std::min(mdl[q01], mdl[q11]));
    std::uint8_t c;
    if (dmin > 0.0f && dmin >= f.free_from) {
      c = kFree;
    } else {
      const int side = f.offset + (1 << l);
      const float* fgl = fgp[l];
      const std::uint8_t* rbl = rbp[l];
      if (meets(fg_box, f.u0, f.v0, side) &&
          std::min(std::min(fgl[q00], fgl[q10]), std::min(fgl[q01], fgl[q11])) <= f.foreground_to) {
        c = kForeground;  // at or behind a foreground pixel's surface: may hold that person
      } else if (!(meets(robot_box, f.u0, f.v0, side) && (rbl[q00] | rbl[q10] | rbl[q01] | rbl[q11])) &&
               dmin > 0.0f && dmin >= f.static_from)
        c = kStatic;
      else
        c = kHidden;
    }
    cell[f.voxel] = c;
  }
  // The seen surface: the voxels that hold a foreground return's point (a foreground voxel, as
  // the point is at the voxel's depth).
  std::fill(cs.surface.begin(), cs.surface.end(), std::uint8_t{0});
  if (fg_box.u1 >= fg_box.u0) {
    const double* rx = cam.raysX();
    const double* ry = cam.raysY();
    const Eigen::Matrix3d R = X_BC.linear();
    const Eigen::Vector3d t = X_BC.translation();
    const double inv = 1.0 / options_.voxel_m;
    for (int v = fg_box.v0; v <= fg_box.v1; ++v)
      for (int u = fg_box.u0; u <= fg_box.u1; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * w + u;
        if (!std::isfinite(fg[p])) continue;
        const double z = fg[p];
        const Eigen::Vector3d q = (R * Eigen::Vector3d(rx[p] * z, ry[p] * z, z) + t - options_.box_min_B) * inv;
        const int i = static_cast<int>(std::floor(q.x())), j = static_cast<int>(std::floor(q.y())),
                  k = static_cast<int>(std::floor(q.z()));
        if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) continue;
        cs.surface[index(i, j, k)] = 1;
      }
  }
}

// One-voxel cube dilation (26 neighbours) of the 0/1 `grid` within the voxel box [lo, hi]
// (inclusive; the dilation is clipped to it, and the grid outside it is left as it is).
// Separable: along x each line, along y and z whole rows at once.
void OcclusionMap::dilateOnce(std::vector<std::uint8_t>& grid, const int lo[3], const int hi[3]) {
  const int mx = hi[0] - lo[0] + 1, my = hi[1] - lo[1] + 1, mz = hi[2] - lo[2] + 1;
  if (mx <= 0 || my <= 0 || mz <= 0) return;
  const std::size_t nx = static_cast<std::size_t>(n_[0]), slice = nx * static_cast<std::size_t>(n_[1]);
  std::uint8_t* g = grid.data();
  std::uint8_t* t = dilated_.data();
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const std::size_t base = static_cast<std::size_t>(k) * slice + static_cast<std::size_t>(j) * nx + lo[0];
      const std::uint8_t* in = g + base;
      std::uint8_t* out = t + base;
      if (mx == 1) {
        out[0] = in[0];
        continue;
      }
      out[0] = in[0] | in[1];
      for (int c = 1; c + 1 < mx; ++c) out[c] = in[c - 1] | in[c] | in[c + 1];
      out[mx - 1] = in[mx - 2] | in[mx - 1];
    }
  for (int k = lo[2]; k <= hi[2]; ++k) {
    const std::size_t base = static_cast<std::size_t>(k) * slice + static_cast<std::size_t>(lo[1]) * nx + lo[0];
    dilateRows(t + base, g + base, my, mx, nx);
  }
  for (int j = lo[1]; j <= hi[1]; ++j) {
    const std::size_t base = static_cast<std::size_t>(lo[2]) * slice + static_cast<std::size_t>(j) * nx + lo[0];
    dilateRows(g + base, t + base, mz, mx, slice);
    for (int k = 0; k < mz; ++k) std::copy_n(t + base + k * slice, mx, g + base + k * slice);
  }
}

// reach_ (1 on the seen surface) := 1 where a voxel's centre lies within the reach (plus a
// voxel's diagonal) of a seen-surface voxel's centre, within the voxel box [lo, hi] (which holds
// every such voxel and every voxel so near one): the exact Euclidean distance transform,
// separable — per line along x, then y, then z, the squared distance over the lines before.
void OcclusionMap::withinReach(const int lo[3], const int hi[3]) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  const std::size_t nx = static_cast<std::size_t>(n_[0]), slice = nx * static_cast<std::size_t>(n_[1]);
  float* d2 = reach_d2_.data();
  float* in = line_in_.data();
  float* out = line_out_.data();
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const std::size_t base = static_cast<std::size_t>(k) * slice + static_cast<std::size_t>(j) * nx;
      for (int i = lo[0]; i <= hi[0]; ++i) d2[base + i] = reach_[base + i] ? 0.0f : inf;
    }
  // Along axis a (stride between neighbours), over every line of the box across the other two.
  auto pass = [&](int a, std::size_t stride) {
    const int b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;
    const std::size_t step[3] = {1, nx, slice};
    const int n = hi[a] - lo[a] + 1;
    for (int y = lo[c]; y <= hi[c]; ++y)
      for (int x = lo[b]; x <= hi[b]; ++x) {
        const std::size_t first = static_cast<std::size_t>(lo[a]) * step[a] + static_cast<std::size_t>(x) * step[b] +
                                  static_cast<std::size_t>(y) * step[c];
        for (int q = 0; q < n; ++q) in[q] = d2[first + static_cast<std::size_t>(q) * stride];
        squaredDistanceLine(in, out, n, line_v_.data(), line_z_.data());
        for (int q = 0; q < n; ++q) d2[first + static_cast<std::size_t>(q) * stride] = out[q];
      }
  };
  pass(0, 1);
  pass(1, nx);
  pass(2, slice);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const std::size_t base = static_cast<std::size_t>(k) * slice + static_cast<std::size_t>(j) * nx;
      for (int i = lo[0]; i <= hi[0]; ++i) reach_[base + i] = d2[base + i] <= reach2_voxels_ ? 1 : 0;
    }
}

void OcclusionMap::update(double t_s) {
  const std::size_t voxels = fused_.size();
  // Raw pointers: the uint8 stores below would otherwise make the compiler reload every
  // vector's data pointer after each store (a uint8 may alias anything).
  std::uint8_t* const fused = fused_.data();
  std::uint8_t* const possible = possible_.data();
  std::uint8_t* const scratch = scratch_.data();
  std::uint8_t* const reach = reach_.data();
  // Fused over the cameras observed: bit 0 seen free (or static) by one, bit 1 foreground in
  // one, bit 2 in one's view.
  std::fill(scratch_.begin(), scratch_.end(), std::uint8_t{0});
  std::uint8_t* const acc = scratch;
  for (const CameraState& cs : cams_) {
    if (!cs.observed) continue;
    const std::uint8_t* c = cs.cell.data();
    for (std::size_t v = 0; v < voxels; ++v)
      acc[v] |= static_cast<std::uint8_t>(((c[v] == kFree) | (c[v] == kStatic)) | ((c[v] == kForeground) << 1) |
                                          ((c[v] != kOutOfView) << 2));
  }
  // A seen person's surface: foreground with a foreground return in it, in some camera.
  std::uint8_t* const seen = seen_.data();
  std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
  for (const CameraState& cs : cams_)
    if (cs.observed)
      for (std::size_t v = 0; v < voxels; ++v) seen[v] |= cs.surface[v];
  for (std::size_t v = 0; v < voxels; ++v) {
    const std::uint8_t b = acc[v];
    // kFree = 1, kHidden = 2, kForeground = 3, kOutOfView = 0.
    fused[v] = static_cast<std::uint8_t>((b & 1) ? kFree : (b & 2) ? kForeground : (b & 4) ? kHidden : kOutOfView);
  }
  // Growth owed since the last update; the cube steps taken are never behind v·t.
  const double dt = updated_ ? std::max(0.0, t_s - t_last_s_) : 0.0;
  if (!updated_ || t_s > t_last_s_) t_last_s_ = t_s;
  updated_ = true;
  growth_owed_m_ += options_.human_speed_mps * dt;
  int steps = 0;
  if (growth_owed_m_ > 0) {
    steps = static_cast<int>(std::ceil(growth_owed_m_ / options_.voxel_m - 1e-9));
    growth_owed_m_ -= steps * options_.voxel_m;
  }
  // Within a person's reach of a person seen now: within the reach (Euclidean) of the seen
  // surface, inside the box R of its bounding box grown by the reach (nothing outside it is).
  int f_lo[3] = {n_[0], n_[1], n_[2]}, f_hi[3] = {-1, -1, -1};
  const std::size_t nx = static_cast<std::size_t>(n_[0]);
  for (int k = 0; k < n_[2]; ++k)
    for (int j = 0; j < n_[1]; ++j) {
      const std::size_t base = (static_cast<std::size_t>(k) * n_[1] + j) * nx;
      int any = 0;
      for (std::size_t i = 0; i < nx; ++i) any |= (reach[base + i] = fused[base + i] == kForeground && seen[base + i]);
      if (!any) continue;
      int i0 = 0, i1 = n_[0] - 1;
      while (!reach[base + i0]) ++i0;
      while (!reach[base + i1]) --i1;
      f_lo[0] = std::min(f_lo[0], i0), f_hi[0] = std::max(f_hi[0], i1);
      f_lo[1] = std::min(f_lo[1], j), f_hi[1] = std::max(f_hi[1], j);
      f_lo[2] = std::min(f_lo[2], k), f_hi[2] = std::max(f_hi[2], k);
    }
  bool any_reach = f_hi[0] >= 0;
  if (any_reach) {
    int r_lo[3], r_hi[3], g_lo[3], g_hi[3];
    for (int a = 0; a < 3; ++a) {
      r_lo[a] = std::max(0, f_lo[a] - reach_steps_), r_hi[a] = std::min(n_[a] - 1, f_hi[a] + reach_steps_);
      // Reachability within R needs the growth over R grown by its steps (a step carries
      // one voxel), G.
      g_lo[a] = std::max(0, r_lo[a] - steps), g_hi[a] = std::min(n_[a] - 1, r_hi[a] + steps);
    }
    withinReach(r_lo, r_hi);
    // Reachable from the previous possible region or the sources at human speed, through
    // space not seen free (one voxel step at a time: what crossed seen space would have been
    // seen there at the frame rate); exact within R (clipping to G loses only what is more
    // than `steps` voxels outside R).
    for (int k = g_lo[2]; k <= g_hi[2]; ++k)
      for (int j = g_lo[1]; j <= g_hi[1]; ++j) {
        const std::size_t base = (static_cast<std::size_t>(k) * n_[1] + j) * nx;
        for (int i = g_lo[0]; i <= g_hi[0]; ++i) {
          const std::uint8_t f = fused[base + i];
          scratch[base + i] = static_cast<std::uint8_t>((possible[base + i] != 0) | (f == kForeground) | (f == kOutOfView));
        }
      }
    for (int s = 0; s < steps; ++s) {
      dilateOnce(scratch_, g_lo, g_hi);
      for (int k = g_lo[2]; k <= g_hi[2]; ++k)
        for (int j = g_lo[1]; j <= g_hi[1]; ++j) {
          const std::size_t base = (static_cast<std::size_t>(k) * n_[1] + j) * nx;
          for (int i = g_lo[0]; i <= g_hi[0]; ++i)
            scratch[base + i] = static_cast<std::uint8_t>((scratch[base + i] != 0) & (fused[base + i] != kFree));
        }
    }
    // reach_ and scratch_ are meaningful within R (reach_ is 0 elsewhere).
    for (std::size_t v = 0; v < voxels; ++v) {
      const std::uint8_t f = fused[v];
      possible[v] = static_cast<std::uint8_t>((f == kForeground) | (f == kOutOfView) |
                                              ((f == kHidden) & (scratch[v] != 0) & (reach[v] != 0)));
    }
  } else {
    for (std::size_t v = 0; v < voxels; ++v) {
      const std::uint8_t f = fused[v];
      possible[v] = static_cast<std::uint8_t>((f == kForeground) | (f == kOutOfView));
    }
  }
}

// The voxel index ranges of the cube of half side radius_m around p, one voxel wider on each
// side than the division says (its rounding must not drop a voxel at exactly radius_m; the
// callers' distance tests decide); false when it misses the box.
bool OcclusionMap::voxelRange(const Eigen::Vector3d& p, double radius_m, int lo[3], int hi[3]) const {
  const double h = options_.voxel_m;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, static_cast<int>(std::floor((p[a] - radius_m - options_.box_min_B[a]) / h)) - 1);
    hi[a] = std::min(n_[a] - 1, static_cast<int>(std::floor((p[a] + radius_m - options_.box_min_B[a]) / h)) + 1);
    if (lo[a] > hi[a]) return false;
  }
  return true;
}

OcclusionMap::Nearest OcclusionMap::nearestUnknown(const Eigen::Vector3d& p, double radius_m) const {
  Nearest best;
  if (fused_.empty() || !(radius_m >= 0)) return best;
  const double h = options_.voxel_m;
  int lo[3], hi[3];
  if (!voxelRange(p, radius_m, lo, hi)) return best;
  double best2 = radius_m * radius_m;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const std::size_t v = index(i, j, k);
        const bool unknown = fused_[v] == kOutOfView || (fused_[v] == kHidden && possible_[v]);
        if (!unknown) continue;
        const Eigen::Vector3d c0 = options_.box_min_B + h * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3d q = p.cwiseMax(c0).cwiseMin(c0 + Eigen::Vector3d::Constant(h));
        const double d2 = (q - p).squaredNorm();
        if (d2 <= best2 && (!best.found || d2 < best2)) {
          best.found = true;
          best2 = d2;
          best.p_B = q;
        }
      }
  if (best.found) best.distance_m = std::sqrt(best2);
  return best;
}

double OcclusionMap::unseenFraction(const Eigen::Vector3d& p, double radius_m) const {
  if (fused_.empty() || !(radius_m >= 0)) return 0.0;
  int lo[3], hi[3];
  if (!voxelRange(p, radius_m, lo, hi)) return 0.0;
  long total = 0, unseen = 0;
  const double r2 = radius_m * radius_m;
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        if ((centre(i, j, k) - p).squaredNorm() > r2) continue;
        ++total;
        unseen += fused_[index(i, j, k)] != kFree;
      }
  return total ? static_cast<double>(unseen) / static_cast<double>(total) : 0.0;
}

}  // namespace setik
