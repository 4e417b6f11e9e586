#pragma once
// JointStateHistory — the arm's recent joint states with their measurement times, to know q
// at any recent instant, e.g. the capture time of a depth frame (the self-filter must remove
// the arm where it was when the frame was taken, not where it is now). Linear interpolation
// between the two samples around the instant; a continuous joint is interpolated along the
// shorter arc (a driver may wrap its angle between two samples).
// A ring of fixed capacity: no allocation after construction. Not thread-safe.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "setik/robot_model.hpp"

namespace setik::online {

enum class HistoryLookup {
  Interpolated,  // between two samples (or exactly on one)
  Held,          // after the newest sample, within max_hold_s: the newest sample
  TooOld,        // before the oldest sample kept
  TooNew,        // after the newest sample by more than max_hold_s
  Empty,         // no sample yet
};

const char* toString(HistoryLookup lookup);

class JointStateHistory {
 public:
  // capacity: samples kept (256 = 2.56 s at 100 Hz).
  explicit JointStateHistory(const RobotModel& model, int capacity = 256);

  // Appends the state measured at t_s (size dof()). A sample older than the newest, or with
  // non-finite values, is rejected (false); one at the newest sample's time replaces it.
  bool push(double t_s, const Eigen::Ref<const Eigen::VectorXd>& q);
  // q at t_s into q_out (size dof()). After the newest sample by at most max_hold_s the
  // newest is returned (Held); q_out is untouched for TooOld, TooNew and Empty. Samples stamped
  // after horizon_s are ignored, as if not received yet (a lookup decided by stamps alone).
  HistoryLookup sample(double t_s, Eigen::Ref<Eigen::VectorXd> q_out, double max_hold_s = 0.0,
                       double horizon_s = std::numeric_limits<double>::infinity()) const;

  bool empty() const { return size_ == 0; }
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  double oldestTime() const;  // [s]; NaN when empty
  double newestTime() const;  // [s]; NaN when empty
  void clear() { size_ = 0; }

 private:
  int slot(int i) const { return (head_ + i) % capacity_; }  // i = 0: oldest

  int dof_, capacity_;
  std::vector<char> continuous_;
  Eigen::MatrixXd q_;         // dof × capacity
  std::vector<double> t_;     // capacity
  int head_ = 0, size_ = 0;   // oldest slot, number of samples
};

}  // namespace setik::online
