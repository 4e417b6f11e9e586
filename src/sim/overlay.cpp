#include "setik/sim/overlay.hpp"

#include "setik/error.hpp"
#include "setik/perception/camera.hpp"
#include "setik/perception/distance_overlay.hpp"

namespace setik::sim {

void writeOverlayPng(const std::string& path, const ClosestFrame& f) {
  if (!f.valid) throw Error(path, "", "no frame to draw");
  // The perception library's Fig. 6-style drawing (colour-mapped filtered depth, control
  // points in grey, closest points in white, labelled distances).
  const CameraModel camera(f.width, f.height, f.fx, f.fy, f.cx, f.cy, f.distortion, path);
  writeDistanceOverlay(path, camera, f.filtered, f.names, f.results);
}

}  // namespace setik::sim
