// Fuzz target: the 16-bit depth PNG loader must turn any file into a DepthImage or a
// setik::Error, with and without an expected camera size. The loader takes paths: each input
// is written to a per-process temporary file first.
#include <cstddef>
#include <cstdint>
#include <string>

#include "input_file.hpp"
#include "setik/error.hpp"
#include "setik/perception/depth_image.hpp"

using setik::fuzz::tempPath;
using setik::fuzz::writeFile;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = tempPath("depth", ".png");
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
