// A joint-space path through waypoints, timed within the joint velocity and acceleration limits:
// each segment is a synchronized trapezoid (all joints start and stop together, at rest at every
// waypoint), the common profile scaled so that no joint exceeds its own limits.
#pragma once

#include <vector>

#include "maintbot/robot/kinematics.hpp"

namespace maintbot::motion {

// The least time in which any motion, on any path, takes the arm at rest from q0 to q1 at rest
// within per-joint velocity and acceleration limits: each joint alone needs its own bang-bang
// (triangle) or trapezoid time for its displacement, and a straight joint line timed by the
// slowest joint achieves the largest of them. A TimedPath segment is never faster (its common
// profile can be limited by one joint's speed and another's acceleration).
[[nodiscard]] double rest_to_rest_time(const robot::VectorX& q0, const robot::VectorX& q1,
                                       const robot::VectorX& max_velocity,
                                       const robot::VectorX& max_acceleration);

class TimedPath {
 public:
  TimedPath() = default;
  // Throws InputError for mismatched sizes or non-positive limits.
  TimedPath(std::vector<robot::VectorX> waypoints, const robot::VectorX& max_velocity,
            const robot::VectorX& max_acceleration);

  [[nodiscard]] const std::vector<robot::VectorX>& waypoints() const { return waypoints_; }
  [[nodiscard]] const std::vector<double>& arrival_times() const { return times_; }
  [[nodiscard]] double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  [[nodiscard]] bool empty() const { return waypoints_.empty(); }

  [[nodiscard]] robot::VectorX position(double t) const;
  [[nodiscard]] robot::VectorX velocity(double t) const;
  // position(t) and velocity(t) into `q` and `qd`, without allocating once they have the
  // waypoints' size (for control loops).
  void sample(double t, robot::VectorX& q, robot::VectorX& qd) const;

 private:
  struct Segment {
    double duration = 0.0;
    double accel_time = 0.0;  // of the normalized profile s: 0 -> 1
    double peak_rate = 0.0;   // ds/dt at cruise
  };
  // s(t) and ds/dt of segment k at local time t.
  void profile(const Segment& seg, double t, double& s, double& ds) const;
  [[nodiscard]] std::size_t segment_at(double t, double& local) const;

  std::vector<robot::VectorX> waypoints_;
  std::vector<Segment> segments_;
  std::vector<double> times_;  // arrival at each waypoint; times_[0] = 0
};

}  // namespace maintbot::motion
