// The distance loops of distance_kernel.hpp and the self-filter test of filter_kernel.hpp,
// sixteen pixels at a time (AVX-512F; this file is compiled with -mavx512f and
// -ffp-contract=off, and is only called when the CPU supports AVX-512F).
#include "distance_kernel.hpp"
#include "filter_kernel.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>

#include <bit>
#include <cstring>

namespace setik::perception_detail {
namespace {
struct Avx512Ops {
  using V = __m512;
  using M = __mmask16;
  static constexpr int N = 16;
  static V set1(float x) { return _mm512_set1_ps(x); }
  static V load(const float* p) { return _mm512_loadu_ps(p); }
  static V loadPartial(const float* p, int n) { return _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << n) - 1), p); }
  static V add(V a, V b) { return _mm512_add_ps(a, b); }
  static V sub(V a, V b) { return _mm512_sub_ps(a, b); }
  static V mul(V a, V b) { return _mm512_mul_ps(a, b); }
  static V div(V a, V b) { return _mm512_div_ps(a, b); }
  static V max(V a, V b) { return _mm512_max_ps(a, b); }
  static V min(V a, V b) { return _mm512_min_ps(a, b); }
  static V select(M m, V a, V b) { return _mm512_mask_blend_ps(m, b, a); }
  static float hmin(V v) { return _mm512_reduce_min_ps(v); }
  static float hmax(V v) { return _mm512_reduce_max_ps(v); }
  static M gt(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OS); }
  static M ge(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OS); }
  static M le(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OS); }
  static M eq(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_EQ_OQ); }
  static M mand(M a, M b) { return static_cast<M>(a & b); }
  static M lt(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OS); }
  static M mandnot(M a, M b) { return static_cast<M>(~a & b); }
  static V zeroWhere(M m, V v) { return _mm512_maskz_mov_ps(static_cast<M>(~m), v); }
  static void store(float* p, V v) { _mm512_storeu_ps(p, v); }
  static void storePartial(float* p, V v, int n) { _mm512_mask_storeu_ps(p, static_cast<M>((1u << n) - 1), v); }
  static void storeMask(std::uint8_t* p, M m, int n) {
    const __m128i bytes = _mm512_cvtepi32_epi8(_mm512_maskz_set1_epi32(m, -1));  // 0xFF per set lane
    if (n == N) {
      _mm_storeu_si128(reinterpret_cast<__m128i*>(p), bytes);
    } else {
      alignas(16) std::uint8_t b[16];
      _mm_store_si128(reinterpret_cast<__m128i*>(b), bytes);
      std::memcpy(p, b, static_cast<std::size_t>(n));
    }
  }
  static unsigned bits(M m) { return m; }
  struct Counter {
    int n = 0;
    void add(M m) { n += std::popcount(static_cast<unsigned>(m)); }
    int total() const { return n; }
  };
};
}  // namespace

PixelCounts countRectAvx512(const float* d, const float* x, std::size_t stride, int rows, const DepthBounds& b, int ua,
                         int ub) {
  return countRect<Avx512Ops>(d, x, stride, rows, b, ua, ub);
}
PixelCounts scanRectAvx512(const ScanRect& rect, const DepthBounds& b, int ua, int ub, float thr) {
  return scanRect<Avx512Ops>(rect, b, ua, ub, thr);
}
void summarizeTilesAvx512(const float* d, const float* x, std::size_t stride, int cols, int rows, const DepthBounds& b,
                    DepthTiles::Summary* out) {
  summarizeTiles<Avx512Ops>(d, x, stride, cols, rows, b, out);
}

int filterRunAvx512(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub) {
  return filterRun<Avx512Ops>(in, virt, out, mask, t, ua, ub);
}

}  // namespace setik::perception_detail
#endif
