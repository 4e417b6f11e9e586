#pragma once
// The inner loops of the depth-space distance (depth_distance.cpp), several pixels at a time:
//  * count (columns [ua, ub] of a few rows): their invalid pixels and their pixels in the depth
//    window (the rays are read only where some of them may be undefined);
//  * scan (the same): the same counts, and the float pass, which hands every pixel of the depth
//    window whose squared distance may be within the threshold to the caller's exact (double) test;
//  * summarize (a row of DepthTiles' tiles): per tile, its valid pixels and their smallest and
//    largest depth.
// Each pixel gets the operations of the one-pixel loops in depth_distance.cpp (same order, IEEE
// float, no fused multiply-add), so the pixels counted and handed over are the same at every
// width; a group of pixels is handed over in increasing u, as one pixel at a time would be.
//
// Written once over the float lanes of an instruction set (Ops: simd::Sse2, simd::Avx or
// simd::Avx512 of float, setik/simd_*.hpp; simd_lanes.hpp lists their operations) and instantiated for
// each: the baseline (baseline_ops.hpp) in depth_distance.cpp, AVX and AVX-512 in
// kernels_avx*.cpp (each with its -m flag and -ffp-contract=off). Internal linkage, so that each
// translation unit keeps its own copy.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "setik/simd_lanes.hpp"
#include "setik/perception/depth_tiles.hpp"

namespace setik::perception_detail {

// The depth tests of one point (float bounds rounded as depth_distance.cpp explains).
struct DepthBounds {
  float lo_valid, hi_valid;  // valid: lo_valid < d <= hi_valid (and a finite ray)
  float d_hi, d_lo;          // depth window: d_lo <= d <= d_hi
};

struct PixelCounts {
  int invalid = 0, examined = 0;
};

// The scan of columns [ua, ub] of `rows` rows: d, x, y point to the first row's depths and
// float rays (column 0; row stride `stride`), P is the point (camera frame, float);
// consider(ctx, u, r) is the exact test of pixel u of row r (0 = the first) and returns the new
// threshold.
struct ScanRect {
  const float* d;
  const float* x;
  const float* y;
  std::size_t stride;
  int rows;
  float Px, Py, Pz;
  float (*consider)(void* ctx, int u, int r);
  void* ctx;
};
// The three loops of one instruction set: distanceKernelsOf<Ops>() for the float lanes Ops;
// distanceKernelsAvx() and distanceKernelsAvx512() are defined in the files compiled for those
// instruction sets (kernels_avx*.cpp).
struct DistanceKernels {
  PixelCounts (*count)(const float* d, const float* x, std::size_t stride, int rows, const DepthBounds& b, int ua,
                       int ub);
  PixelCounts (*scan)(const ScanRect& rect, const DepthBounds& b, int ua, int ub, float thr);
  void (*summarize)(const float* d, const float* x, std::size_t stride, int cols, int rows, const DepthBounds& b,
                    DepthTiles::Summary* out);
};
DistanceKernels distanceKernelsAvx();
DistanceKernels distanceKernelsAvx512();

namespace {

using simd::countBits;
using simd::loadUpTo;

// The depth tests of DepthBounds on a group of pixels.
template <class Ops>
struct DepthTests {
  using V = typename Ops::V;
  using M = typename Ops::M;
  V lo, hi, dhi, dlo;
  explicit DepthTests(const DepthBounds& b)
      : lo(Ops::set1(b.lo_valid)), hi(Ops::set1(b.hi_valid)), dhi(Ops::set1(b.d_hi)), dlo(Ops::set1(b.d_lo)) {}
  M validDepth(V d) const { return Ops::mand(Ops::gt(d, lo), Ops::le(d, hi)); }
  M inWindow(M valid, V d) const { return Ops::mand(valid, Ops::mand(Ops::le(d, dhi), Ops::ge(d, dlo))); }
};

// The counts of one run, group by group; in a partial last group of n lanes, the lanes past
// the run are not counted.
template <class Ops>
struct RunCounter {
  typename Ops::Counter valid, in;
  int valid_tail = 0, in_tail = 0;
  void add(typename Ops::M v, typename Ops::M i, int n) {
    if (n == Ops::N) {
      valid.add(v), in.add(i);
    } else {
      const unsigned lanes = (1u << n) - 1;
      valid_tail += countBits(Ops::bits(v) & lanes), in_tail += countBits(Ops::bits(i) & lanes);
    }
  }
  PixelCounts counts(int pixels) const {
    PixelCounts c;
    c.invalid = pixels - (valid.total() + valid_tail);
    c.examined = in.total() + in_tail;
    return c;
  }
};

// x = nullptr: every ray of the rectangle is finite (x is not read).
template <class Ops, bool kRays>
PixelCounts countRectWith(const float* d, const float* x, std::size_t stride, int rows, const DepthBounds& b, int ua,
                          int ub) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  const DepthTests<Ops> tests(b);
  RunCounter<Ops> counter;
  for (int r = 0; r < rows; ++r, d += stride) {
    for (int u = ua; u <= ub; u += N) {
      const int n = ub - u + 1 < N ? ub - u + 1 : N;
      const V di = loadUpTo<Ops>(d + u, n);
      M valid = tests.validDepth(di);
      if constexpr (kRays) {
        const V xi = loadUpTo<Ops>(x + u, n);
        valid = Ops::mand(valid, Ops::eq(xi, xi));
      }
      counter.add(valid, tests.inWindow(valid, di), n);
    }
    if constexpr (kRays) x += stride;
  }
  return counter.counts(rows * (ub - ua + 1));
}

template <class Ops>
PixelCounts countRect(const float* d, const float* x, std::size_t stride, int rows, const DepthBounds& b, int ua,
                      int ub) {
  return x ? countRectWith<Ops, true>(d, x, stride, rows, b, ua, ub)
           : countRectWith<Ops, false>(d, x, stride, rows, b, ua, ub);
}

// The scan also counts the rectangle, as countRect() does; a group without a pixel in the
// depth window is only counted. Rows in order, each from ua to ub.
template <class Ops>
PixelCounts scanRect(const ScanRect& rect, const DepthBounds& b, int ua, int ub, float thr) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  const DepthTests<Ops> tests(b);
  const V Px = Ops::set1(rect.Px), Py = Ops::set1(rect.Py), Pz = Ops::set1(rect.Pz), one = Ops::set1(1.0f);
  V vthr = Ops::set1(thr);
  RunCounter<Ops> counter;
  for (int r = 0; r < rect.rows; ++r) {
    const std::size_t row = r * rect.stride;
    const float *d = rect.d + row, *x = rect.x + row, *y = rect.y + row;
    for (int u = ua; u <= ub; u += N) {
      const int n = ub - u + 1 < N ? ub - u + 1 : N;
      const unsigned lanes = (1u << n) - 1;
      const V di = loadUpTo<Ops>(d + u, n);
      const V xi = loadUpTo<Ops>(x + u, n);
      const M valid = Ops::mand(tests.validDepth(di), Ops::eq(xi, xi));
      const M in = tests.inWindow(valid, di);
      counter.add(valid, in, n);
      if (!(Ops::bits(in) & lanes)) continue;
      const V yi = loadUpTo<Ops>(y + u, n);
      // t_line = rᵀP / ‖r‖², t = max(d, t_line), e = ‖t·r − P‖² (r = (x, y, 1)).
      const V n2 = Ops::add(Ops::add(Ops::mul(xi, xi), Ops::mul(yi, yi)), one);
      const V rp = Ops::add(Ops::add(Ops::mul(xi, Px), Ops::mul(yi, Py)), Pz);
      const V t = Ops::max(di, Ops::div(rp, n2));
      const V vx = Ops::sub(Ops::mul(xi, t), Px), vy = Ops::sub(Ops::mul(yi, t), Py), vz = Ops::sub(t, Pz);
      const V e = Ops::add(Ops::add(Ops::mul(vx, vx), Ops::mul(vy, vy)), Ops::mul(vz, vz));
      unsigned bits = Ops::bits(Ops::mand(in, Ops::le(e, vthr))) & lanes;
      if (!bits) continue;
      for (; bits; bits &= bits - 1) thr = rect.consider(rect.ctx, u + std::countr_zero(bits), r);
      vthr = Ops::set1(thr);
    }
  }
  return counter.counts(rect.rows * (ub - ua + 1));
}

// The tiles of `rows` rows whose first row spans `cols` pixels from d (row stride `stride`):
// DepthTiles::kWidth columns each, the last one possibly narrower. x = their rays' x (same
// layout), or nullptr when they are all finite. Validity as in countRect (the zero lanes of a
// partial load are invalid: lo_valid >= 0). Writes d_min, d_max and valid of out[0, 1, ...].
template <class Ops, bool kRays>
void summarizeTilesWith(const float* d, const float* x, std::size_t stride, int cols, int rows, const DepthBounds& b,
                        DepthTiles::Summary* out) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N, kTW = DepthTiles::kWidth;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const DepthTests<Ops> tests(b);
  const V inf = Ops::set1(kInf), minus_inf = Ops::set1(-kInf);
  for (int u0 = 0; u0 < cols; u0 += kTW, ++out) {
    const int width = cols - u0 < kTW ? cols - u0 : kTW;
    V lo = inf, hi = minus_inf;
    typename Ops::Counter valid;
    // n pixels (n <= N) at dr, rays at xr.
    auto add = [&](const float* dr, const float* xr, int n) {
      const V di = loadUpTo<Ops>(dr, n);
      M m = tests.validDepth(di);
      if constexpr (kRays) {
        const V xi = loadUpTo<Ops>(xr, n);
        m = Ops::mand(m, Ops::eq(xi, xi));
      }
      lo = Ops::min(lo, Ops::select(m, di, inf));
      hi = Ops::max(hi, Ops::select(m, di, minus_inf));
      valid.add(m);
    };
    for (int r = 0; r < rows; ++r) {
      const float* dr = d + r * stride + u0;
      const float* xr = kRays ? x + r * stride + u0 : nullptr;
      if (width == kTW) {
        for (int k = 0; k < kTW; k += N) add(dr + k, kRays ? xr + k : nullptr, N);  // a whole tile row
      } else {
        for (int k = 0; k < width; k += N) add(dr + k, kRays ? xr + k : nullptr, width - k < N ? width - k : N);
      }
    }
    out->d_min = Ops::hmin(lo), out->d_max = Ops::hmax(hi), out->valid = valid.total();
  }
}

template <class Ops>
void summarizeTiles(const float* d, const float* x, std::size_t stride, int cols, int rows, const DepthBounds& b,
                    DepthTiles::Summary* out) {
  if (x) summarizeTilesWith<Ops, true>(d, x, stride, cols, rows, b, out);
  else summarizeTilesWith<Ops, false>(d, x, stride, cols, rows, b, out);
}

template <class Ops>
DistanceKernels distanceKernelsOf() {
  return {countRect<Ops>, scanRect<Ops>, summarizeTiles<Ops>};
}

}  // namespace
}  // namespace setik::perception_detail
