#pragma once
// The overlay figure (like the paper's Fig. 6): the self-filtered depth frame, the robot's
// removed pixels shaded, each control point (light grey circle) joined to its closest
// obstacle point (white circle) and labelled with the distance. Drawn with OpenCV.
#include <string>

#include "setik/sim/simulation_run.hpp"

namespace setik::sim {

// Writes a colour PNG; throws setik::Error when the file cannot be written.
void writeOverlayPng(const std::string& path, const ClosestFrame& frame);

}  // namespace setik::sim
