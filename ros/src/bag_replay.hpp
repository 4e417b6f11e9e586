#pragma once
// replayBag — re-runs a recorded setik_ros session offline (`setik replay BAG --out DIR`), the
// way a user debugs a real session: the bag's ~session message gives the configuration and
// the robot; the recorded joint states, depth frames, camera infos and tf go through the same
// perception (online::LivePerception: each frame at the joint state of its capture time) and
// control (online::ControlLoop) as in the node, and the result is the log, summary and overlay
// frame of `setik run` (sim::Recorder, sim::Judge on the measured state: a real session has no
// ground truth, so the true distances are NaN).
// With the node's ~status in the bag, the replay runs exactly the recorded cycles: each cycle's
// time, joint state (the q and stamp the node used), operator stop and inputs (goal, twist, jog,
// as the node applied them) come from its status message, and before it each camera's frame
// the status names (camera_stamps) is perceived, at the joint state the node interpolated for
// it; the replayed command is then compared with the recorded one. This depends on the recorded
// messages alone, not on the order in which the recorder received them. It is exact when the
// status is published every cycle and, with the occlusion map on (its memory depends on the
// frames' order), when a cycle ran between any two frames of a camera and the node perceived
// frames of different cameras that entered the same cycle in camera order. Without a status topic the
// cycles run at the control rate on the newest recorded joint state, with the input topics and
// the frames as the recorder received them.
// This header does not include ROS headers (the setik program includes it).
#include <functional>
#include <string>

#include "setik/sim/run_log.hpp"
#include "setik/sim/run_summary.hpp"
#include "setik/sim/simulation_run.hpp"

namespace setik::ros1 {

struct ReplayOptions {
  std::string config_path;  // "" = the session's configuration text
  std::string urdf_path;    // "" = the session's URDF text
  double tolerance_rad_s = 1e-6;  // a replayed command "matches" the recorded one within this
  std::function<void(double fraction)> progress;
};

struct ReplayComparison {
  long cycles = 0;           // control cycles replayed
  long compared = 0;         // with a recorded command to compare with
  long matching = 0;         // every joint within the tolerance
  double max_abs_difference_rad_s = 0.0;
  double tolerance_rad_s = 0.0;
  double first_mismatch_s = -1.0;  // time of the first cycle beyond the tolerance [s]; -1: none
};

struct ReplayResult {
  sim::RunLog log;
  sim::RunSummary summary;
  sim::ClosestFrame closest;
  ReplayComparison comparison;
  std::string config_source;   // where the configuration came from
  long frames_perceived = 0, frames_skipped = 0;
  long frames_missing = 0;  // named by a status (the node perceived them) but not in the bag
};

// Throws setik::Error naming the bag and the reason (not a bag, no session, bad messages).
ReplayResult replayBag(const std::string& bag_path, const ReplayOptions& options = {});

}  // namespace setik::ros1
