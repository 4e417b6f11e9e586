#include "setik/perception/depth_image.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "setik/error.hpp"

namespace setik {

DepthImage loadDepthPng(const std::string& path, const CameraModel* expected, DepthLoadOptions options) {
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "", "cannot open depth image");
  }
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Error(path, "", "cannot decode depth image (" + e.msg + ")");
  }
  if (m.empty()) throw Error(path, "", "cannot decode depth image (not an image, or truncated)");
  if (m.channels() != 1)
    throw Error(path, "", "depth image must be single-channel, got " + std::to_string(m.channels()) +
                              " channels (a colour image?)");
  if (m.depth() == CV_8U || m.depth() == CV_8S)
    throw Error(path, "", "depth image is 8-bit; expected 16-bit millimetres");
  if (m.depth() != CV_16U) throw Error(path, "", "depth image must be unsigned 16-bit millimetres");
  if (expected && (m.cols != expected->width() || m.rows != expected->height()))
    throw Error(path, "", "depth image is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                              " but the camera intrinsics (" + expected->source() + ") are " +
                              std::to_string(expected->width()) + "x" + std::to_string(expected->height()));
  if (!std::isfinite(options.depth_shift_mm)) throw Error(path, "depth_shift_mm", "must be finite");
  DepthImage out(m.cols, m.rows, 0.0f);
  for (int v = 0; v < m.rows; ++v) {
    const std::uint16_t* src = m.ptr<std::uint16_t>(v);
    float* dst = out.row(v);
    for (int u = 0; u < m.cols; ++u) {
      if (src[u] == 0) continue;
      const double mm = src[u] + options.depth_shift_mm;
      dst[u] = mm > 0 ? static_cast<float>(mm * 1e-3) : 0.0f;
    }
  }
  return out;
}

void writeDepthPng(const std::string& path, const DepthImage& depth) {
  if (depth.empty()) throw Error(path, "", "empty depth image");
  cv::Mat m(depth.height, depth.width, CV_16UC1);
  for (int v = 0; v < depth.height; ++v) {
    const float* src = depth.row(v);
    std::uint16_t* dst = m.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.width; ++u) {
      const double mm = std::round(static_cast<double>(src[u]) * 1000.0);
      dst[u] = (mm > 0 && mm <= 65535.0) ? static_cast<std::uint16_t>(mm) : 0;
    }
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw Error(path, "", "cannot write PNG (" + e.msg + ")");
  }
  if (!ok) throw Error(path, "", "cannot write PNG");
}

void writeMaskPng(const std::string& path, const MaskImage& mask) {
  if (mask.empty()) throw Error(path, "", "empty mask");
  cv::Mat m(mask.height, mask.width, CV_8UC1, const_cast<std::uint8_t*>(mask.data.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw Error(path, "", "cannot write PNG (" + e.msg + ")");
  }
  if (!ok) throw Error(path, "", "cannot write PNG");
}

}  // namespace setik
