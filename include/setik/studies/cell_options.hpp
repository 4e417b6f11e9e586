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

  // Cameras: one, or two with this probability; each from the base scenario's camera (model,
  // intrinsics, noise profile, rate), at a new pose with a new latency and calibration error.
  double two_cameras_probability = 0.5;
  double camera_distance_min_m = 1.5;
  double camera_distance_max_m = 3.5;
  double camera_height_min_m = 0.3;
  double camera_height_max_m = 2.2;
  double camera_target_jitter_m = 0.1;
  double latency_min_s = 0.033;
  double latency_max_s = 0.100;
  double calibration_translation_max_m = 0.005;
  double calibration_rotation_max_deg = 0.25;
  // A camera pose the scenario loader's coverage rule refuses (requireCameraCoverage, on that
  // camera alone) is drawn again, at most this many times; then the run's draw is an error.
  int max_camera_redraws = 20;

  // People: one, or two with this probability; person k is the base scenario's person
  // k mod (number of people), its script rotated about B's z axis to a new azimuth (anywhere)
  // and re-timed to a body speed drawn in [min, max] with the hands at most hand_speed_max_mps.
  double two_people_probability = 0.5;
  double body_speed_min_mps = 0.1;
  double body_speed_max_mps = 1.6;
  double hand_speed_max_mps = 2.0;
  double second_person_min_separation_deg = 60.0;

  // The occlusion map (perception.occlusion) on in every run: a drawn camera can stand behind
  // the arm, whose self-filtered pixels hide a person. false only to measure what the map
  // costs and what it buys (`--cell-without-occlusion`).
  bool occlusion = true;

  static constexpr auto fields() {
    using C = CellOptions;
    return std::tuple{
        Field{"two_cameras_probability", &C::two_cameras_probability, "probability of two cameras (else one)"},
        Field{"camera_distance_min_m", &C::camera_distance_min_m, "camera eye's horizontal distance from B's z axis, least [m]"},
        Field{"camera_distance_max_m", &C::camera_distance_max_m, "... and most [m]"},
        Field{"camera_height_min_m", &C::camera_height_min_m, "camera eye's z in B, least [m]"},
        Field{"camera_height_max_m", &C::camera_height_max_m, "... and most [m]"},
        Field{"camera_target_jitter_m", &C::camera_target_jitter_m, "look-at target: workspace centre ± this per axis [m]"},
        Field{"latency_min_s", &C::latency_min_s, "camera latency, capture to perception, least [s]"},
        Field{"latency_max_s", &C::latency_max_s, "... and most [s]"},
        Field{"calibration_translation_max_m", &C::calibration_translation_max_m,
              "|translation error of the believed X_BC|, uniform in [0, max] [m]"},
        Field{"calibration_rotation_max_deg", &C::calibration_rotation_max_deg,
              "its rotation error's angle, uniform in [0, max] [deg]"},
        Field{"max_camera_redraws", &C::max_camera_redraws,
              "redraws of a camera pose the coverage rule refuses, at most (then the draw is an error)"},
        Field{"two_people_probability", &C::two_people_probability, "probability of two people (else one)"},
        Field{"body_speed_min_mps", &C::body_speed_min_mps, "a person's peak body speed, least [m/s]"},
        Field{"body_speed_max_mps", &C::body_speed_max_mps, "... and most (ISO 13855 walking speed: 1.6 m/s) [m/s]"},
        Field{"hand_speed_max_mps", &C::hand_speed_max_mps, "a person's peak hand speed, most (ISO 13855: 2.0 m/s) [m/s]"},
        Field{"second_person_min_separation_deg", &C::second_person_min_separation_deg,
              "the two people's script rotations differ by this at least [deg]"},
        Field{"occlusion", &C::occlusion, "the occlusion map on in every run"},
    };
  }
  // Throws setik::Error("sweep", "cell.<field>", reason).
  void validate() const;
};

}  // namespace setik::sim
