#include "setik/simd.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>

namespace setik {

namespace {
// The levels' names, in the order of SimdLevel (toString(), SETIK_SIMD).
constexpr const char* kSimdNames[] = {"sse2", "avx", "avx512"};

SimdLevel detect() {
#if defined(SETIK_X86_DISPATCH)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return SimdLevel::Avx512;
  if (__builtin_cpu_supports("avx")) return SimdLevel::Avx;
#endif
  return SimdLevel::Sse2;
}

SimdLevel capped(SimdLevel level) { return level < simdSupported() ? level : simdSupported(); }

// The level at the first use: the supported one, or SETIK_SIMD's. An unknown name is reported
// on stderr and the supported level used (the results are the same at every level).
SimdLevel initial() {
  const char* env = std::getenv("SETIK_SIMD");
  if (!env || !*env) return simdSupported();
  for (std::size_t i = 0; i < std::size(kSimdNames); ++i)
    if (!std::strcmp(env, kSimdNames[i])) return capped(static_cast<SimdLevel>(i));
  std::fprintf(stderr, "setik: SETIK_SIMD=%s is not one of sse2, avx, avx512; using %s\n", env,
               toString(simdSupported()));
  return simdSupported();
}

std::atomic<int>& current() {
  static std::atomic<int> level{static_cast<int>(initial())};
  return level;
}
}  // namespace

SimdLevel simdSupported() {
  static const SimdLevel supported = detect();
  return supported;
}

SimdLevel simdLevel() { return static_cast<SimdLevel>(current().load(std::memory_order_relaxed)); }

SimdLevel setSimdLevel(SimdLevel level) {
  const SimdLevel l = capped(level);
  current().store(static_cast<int>(l), std::memory_order_relaxed);
  return l;
}

const char* toString(SimdLevel level) {
  const auto i = static_cast<std::size_t>(level);
  return i < std::size(kSimdNames) ? kSimdNames[i] : "?";
}

}  // namespace setik
