// The one inverse kinematics of maintbot (issue 16): damped least squares on a chain,
//   q <- clamp(q + dq),  dq = J^T (J J^T + lambda^2 I)^-1 e,  |dq|_inf cut to max_step_rad,
// for a frame F on the last link, with a pluggable error term e (the goal minus where F is,
// [linear; angular] in W: a whole pose, or a position and an axis for a camera) and a pluggable
// test of when e is small enough. The executor's transfers, perception's view poses, the path
// planner's tool-centre paths, the tests, the benchmarks and the example all call it.
#pragma once

#include <functional>
#include <limits>
#include <span>

#include "maintbot/core/pose.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::robot {

struct IkStep {
  int max_iterations = 300;
  double damping_squared = 1e-4;  // lambda^2 of (J J^T + lambda^2 I)
  double max_step_rad = std::numeric_limits<double>::infinity();  // per joint and iteration
  bool clamp_to_limits = true;  // every iterate inside the joint limits
  // Redundancy, for chains of more than six joints only (a six-axis arm has no null space to
  // use, and its solutions stay as they were): each step adds a motion in the null space of J,
  //   dq += (I - J^+ J) dq_0,  dq_0 = k_p W (q_p - q) - k_l grad H(q)  (core/redundancy.hpp),
  // that draws q towards the preferred posture q_p (the middle of the joint ranges when empty)
  // and away from the limits (the Chan-Dubey criterion H).
  // Once `done` holds, a redundant chain goes on moving in the null space for up to this many
  // steps while `done` keeps holding (and ends at the last iterate where it did).
  int settling_iterations = 30;
  double posture_gain = 0.05;
  double limit_gain = 0.3;
  std::span<const double> preferred_q{};  // q_p, dof() values (or none)
};

struct IkResult {
  VectorX q;               // the last iterate (the solution when converged)
  bool converged = false;  // `done` held for it
  int iterations = 0;      // steps taken
};

// e(X_WF): the goal minus the frame's pose X_WF, [linear; angular] in W.
using IkErrorTerm = std::function<Vector6(const Pose& X_WF)>;
// Whether e is small enough to stop.
using IkDone = std::function<bool(const Vector6& e)>;

// Iterates from q: done(e) is tested before each step, so it holds for the result when converged;
// after max_iterations steps the last iterate comes back untested (a caller may test it).
[[nodiscard]] IkResult solve_ik(const Kinematics& kinematics, const Pose& X_LF, VectorX q,
                                const IkErrorTerm& error, const IkDone& done,
                                const IkStep& step = {});

// Where a whole pose counts as reached.
struct PoseTolerance {
  double position_m = 1e-3;
  double angle_rad = 1e-2;
};

// The common case: F onto X_WG (core's pose_error), done within `tolerance`.
[[nodiscard]] IkResult solve_pose_ik(const Kinematics& kinematics, const Pose& X_LF,
                                     const Pose& X_WG, VectorX q, const PoseTolerance& tolerance,
                                     const IkStep& step = {});

}  // namespace maintbot::robot
