#pragma once
// The overlay figure of a run (like the paper's Fig. 6): the self-filtered depth frame of the
// closest approach with each control point (light grey) joined to its closest obstacle point
// (white) and labelled, drawn by setik::writeDistanceOverlay (perception).
#include <string>

#include "setik/sim/simulation_run.hpp"

namespace setik::sim {

// Writes a colour PNG; throws setik::Error when the file cannot be written.
void writeOverlayPng(const std::string& path, const ClosestFrame& frame);

}  // namespace setik::sim
