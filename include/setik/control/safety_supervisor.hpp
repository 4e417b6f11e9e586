#pragma once
// SafetySupervisor — fault handling around a Controller (policy in docs/safety.md).
//
//   setik::Controller controller(model, config);
//   setik::SafetySupervisor safety(controller);            // SafetyConfig defaults
//   loop: fill `in` (q, time, obstacles with stamps and unknown flags, goals);
//         setik::Status s = safety.update(controller, in, out);   // instead of controller.update
//         send(out.qdot);           // always finite; zero or a bounded stop on a fault
//
// Per cycle, in this order:
//  1. Joint state. q (and time, measured q̇) with NaN/Inf, or q farther from the last ACCEPTED
//     state than  jump_ratio · q̇max_j · (t − t_accepted) + jump_abs_rad  (continuous joints
//     compared modulo 2π): the cycle is refused — q̇ = 0, Status InvalidInput / StateJump,
//     nothing of it reaches the controller or the accepted state.
//  2. Perception. With control points, the data is stale when input.time_s minus the NEWEST
//     obstacle stamp exceeds perception_timeout_s (no new frame, or frames older than that,
//     or a stamp in the future by more than the timeout). A control point whose obstacle
//     input is flagged unknown (ObstacleInput::unknown: its surroundings could not be seen) or
//     holds a non-finite point is treated as occupied space of unknown distance.
//  3b. Evasion. An obstacle task whose distance is below contact_distance_m (e.g. a camera
//     blocked by a measured surface: every point lies in its shadow, distance ≈ 0) is a stop.
//     Below its physical distance σ_m the arm keeps evading as long as the controller's command
//     moves the point away (J q̇ > evading_speed_mps); it stops when the command does not —
//     evading cannot keep the distance. A set-based task past its safety threshold, inserted,
//     that the final command drives further toward its invalid side faster than its reference
//     asks, by more than pushed_tolerance (a higher level pushes it:
//     TaskDiagnostics::push_rate), is a stop too. Inside its band it may be pushed: it is
//     still in its valid set.
//  3. The controller runs (its diagnostics stay available). If it refuses the cycle, q̇ = 0.
//  4. On a perception fault: stop with bounded deceleration — q̇ = s·q̇_last, s falling each cycle
//     as fast as every joint's deceleration bound allows (the direction is kept). The bound is
//     the controller's acceleration limit of each joint (the arm brakes as hard as the commands
//     may accelerate it), or max_deceleration_rad_s2 for every joint when that is set (a
//     controller without acceleration limits: the stop is immediate); harder only when a joint would otherwise
//     cross its stop limit: the safety threshold of its joint-limit task where the hierarchy
//     has one (an actuator's lag carries a joint on a little after its command has stopped;
//     the task's margin takes that), else its position limit. Then hold q̇ = 0 until the
//     fault clears. A stop always runs
//     to zero before resuming. Resume: the controller's command scaled uniformly so that its
//     largest joint speed grows by at most max_acceleration_rad_s2·dt per cycle (a positive uniform
//     scale keeps the set-based decisions valid). After a refused cycle the same ramp applies.
//  Start-up: until the arm's first motion (since construction or reset()) there is nothing to
//     ramp back to, so the first cycle without a fault sends the controller's command unscaled
//     (its acceleration limits start from rest, as at t = 0). Obstacle inputs that have never
//     held data (stamp −inf, as ControlLoop and the simulator give them before a camera's first
//     frame) are stale: the arm waits at rest (state Waiting, Status PerceptionStale).
// Status: Ok (Normal, Resuming), PerceptionStale (stopping/holding, stale data), Stopping
// (stopping/holding for unknown space, an obstacle inside σ_m or a stop request), InvalidInput / StateJump /
// NonFiniteResult (refused); StateStale or Stopping from refuseCycle(). ControlOutput::safety says
// the state and every reason.
// No heap allocation per cycle. Not thread-safe (one per control thread, like the Controller).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "setik/control/control_io.hpp"
#include "setik/control/safety_diagnostics.hpp"
#include "setik/control/status.hpp"
#include "setik/fields.hpp"

namespace setik {

class Controller;

struct SafetyConfig {
  #include "setik/control/fields/SafetyConfig.inc"  // members and fields() from schema/control/safety_supervisor.yaml

  // Throws setik::Error(source, "safety.<field>", reason).
  void validate(const std::string& source = "safety config") const;
};

class SafetySupervisor {
 public:
  explicit SafetySupervisor(const Controller& controller, SafetyConfig config = {});

  // One supervised cycle (see above). `controller` must be the one given at construction.
  Status update(Controller& controller, const ControlInput& input, ControlOutput& output);
  // Operator stop: while on, the arm is stopped with bounded deceleration and held
  // (reason kStopRequested is not a fault of the input; Status Stopping).
  void requestStop(bool on) { stop_requested_ = on; }
  // A cycle the caller cannot run: no current joint state (the driver went silent and its
  // newest state is older than allowed: reason kStateStale, Status StateStale) or an
  // immediate operator stop (kStopRequested, Status Stopping). q̇ = 0 at once (state Refused,
  // the given reasons), the controller does not run and the accepted state is kept, so the
  // next supervised cycle is checked against it and ramps up from rest (the controller is told
  // the zero command, so its acceleration bound starts from rest too).
  Status refuseCycle(Controller& controller, double time_s, std::uint32_t reasons, Status status,
                     ControlOutput& output);
  // Forget the accepted state and the last command (e.g. after re-homing the arm).
  void reset();

  const SafetyConfig& config() const { return config_; }
  SafetyState state() const { return state_; }
  const Eigen::VectorXd& lastCommand() const { return qdot_last_; }
  // The deceleration bound of each joint while stopping [rad/s²] (see max_deceleration_rad_s2).
  const Eigen::VectorXd& stopDeceleration() const { return decel_; }

 private:
  Status refuse(Controller& controller, ControlOutput& out, Status status, double time);
  void stopStep(const ControlInput& in, ControlOutput& out, double dt);

  SafetyConfig config_;
  int n_ = 0;
  int num_points_ = 0;
  Eigen::VectorXd qdot_max_, lower_, upper_;  // lower_/upper_: the stop limits (see 4. above)
  Eigen::VectorXd decel_;                      // per joint, while stopping [rad/s²]
  Eigen::Array<bool, Eigen::Dynamic, 1> continuous_;
  std::vector<int> obstacle_tasks_;      // indices of the controller's obstacle tasks
  std::vector<double> obstacle_sigma_m_; // their physical distances σ_m [m]
  std::vector<char> set_based_;          // per task: set-based (checked for being pushed)
  std::vector<double> safety_lower_, safety_upper_;  // per task: σ_s,l, σ_s,u
  Eigen::VectorXd q_accepted_, qdot_last_;
  double t_accepted_ = 0.0, t_cmd_ = 0.0;
  bool has_accepted_ = false, has_cmd_ = false;
  bool stop_requested_ = false;
  bool moved_ = false;  // a non-zero command was sent since construction or reset()
  SafetyState state_ = SafetyState::Normal;
};

}  // namespace setik
