#pragma once
// Randomized closed-loop sweeps: N variants of a scenario, run in a thread pool, each
// with its own SimulationRun; deterministic per (seed, run index) whatever the thread count.
//
// A variant (makeVariant) changes, from the base scenario:
//  * people: the timeline is time-warped, piecewise linearly between consecutive key times:
//    the segments in which someone moves are all stretched by one factor, so that the
//    script's fastest body part (feet centre or a hand, measured by sampling Person::poseAt)
//    peaks at the variant's APPROACH SPEED v ~ U(min_speed_mps, max_speed_mps) and the other
//    motions keep their speed ratios (every_motion_at_speed: each segment's own peak becomes
//    v instead — slow pushes become fast ones); idle segments keep at most max_idle_s, the idle lead-in before the first motion becomes
//    lead_s ~ U(lead_min_s, lead_max_s) (the runs focus on the approach); the path is rotated about the base z axis by ±path_rotation_deg and shifted by up to
//    path_shift_m (positions, facing and reach targets alike);
//  * targets: every waypoint / fixed goal coordinate jittered by ±target_jitter_m;
//  * camera noise: σ at 1 m scaled by U(noise_scale_min, noise_scale_max);
//  * seed: a hash of (seed, index) (camera noise, random faults);
//  * duration: duration_s when > 0, else the warped timeline's end + 2 s (≤ the base's).
// Each run is judged by the Judge (judge.hpp) on the true geometry: a run VIOLATES when the
// judge counts a robot-caused violation, a joint beyond its URDF limits or a wall crossed, or
// when the run throws.
//
// With options.cell.enabled (`--cell`) a variant ALSO draws a randomized cell: cameras, their
// latencies and calibration errors, one or two people from any direction at 0.1-1.6 m/s, the
// occlusion map on (cell_variant.hpp); the people's re-timing and rotation then replace the
// warp and rotation above. Each run records the cell drawn, and the totals the distributions
// over the runs (cell_totals.hpp).
//
// Shards: with shard_count N > 1 a sweep runs only shard shard_index's block of the run indices
// (shardRange); run i is the same variant with the same seed as in the whole sweep. Shard results
// (sweep.json files) are combined by mergeSweeps into the result of the whole sweep: the per-run
// records are the ones the whole sweep would have had, and the totals are computed from them by
// the same code, in index order.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "setik/fields.hpp"
#include "setik/studies/cell_options.hpp"
#include "setik/studies/cell_totals.hpp"
#include "setik/studies/cell_variant.hpp"
#include "setik/sim/run_summary.hpp"
#include "setik/sim/scenario.hpp"

namespace setik::sim {

struct SweepOptions {
  #include "setik/studies/fields/SweepOptions.inc"  // members and fields() from schema/studies/sweep.yaml
  int threads = 2;                       // who runs the variants, not what they are: not listed
  int shard_index = 0, shard_count = 1;  // run only this block of the indices (0 <= index < count)
  CellOptions cell;                      // the randomized cell (off by default)

  // The options that define the variants (sweep.json's `options`; the cell is written under
  // options.cell when enabled, the shard beside the options).
  void validate() const;                 // throws setik::Error("sweep", "--field", reason)
};

// The block of run indices [first, end) of shard `index` of `count` over `runs` runs:
// consecutive blocks whose sizes differ by at most one.
struct IndexRange {
  int first = 0, end = 0;
};
IndexRange shardRange(int runs, int index, int count);

struct SweepRun {
  // The plain fields, in sweep.json's per-run records; the judge, the cell and the stop
  // reasons are written beside them.
  #include "setik/studies/fields/SweepRun.inc"  // members and fields() from schema/studies/sweep.yaml
  JudgeSummary judge;                // the run's verdict
  bool violated() const;             // judged robot-caused violations, joint limits, walls, or an error
  CellDraw cell;                     // the cell drawn (options.cell.enabled only)
  // Control steps each supervisor reason held (SafetySummary::reason_steps; written in
  // sweep.json for cell sweeps only, by reason name, the non-zero ones).
  std::array<long, safety_reason::kNumSafetyReasons> stop_reason_steps{};
};

// Where a merged result came from (one entry per shard result).
struct SweepPart {
  std::string source;                // the shard's sweep.json
  int shard_index = 0, shard_count = 1;
  int runs = 0;
  double wall_time_s = 0.0;
};

struct SweepResult {
  std::string scenario;
  std::string scenario_digest;       // Scenario::digest of the base scenario
  SweepOptions options;              // options.runs: the whole sweep's run count
  int runs = 0;                      // runs in this result (per_run.size(); less in a shard)
  int violations = 0;                // runs that violated (see above)
  int breached = 0;                  // runs with a robot-caused protective breach
  int non_finite = 0;                // runs with any non-finite command
  double min_distance_m = 0.0;       // perceived, over all runs and control points
  double min_true_distance_m = 0.0;  // truth, over all runs and control points
  // The judges' counts summed over the runs (min_separation_m: the minimum).
  JudgeSummary judge;
  double first_violation_speed_mps = 0.0;  // slowest violating run's speed (NaN: none)
  double wall_time_s = 0.0;          // merged: the sum of the shards' wall times
  CellTotals cell;                   // options.cell.enabled only
  std::vector<SweepRun> per_run;     // by index
  std::vector<SweepPart> merged_from;  // empty unless made by mergeSweeps
  std::string toJson() const;        // sweep.json (sweep_json.cpp; read back: sweep_merge.hpp)
  // Recomputes runs and the totals (violations ... judge) from per_run, in index order.
  void summarize();
};

// The variant of run `index` (pure function of base, options and index). Throws setik::Error
// when the base scenario has no people (nothing to sweep). With options.cell.enabled it is
// makeCellVariant's, and `cell` (when given) receives what was drawn.
Scenario makeVariant(const Scenario& base, const SweepOptions& options, int index, double* speed_mps = nullptr,
                     CellDraw* cell = nullptr);

// Peak speed [m/s] of a person's scripted feet centre and hands over [0, t_end].
double peakScriptSpeed(const Person& person, double t_end_s);

// Runs every variant; `progress(done, total)` is called from worker threads (serialised).
SweepResult runSweep(const Scenario& base, const SweepOptions& options,
                     const std::function<void(int done, int total)>& progress = {});

}  // namespace setik::sim
