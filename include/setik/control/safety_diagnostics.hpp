#pragma once
// SafetyDiagnostics — what the SafetySupervisor (safety_supervisor.hpp) did this cycle and why.
// Filled in ControlOutput::safety by SafetySupervisor::update(); a bare Controller leaves it at
// its defaults (state Normal, no reasons). Policy: docs/safety.md.
#include <cstdint>
#include <string>

namespace setik {

enum class SafetyState : int {
  Normal = 0,    // the controller's command goes out unchanged
  Stopping = 1,  // a fault: the last command's direction, speed ramped down at ≤ max deceleration
  Holding = 2,   // stopped (q̇ = 0) until the fault clears
  Resuming = 3,  // fault cleared: the controller's command, speed ramped up at ≤ max acceleration
  Refused = 4,   // this cycle's joint state was refused (NaN/Inf or a jump): q̇ = 0
  Waiting = 5,   // at rest from the start: no obstacle data has arrived yet (no camera's first
                 // frame; reason kPerceptionStale). Not a fault stop: the arm's first motion
                 // afterwards is the controller's own command
};

// Reasons, a bit set (several faults may hold at once).
namespace safety_reason {
constexpr std::uint32_t kNone = 0;
constexpr std::uint32_t kPerceptionStale = 1u << 0;   // no fresh frame / frames older than the timeout
constexpr std::uint32_t kObstacleUnknown = 1u << 1;   // a control point's surroundings are unknown
constexpr std::uint32_t kStateNonFinite = 1u << 2;    // q (or time, q̇ measured) has NaN/Inf
constexpr std::uint32_t kStateJump = 1u << 3;         // q moved farther than the velocity limits allow
constexpr std::uint32_t kControllerError = 1u << 4;   // the controller refused the cycle itself
constexpr std::uint32_t kObstacleNonFinite = 1u << 5; // an obstacle point marked valid has NaN/Inf
constexpr std::uint32_t kStopRequested = 1u << 6;     // SafetySupervisor::requestStop(true)
constexpr std::uint32_t kObstacleInside = 1u << 7;    // contact, or inside σ_m and not evading
constexpr std::uint32_t kSafetyTaskPushed = 1u << 8;  // a safety task pushed past its threshold
constexpr std::uint32_t kStateStale = 1u << 9;        // no joint state recent enough (refuseCycle)

constexpr int kNumSafetyReasons = 10;  // bits 0 .. kNumSafetyReasons-1 above
static_assert(kStateStale == 1u << (kNumSafetyReasons - 1), "kNumSafetyReasons counts every reason bit");
}  // namespace safety_reason

const char* toString(SafetyState state);
// The name of reason bit `bit` (0 .. kNumSafetyReasons-1), e.g. "perception_stale"; "?" beyond.
const char* safetyReasonName(int bit);
// "perception_stale|obstacle_unknown" etc.; "none" for 0.
std::string reasonsToString(std::uint32_t reasons);

struct SafetyDiagnostics {
  SafetyState state = SafetyState::Normal;
  std::uint32_t reasons = safety_reason::kNone;  // the faults holding this cycle
  double perception_age_s = 0.0;    // input time − newest obstacle stamp [s] (0 without points)
  int unknown_points = 0;           // control points whose surroundings are unknown
  int first_unknown_point = -1;     // index of the first of them (-1: none)
  int pushed_task = -1;             // a task index behind kSafetyTaskPushed (-1: none)
  double speed_envelope_rad_s = 0.0;      // ‖q̇‖∞ allowed this cycle while stopping/resuming [rad/s]
  double jump_ratio = 0.0;          // max_j |Δq_j| / allowed_j since the last accepted state
  int worst_joint_jump = -1;        // the joint of jump_ratio
};

}  // namespace setik
