#pragma once
// CellOptions — the ranges of a sweep's RANDOMIZED CELL (`setik sweep --cell`,
// SweepOptions::cell): besides the scenario's own variation (sweep.hpp), every run draws its
// cameras and people anew, so that a sweep's result holds for a family of cells rather than
// for the one cell the scenario draws. What is drawn and how: cell_variant.hpp.
//
// Frames and units: the base frame B (the arm base at the origin, z up); a camera eye's
// "distance" is its horizontal distance from B's z axis, its "height" its z in B; speeds are
// peaks of the scripted feet centre (body) and hands in B.
#include <string>

#include "setik/fields.hpp"

namespace setik::sim {

struct CellOptions {
  bool enabled = false;  // `--cell` (in sweep.json: the options hold a `cell` object)

  #include "setik/studies/fields/CellOptions.inc"  // members and fields() from schema/studies/cell_options.yaml

  // Throws setik::Error("sweep", "cell.<field>", reason).
  void validate() const;
};

}  // namespace setik::sim
