// The rectangle cast of cast_kernel.hpp, eight pixels at a time (AVX-512F; this file is compiled
// with -mavx512f and -ffp-contract=off, and is only called when the CPU supports AVX-512F).
#include "setik/simd_avx512.hpp"
#include "cast_kernel.hpp"

#if defined(__AVX512F__)
namespace setik::render_detail {
void castRectAvx512(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend) {
  castRect<simd::Avx512<double>>(k, image, ua, ub, va, vend);
}
}  // namespace setik::render_detail
#endif
