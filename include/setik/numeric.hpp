#pragma once
// Small numeric helpers every layer uses: +infinity and a quiet NaN as constants, and the splitmix64 mixer that
// derives independent, reproducible seeds and noise keys from a seed and indices.
#include <cstdint>
#include <limits>

namespace setik {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// splitmix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer; consecutive inputs give
// statistically independent outputs.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace setik
