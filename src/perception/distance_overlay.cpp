#include "setik/perception/distance_overlay.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "setik/error.hpp"

namespace setik {

void writeDistanceOverlay(const std::string& path, const CameraModel& camera, const DepthImage& depth,
                          std::span<const std::string> names, std::span<const PointDistance> results) {
  if (depth.width != camera.width() || depth.height != camera.height())
    throw Error(path, "", "overlay: depth image size differs from the camera's");
  // Colour map over the valid depth range of the frame.
  float lo = 1e30f, hi = 0.0f;
  for (float z : depth.data)
    if (z > 0 && std::isfinite(z)) lo = std::min(lo, z), hi = std::max(hi, z);
  cv::Mat gray(depth.height, depth.width, CV_8UC1, cv::Scalar(0));
  cv::Mat valid(depth.height, depth.width, CV_8UC1, cv::Scalar(0));
  const float span = hi > lo ? hi - lo : 1.0f;
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      if (!(z > 0) || !std::isfinite(z)) continue;
      gray.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::lround(255.0f * (z - lo) / span));
      valid.at<std::uint8_t>(v, u) = 255;
    }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_JET);
  cv::Mat out(depth.height, depth.width, CV_8UC3, cv::Scalar(0, 0, 0));
  colour.copyTo(out, valid);
  const double scale = std::max(0.35, depth.width / 1200.0);
  const int radius = std::max(4, depth.width / 90);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PointDistance& r = results[i];
    const std::string name = i < names.size() ? names[i] : "p" + std::to_string(i);
    cv::Point p(-1, -1);
    Eigen::Vector2d uv;
    const bool have_p = camera.project(r.p_C_point, uv) && std::isfinite(uv.x());
    if (have_p) p = cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
    if (r.found) {
      const cv::Point o(r.u, r.v);
      if (have_p) cv::line(out, p, o, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      cv::circle(out, o, radius, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    }
    if (have_p) {
      cv::circle(out, p, radius, cv::Scalar(200, 200, 200), cv::FILLED, cv::LINE_AA);
      cv::circle(out, p, radius, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
      const std::string tag = "P" + std::to_string(i + 1);
      const cv::Point at(p.x + radius + 2, p.y - radius - 2);
      cv::putText(out, tag, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(out, tag, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    // Legend line, top left.
    char label[200];
    if (r.found) std::snprintf(label, sizeof label, "P%zu %s: d = %.3f m", i + 1, name.c_str(), r.distance_m);
    else std::snprintf(label, sizeof label, "P%zu %s: nothing within rho", i + 1, name.c_str());
    const cv::Point at(6, static_cast<int>(18 + i * 30 * scale / 0.5));
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
    cv::putText(out, label, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, out);
  } catch (const cv::Exception& e) {
    throw Error(path, "", "cannot write overlay PNG (" + e.msg + ")");
  }
  if (!ok) throw Error(path, "", "cannot write overlay PNG");
}

}  // namespace setik
