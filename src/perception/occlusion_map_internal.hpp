#pragma once
// What the files of OcclusionMap (occlusion_*.cpp) share: the pyramid's number of levels, the
// foreground depth of "no foreground", and the per-pixel kernels of a frame
// (occlusion_pixels.cpp), which the classification of a frame (occlusion_classify.cpp) and the
// pyramid (occlusion_pyramid.cpp) call, with their SIMD parts. Private to src/perception.
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>

#include "setik/simd_lanes.hpp"

namespace setik::occlusion_detail {

// Footprint squares up to 2^(kLevels−1+1) pixels wide are covered by 4 squares of the sparse
// table's top level; a wider footprint (a voxel closer than about 0.25 m to a Kinect) counts as
// out of view.
constexpr int kLevels = 7;
// The foreground depth (fg_depth) where no pixel is foreground: +inf, so that no voxel is at or
// behind it.
constexpr float kNoForeground = std::numeric_limits<float>::infinity();

// out[x] = min of the four inputs at x, for x in [0, n): one row of a pyramid level from the
// level below. The depths hold no NaN and no −0 (measured depths are > 0, the rest 0, the range
// or +inf), so the SIMD minimum equals std::min's.
void min4(const float* a, const float* b, const float* c, const float* d, float* out, int n);

// edge[p] = 1 where pixel p's return and a 4-neighbour's (both valid: in (lo, hi]) differ by
// more than the foreground tolerance at p's depth, tol0 + tol1·d (0 elsewhere).
void markEdges(const float* d, std::uint8_t* edge, int w, int h, float lo, float hi, float tol0, float tol1);

// Level 0 of a camera frame, for each of its `pixels` pixels: from the frame's depth [m], the
// arm's pixels (robot_px, nonzero = the arm's; nullptr: none), the arm's virtual depth
// (arm_depth; nullptr: none) and the frame's depth discontinuities (edge, markEdges), with valid
// depths in (lo, hi] and the foreground tolerance tol0 + tol1·d: the pixel's min depth (md), its
// static depth (st, updated), whether it is raw foreground (raw_fg, 0/1, before the support
// test) and whether it is the arm's (rb0, 0/1). The rule is written out at the definition.
void classifyPixels(const float* depth, const std::uint8_t* robot_px, const float* arm_depth, const std::uint8_t* edge,
                    std::size_t pixels, float lo, float hi, float tol0, float tol1, float* md, float* st,
                    std::uint8_t* raw_fg, std::uint8_t* rb0);

// The SIMD parts of the three, several pixels at a time, written once over the float lanes of an
// instruction set (Ops, setik/simd_*.hpp) with the same float operations as the scalar loops of
// occlusion_pixels.cpp, so that every level gives the same bytes and depths. Instantiated for
// SSE2 in occlusion_pixels.cpp and for AVX and AVX-512 in kernels_avx*.cpp; the function of the
// level in use is chosen per call there. Each does whole groups of Ops::N pixels and returns
// where it stopped; the scalar loop does the rest.
//  * min4Groups: min4()'s out[x] from x = 0.
//  * edgeGroups: row v of markEdges() for 0 < v < h − 1 (d and edge point to the row), from
//    column 1 while a group's right neighbours are in the row.
//  * classifyGroups: classifyPixels() from pixel 0.
using Min4Fn = int (*)(const float* a, const float* b, const float* c, const float* d, float* out, int n);
using EdgeGroupsFn = int (*)(const float* d, std::uint8_t* edge, int w, float lo, float hi, float tol0, float tol1);
using ClassifyGroupsFn = std::size_t (*)(const float* depth, const std::uint8_t* robot_px, const float* arm_depth,
                                         const std::uint8_t* edge, std::size_t pixels, float lo, float hi, float tol0,
                                         float tol1, float* md, float* st, std::uint8_t* raw_fg, std::uint8_t* rb0);

// The three SIMD parts of one instruction set: occlusionKernelsOf<Ops>() for the float lanes
// Ops; occlusionKernelsAvx() and occlusionKernelsAvx512() are defined in the files compiled for
// those instruction sets (kernels_avx*.cpp).
struct OcclusionKernels {
  Min4Fn min4;
  EdgeGroupsFn edges;
  ClassifyGroupsFn classify;
};
OcclusionKernels occlusionKernelsAvx();
OcclusionKernels occlusionKernelsAvx512();

namespace {

template <class Ops>
int min4Groups(const float* a, const float* b, const float* c, const float* d, float* out, int n) {
  int x = 0;
  for (; x + Ops::N <= n; x += Ops::N)
    Ops::store(out + x, Ops::min(Ops::min(Ops::load(a + x), Ops::load(b + x)), Ops::min(Ops::load(c + x), Ops::load(d + x))));
  return x;
}

template <class Ops>
int edgeGroups(const float* d, std::uint8_t* edge, int w, float lo, float hi, float tol0, float tol1) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  const V vlo = Ops::set1(lo), vhi = Ops::set1(hi), vt0 = Ops::set1(tol0), vt1 = Ops::set1(tol1);
  auto ok = [&](V z) { return Ops::mand(Ops::gt(z, vlo), Ops::le(z, vhi)); };
  int u = 1;
  for (; u + Ops::N + 1 <= w; u += Ops::N) {
    const float* c = d + u;
    const V z = Ops::load(c);
    const V tol = Ops::add(vt0, Ops::mul(vt1, z));
    M e = Ops::none();
    for (const float* n : {c - 1, c + 1, c - w, c + w}) {
      const V zn = Ops::load(n);
      e = Ops::mor(e, Ops::mand(ok(zn), Ops::gt(Ops::abs(Ops::sub(z, zn)), tol)));
    }
    Ops::storeMask(edge + u, Ops::mand(e, ok(z)), Ops::N, 1);
  }
  return u;
}

// Branch-free: the rule of classifyPixels() evaluated for every case, and selected.
template <class Ops>
std::size_t classifyGroups(const float* depth, const std::uint8_t* robot_px, const float* arm_depth,
                           const std::uint8_t* edge, std::size_t pixels, float lo, float hi, float tol0, float tol1,
                           float* md, float* st, std::uint8_t* raw_fg, std::uint8_t* rb0) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  const V vlo = Ops::set1(lo), vhi = Ops::set1(hi), vt0 = Ops::set1(tol0), vt1 = Ops::set1(tol1);
  const V zero = Ops::set1(0.0f), tenth = Ops::set1(0.1f), inf = Ops::set1(std::numeric_limits<float>::infinity());
  std::size_t p0 = 0;
  for (; p0 + N <= pixels; p0 += N) {
    const V d = Ops::load(depth + p0);
    const M valid = Ops::mand(Ops::lt(Ops::abs(d), inf), Ops::mand(Ops::gt(d, vlo), Ops::le(d, vhi)));
    const M robot = robot_px ? Ops::maskFromBytes(robot_px + p0) : Ops::none();
    const M mixed = Ops::maskFromBytes(edge + p0);
    const V s = Ops::load(st + p0);
    const V tol = Ops::add(vt0, Ops::mul(vt1, s));
    const V arm = arm_depth ? Ops::load(arm_depth + p0) : zero;
    const V arm_or_0 = Ops::select(Ops::gt(arm, zero), arm, zero);
    Ops::store(md + p0, Ops::select(valid, d, Ops::select(robot, arm_or_0, vhi)));
    const M jump = Ops::mor(Ops::eq(s, zero), Ops::gt(d, Ops::add(s, tol)));
    const M within = Ops::ge(d, Ops::sub(s, tol));
    const V mean = Ops::add(s, Ops::mul(tenth, Ops::sub(d, s)));
    const V kept = Ops::select(mixed, s, Ops::select(jump, d, Ops::select(within, mean, s)));
    Ops::store(st + p0, Ops::select(robot, s, Ops::select(valid, kept, zero)));
    const M fg = Ops::mandnot(Ops::mor(robot, mixed), Ops::mandnot(jump, Ops::mandnot(within, valid)));
    Ops::storeMask(rb0 + p0, robot, N, 1);
    Ops::storeMask(raw_fg + p0, fg, N, 1);
  }
  return p0;
}

template <class Ops>
OcclusionKernels occlusionKernelsOf() {
  return {min4Groups<Ops>, edgeGroups<Ops>, classifyGroups<Ops>};
}

}  // namespace
}  // namespace setik::occlusion_detail
