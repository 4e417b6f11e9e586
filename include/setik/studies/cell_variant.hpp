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
  Eigen::Vector3d p_B_eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_target = Eigen::Vector3d::Zero();
  double azimuth_deg = 0.0;
  double distance_m = 0.0;
  double height_m = 0.0;
  double latency_s = 0.0;
  double calibration_translation_m = 0.0;
  double calibration_rotation_deg = 0.0;
  int redraws = 0;

  static constexpr auto fields() {
    using C = CellCamera;
    return std::tuple{
        Field{"eye_m", &C::p_B_eye, "the camera's eye [m, B]"},
        Field{"target_m", &C::p_B_target, "its look-at target [m, B]"},
        Field{"azimuth_deg", &C::azimuth_deg, "the eye's azimuth about B's z axis, atan2(y, x), in [0, 360) [deg]"},
        Field{"distance_m", &C::distance_m, "the eye's horizontal distance from B's z axis [m]"},
        Field{"height_m", &C::height_m, "the eye's z in B [m]"},
        Field{"latency_s", &C::latency_s, "capture to perception [s]"},
        Field{"calibration_translation_m", &C::calibration_translation_m,
              "|translation of the calibration error ΔX| (drawn) [m]"},
        Field{"calibration_rotation_deg", &C::calibration_rotation_deg, "rotation angle of ΔX (drawn) [deg]"},
        Field{"redraws", &C::redraws, "poses refused by the coverage rule before this one"},
    };
  }
};

struct CellPerson {
  double rotation_deg = 0.0;
  double start_azimuth_deg = 0.0;
  double body_speed_mps = 0.0;
  double lead_s = 0.0;
  double peak_body_speed_mps = 0.0;
  double peak_hand_speed_mps = 0.0;

  static constexpr auto fields() {
    using C = CellPerson;
    return std::tuple{
        Field{"rotation_deg", &C::rotation_deg, "the script's rotation about B's z axis, in [0, 360) [deg]"},
        Field{"start_azimuth_deg", &C::start_azimuth_deg,
              "the feet centre's azimuth at t = 0 about B's z axis, in [0, 360) [deg]"},
        Field{"body_speed_mps", &C::body_speed_mps, "body speed drawn [m/s]"},
        Field{"lead_s", &C::lead_s, "idle lead-in before the first motion [s]"},
        Field{"peak_body_speed_mps", &C::peak_body_speed_mps, "measured over the run: the feet centre's peak [m/s]"},
        Field{"peak_hand_speed_mps", &C::peak_hand_speed_mps, "measured over the run: the faster hand's peak [m/s]"},
    };
  }
};

struct CellDraw {
  std::vector<CellCamera> cameras;
  std::vector<CellPerson> people;
  bool occlusion = true;

  static constexpr auto fields() {
    using C = CellDraw;
    return std::tuple{Field{"occlusion", &C::occlusion, "the occlusion map was on"},
                      Field{"cameras", &C::cameras, "the cameras drawn"},
                      Field{"people", &C::people, "the people drawn"}};
  }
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
