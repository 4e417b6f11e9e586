// The distance loops of distance_kernel.hpp, the self-filter test of filter_kernel.hpp and the
// occlusion map's pixel kernels (occlusion_map_internal.hpp), sixteen pixels at a time
// (AVX-512F; this file is compiled with -mavx512f and -ffp-contract=off, and is only
// called when the CPU supports AVX-512F).
#include "setik/simd_avx512.hpp"
#include "distance_kernel.hpp"
#include "filter_kernel.hpp"
#include "occlusion_map_internal.hpp"

#if defined(__AVX512F__)
namespace setik::perception_detail {
DistanceKernels distanceKernelsAvx512() { return distanceKernelsOf<simd::Avx512<float>>(); }

int filterRunAvx512(const float* in, const float* virt, float* out, std::uint8_t* mask, float t, int ua, int ub) {
  return filterRun<simd::Avx512<float>>(in, virt, out, mask, t, ua, ub);
}
}  // namespace setik::perception_detail

namespace setik::occlusion_detail {
OcclusionKernels occlusionKernelsAvx512() { return occlusionKernelsOf<simd::Avx512<float>>(); }
}  // namespace setik::occlusion_detail
#endif
