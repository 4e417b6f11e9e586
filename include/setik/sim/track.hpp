#pragma once
// Track — a scripted value over time: keyframes (time, value) interpolated with an easing.
//
// Before the first key the track holds the first value, after the last key the last value.
// Between two keys the easing of the LATER key shapes the segment: Smooth (smoothstep, zero
// velocity at both keys), Linear (constant speed, used for walking) or Step (jump at the later
// key). Values are interpolated with lerp(a, b, s); T must support a + (b - a) * s.
#include <algorithm>
#include <cmath>
#include <vector>

namespace setik::sim {

enum class Ease { Smooth, Linear, Step };

// Easing of s in [0, 1].
inline double ease(Ease e, double s) {
  s = std::clamp(s, 0.0, 1.0);
  switch (e) {
    case Ease::Smooth: return s * s * (3.0 - 2.0 * s);
    case Ease::Linear: return s;
    case Ease::Step: return s >= 1.0 ? 1.0 : 0.0;
  }
  return s;
}

template <typename T>
struct Key {
  double t_s = 0.0;
  T value{};
  Ease ease = Ease::Smooth;
};

// Where time t falls on a track: the two keys around it and the eased fraction between them.
struct TrackPosition {
  int lower = 0;   // index of the key at or before t (0 before the first key)
  int upper = 0;   // index of the key after t (== lower when t is outside the keys)
  double s = 0.0;  // eased fraction in [0, 1]
};

template <typename T>
class Track {
 public:
  Track() = default;
  explicit Track(std::vector<Key<T>> keys) : keys_(std::move(keys)) {}

  // Keys must be added in non-decreasing time order (the scenario loader checks that).
  void add(double t_s, const T& value, Ease e = Ease::Smooth) { keys_.push_back({t_s, value, e}); }
  bool empty() const { return keys_.empty(); }
  const std::vector<Key<T>>& keys() const { return keys_; }

  TrackPosition locate(double t_s) const {
    TrackPosition p;
    const int n = static_cast<int>(keys_.size());
    if (n == 0 || t_s <= keys_.front().t_s) return p;
    if (t_s >= keys_.back().t_s) {
      p.lower = p.upper = n - 1;
      return p;
    }
    // first key strictly after t
    auto it = std::upper_bound(keys_.begin(), keys_.end(), t_s,
                               [](double t, const Key<T>& k) { return t < k.t_s; });
    p.upper = static_cast<int>(it - keys_.begin());
    p.lower = p.upper - 1;
    const double t0 = keys_[static_cast<std::size_t>(p.lower)].t_s;
    const double t1 = keys_[static_cast<std::size_t>(p.upper)].t_s;
    const double span = t1 - t0;
    p.s = span > 0.0 ? ease(keys_[static_cast<std::size_t>(p.upper)].ease, (t_s - t0) / span) : 1.0;
    return p;
  }

  // Interpolated value; T() when the track is empty.
  T sample(double t_s) const {
    if (keys_.empty()) return T{};
    const TrackPosition p = locate(t_s);
    const T& a = keys_[static_cast<std::size_t>(p.lower)].value;
    const T& b = keys_[static_cast<std::size_t>(p.upper)].value;
    if (p.lower == p.upper) return a;
    return a + (b - a) * p.s;
  }

 private:
  std::vector<Key<T>> keys_;
};

}  // namespace setik::sim
