#pragma once
// The randomized cell of a sweep (`setik sweep --cell`, CellOptions): run `index` of a sweep
// draws, deterministically from (sweep seed, index), a new cell around the base scenario's arm:
//  * cameras: one or two; each a copy of the base scenario's camera k mod (its cameras) (model,
//    intrinsics, noise profile, rate; noise σ scaled as in every sweep variant), its eye
//    uniform on the shell around the base — azimuth in [0°, 360°), horizontal distance and
//    height (z in B) uniform in their ranges — looking at the arm's workspace centre (the
//    middle of the bounding box of the control points at q0 and the goal points) jittered by
//    ± camera_target_jitter_m per axis, with B's +z up in the image; latency uniform in its
//    range; a calibration error: perception believes X_BC_believed = X_BC · ΔX, ΔX a rotation
//    about a uniformly random axis by an angle uniform in [0, max] and a translation in a
//    uniformly random direction (camera frame) of length uniform in [0, max]. A pose that the
//    scenario loader's coverage rule refuses for that camera alone (control points out of its
//    view at q0) is drawn again; after max_camera_redraws the draw is an error naming the run.
//  * people: one or two; person k is the base's person k mod (its people), its whole script
//    (positions, facing, hand targets) rotated about B's z axis — so it still approaches the
//    arm, from another direction — by a rotation uniform in [0°, 360°) (the second person's
//    differs from the first's by at least second_person_min_separation_deg), shifted by up
//    to the sweep's path_shift_m, and re-timed on its own: a body speed v is drawn in
//    [body_speed_min_mps, body_speed_max_mps]; every segment between the person's key times in
//    which it moves is stretched by the one factor that puts the feet centre's peak speed at v
//    (the script's speed ratios kept), or more in a segment whose hands would then exceed
//    hand_speed_max_mps (there the hands peak at that limit and the body is slower than v);
//    the idle lead-in before the first motion lasts U(lead_min_s, lead_max_s) of the sweep
//    options, later idle segments at most max_idle_s. A script whose feet never move is timed
//    by its hands at v.
//  * the occlusion map (perception.occlusion) on (CellOptions::occlusion); the goal targets
//    jittered by the sweep's target_jitter_m; duration as in every sweep variant (the
//    options' duration_s, else the latest person's warped script end + 2 s, at most the base's).
// CellDraw records what was drawn, with the people's peak speeds MEASURED on the variant's
// scripts over the run's duration (sampled every 10 ms).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "setik/sim/scenario.hpp"
#include "setik/fields.hpp"

namespace setik::sim {

struct SweepOptions;

struct CellCamera {
  #include "setik/studies/fields/CellCamera.inc"  // members and fields() from schema/studies/cell_variant.yaml
};

struct CellPerson {
  #include "setik/studies/fields/CellPerson.inc"  // members and fields() from schema/studies/cell_variant.yaml
};

struct CellDraw {
  #include "setik/studies/fields/CellDraw.inc"  // members and fields() from schema/studies/cell_variant.yaml

  // The run's approach speed: the fastest person's measured peak body (feet-centre) speed.
  double approachSpeedMps() const;
};

// The cell variant of run `index` (pure function of base, options and index; options.cell
// must be enabled). Throws setik::Error when the base has no people, nobody in it moves, or
// no camera pose passes the coverage rule within the redraws ("sweep: --cell: run 17: ...").
Scenario makeCellVariant(const Scenario& base, const SweepOptions& options, int index, CellDraw* draw = nullptr);

// The arm's workspace centre the cameras look at: the middle of the bounding box of the
// control points at q0 and the goal's points (waypoints or fixed position) [m, B].
Eigen::Vector3d workspaceCentre(const Scenario& s);

}  // namespace setik::sim
