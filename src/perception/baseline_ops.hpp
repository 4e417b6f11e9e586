#pragma once
// BaselineOps: the float lanes of the perception kernels (distance_kernel.hpp,
// filter_kernel.hpp) on the build's baseline: SSE2 on x86-64 (include/setik/simd_sse2.hpp), four pixels at
// a time; elsewhere one pixel at a time with the same operations. Internal linkage (see the
// kernels).
#include <cstdint>

#include "setik/simd_sse2.hpp"

namespace setik::perception_detail {
namespace {

#if defined(__SSE2__)
using BaselineOps = simd::Sse2<float>;
#else
// Portable: one pixel at a time, the same operations.
struct BaselineOps {
  using V = float;
  using M = bool;
  static constexpr int N = 1;
  static V set1(float x) { return x; }
  static V load(const float* p) { return *p; }
  static V loadPartial(const float* p, int) { return *p; }
  static void storePartial(float* p, V v, int) { *p = v; }
  static V add(V a, V b) { return a + b; }
  static V sub(V a, V b) { return a - b; }
  static V mul(V a, V b) { return a * b; }
  static V div(V a, V b) { return a / b; }
  static V max(V a, V b) { return a > b ? a : b; }
  static V min(V a, V b) { return a < b ? a : b; }
  static V select(M m, V a, V b) { return m ? a : b; }
  static float hmin(V v) { return v; }
  static float hmax(V v) { return v; }
  static M gt(V a, V b) { return a > b; }
  static M ge(V a, V b) { return a >= b; }
  static M le(V a, V b) { return a <= b; }
  static M eq(V a, V b) { return a == b; }
  static M lt(V a, V b) { return a < b; }
  static M mand(M a, M b) { return a && b; }
  static M mandnot(M a, M b) { return !a && b; }
  static V zeroWhere(M m, V v) { return m ? 0.0f : v; }
  static void store(float* p, V v) { *p = v; }
  static void storeMask(std::uint8_t* p, M m, int, std::uint8_t one = 0xFF) { *p = m ? one : 0; }
  static unsigned bits(M m) { return m; }
  struct Counter {
    int n = 0;
    void add(M m) { n += m; }
    int total() const { return n; }
  };
};
#endif

}  // namespace
}  // namespace setik::perception_detail
