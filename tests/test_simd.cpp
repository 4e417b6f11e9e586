// The vector instruction set in use: detected as the CPU reports it (Linux: /proc/cpuinfo's
// flags, read independently of the compiler's CPU detection), and setSimdLevel() capped to it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "setik/simd.hpp"

using namespace setik;

namespace {
// The flags of the first processor in /proc/cpuinfo, as " flag1 flag2 ... " (empty if absent).
std::string cpuFlags() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("flags", 0) == 0) return " " + line.substr(line.find(':') + 1) + " ";
  return {};
}
}  // namespace

TEST(Simd, DetectsWhatTheCpuReports) {
#if defined(__x86_64__)
  const std::string flags = cpuFlags();
  if (flags.empty()) GTEST_SKIP() << "no /proc/cpuinfo";
  const SimdLevel expected = flags.find(" avx512f ") != std::string::npos ? SimdLevel::Avx512
                             : flags.find(" avx ") != std::string::npos   ? SimdLevel::Avx
                                                                          : SimdLevel::Sse2;
  EXPECT_EQ(simdSupported(), expected) << "cpu flags:" << flags;
#else
  EXPECT_EQ(simdSupported(), SimdLevel::Sse2);
#endif
}

TEST(Simd, SetLevelIsCappedToTheSupportedOne) {
  const SimdLevel before = simdLevel();
  EXPECT_EQ(setSimdLevel(SimdLevel::Sse2), SimdLevel::Sse2);
  EXPECT_EQ(simdLevel(), SimdLevel::Sse2);
  EXPECT_EQ(setSimdLevel(SimdLevel::Avx512), simdSupported());
  EXPECT_EQ(simdLevel(), simdSupported());
  setSimdLevel(before);
  EXPECT_STREQ(toString(SimdLevel::Avx), "avx");
}
