#include "setik/sim/overlay.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "setik/error.hpp"

namespace setik::sim {

void writeOverlayPng(const std::string& path, const ClosestFrame& f) {
  if (!f.valid) throw Error(path, "", "no frame to draw");
  const int W = f.filtered.width, H = f.filtered.height;
  cv::Mat depth(H, W, CV_32F, const_cast<float*>(f.filtered.data.data()));
  // Depth 0.5..4.5 m -> 255..0 (near is bright), invalid pixels black.
  cv::Mat gray;
  depth.convertTo(gray, CV_8U, -255.0 / 4.0, 255.0 * 4.5 / 4.0);
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_VIRIDIS);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      if (!(f.filtered.at(u, v) > 0.0f)) colour.at<cv::Vec3b>(v, u) = {0, 0, 0};
      if (!f.robot_mask.empty() && f.robot_mask.at(u, v)) colour.at<cv::Vec3b>(v, u) = {70, 70, 90};
    }
  cv::Mat big;
  const int scale = 2;
  cv::resize(colour, big, cv::Size(W * scale, H * scale), 0, 0, cv::INTER_NEAREST);
  for (std::size_t i = 0; i < f.names.size(); ++i) {
    const Eigen::Vector2d& p = f.point_px[i];
    const Eigen::Vector2d& o = f.closest_px[i];
    if (!std::isfinite(p.x())) continue;
    const cv::Point P(static_cast<int>(std::lround(p.x() * scale)), static_cast<int>(std::lround(p.y() * scale)));
    if (std::isfinite(o.x())) {
      const cv::Point O(static_cast<int>(std::lround(o.x() * scale)), static_cast<int>(std::lround(o.y() * scale)));
      cv::line(big, P, O, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      cv::circle(big, O, 7, cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    }
    cv::circle(big, P, 7, cv::Scalar(200, 200, 200), cv::FILLED, cv::LINE_AA);
    char label[128];
    if (std::isfinite(f.distance_m[i])) std::snprintf(label, sizeof label, "%s: %.3f m", f.names[i].c_str(), f.distance_m[i]);
    else std::snprintf(label, sizeof label, "%s: none within rho", f.names[i].c_str());
    cv::putText(big, label, P + cv::Point(10, -10), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  char title[128];
  std::snprintf(title, sizeof title, "filtered depth, camera %d, t = %.2f s (closest approach)", f.camera, f.t_s);
  cv::putText(big, title, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  bool ok = false;
  try {
    ok = cv::imwrite(path, big);
  } catch (const cv::Exception& e) {
    throw Error(path, "", std::string("cannot be written: ") + e.what());
  }
  if (!ok) throw Error(path, "", "cannot be written");
}

}  // namespace setik::sim
