#include "setik/online/joint_state_history.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "setik/error.hpp"

namespace setik::online {

const char* toString(HistoryLookup lookup) {
  switch (lookup) {
    case HistoryLookup::Interpolated: return "interpolated";
    case HistoryLookup::Held: return "held";
    case HistoryLookup::TooOld: return "too_old";
    case HistoryLookup::TooNew: return "too_new";
    case HistoryLookup::Empty: return "empty";
  }
  return "?";
}

JointStateHistory::JointStateHistory(const RobotModel& model, int capacity)
    : dof_(model.dof()), capacity_(capacity) {
  if (capacity < 2) throw Error("JointStateHistory", "capacity", "must be >= 2, got " + std::to_string(capacity));
  continuous_.resize(static_cast<std::size_t>(dof_));
  for (int j = 0; j < dof_; ++j) continuous_[static_cast<std::size_t>(j)] = model.joint(j).type == JointType::Continuous;
  q_ = Eigen::MatrixXd::Zero(dof_, capacity_);
  t_.assign(static_cast<std::size_t>(capacity_), 0.0);
}

bool JointStateHistory::push(double t_s, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != dof_ || !q.allFinite() || !std::isfinite(t_s)) return false;
  if (size_ > 0) {
    const int newest = slot(size_ - 1);
    const double tn = t_[static_cast<std::size_t>(newest)];
    if (t_s < tn) return false;
    if (t_s == tn) {
      q_.col(newest) = q;
      return true;
    }
  }
  int s;
  if (size_ < capacity_) {
    s = slot(size_);
    ++size_;
  } else {
    s = head_;  // overwrite the oldest
    head_ = (head_ + 1) % capacity_;
  }
  q_.col(s) = q;
  t_[static_cast<std::size_t>(s)] = t_s;
  return true;
}

double JointStateHistory::oldestTime() const {
  return size_ ? t_[static_cast<std::size_t>(slot(0))] : std::numeric_limits<double>::quiet_NaN();
}

double JointStateHistory::newestTime() const {
  return size_ ? t_[static_cast<std::size_t>(slot(size_ - 1))] : std::numeric_limits<double>::quiet_NaN();
}

HistoryLookup JointStateHistory::sample(double t_s, Eigen::Ref<Eigen::VectorXd> q_out, double max_hold_s,
                                        double horizon_s) const {
  if (size_ == 0) return HistoryLookup::Empty;
  if (q_out.size() != dof_) throw Error("JointStateHistory::sample", "q_out", "must have " + std::to_string(dof_) + " entries");
  auto at = [&](int i) { return t_[static_cast<std::size_t>(slot(i))]; };
  // The last of samples [0, n) stamped at or before t, given at(0) <= t < at(n − 1) (times
  // are non-decreasing): a binary search.
  auto lastAtOrBefore = [&](double t, int n) {
    int lo = 0, hi = n - 1;  // at(lo) <= t < at(hi)
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (at(mid) <= t) lo = mid;
      else hi = mid;
    }
    return lo;
  };
  // n = the samples stamped at or before the horizon.
  int n = size_;
  if (!(at(n - 1) <= horizon_s)) {
    if (!(at(0) <= horizon_s)) return HistoryLookup::TooOld;
    n = lastAtOrBefore(horizon_s, n) + 1;
  }
  const double newest = at(n - 1);
  if (t_s >= newest) {
    if (t_s - newest > max_hold_s) return HistoryLookup::TooNew;
    q_out = q_.col(slot(n - 1));
    return t_s == newest ? HistoryLookup::Interpolated : HistoryLookup::Held;
  }
  if (t_s < at(0)) return HistoryLookup::TooOld;
  const int lo = lastAtOrBefore(t_s, n);
  const int a = slot(lo), b = slot(lo + 1);
  const double ta = t_[static_cast<std::size_t>(a)], tb = t_[static_cast<std::size_t>(b)];
  const double w = (t_s - ta) / (tb - ta);
  for (int j = 0; j < dof_; ++j) {
    double dq = q_(j, b) - q_(j, a);
    if (continuous_[static_cast<std::size_t>(j)]) dq = std::remainder(dq, 2.0 * std::numbers::pi);
    q_out[j] = q_(j, a) + w * dq;
  }
  return HistoryLookup::Interpolated;
}

}  // namespace setik::online
