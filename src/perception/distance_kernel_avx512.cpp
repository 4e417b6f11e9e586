// The distance loops of distance_kernel.hpp, sixteen pixels at a time (AVX-512F; this file is
// compiled with -mavx512f and -ffp-contract=off, and is only called when the CPU supports it).
#include "distance_kernel.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>

#include <bit>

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
  static M gt(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OS); }
  static M ge(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OS); }
  static M le(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OS); }
  static M eq(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_EQ_OQ); }
  static M mand(M a, M b) { return static_cast<M>(a & b); }
  static unsigned bits(M m) { return m; }
  struct Counter {
    int n = 0;
    void add(M m) { n += std::popcount(static_cast<unsigned>(m)); }
    int total() const { return n; }
  };
};
}  // namespace

RowCounts countRunAvx512(const float* d, const float* x, const DepthBounds& b, int ua, int ub) {
  return countRun<Avx512Ops>(d, x, b, ua, ub);
}
RowCounts scanRunAvx512(const ScanRow& row, const DepthBounds& b, int ua, int ub, float thr) {
  return scanRun<Avx512Ops>(row, b, ua, ub, thr);
}

}  // namespace setik::perception_detail
#endif
