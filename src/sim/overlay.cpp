#include "setik/sim/overlay.hpp"

#include <cstdio>
#include <limits>

#include "setik/error.hpp"
#include "setik/camera.hpp"
#include "setik/numeric.hpp"
#include "setik/perception/distance_overlay.hpp"

namespace setik::sim {


void captureClosestFrame(const DepthCameraSensor& s, int c, double t_s, const std::vector<std::string>& names,
                         ClosestFrame& closest) {
  const CameraModel& cam = s.camera();
  closest.valid = true;
  closest.t_s = t_s;
  closest.camera = c;
  closest.camera_name = s.name();
  closest.filtered = s.perception().filtered();
  closest.robot_mask = s.perception().mask();
  closest.fx = cam.fx();
  closest.fy = cam.fy();
  closest.cx = cam.cx();
  closest.cy = cam.cy();
  closest.width = cam.width();
  closest.height = cam.height();
  closest.distortion = cam.distortion();
  const auto results = s.results();
  closest.results.assign(results.begin(), results.end());
  closest.names.clear();
  closest.point_px.clear();
  closest.closest_px.clear();
  closest.distance_m.clear();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PointDistance& r = results[i];
    closest.names.push_back(names[i]);
    closest.point_px.push_back(r.point_projects ? r.point_pixel : Eigen::Vector2d(kNaN, kNaN));
    closest.closest_px.push_back(r.found ? Eigen::Vector2d(r.u, r.v) : Eigen::Vector2d(kNaN, kNaN));
    closest.distance_m.push_back(r.found ? r.distance_m : kInf);
  }
}

void writeOverlayPng(const std::string& path, const ClosestFrame& f) {
  if (!f.valid) throw Error(path, "", "no frame to draw");
  // The perception library's Fig. 6-style drawing (colour-mapped filtered depth, control
  // points in grey, closest points in white, labelled distances), titled with the camera.
  const CameraModel camera(f.width, f.height, f.fx, f.fy, f.cx, f.cy, f.distortion, path);
  DistanceOverlayOptions options;
  char title[160];
  std::snprintf(title, sizeof title, "closest approach: camera '%s' (#%d), t = %.2f s", f.camera_name.c_str(),
                f.camera, f.t_s);
  options.title = title;
  writeDistanceOverlay(path, camera, f.filtered, f.names, f.results, options);
}

}  // namespace setik::sim
