// The distance loops of distance_kernel.hpp and the self-filter test of filter_kernel.hpp,
// eight pixels at a time (AVX; this file is compiled with -mavx and -ffp-contract=off, and
// is only called when the CPU supports AVX).
#include "distance_kernel.hpp"
#include "filter_kernel.hpp"

#if defined(__AVX__)
#include <immintrin.h>

#include <bit>
#include <cstring>

namespace setik::perception_detail {
namespace {
struct AvxOps {
  using V = __m256;
  using M = __m256;
  static constexpr int N = 8;
  static V set1(float x) { return _mm256_set1_ps(x); }
  static V load(const float* p) { return _mm256_loadu_ps(p); }
  static V loadPartial(const float* p, int n) {
    const auto lane = [n](int j) { return j < n ? -1 : 0; };
    return _mm256_maskload_ps(p, _mm256_setr_epi32(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7)));
  }
  static V add(V a, V b) { return _mm256_add_ps(a, b); }
  static V sub(V a, V b) { return _mm256_sub_ps(a, b); }
  static V mul(V a, V b) { return _mm256_mul_ps(a, b); }
  static V div(V a, V b) { return _mm256_div_ps(a, b); }
  static V max(V a, V b) { return _mm256_max_ps(a, b); }
  static V min(V a, V b) { return _mm256_min_ps(a, b); }
  static V select(M m, V a, V b) { return _mm256_or_ps(_mm256_and_ps(m, a), _mm256_andnot_ps(m, b)); }
  static float hmin(V v) {
    __m128 h = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    h = _mm_min_ps(h, _mm_shuffle_ps(h, h, 0x4E));
    return _mm_cvtss_f32(_mm_min_ps(h, _mm_shuffle_ps(h, h, 0xB1)));
  }
  static float hmax(V v) {
    __m128 h = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    h = _mm_max_ps(h, _mm_shuffle_ps(h, h, 0x4E));
    return _mm_cvtss_f32(_mm_max_ps(h, _mm_shuffle_ps(h, h, 0xB1)));
  }
  static M gt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GT_OS); }
  static M ge(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GE_OS); }
  static M le(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LE_OS); }
  static M eq(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_EQ_OQ); }
  static M mand(M a, M b) { return _mm256_and_ps(a, b); }
  static M lt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LT_OS); }
  static M mandnot(M a, M b) { return _mm256_andnot_ps(a, b); }
  static V zeroWhere(M m, V v) { return _mm256_andnot_ps(m, v); }
  static void store(float* p, V v) { _mm256_storeu_ps(p, v); }
  static __m256i lanes(int n) {
    const auto lane = [n](int j) { return j < n ? -1 : 0; };
    return _mm256_setr_epi32(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7));
  }
  static void storePartial(float* p, V v, int n) { _mm256_maskstore_ps(p, lanes(n), v); }
  static void storeMask(std::uint8_t* p, M m, int n) {
    const __m128i m16 = _mm_packs_epi32(_mm_castps_si128(_mm256_castps256_ps128(m)),
                                        _mm_castps_si128(_mm256_extractf128_ps(m, 1)));
    const long long bytes = _mm_cvtsi128_si64(_mm_packs_epi16(m16, m16));  // 0xFF per set lane
    std::memcpy(p, &bytes, static_cast<std::size_t>(n));
  }
  static unsigned bits(M m) { return static_cast<unsigned>(_mm256_movemask_ps(m)); }
  struct Counter {
    int n = 0;
    void add(M m) { n += std::popcount(bits(m)); }
    int total() const { return n; }
  };
};
}  // namespace

PixelCounts countRectAvx(const float* d, const float* x, std::size_t stride, int rows, const DepthBounds& b, int ua,
                         int ub) {
  return countRect<AvxOps>(d, x, stride, rows, b, ua, ub);
}
PixelCounts scanRectAvx(const ScanRect& rect, const DepthBounds& b, int ua, int ub, float thr) {
  return scanRect<AvxOps>(rect, b, ua, ub, thr);
}
void summarizeTilesAvx(const float* d, const float* x, std::size_t stride, int cols, int rows, const DepthBounds& b,
                    DepthTiles::Summary* out) {
  summarizeTiles<AvxOps>(d, x, stride, cols, rows, b, out);
}

int filterRunAvx(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub) {
  return filterRun<AvxOps>(in, virt, out, mask, t, ua, ub);
}

}  // namespace setik::perception_detail
#endif
