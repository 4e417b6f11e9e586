// The rectangle cast of cast_kernel.hpp, four pixels at a time (AVX; this file is compiled with
// -mavx and -ffp-contract=off, and is only called when the CPU supports AVX).
#include "cast_kernel.hpp"

#if defined(__AVX__)
#include <immintrin.h>

namespace setik::render_detail {
namespace {
struct AvxOps {
  using V = __m256d;
  using M = __m256d;
  static constexpr int N = 4;
  static V set1(double x) { return _mm256_set1_pd(x); }
  static V load(const double* p) { return _mm256_loadu_pd(p); }
  static V loadPartial(const double* p, int n) {
    return _mm256_maskload_pd(p, _mm256_set_epi64x(n > 3 ? -1 : 0, n > 2 ? -1 : 0, n > 1 ? -1 : 0, -1));
  }
  static V add(V a, V b) { return _mm256_add_pd(a, b); }
  static V sub(V a, V b) { return _mm256_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm256_mul_pd(a, b); }
  static V div(V a, V b) { return _mm256_div_pd(a, b); }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }
  static M lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OS); }
  static M gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OS); }
  static M ge(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OS); }
  static M eq(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
  static M unord(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_UNORD_Q); }
  static M none() { return _mm256_setzero_pd(); }
  static M mor(M a, M b) { return _mm256_or_pd(a, b); }
  static M mnot(M a) { return _mm256_xor_pd(a, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))); }
  static M mandnot(M a, M b) { return _mm256_andnot_pd(a, b); }
  // Not _mm256_blendv_pd: GCC 12 turns a blend on a comparison into one branch per lane here.
  static V select(M m, V p, V q) { return _mm256_or_pd(_mm256_and_pd(m, p), _mm256_andnot_pd(m, q)); }
  static int bits(M m) { return _mm256_movemask_pd(m); }
  static void storeFloats(float* z, V t) { _mm_store_ps(z, _mm256_cvtpd_ps(t)); }
};
}  // namespace

void castRectAvx(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend) {
  castRect<AvxOps>(k, image, ua, ub, va, vend);
}

}  // namespace setik::render_detail
#endif
