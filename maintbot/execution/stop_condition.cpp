#include "maintbot/execution/stop_condition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace maintbot::execution {

using skills::Predicate;
using skills::PredicateKind;
using Signal = skills::ApResult::Signal;

bool predicate_holds(const Predicate& p, const CycleReadings& r, const control::Setpoint& goal,
                     int settle_frames) noexcept {
  switch (p.kind) {
    case PredicateKind::kPoseReached: {
      const Vector6 e_W = pose_error(r.X_WT, goal.X_WG);
      const Rotation R_WK = (goal.frame == TaskFrame::kWorld ? Rotation(Rotation::Identity())
                                                             : Rotation(r.X_WT.linear())) *
                            goal.R_FK;
      Vector6 e_K;
      e_K << R_WK.transpose() * e_W.head<3>(), R_WK.transpose() * e_W.tail<3>();
      for (std::size_t i = 0; i < 6; ++i) {
        if (goal.axes[i] != control::AxisControl::kPosition) {
          e_K[static_cast<Eigen::Index>(i)] = 0.0;
        }
      }
      return e_K.head<3>().norm() < std::max(p.tolerance, 1e-4) &&
             e_K.tail<3>().norm() < std::max(p.angle_tolerance, 1e-3);
    }
    case PredicateKind::kFeatureError:
      return r.settled_frames >= settle_frames;
    case PredicateKind::kForceAbove:
      return std::abs(r.F_K[p.axis]) > p.threshold;
    case PredicateKind::kForceBelow:
      return std::abs(r.F_K[p.axis]) < p.threshold;
    case PredicateKind::kForceDrop:
      return r.peak_force_n - std::abs(r.F_K[p.axis]) > p.threshold;
    case PredicateKind::kTravelled:
      return (r.X_WT.translation() - r.p_start).norm() > p.tolerance;
    case PredicateKind::kToolDone:
      return r.tool == robot::ToolActivity::kDone;
    case PredicateKind::kToolFault:
      return r.tool == robot::ToolActivity::kFailed;
  }
  return false;
}

bool success_holds(const std::vector<Predicate>& success, bool all_of, const CycleReadings& r,
                   const control::Setpoint& goal, int settle_frames) noexcept {
  if (success.empty()) return false;
  bool done = all_of;
  for (const Predicate& p : success) {
    const bool holds = predicate_holds(p, r, goal, settle_frames);
    done = all_of ? (done && holds) : (done || holds);
  }
  return done;
}

Signal failure_signal(const Predicate& p, const Wrench& F_K, const robot::ToolStatus& tool,
                      std::string& detail) {
  if (p.kind == PredicateKind::kTravelled) {
    detail = "no contact within the expected travel";
    return Signal::kContactNotFound;
  }
  if (p.kind == PredicateKind::kForceAbove && p.axis >= 3) {
    detail = fmt::format("torque {:.2f} N·m about {} above the limit {:.2f} N·m", F_K[p.axis],
                         "xyz"[p.axis - 3], p.threshold);
    return Signal::kTorqueLimit;
  }
  if (p.kind == PredicateKind::kToolFault || p.kind == PredicateKind::kForceAbove) {
    detail = tool.message.empty() ? "force guard" : tool.message;
    if (tool.bit_stalled) return Signal::kTorqueLimit;
    return p.kind == PredicateKind::kForceAbove ? Signal::kForceLimit : Signal::kCamOut;
  }
  detail = "failure condition";
  return Signal::kGoalNotReached;
}

Signal timeout_signal(const skills::SkillPrimitive& ap, const std::vector<Predicate>& success,
                      bool visual, bool wait_for_tool, std::string& detail) {
  detail = fmt::format("time-out after {:.1f} s", ap.lambda.timeout);
  if (visual) return Signal::kFeaturesLost;
  for (const Predicate& p : success) {
    if (p.kind == PredicateKind::kForceAbove) return Signal::kContactNotFound;
  }
  if (wait_for_tool) {
    return ap.tau.cmd == skills::ToolCmd::kUnscrew ? Signal::kCamOut : Signal::kToolChangerFault;
  }
  return Signal::kGoalNotReached;
}

}  // namespace maintbot::execution
