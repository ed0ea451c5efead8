#include "maintbot/motion/timed_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "maintbot/core/error.hpp"

namespace maintbot::motion {

double rest_to_rest_time(const robot::VectorX& q0, const robot::VectorX& q1,
                         const robot::VectorX& max_velocity,
                         const robot::VectorX& max_acceleration) {
  const Eigen::Index n = q0.size();
  if (q1.size() != n || max_velocity.size() != n || max_acceleration.size() != n ||
      (max_velocity.array() <= 0.0).any() || (max_acceleration.array() <= 0.0).any()) {
    throw InputError({}, "rest-to-rest time needs positive limits for every joint");
  }
  double t = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = std::abs(q1[i] - q0[i]);
    const double v = max_velocity[i];
    const double a = max_acceleration[i];
    // Triangle when the joint cannot reach v within d, else accelerate, cruise, brake.
    t = std::max(t, d <= v * v / a ? 2.0 * std::sqrt(d / a) : d / v + v / a);
  }
  return t;
}

TimedPath::TimedPath(std::vector<robot::VectorX> waypoints, const robot::VectorX& max_velocity,
                     const robot::VectorX& max_acceleration)
    : waypoints_(std::move(waypoints)) {
  if (waypoints_.empty()) return;
  const Eigen::Index n = waypoints_.front().size();
  if (max_velocity.size() != n || max_acceleration.size() != n ||
      (max_velocity.array() <= 0.0).any() || (max_acceleration.array() <= 0.0).any()) {
    throw InputError({}, "timed path needs positive velocity and acceleration limits per joint");
  }
  times_.push_back(0.0);
  for (std::size_t k = 1; k < waypoints_.size(); ++k) {
    if (waypoints_[k].size() != n) throw InputError({}, "waypoints of different sizes");
    const robot::VectorX d = (waypoints_[k] - waypoints_[k - 1]).cwiseAbs();
    // Rates of the normalized coordinate s that keep every joint within its limits.
    double v = std::numeric_limits<double>::infinity();
    double a = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < n; ++i) {
      if (d[i] < 1e-12) continue;
      v = std::min(v, max_velocity[i] / d[i]);
      a = std::min(a, max_acceleration[i] / d[i]);
    }
    Segment seg;
    if (std::isinf(v)) {
      segments_.push_back(seg);  // a repeated waypoint: zero time
      times_.push_back(times_.back());
      continue;
    }
    if (v * v / a >= 1.0) {  // triangle: never reaches v
      seg.accel_time = std::sqrt(1.0 / a);
      seg.peak_rate = a * seg.accel_time;
      seg.duration = 2.0 * seg.accel_time;
    } else {
      seg.accel_time = v / a;
      seg.peak_rate = v;
      seg.duration = 1.0 / v + v / a;
    }
    segments_.push_back(seg);
    times_.push_back(times_.back() + seg.duration);
  }
}

void TimedPath::profile(const Segment& seg, double t, double& s, double& ds) const {
  if (seg.duration <= 0.0) {
    s = 1.0;
    ds = 0.0;
    return;
  }
  const double a = seg.peak_rate / seg.accel_time;
  const double cruise_end = seg.duration - seg.accel_time;
  if (t <= seg.accel_time) {
    s = 0.5 * a * t * t;
    ds = a * t;
  } else if (t <= cruise_end) {
    s = 0.5 * a * seg.accel_time * seg.accel_time + seg.peak_rate * (t - seg.accel_time);
    ds = seg.peak_rate;
  } else {
    const double r = std::max(seg.duration - t, 0.0);
    s = 1.0 - 0.5 * a * r * r;
    ds = a * r;
  }
}

std::size_t TimedPath::segment_at(double t, double& local) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  std::size_t k = it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin()) - 1;
  k = std::min(k, segments_.size() - 1);
  local = std::clamp(t - times_[k], 0.0, segments_[k].duration);
  return k;
}

robot::VectorX TimedPath::position(double t) const {
  if (segments_.empty()) return waypoints_.empty() ? robot::VectorX() : waypoints_.front();
  double local = 0.0;
  const std::size_t k = segment_at(t, local);
  double s = 0.0;
  double ds = 0.0;
  profile(segments_[k], local, s, ds);
  return waypoints_[k] + s * (waypoints_[k + 1] - waypoints_[k]);
}

robot::VectorX TimedPath::velocity(double t) const {
  if (segments_.empty() || t >= duration()) {
    return waypoints_.empty() ? robot::VectorX() : robot::VectorX::Zero(waypoints_[0].size());
  }
  double local = 0.0;
  const std::size_t k = segment_at(t, local);
  double s = 0.0;
  double ds = 0.0;
  profile(segments_[k], local, s, ds);
  return ds * (waypoints_[k + 1] - waypoints_[k]);
}

void TimedPath::sample(double t, robot::VectorX& q, robot::VectorX& qd) const {
  if (waypoints_.empty()) return;
  if (segments_.empty()) {
    q = waypoints_.front();
    qd.setZero(q.size());
    return;
  }
  double local = 0.0;
  const std::size_t k = segment_at(t, local);
  double s = 0.0;
  double ds = 0.0;
  profile(segments_[k], local, s, ds);
  q.noalias() = waypoints_[k] + s * (waypoints_[k + 1] - waypoints_[k]);
  if (t >= duration()) {
    qd.setZero(q.size());
  } else {
    qd.noalias() = ds * (waypoints_[k + 1] - waypoints_[k]);
  }
}

}  // namespace maintbot::motion
