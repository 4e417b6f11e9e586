#pragma once
// The SSE2 lanes (simd_lanes.hpp): four floats or two doubles at a time. SSE2 is the x86-64
// baseline: the files that use these are compiled with the library's ordinary flags, which have
// no fused multiply-add to contract into. Defined where the compiler targets SSE2.
#include "setik/simd_lanes.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstddef>
#include <cstring>

namespace setik::simd {
namespace {

template <class S>
struct Sse2;

template <>
struct Sse2<float> : Arithmetic, VectorComparisons {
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
  static void store(float* p, V v) { _mm_storeu_ps(p, v); }
  static void storePartial(float* p, V v, int n) {
    alignas(16) float four[4];
    _mm_store_ps(four, v);
    for (int j = 0; j < n; ++j) p[j] = four[j];
  }
  static V max(V a, V b) { return _mm_max_ps(a, b); }
  static V min(V a, V b) { return _mm_min_ps(a, b); }
  static V abs(V a) { return _mm_and_ps(a, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))); }
  static M none() { return _mm_setzero_ps(); }
  static M mand(M a, M b) { return _mm_and_ps(a, b); }
  static M mor(M a, M b) { return _mm_or_ps(a, b); }
  static M mandnot(M a, M b) { return _mm_andnot_ps(a, b); }
  static V select(M m, V a, V b) { return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b)); }
  static V zeroWhere(M m, V v) { return _mm_andnot_ps(m, v); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm_movemask_ps(m)); }
  static float hmin(V v) {
    v = _mm_min_ps(v, _mm_shuffle_ps(v, v, 0x4E));
    return _mm_cvtss_f32(_mm_min_ps(v, _mm_shuffle_ps(v, v, 0xB1)));
  }
  static float hmax(V v) {
    v = _mm_max_ps(v, _mm_shuffle_ps(v, v, 0x4E));
    return _mm_cvtss_f32(_mm_max_ps(v, _mm_shuffle_ps(v, v, 0xB1)));
  }
  // The four flags as four bytes, 0xFF where set.
  static std::int32_t maskBytes(M m) {
    const __m128i m16 = _mm_packs_epi32(_mm_castps_si128(m), _mm_castps_si128(m));
    return _mm_cvtsi128_si32(_mm_packs_epi16(m16, m16));
  }
  static void storeMask(std::uint8_t* p, M m, int n, std::uint8_t one = 0xFF) {
    // Unsigned arithmetic: 0xFF · 0x01010101 does not fit a signed int.
    const std::uint32_t bytes = static_cast<std::uint32_t>(maskBytes(m)) & (one * 0x01010101u);
    std::memcpy(p, &bytes, static_cast<std::size_t>(n));
  }
  static M maskFromBytes(const std::uint8_t* p) {
    std::int32_t four;
    std::memcpy(&four, p, 4);
    const __m128i b = _mm_cvtsi32_si128(four), zero = _mm_setzero_si128();
    const __m128i w32 = _mm_unpacklo_epi16(_mm_unpacklo_epi8(b, zero), zero);
    return _mm_castsi128_ps(_mm_xor_si128(_mm_cmpeq_epi32(w32, zero), _mm_set1_epi32(-1)));
  }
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

template <>
struct Sse2<double> : Arithmetic, VectorComparisons {
  using V = __m128d;
  using M = __m128d;
  static constexpr int N = 2;
  static V set1(double x) { return _mm_set1_pd(x); }
  static V load(const double* p) { return _mm_loadu_pd(p); }
  static V loadPartial(const double* p, int) { return _mm_load_sd(p); }
  static V sqrt(V a) { return _mm_sqrt_pd(a); }
  static M unord(V a, V b) { return _mm_cmpunord_pd(a, b); }
  static M none() { return _mm_setzero_pd(); }
  static M mor(M a, M b) { return _mm_or_pd(a, b); }
  static M mnot(M a) { return _mm_xor_pd(a, _mm_castsi128_pd(_mm_set1_epi32(-1))); }
  static M mandnot(M a, M b) { return _mm_andnot_pd(a, b); }
  static V select(M m, V a, V b) { return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b)); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm_movemask_pd(m)); }
  static void storeFloats(float* z, V v) { _mm_storel_pi(reinterpret_cast<__m64*>(z), _mm_cvtpd_ps(v)); }
};

}  // namespace
}  // namespace setik::simd
#endif
