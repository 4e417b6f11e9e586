#pragma once
// A picture like the paper's Fig. 6: the (filtered) depth image colour-mapped, each control
// point as a light grey circle, its closest obstacle point as a white circle, a line between
// them and a label "name d=0.42m". Pixels without depth are black.
#include <span>
#include <string>
#include <vector>

#include "setik/control_point.hpp"
#include "setik/perception/camera.hpp"
#include "setik/perception/depth_distance.hpp"
#include "setik/render/image.hpp"

namespace setik {

// Writes a colour PNG; names[i] labels results[i]. Throws setik::Error on I/O failure.
void writeDistanceOverlay(const std::string& path, const CameraModel& camera, const DepthImage& depth,
                          std::span<const std::string> names, std::span<const PointDistance> results);

}  // namespace setik
