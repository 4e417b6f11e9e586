#pragma once
// The AVX lanes (simd_lanes.hpp): eight floats or four doubles at a time. For the files compiled with
// -mavx and -ffp-contract=off, which are only called when the CPU supports AVX. The 128-bit
// steps (the last two of a reduction, the byte flags of each half) are SSE2's (simd_sse2.hpp).
#include "setik/simd_lanes.hpp"
#include "setik/simd_sse2.hpp"

#if defined(__AVX__)
#include <immintrin.h>

#include <cstddef>
#include <cstring>

namespace setik::simd {
namespace {

template <class S>
struct Avx;

template <>
struct Avx<float> : Arithmetic, VectorComparisons {
  using V = __m256;
  using M = __m256;
  static constexpr int N = 8;
  // Lane j of the result is all ones for j < n.
  static __m256i firstLanes(int n) {
    const auto lane = [n](int j) { return j < n ? -1 : 0; };
    return _mm256_setr_epi32(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7));
  }
  static V set1(float x) { return _mm256_set1_ps(x); }
  static V load(const float* p) { return _mm256_loadu_ps(p); }
  static V loadPartial(const float* p, int n) { return _mm256_maskload_ps(p, firstLanes(n)); }
  static void store(float* p, V v) { _mm256_storeu_ps(p, v); }
  static void storePartial(float* p, V v, int n) { _mm256_maskstore_ps(p, firstLanes(n), v); }
  static V max(V a, V b) { return _mm256_max_ps(a, b); }
  static V min(V a, V b) { return _mm256_min_ps(a, b); }
  static V abs(V a) { return _mm256_and_ps(a, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff))); }
  static M none() { return _mm256_setzero_ps(); }
  static M mand(M a, M b) { return _mm256_and_ps(a, b); }
  static M mor(M a, M b) { return _mm256_or_ps(a, b); }
  static M mandnot(M a, M b) { return _mm256_andnot_ps(a, b); }
  static V select(M m, V a, V b) { return _mm256_or_ps(_mm256_and_ps(m, a), _mm256_andnot_ps(m, b)); }
  static V zeroWhere(M m, V v) { return _mm256_andnot_ps(m, v); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_ps(m)); }
  static float hmin(V v) { return Sse2<float>::hmin(_mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1))); }
  static float hmax(V v) { return Sse2<float>::hmax(_mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1))); }
  static void storeMask(std::uint8_t* p, M m, int n, std::uint8_t one = 0xFF) {
    const __m128i m16 = _mm_packs_epi32(_mm_castps_si128(_mm256_castps256_ps128(m)),
                                        _mm_castps_si128(_mm256_extractf128_ps(m, 1)));
    const std::uint64_t bytes = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_packs_epi16(m16, m16))) &
                                (one * 0x0101010101010101ull);
    std::memcpy(p, &bytes, static_cast<std::size_t>(n));
  }
  static M maskFromBytes(const std::uint8_t* p) {
    return _mm256_insertf128_ps(_mm256_castps128_ps256(Sse2<float>::maskFromBytes(p)),
                                Sse2<float>::maskFromBytes(p + 4), 1);
  }
  using Counter = BitCounter<Avx<float>>;
};

template <>
struct Avx<double> : Arithmetic, VectorComparisons {
  using V = __m256d;
  using M = __m256d;
  static constexpr int N = 4;
  static V set1(double x) { return _mm256_set1_pd(x); }
  static V load(const double* p) { return _mm256_loadu_pd(p); }
  static V loadPartial(const double* p, int n) {
    return _mm256_maskload_pd(p, _mm256_set_epi64x(n > 3 ? -1 : 0, n > 2 ? -1 : 0, n > 1 ? -1 : 0, -1));
  }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }
  static M unord(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_UNORD_Q); }
  static M none() { return _mm256_setzero_pd(); }
  static M mor(M a, M b) { return _mm256_or_pd(a, b); }
  static M mnot(M a) { return _mm256_xor_pd(a, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))); }
  static M mandnot(M a, M b) { return _mm256_andnot_pd(a, b); }
  // Not _mm256_blendv_pd: GCC 12 turns a blend on a comparison into one branch per lane in the
  // ray cast.
  static V select(M m, V a, V b) { return _mm256_or_pd(_mm256_and_pd(m, a), _mm256_andnot_pd(m, b)); }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }
  static void storeFloats(float* z, V v) { _mm_store_ps(z, _mm256_cvtpd_ps(v)); }
};

}  // namespace
}  // namespace setik::simd
#endif
