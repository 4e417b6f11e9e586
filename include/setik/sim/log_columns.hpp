#pragma once
// The names of the run log's columns (RunLog, DIR/log.csv), written by the Recorder and read by
// the replay page, the controller comparison and the plots: every name is made here. A vector
// is three columns <prefix>_x, _y, _z.
#include <string>
#include <string_view>

namespace setik::sim::log_column {

inline constexpr std::string_view kTime = "t_s";
inline constexpr std::string_view kStatus = "status";              // the controller's Status (text)
inline constexpr std::string_view kEndEffector = "ee";              // vector [m, B]
inline constexpr std::string_view kGoal = "goal";                   // vector [m, B]
inline constexpr std::string_view kGoalError = "ee_error_m";
inline constexpr std::string_view kWaypointVisit = "waypoint_visit";
inline constexpr std::string_view kStall = "stall";                 // 1: an equality task is starved
inline constexpr std::string_view kStallTask = "stall_task";        // its index, -1: none
inline constexpr std::string_view kJudgeSeparation = "judge_separation_m";
inline constexpr std::string_view kJudgeArm = "judge_arm";          // vector: the arm's closest point
inline constexpr std::string_view kJudgePerson = "judge_person";    // vector: the person's
inline constexpr std::string_view kJudgeApproach = "judge_approach_mps";
inline constexpr std::string_view kSolverTime = "solver_us";
inline constexpr std::string_view kSafetyState = "safety_state";    // SafetyState (text)
inline constexpr std::string_view kSafetyReasons = "safety_reasons";  // reason names (text)
inline constexpr std::string_view kSafetyPushedTask = "safety_pushed_task";  // task name (text)
inline constexpr std::string_view kPerceptionAge = "perception_age_s";
inline constexpr std::string_view kUnknownPoints = "unknown_points";

// A vector's component column: axis 0, 1, 2 → <prefix>_x, _y, _z.
inline std::string axis(std::string_view prefix, int axis) {
  return std::string(prefix) + "_" + "xyz"[axis];
}
inline std::string jointPosition(std::string_view joint) { return "q_" + std::string(joint); }
inline std::string jointVelocity(std::string_view joint) { return "qdot_" + std::string(joint); }
inline std::string taskValue(std::string_view task) { return "task_" + std::string(task) + "_value"; }
inline std::string taskActive(std::string_view task) { return "task_" + std::string(task) + "_active"; }
inline std::string taskInZone(std::string_view task) { return "task_" + std::string(task) + "_in_zone"; }
inline std::string levelScale(std::string_view level) { return "level_" + std::string(level) + "_scale"; }
inline std::string levelSaturated(std::string_view level) { return "level_" + std::string(level) + "_saturated"; }
// A control point's columns: its position (vector), the perceived distance, the held closest
// obstacle point (vector <cp>_closest), whether one was found, the true distance.
inline std::string controlPoint(std::string_view point) { return "cp_" + std::string(point); }
inline std::string controlPointDistance(std::string_view point) { return controlPoint(point) + "_distance_m"; }
inline std::string controlPointClosest(std::string_view point) { return controlPoint(point) + "_closest"; }
inline std::string controlPointFound(std::string_view point) { return controlPoint(point) + "_found"; }
inline std::string controlPointTrueDistance(std::string_view point) { return controlPoint(point) + "_true_distance_m"; }

}  // namespace setik::sim::log_column
