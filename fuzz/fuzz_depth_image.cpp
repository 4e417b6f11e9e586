// Fuzz target: the 16-bit depth PNG loader must turn any file into a DepthImage or a
// setik::Error, with and without an expected camera size. The loader takes paths: each input
// is written to a per-process temporary file first.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "setik/error.hpp"
#include "setik/perception/depth_image.hpp"

namespace {
bool writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/setik_fuzz_depth_" + std::to_string(::getpid()) + ".png";
  static const setik::CameraModel cam(64, 48, 50, 50, 32, 24, {}, "fuzz_camera");
  if (!writeFile(path, data, size)) return 0;
  try {
    const setik::DepthImage d = setik::loadDepthPng(path);
    double sum = 0;
    for (float v : d.data) sum += v;  // touch every pixel
    (void)sum;
  } catch (const setik::Error&) {
  }
  try {
    setik::DepthLoadOptions o;
    o.depth_shift_mm = 17.0;
    (void)setik::loadDepthPng(path, &cam, o);
  } catch (const setik::Error&) {
  }
  return 0;
}
