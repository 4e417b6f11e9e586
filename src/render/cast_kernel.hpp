#pragma once
// Ray casting of a rectangle of pixels against a cylinder or a box, several pixels of a row
// at a time: the very operations of DepthRenderer::intersect() (same order, IEEE double in
// every lane, minima/maxima and swaps as the same comparisons), so every depth is
// bit-identical to casting one ray at a time. A lane off intersect()'s common branch (NaN ray,
// ray parallel to the cylinder's axis or to a box face, overflow) is handed to the caller's
// one-pixel fallback.
//
// The kernel is written once, over the double lanes of an instruction set (Ops: simd::Sse2,
// simd::Avx or simd::Avx512 of double, setik/simd_*.hpp), and instantiated for each: SSE2, the x86-64
// baseline, in depth_renderer.cpp; AVX and AVX-512 in cast_kernel_avx.cpp and
// cast_kernel_avx512.cpp, compiled with their -m flag and -ffp-contract=off (no fused
// multiply-add, which would round differently). Everything here has internal linkage so that
// each translation unit keeps its own copy.
#include <cstddef>
#include <cstdint>

#include "setik/simd_lanes.hpp"

namespace setik::render_detail {

// Per-primitive constants, in the shape frame S.
struct CastConstants {
  double a[3], bx[3], by[3];    // the pixel ray (x, y, 1) of C is d_S = a + x·bx + y·by
  double o[3];                  // the camera centre in S
  double num_lo[3], num_hi[3];  // slab numerators (−h − o_i), (h − o_i); cylinder: z only
  double cyl_c;                 // o_x² + o_y² − r² (cylinder)
  double near_clip;             // [m]
  bool box;                     // box (three slabs) or cylinder (quadric + z slab)
  int id;                       // label written with a depth
};

// The image: rays and pixels of (u, v) at index v·width + u.
struct CastImage {
  const double* rx;
  const double* ry;
  float* depth;
  std::int32_t* labels;  // or nullptr
  int width;
  void (*fallback)(void* ctx, int u, int v);  // one ray at a time (intersect())
  void* ctx;
};

// Casts the pixels [ua, ub] × [va, vend) (ua <= ub), with AVX or AVX-512 (castRect<Ops> below
// for the others).
void castRectAvx(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend);
void castRectAvx512(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend);

namespace {

template <class Ops, bool kBox>
void castRectWith(const CastConstants& k, const CastImage& im, int ua, int ub, int va, int vend) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  constexpr unsigned kAll = (1u << N) - 1;
  const V ax = Ops::set1(k.a[0]), ay = Ops::set1(k.a[1]), az = Ops::set1(k.a[2]);
  const V bxx = Ops::set1(k.bx[0]), bxy = Ops::set1(k.bx[1]), bxz = Ops::set1(k.bx[2]);
  const V byx = Ops::set1(k.by[0]), byy = Ops::set1(k.by[1]), byz = Ops::set1(k.by[2]);
  const V zero = Ops::set1(0.0), zn = Ops::set1(k.near_clip), minus_one = Ops::set1(-1.0);
  const V ox = Ops::set1(k.o[0]), oy = Ops::set1(k.o[1]), cc = Ops::set1(k.cyl_c), tiny = Ops::set1(1e-300);
  const V inf = Ops::set1(__builtin_inf()), minus_inf = Ops::set1(-__builtin_inf());
  for (int v = va; v < vend; ++v) {
    for (int u = ua; u <= ub; u += N) {
      const std::size_t i = static_cast<std::size_t>(v) * im.width + u;
      // The last group of the row may be partial: its lanes past ub are neither cast nor written.
      const int n = ub - u + 1 < N ? ub - u + 1 : N;
      const unsigned lanes = (1u << n) - 1;
      const V x = simd::loadUpTo<Ops>(im.rx + i, n), y = simd::loadUpTo<Ops>(im.ry + i, n);
      const V d[3] = {Ops::add(Ops::add(ax, Ops::mul(x, bxx)), Ops::mul(y, byx)),
                      Ops::add(Ops::add(ay, Ops::mul(x, bxy)), Ops::mul(y, byy)),
                      Ops::add(Ops::add(az, Ops::mul(x, bxz)), Ops::mul(y, byz))};
      V t0 = minus_inf, t1 = inf;
      M off = Ops::unord(x, x);
      M miss = Ops::none();  // certain misses (cylinder: negative discriminant)
      // One slab: t0 = max(t0, lo), t1 = min(t1, hi) as the std::max/std::min of intersect().
      auto slab = [&](int c) {
        const V lo = Ops::div(Ops::set1(k.num_lo[c]), d[c]), hi = Ops::div(Ops::set1(k.num_hi[c]), d[c]);
        off = Ops::mor(off, Ops::mor(Ops::eq(d[c], zero), Ops::unord(lo, hi)));
        const M swap = Ops::gt(lo, hi);
        const V lo2 = Ops::select(swap, hi, lo), hi2 = Ops::select(swap, lo, hi);
        t0 = Ops::select(Ops::lt(t0, lo2), lo2, t0);
        t1 = Ops::select(Ops::lt(hi2, t1), hi2, t1);
      };
      if constexpr (kBox) {
        slab(0), slab(1), slab(2);
      } else {
        const V A = Ops::add(Ops::mul(d[0], d[0]), Ops::mul(d[1], d[1]));
        const V B = Ops::add(Ops::mul(ox, d[0]), Ops::mul(oy, d[1]));
        const V disc = Ops::sub(Ops::mul(B, B), Ops::mul(A, cc));
        off = Ops::mor(off, Ops::mor(Ops::lt(A, tiny), Ops::eq(d[2], zero)));
        miss = Ops::lt(disc, zero);
        // Every ray misses the infinite cylinder (and none is a special case): done, without the
        // square root and divisions.
        if (((Ops::bits(miss) | ~lanes) & kAll) == kAll && (Ops::bits(off) & lanes) == 0) continue;
        const V s = Ops::sqrt(disc), nb = Ops::mul(B, minus_one);
        t0 = Ops::div(Ops::sub(nb, s), A);
        t1 = Ops::div(Ops::add(nb, s), A);
        slab(2);
        // Lanes that hit with a NaN bound (overflow) go the one-pixel way too.
        off = Ops::mor(off, Ops::mandnot(miss, Ops::unord(t0, t1)));
      }
      M hit = Ops::mnot(Ops::mor(miss, Ops::mor(Ops::gt(t0, t1), Ops::lt(t1, zero))));
      const V t = Ops::select(Ops::ge(t0, zn), t0, t1);
      hit = Ops::mandnot(Ops::lt(t, zn), hit);
      const unsigned m_off = Ops::bits(off) & lanes, m_hit = Ops::bits(hit) & lanes & ~m_off;
      if (!(m_off | m_hit)) continue;
      alignas(64) float z[N];
      Ops::storeFloats(z, t);
      for (int j = 0; j < n; ++j) {
        float& dst = im.depth[i + j];
        if (m_off & (1u << j)) {
          im.fallback(im.ctx, u + j, v);
        } else if ((m_hit & (1u << j)) && (dst == 0.0f || z[j] < dst)) {
          dst = z[j];
          if (im.labels) im.labels[i + j] = k.id;
        }
      }
    }
  }
}

template <class Ops>
void castRect(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend) {
  if (k.box)
    castRectWith<Ops, true>(k, image, ua, ub, va, vend);
  else
    castRectWith<Ops, false>(k, image, ua, ub, va, vend);
}

}  // namespace
}  // namespace setik::render_detail
