// Fuzz target: the camera_info loaders (ROS camera_info YAML, iai_kinect2 OpenCV YAML) must turn
// any file into a CameraModel or a setik::Error. The loaders take paths: each input is written
// to a per-process temporary file first.
#include <cstddef>
#include <cstdint>
#include <string>

#include "input_file.hpp"
#include "setik/error.hpp"
#include "setik/perception/camera_info.hpp"

using setik::fuzz::tempPath;
using setik::fuzz::writeFile;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = tempPath("camera_info", ".yaml");
  if (!writeFile(path, data, size)) return 0;
  try {
    const setik::CameraModel cam = setik::loadCameraModel(path);
    Eigen::Vector2d uv;
    (void)cam.project(Eigen::Vector3d(0.1, -0.2, 1.5), uv);
    (void)cam.backproject(cam.width() / 2, cam.height() / 2, 1.0);
  } catch (const setik::Error&) {
  }
  try {
    (void)setik::loadKinect2DepthShift(path);
  } catch (const setik::Error&) {
  }
  return 0;
}
