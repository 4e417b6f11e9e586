#pragma once
// Test support for camera calibration: camera images synthesized from textured planar quads
// (ArUco markers, ChArUco boards) at known poses. Every pixel's ray (distortion exact, from
// the camera's own per-pixel rays, bilinearly interpolated for sub-pixel samples) is
// intersected with each quad's plane and the texture is sampled (ss × ss samples per pixel);
// then a 0.5 px Gaussian blur and Gaussian noise. Independent of the detection and the solver.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "setik/camera.hpp"
#include "setik/perception/camera_calibration.hpp"
#include "setik/perception/marker_calibration.hpp"

namespace setik::test_support {

struct TexturedQuad {
  GrayImage texture;
  Eigen::Isometry3d X_CQ = Eigen::Isometry3d::Identity();  // quad frame Q in the camera frame
  // The texture covers x in [x0, x0 + width_m], y in [y_top - height_m, y_top] of the plane z = 0
  // of Q; texture row 0 is at y_top (y up, rows down).
  double x0 = 0, y_top = 0, width_m = 0, height_m = 0;
};

// A marker of side size_m centred on its frame M, with its white quiet zone (90 px of 360).
inline TexturedQuad markerQuad(int id, double size_m, const Eigen::Isometry3d& X_CM) {
  constexpr int kMarkerPx = 360, kQuietPx = 90;
  const double total = size_m * (kMarkerPx + 2.0 * kQuietPx) / kMarkerPx;
  return {generateMarkerImage(id, kMarkerPx, kQuietPx), X_CM, -total / 2, total / 2, total, total};
}

// A ChArUco board. OpenCV's board frame has its origin at the image's top-left corner, x along
// the rows, y down the columns, z into the board: the quad frame (y up, z out) is it turned
// by 180° about x.
inline TexturedQuad boardQuad(const CalibrationTarget& t, const Eigen::Isometry3d& X_C_board) {
  const double w = t.board_squares_x * t.board_square_m, h = t.board_squares_y * t.board_square_m;
  const Eigen::Isometry3d X_CQ = X_C_board * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  return {generateCharucoImage(t, 100), X_CQ, 0.0, 0.0, w, h};
}

inline GrayImage synthesize(const CameraModel& cam, const std::vector<TexturedQuad>& quads, std::mt19937& rng,
                            double noise = 2.0, int ss = 3) {
  cv::Mat img(cam.height(), cam.width(), CV_32F, cv::Scalar(0));
  std::vector<Eigen::Isometry3d> X_QC;
  for (const auto& q : quads) X_QC.push_back(q.X_CQ.inverse());
  for (int v = 0; v < cam.height(); ++v)
    for (int u = 0; u < cam.width(); ++u) {
      double acc = 0;
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const double uu = std::clamp(u - 0.5 + (sx + 0.5) / ss, 0.0, cam.width() - 1.0);
          const double vv = std::clamp(v - 0.5 + (sy + 0.5) / ss, 0.0, cam.height() - 1.0);
          const int u0 = std::min(static_cast<int>(uu), cam.width() - 2), v0 = std::min(static_cast<int>(vv), cam.height() - 2);
          const double a = uu - u0, b = vv - v0;
          auto lerp = [&](auto f) {
            return (1 - a) * (1 - b) * f(u0, v0) + a * (1 - b) * f(u0 + 1, v0) + (1 - a) * b * f(u0, v0 + 1) +
                   a * b * f(u0 + 1, v0 + 1);
          };
          const Eigen::Vector3d ray(lerp([&](int x, int y) { return cam.rayX(x, y); }),
                                    lerp([&](int x, int y) { return cam.rayY(x, y); }), 1.0);
          double value = 110, best_t = 1e30;  // grey background
          for (std::size_t k = 0; k < quads.size(); ++k) {
            const TexturedQuad& q = quads[k];
            const Eigen::Vector3d o = X_QC[k].translation(), d = X_QC[k].linear() * ray;
            if (std::abs(d.z()) < 1e-12) continue;
            const double t = -o.z() / d.z();
            if (!(t > 0) || t >= best_t) continue;
            const Eigen::Vector3d p = o + t * d;
            const double tu = (p.x() - q.x0) / q.width_m * q.texture.width - 0.5;
            const double tv = (q.y_top - p.y()) / q.height_m * q.texture.height - 0.5;
            const int iu = static_cast<int>(std::lround(tu)), iv = static_cast<int>(std::lround(tv));
            if (iu < 0 || iv < 0 || iu >= q.texture.width || iv >= q.texture.height) continue;
            best_t = t;
            value = 30 + 0.8 * q.texture.at(iu, iv);
          }
          acc += value;
        }
      img.at<float>(v, u) = static_cast<float>(acc / (ss * ss));
    }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.5);
  std::normal_distribution<double> n(0, noise);
  GrayImage out(cam.width(), cam.height());
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      out.at(u, v) = static_cast<std::uint8_t>(std::clamp(img.at<float>(v, u) + n(rng), 0.0, 255.0));
  return out;
}

// Writes `image` as an 8-bit PNG (for the tests that hand an image to the setik program).
inline void writePng(const GrayImage& image, const std::filesystem::path& path) {
  const cv::Mat m(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data.data()));
  cv::imwrite(path.string(), m);
}

}  // namespace setik::test_support
