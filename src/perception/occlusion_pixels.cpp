// The per-pixel kernels of an occlusion map's frame: the frame's depth discontinuities, the
// level-0 classification of its pixels, and the 2×2 minimum the pyramid's levels are built
// with. Several pixels at a time at the instruction set in use (the SIMD parts in
// occlusion_map_internal.hpp: SSE2 here, AVX and AVX-512 in kernels_avx*.cpp), then the scalar
// loop; all give the same results.
#include <algorithm>
#include <cmath>

#include "setik/simd_sse2.hpp"
#include "occlusion_map_internal.hpp"
#include "setik/simd.hpp"

namespace setik::occlusion_detail {

namespace {
// The SIMD parts of `level` this build has (none: the scalar loops do every pixel).
OcclusionKernels occlusionKernels([[maybe_unused]] SimdLevel level) {
#if defined(SETIK_X86_DISPATCH)
  if (level == SimdLevel::Avx512) return occlusionKernelsAvx512();
  if (level == SimdLevel::Avx) return occlusionKernelsAvx();
#endif
#if defined(__SSE2__)
  return occlusionKernelsOf<simd::Sse2<float>>();
#else
  return {[](const float*, const float*, const float*, const float*, float*, int) { return 0; },
          [](const float*, std::uint8_t*, int, float, float, float, float) { return 1; },  // from column 1
          [](const float*, const std::uint8_t*, const float*, const std::uint8_t*, std::size_t, float, float, float,
             float, float*, float*, std::uint8_t*, std::uint8_t*) { return std::size_t{0}; }};
#endif
}
}  // namespace

void min4(const float* a, const float* b, const float* c, const float* d, float* out, int n) {
  for (int x = occlusionKernels(simdLevel()).min4(a, b, c, d, out, n); x < n; ++x)
    out[x] = std::min(std::min(a[x], b[x]), std::min(c[x], d[x]));
}

void markEdges(const float* d, std::uint8_t* edge, int w, int h, float lo, float hi, float tol0, float tol1) {
  auto valid = [&](float z) { return z > lo && z <= hi; };  // false for NaN
  auto scalar = [&](int u, int v) {
    const std::size_t p = static_cast<std::size_t>(v) * w + u;
    const float z = d[p];
    bool e = false;
    if (valid(z)) {
      const float tol = tol0 + tol1 * z;
      auto differs = [&](std::size_t q) { return valid(d[q]) && std::abs(z - d[q]) > tol; };
      e = (u > 0 && differs(p - 1)) || (u + 1 < w && differs(p + 1)) || (v > 0 && differs(p - w)) ||
          (v + 1 < h && differs(p + w));
    }
    edge[p] = e ? 1 : 0;
  };
  const EdgeGroupsFn groups = occlusionKernels(simdLevel()).edges;
  for (int v = 0; v < h; ++v) {
    int u = 0;
    if (v > 0 && v + 1 < h) {
      scalar(0, v);
      const std::size_t row = static_cast<std::size_t>(v) * w;
      u = groups(d + row, edge + row, w, lo, hi, tol0, tol1);
    }
    for (; u < w; ++u) scalar(u, v);
  }
}

// Level 0: each pixel's measured depth (0 = none) and whether it is foreground. The static
// depth follows the surface a pixel sees: its first return, then a running mean of the
// returns within the tolerance (noise: a running max would drift up by the extremes of the
// noise, and the next ordinary return would look nearer), and jumps to a return farther by
// more (what stood in front has gone). A return nearer by more is foreground. Except along
// this frame's depth discontinuities (a return that differs from a 4-neighbour's by more
// than the tolerance, markEdges): there a time-of-flight pixel mixes the two surfaces (a flying
// pixel, anywhere between the near and the far depth), so its return neither moves the static
// depth (a mixed return farther than the near surface would push it back, and the near
// surface's ordinary returns would then look nearer for good) nor counts as foreground (a
// mixed return nearer than the far surface is no person). What is lost: a person's
// silhouette pixels, and a person thinner than three pixels (the distances, which see every
// return, still have them).
void classifyPixels(const float* depth, const std::uint8_t* robot_px, const float* arm_depth, const std::uint8_t* edge,
                    std::size_t pixels, float lo, float hi, float tol0, float tol1, float* md, float* st,
                    std::uint8_t* raw_fg, std::uint8_t* rb0) {
  const std::size_t p0 = occlusionKernels(simdLevel())
                            .classify(depth, robot_px, arm_depth, edge, pixels, lo, hi, tol0, tol1, md, st, raw_fg, rb0);
  for (std::size_t p = p0; p < pixels; ++p) {
    const float d = depth[p];
    const bool valid = std::isfinite(d) && d > lo && d <= hi;
    const bool robot = robot_px && robot_px[p] != 0;
    const float s = st[p];
    const float tol = tol0 + tol1 * s;
    // A ray without a return is free up to the range (nothing in front returned either; what
    // stood there has gone: the static depth is forgotten); a robot pixel without a return
    // is free up to the arm's (inflated) surface. Surfaces that return nothing (black
    // clothing at a distance) are invisible here as they are to the distances; a camera
    // blocked or covered is the unknown-space monitor's (own pixel, lost returns).
    const float arm = arm_depth ? arm_depth[p] : 0.0f;
    md[p] = valid ? d : robot ? (arm > 0.0f ? arm : 0.0f) : hi;
    rb0[p] = robot ? 1 : 0;
    const bool jump = s == 0.0f || d > s + tol;  // the first return, or a farther surface
    const bool within = d >= s - tol;            // the same surface: the running mean
    const float mean = s + 0.1f * (d - s);
    const bool mixed = edge[p] != 0;
    st[p] = robot ? s : !valid ? 0.0f : mixed ? s : jump ? d : within ? mean : s;
    raw_fg[p] = !robot && !mixed && valid && !jump && !within ? 1 : 0;  // nearer by more: foreground
  }
}

}  // namespace setik::occlusion_detail
