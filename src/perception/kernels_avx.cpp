// The distance loops of distance_kernel.hpp, the self-filter test of filter_kernel.hpp and the
// occlusion map's pixel kernels (occlusion_map_internal.hpp), eight pixels at a time
// (AVX; this file is compiled with -mavx and -ffp-contract=off, and is only called when
// the CPU supports AVX).
#include "setik/simd_avx.hpp"
#include "distance_kernel.hpp"
#include "filter_kernel.hpp"
#include "occlusion_map_internal.hpp"

#if defined(__AVX__)
namespace setik::perception_detail {
DistanceKernels distanceKernelsAvx() { return distanceKernelsOf<simd::Avx<float>>(); }

int filterRunAvx(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub) {
  return filterRun<simd::Avx<float>>(in, virt, out, mask, t, ua, ub);
}
}  // namespace setik::perception_detail

namespace setik::occlusion_detail {
OcclusionKernels occlusionKernelsAvx() { return occlusionKernelsOf<simd::Avx<float>>(); }
}  // namespace setik::occlusion_detail
#endif
