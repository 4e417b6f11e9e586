// The rectangle cast of cast_kernel.hpp, eight pixels at a time (AVX-512F; this file is compiled
// with -mavx512f and -ffp-contract=off, and is only called when the CPU supports AVX-512F).
#include "cast_kernel.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>

namespace setik::render_detail {
namespace {
struct Avx512Ops {
  using V = __m512d;
  using M = __mmask8;
  static constexpr int N = 8;
  static V set1(double x) { return _mm512_set1_pd(x); }
  static V load(const double* p) { return _mm512_loadu_pd(p); }
  static V loadPartial(const double* p, int n) { return _mm512_maskz_loadu_pd(static_cast<__mmask8>((1 << n) - 1), p); }
  static V add(V a, V b) { return _mm512_add_pd(a, b); }
  static V sub(V a, V b) { return _mm512_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm512_mul_pd(a, b); }
  static V div(V a, V b) { return _mm512_div_pd(a, b); }
  static V sqrt(V a) { return _mm512_sqrt_pd(a); }
  static M lt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OS); }
  static M gt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OS); }
  static M ge(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OS); }
  static M eq(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ); }
  static M unord(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_UNORD_Q); }
  static M none() { return 0; }
  static M mor(M a, M b) { return static_cast<M>(a | b); }
  static M mnot(M a) { return static_cast<M>(~a); }
  static M mandnot(M a, M b) { return static_cast<M>(~a & b); }
  static V select(M m, V p, V q) { return _mm512_mask_blend_pd(m, q, p); }
  static int bits(M m) { return m; }
  static void storeFloats(float* z, V t) { _mm256_store_ps(z, _mm512_cvtpd_ps(t)); }
};
}  // namespace

void castRectAvx512(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend) {
  castRect<Avx512Ops>(k, image, ua, ub, va, vend);
}

}  // namespace setik::render_detail
#endif
