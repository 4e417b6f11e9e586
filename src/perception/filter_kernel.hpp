#pragma once
// The self-filter's per-pixel test over one run of a row, several pixels at a time (the rule of
// self_filter.hpp): a measured depth m is valid when 0 < m < +inf; the pixel is the robot's when
// the virtual depth d > 0 and not (m valid and m <= d − t); a valid robot pixel is removed
// (set to 0). The same float operations as one pixel at a time, at every width.
//
// Written once over the float lanes of an instruction set (setik/simd_*.hpp, as distance_kernel.hpp)
// and instantiated for the baseline (baseline_ops.hpp) in self_filter.cpp and for AVX and
// AVX-512 in kernels_avx*.cpp. Internal linkage, so that each translation unit keeps its own
// copy.
#include <cstdint>

#include "setik/simd_lanes.hpp"

namespace setik::perception_detail {

// Filters [ua, ub] of one row: in → out (out may be in), robot mask bytes (or nullptr);
// returns the number of pixels removed.
int filterRunAvx(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub);
int filterRunAvx512(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub);

namespace {

template <class Ops>
int filterRun(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub) {
  using V = typename Ops::V;
  using M = typename Ops::M;
  constexpr int N = Ops::N;
  const V zero = Ops::set1(0.0f), inf = Ops::set1(__builtin_inff()), vt = Ops::set1(t);
  typename Ops::Counter removed;
  for (int u = ua; u <= ub; u += N) {
    const int n = ub - u + 1 < N ? ub - u + 1 : N;
    const V m = simd::loadUpTo<Ops>(in + u, n), d = simd::loadUpTo<Ops>(virt + u, n);
    const M valid = Ops::mand(Ops::gt(m, zero), Ops::lt(m, inf));
    const M front = Ops::mand(valid, Ops::le(m, Ops::sub(d, vt)));
    const M robot = Ops::mandnot(front, Ops::gt(d, zero));
    const M removes = Ops::mand(robot, valid);  // partial groups: the lanes past n load d = 0
    removed.add(removes);
    simd::storeUpTo<Ops>(out + u, Ops::zeroWhere(removes, m), n);
    if (mask) Ops::storeMask(mask + u, robot, n);
  }
  return removed.total();
}

}  // namespace
}  // namespace setik::perception_detail
