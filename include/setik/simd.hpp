#pragma once
// The x86 vector instruction set setik's inner loops use (ray casting of cylinders and boxes,
// the self-filter's per-pixel test, the depth-space distance scan, the occlusion map's pixel
// classification and pyramid). The results do not depend on it: every level performs the
// same IEEE operations in the same order, only more pixels at a time, so images and distances
// are bit-identical across levels (the tests compare them). By default the widest level the
// CPU supports is used; the environment variable SETIK_SIMD=sse2|avx|avx512 (read once, at the
// first use) or setSimdLevel() choose a narrower one. On other architectures the level is Sse2
// in name only: the portable scalar code runs.
namespace setik {

enum class SimdLevel { Sse2 = 0, Avx = 1, Avx512 = 2 };

// The widest level this CPU (and build) supports.
SimdLevel simdSupported();
// The level in use.
SimdLevel simdLevel();
// Use `level`, capped to simdSupported(); returns the level now in use. Thread-safe; takes
// effect at the next frame.
SimdLevel setSimdLevel(SimdLevel level);
const char* toString(SimdLevel level);

}  // namespace setik
