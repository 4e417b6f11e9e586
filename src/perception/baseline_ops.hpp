#pragma once
// BaselineOps: the float vector operations of the perception kernels (distance_kernel.hpp,
// filter_kernel.hpp) on the build's baseline: SSE2 on x86-64, four pixels at a time; elsewhere
// one pixel at a time with the same operations. Internal linkage (see the kernels).
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace setik::perception_detail {
namespace {

#if defined(__SSE2__)
struct BaselineOps {
  using V = __m128;
  using M = __m128;
  static constexpr int N = 4;
  static V set1(float x) { return _mm_set1_ps(x); }
  static V load(const float* p) { return _mm_loadu_ps(p); }
  static V loadPartial(const float* p, int n) {
    alignas(16) float four[4] = {0, 0, 0, 0};
    for (int j = 0; j < n; ++j) four[j] = p[j];
    return _mm_load_ps(four);
  }
  static V add(V a, V b) { return _mm_add_ps(a, b); }
  static V sub(V a, V b) { return _mm_sub_ps(a, b); }
  static V mul(V a, V b) { return _mm_mul_ps(a, b); }
  static V div(V a, V b) { return _mm_div_ps(a, b); }
  static V max(V a, V b) { return _mm_max_ps(a, b); }
  static V min(V a, V b) { return _mm_min_ps(a, b); }
  static V select(M m, V a, V b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }
  static float hmin(V v) {
    v = _mm_min_ps(v, _mm_shuffle_ps(v, v, 0x4E));
    return _mm_cvtss_f32(_mm_min_ps(v, _mm_shuffle_ps(v, v, 0xB1)));
  }
  static float hmax(V v) {
    v = _mm_max_ps(v, _mm_shuffle_ps(v, v, 0x4E));
    return _mm_cvtss_f32(_mm_max_ps(v, _mm_shuffle_ps(v, v, 0xB1)));
  }
  static M gt(V a, V b) { return _mm_cmpgt_ps(a, b); }
  static M ge(V a, V b) { return _mm_cmpge_ps(a, b); }
  static M le(V a, V b) { return _mm_cmple_ps(a, b); }
  static M eq(V a, V b) { return _mm_cmpeq_ps(a, b); }
  static M lt(V a, V b) { return _mm_cmplt_ps(a, b); }
  static M mand(M a, M b) { return _mm_and_ps(a, b); }
  static M mandnot(M a, M b) { return _mm_andnot_ps(a, b); }
  static V zeroWhere(M m, V v) { return _mm_andnot_ps(m, v); }
  static void store(float* p, V v) { _mm_storeu_ps(p, v); }
  static void storePartial(float* p, V v, int n) {
    alignas(16) float four[4];
    _mm_store_ps(four, v);
    for (int j = 0; j < n; ++j) p[j] = four[j];
  }
  static void storeMask(std::uint8_t* p, M m, int n) {
    const __m128i m16 = _mm_packs_epi32(_mm_castps_si128(m), _mm_castps_si128(m));
    const int bytes = _mm_cvtsi128_si32(_mm_packs_epi16(m16, m16));  // 0xFF per set lane
    std::memcpy(p, &bytes, static_cast<std::size_t>(n));
  }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm_movemask_ps(m)); }
  struct Counter {  // four 32-bit lane counts (a set lane is −1)
    __m128i n = _mm_setzero_si128();
    void add(M m) { n = _mm_sub_epi32(n, _mm_castps_si128(m)); }
    int total() const {
      alignas(16) int lanes[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(lanes), n);
      return lanes[0] + lanes[1] + lanes[2] + lanes[3];
    }
  };
};
#else
// Portable: one pixel at a time, the same operations.
struct BaselineOps {
  using V = float;
  using M = bool;
  static constexpr int N = 1;
  static V set1(float x) { return x; }
  static V load(const float* p) { return *p; }
  static V loadPartial(const float* p, int) { return *p; }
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
  static void storePartial(float* p, V v, int) { *p = v; }
  static void storeMask(std::uint8_t* p, M m, int) { *p = m ? 255 : 0; }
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
