#pragma once
// The AVX-512F lanes (simd_lanes.hpp): sixteen floats or eight doubles at a time, their flags a mask
// register. For the files compiled with -mavx512f and -ffp-contract=off, which are only called
// when the CPU supports AVX-512F.
#include "setik/simd_lanes.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstddef>
#include <cstring>

namespace setik::simd {
namespace {

// The comparisons of both lane types, and the logic of their flags: a mask register.
template <int kPredicate>
__mmask16 compare(__m512 a, __m512 b) { return _mm512_cmp_ps_mask(a, b, kPredicate); }
template <int kPredicate>
__mmask8 compare(__m512d a, __m512d b) { return _mm512_cmp_pd_mask(a, b, kPredicate); }
struct MaskFlags {
  template <class V>
  static auto lt(V a, V b) { return compare<_CMP_LT_OS>(a, b); }
  template <class V>
  static auto le(V a, V b) { return compare<_CMP_LE_OS>(a, b); }
  template <class V>
  static auto gt(V a, V b) { return compare<_CMP_GT_OS>(a, b); }
  template <class V>
  static auto ge(V a, V b) { return compare<_CMP_GE_OS>(a, b); }
  template <class V>
  static auto eq(V a, V b) { return compare<_CMP_EQ_OQ>(a, b); }
  template <class V>
  static auto unord(V a, V b) { return compare<_CMP_UNORD_Q>(a, b); }
  template <class M>
  static M mand(M a, M b) { return static_cast<M>(a & b); }
  template <class M>
  static M mor(M a, M b) { return static_cast<M>(a | b); }
  template <class M>
  static M mandnot(M a, M b) { return static_cast<M>(~a & b); }
  template <class M>
  static M mnot(M a) { return static_cast<M>(~a); }
  // Lane j set for j < n.
  template <class M>
  static M firstLanes(int n) { return static_cast<M>((1u << n) - 1); }
};

template <class S>
struct Avx512;

template <>
struct Avx512<float> : Arithmetic, MaskFlags {
  using V = __m512;
  using M = __mmask16;
  static constexpr int N = 16;
  static V set1(float x) { return _mm512_set1_ps(x); }
  static V load(const float* p) { return _mm512_loadu_ps(p); }
  static V loadPartial(const float* p, int n) { return _mm512_maskz_loadu_ps(firstLanes<M>(n), p); }
  static void store(float* p, V v) { _mm512_storeu_ps(p, v); }
  static void storePartial(float* p, V v, int n) { _mm512_mask_storeu_ps(p, firstLanes<M>(n), v); }
  static V max(V a, V b) { return _mm512_max_ps(a, b); }
  static V min(V a, V b) { return _mm512_min_ps(a, b); }
  static V abs(V a) { return _mm512_abs_ps(a); }
  static M none() { return 0; }
  static V select(M m, V a, V b) { return _mm512_mask_blend_ps(m, b, a); }
  static V zeroWhere(M m, V v) { return _mm512_maskz_mov_ps(static_cast<M>(~m), v); }
  static unsigned bits(M m) { return m; }
  static float hmin(V v) { return _mm512_reduce_min_ps(v); }
  static float hmax(V v) { return _mm512_reduce_max_ps(v); }
  static void storeMask(std::uint8_t* p, M m, int n, std::uint8_t one = 0xFF) {
    const __m128i bytes = _mm512_cvtepi32_epi8(_mm512_maskz_set1_epi32(m, one));
    if (n == N) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(p), bytes);
    } else {
      alignas(16) std::uint8_t b[16];
      _mm_store_si128(reinterpret_cast<__m128i*>(b), bytes);
      std::memcpy(p, b, static_cast<std::size_t>(n));
    }
  }
  static M maskFromBytes(const std::uint8_t* p) {
    const __m512i w32 = _mm512_cvtepu8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
    return _mm512_test_epi32_mask(w32, w32);
  }
  using Counter = BitCounter<Avx512<float>>;
};

template <>
struct Avx512<double> : Arithmetic, MaskFlags {
  using V = __m512d;
  using M = __mmask8;
  static constexpr int N = 8;
  static V set1(double x) { return _mm512_set1_pd(x); }
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static V loadPartial(const double* p, int n) { return _mm512_maskz_loadu_pd(firstLanes<M>(n), p); }
  static V sqrt(V a) { return _mm512_sqrt_pd(a); }
  static M none() { return 0; }
  static V select(M m, V a, V b) { return _mm512_mask_blend_pd(m, b, a); }
  static unsigned bits(M m) { return m; }
  static void storeFloats(float* z, V v) { _mm256_store_ps(z, _mm512_cvtpd_ps(v)); }
};

}  // namespace
}  // namespace setik::simd
#endif
