#pragma once
// What the SIMD kernels of every instruction set share, over a level's wrapper (Ops: Sse2<S>,
// Avx<S> or Avx512<S> of simd_sse2.hpp, simd_avx.hpp, simd_avx512.hpp, for S = float or double lanes). A
// level's wrapper provides, with the same names at every level:
//   V (N lanes of S), M (N lane flags), N; set1, load, loadPartial(p, n) (p[0..n) in the first n
//   lanes and 0 in the others, n < N, reading nothing past them); add, sub, mul, div; the
//   ordered comparisons lt, gt, ge, eq, giving M; none, mor, mandnot(a, b) = ¬a ∧ b,
//   select(m, a, b) = m ? a : b, bits(m) (lane j → bit j);
//   float lanes also: le; store, storePartial(p, v, n) (the first n lanes); min, max
//   (min(a, b) = a < b ? a : b, max(a, b) = a > b ? a : b), abs; mand, zeroWhere(m, v) =
//   m ? 0 : v; hmin, hmax (over the lanes); storeMask(p, m, n, one) (n bytes: `one` where m,
//   else 0); maskFromBytes(p) (N bytes: lane j set where p[j] != 0); Counter (add(m) counts the
//   set lanes of m, total() returns the count);
//   double lanes also: unord (either is NaN), mnot, sqrt, storeFloats(z, v) (N floats, rounded
//   as static_cast<float>).
// Every operation is the IEEE one, element by element, so a kernel that performs the same
// operations in the same order gives the same bits at every level (the AVX and AVX-512 files
// are compiled with -ffp-contract=off: no fused multiply-add). Everything here and in the
// wrappers has internal linkage, so that each translation unit, compiled with its own -m flags,
// keeps its own copy. These headers serve the library's own kernels (render and perception);
// they are public only so that every layer reaches them through the core's include path.
#include <bit>
#include <cstdint>

namespace setik::simd {
namespace {

// The number of set bits, without a library call where the popcnt instruction is not enabled.
inline int countBits(unsigned x) {
#if defined(__POPCNT__)
  return std::popcount(x);
#else
  x = x - ((x >> 1) & 0x55555555u);
  x = (x & 0x33333333u) + ((x >> 2) & 0x33333333u);
  return static_cast<int>((((x + (x >> 4)) & 0x0F0F0F0Fu) * 0x01010101u) >> 24);
#endif
}

// The element-wise IEEE arithmetic of every level: the operators of GCC's vector types
// (__m128, __m256d, __m512, ...), which are what the intrinsics _mm_add_ps, _mm256_mul_pd, ...
// are defined as.
struct Arithmetic {
  template <class V>
  static V add(V a, V b) { return a + b; }
  template <class V>
  static V sub(V a, V b) { return a - b; }
  template <class V>
  static V mul(V a, V b) { return a * b; }
  template <class V>
  static V div(V a, V b) { return a / b; }
};

// The ordered comparisons of the levels whose lane flags are a vector of the lanes' own type,
// all ones where true (SSE2, AVX): the operators of GCC's vector types, compiled to the
// comparison instructions (<, <=, >, >= signalling on NaN, == quiet, as _CMP_LT_OS, ...,
// _CMP_EQ_OQ).
struct VectorComparisons {
  template <class V>
  static V lt(V a, V b) { return (V)(a < b); }
  template <class V>
  static V le(V a, V b) { return (V)(a <= b); }
  template <class V>
  static V gt(V a, V b) { return (V)(a > b); }
  template <class V>
  static V ge(V a, V b) { return (V)(a >= b); }
  template <class V>
  static V eq(V a, V b) { return (V)(a == b); }
};

// The n <= N elements at p: a whole group, or the partial last one.
template <class Ops, class S>
typename Ops::V loadUpTo(const S* p, int n) {
  return n == Ops::N ? Ops::load(p) : Ops::loadPartial(p, n);
}

// Stores the first n <= N lanes of v at p.
template <class Ops, class S>
void storeUpTo(S* p, typename Ops::V v, int n) {
  if (n == Ops::N) {
    Ops::store(p, v);
  } else {
    Ops::storePartial(p, v, n);
  }
}

// A Counter that adds the set bits of each group's flags (the levels without a cheaper
// lane-wise sum).
template <class Ops>
struct BitCounter {
  int n = 0;
  void add(typename Ops::M m) { n += countBits(Ops::bits(m)); }
  int total() const { return n; }
};

}  // namespace
}  // namespace setik::simd
