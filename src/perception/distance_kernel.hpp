#pragma once
// The two inner loops of the depth-space distance (depth_distance.cpp) over one run of a pixel
// row, several pixels at a time:
//  * count: the run's invalid pixels and its pixels in the depth window (the rays are read only
//    where some of them may be undefined);
//  * scan: the same counts, and the float pass, which hands every pixel of the depth window
//    whose squared distance may be within the threshold to the caller's exact (double) test.
// Each pixel gets the operations of the one-pixel loops in depth_distance.cpp (same order, IEEE
// float, no fused multiply-add), so the pixels counted and handed over are the same at every
// width; a group of pixels is handed over in increasing u, as one pixel at a time would be.
//
// Written once over a vector type (Ops) and compiled for each instruction set: the baseline
// (baseline_ops.hpp) in depth_distance.cpp, AVX and AVX-512 in kernels_avx*.cpp (each with its
// -m flag and -ffp-contract=off). Internal linkage, so that each translation unit keeps its own copy.
//
// Ops provides: V (N floats), M (N lane flags); set1, load, loadPartial(p, n) (p[0..n) in the
// first n lanes, n < N, reading nothing past them), add, sub, mul, div, max (max(a, b) =
// a > b ? a : b); the ordered comparisons gt, ge, le, eq giving M; mand; bits(m) (lane j → bit j);
// Counter: add(m) counts the set lanes of m, total() returns the count.
#include <bit>
#include <cstdint>

namespace setik::perception_detail {

// The depth tests of one point (float bounds rounded as depth_distance.cpp explains).
struct DepthBounds {
  float lo_valid, hi_valid;  // valid: lo_valid < d <= hi_valid (and a finite ray)
  float d_hi, d_lo;          // depth window: d_lo <= d <= d_hi
};

struct RowCounts {
  int invalid = 0, examined = 0;
};

// The scan of one row: d, x, y are the row's depths and float rays, P the point (camera
// frame, float); consider(ctx, u) is the exact test of pixel u and returns the new threshold.
struct ScanRow {
  const float* d;
  const float* x;
  const float* y;
  float Px, Py, Pz;
  float (*consider)(void* ctx, int u);
  void* ctx;
};

RowCounts countRunAvx(const float* d, const float* x, const DepthBounds& b, int ua, int ub);
RowCounts countRunAvx512(const float* d, const float* x, const DepthBounds& b, int ua, int ub);
RowCounts scanRunAvx(const ScanRow& row, const DepthBounds& b, int ua, int ub, float thr);
RowCounts scanRunAvx512(const ScanRow& row, const DepthBounds& b, int ua, int ub, float thr);

namespace {

// The number of set bits, without a library call where the popcnt instruction is not enabled.
inline int countBits(unsigned x) {
#if defined(__POPCNT__)
  return std::popcount(x);
#else
  x = x - ((x >> 1) & 0x55555555u);
  x = (x & 0x33333333u) + ((x >> 2) & 0x33333333u);
  return static_cast<int>((((x + (x >> 4)) & 0x0F0F0F0Fu) * 0x01010101u) >> 24);
#endif
}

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
  RowCounts counts(int pixels) const {
    RowCounts c;
    c.invalid = pixels - (valid.total() + valid_tail);
    c.examined = in.total() + in_tail;
    return c;
  }
};

// x = nullptr: every ray of the run is finite (x is not read).
template <class Ops, bool kRays>
RowCounts countRunWith(const float* d, const float* x, const DepthBounds& b, int ua, int ub) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  const DepthTests<Ops> tests(b);
  RunCounter<Ops> counter;
  for (int u = ua; u <= ub; u += N) {
    const int n = ub - u + 1 < N ? ub - u + 1 : N;
    const V di = n == N ? Ops::load(d + u) : Ops::loadPartial(d + u, n);
    M valid = tests.validDepth(di);
    if constexpr (kRays) {
      const V xi = n == N ? Ops::load(x + u) : Ops::loadPartial(x + u, n);
      valid = Ops::mand(valid, Ops::eq(xi, xi));
    }
    counter.add(valid, tests.inWindow(valid, di), n);
  }
  return counter.counts(ub - ua + 1);
}

template <class Ops>
RowCounts countRun(const float* d, const float* x, const DepthBounds& b, int ua, int ub) {
  return x ? countRunWith<Ops, true>(d, x, b, ua, ub) : countRunWith<Ops, false>(d, x, b, ua, ub);
}

// The scan also counts the run, as countRun() does; a group without a pixel in the depth
// window is only counted.
template <class Ops>
RowCounts scanRun(const ScanRow& r, const DepthBounds& b, int ua, int ub, float thr) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  const DepthTests<Ops> tests(b);
  const V Px = Ops::set1(r.Px), Py = Ops::set1(r.Py), Pz = Ops::set1(r.Pz), one = Ops::set1(1.0f);
  V vthr = Ops::set1(thr);
  RunCounter<Ops> counter;
  for (int u = ua; u <= ub; u += N) {
    const int n = ub - u + 1 < N ? ub - u + 1 : N;
    const unsigned lanes = (1u << n) - 1;
    const V di = n == N ? Ops::load(r.d + u) : Ops::loadPartial(r.d + u, n);
    const V xi = n == N ? Ops::load(r.x + u) : Ops::loadPartial(r.x + u, n);
    const M valid = Ops::mand(tests.validDepth(di), Ops::eq(xi, xi));
    const M in = tests.inWindow(valid, di);
    counter.add(valid, in, n);
    if (!(Ops::bits(in) & lanes)) continue;
    const V yi = n == N ? Ops::load(r.y + u) : Ops::loadPartial(r.y + u, n);
    // t_line = rᵀP / ‖r‖², t = max(d, t_line), e = ‖t·r − P‖² (r = (x, y, 1)).
    const V n2 = Ops::add(Ops::add(Ops::mul(xi, xi), Ops::mul(yi, yi)), one);
    const V rp = Ops::add(Ops::add(Ops::mul(xi, Px), Ops::mul(yi, Py)), Pz);
    const V t = Ops::max(di, Ops::div(rp, n2));
    const V vx = Ops::sub(Ops::mul(xi, t), Px), vy = Ops::sub(Ops::mul(yi, t), Py), vz = Ops::sub(t, Pz);
    const V e = Ops::add(Ops::add(Ops::mul(vx, vx), Ops::mul(vy, vy)), Ops::mul(vz, vz));
    unsigned bits = Ops::bits(Ops::mand(in, Ops::le(e, vthr))) & lanes;
    if (!bits) continue;
    for (; bits; bits &= bits - 1) thr = r.consider(r.ctx, u + std::countr_zero(bits));
    vthr = Ops::set1(thr);
  }
  return counter.counts(ub - ua + 1);
}

}  // namespace
}  // namespace setik::perception_detail
