// The rectangle cast of cast_kernel.hpp, four pixels at a time (AVX; this file is compiled with
// -mavx and -ffp-contract=off, and is only called when the CPU supports AVX).
#include "setik/simd_avx.hpp"
#include "cast_kernel.hpp"

#if defined(__AVX__)
namespace setik::render_detail {
void castRectAvx(const CastConstants& k, const CastImage& image, int ua, int ub, int va, int vend) {
  castRect<simd::Avx<double>>(k, image, ua, ub, va, vend);
}
}  // namespace setik::render_detail
#endif
