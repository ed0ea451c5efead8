// RobotExecutor's transfer routing: via points above the cell, the tool-symmetry turn and the
// wrist range, inverse kinematics for joint-space transfers, and the legs that follow a path.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"

namespace maintbot::execution {

using skills::Predicate;
using skills::PredicateKind;
using skills::SkillPrimitive;
using Signal = skills::ApResult::Signal;

namespace {
constexpr double kTurnInJointSpace = 1.0;  // rad of tool turn above which a leg is a transfer
constexpr double kWristMargin = 0.1;       // rad a wrist turn keeps from the last joint's limits
// rad a gripper turns a part before it regrips. Longer strokes were measured on the Panda
// (5.6 rad) and the UR5 (up to 12.4 rad): the load across the axis grows with the time the held
// turn lasts (20–50 N and up to 8 N·m of tilt by the stroke's end, which standing still does not
// relieve) and the arm springs into the part when the fingers open; the cap failed 2 of 3 on each
// arm. Since the depth camera and the localizer were fixed, the UR5 (12.4 rad) and the LWA4p
// (4.0 rad) turn it in 10 of 10 and the Panda fails 10 of 10 at 5.6 rad, 2 of 10 at 4.0 rad:
// the limit belongs to the arm, and until it comes with the arm this one holds for all
// (docs/control.md).
constexpr double kMaxGripperStroke = 3.0;

// rad X_B is turned from X_A about X_A's own z (signed, within ±π).
double turn_about_own_z(const Pose& X_A, const Pose& X_B) {
  const Eigen::Matrix3d R = X_A.linear().transpose() * X_B.linear();
  return std::atan2(R(1, 0), R(0, 0));
}
}  // namespace

std::vector<Pose> RobotExecutor::via_points(const Pose& X_WT, const Pose& X_WG) const {
  std::vector<Pose> via;
  const Vector3 a = X_WT.translation(), b = X_WG.translation();
  const double horizontal = (b - a).head<2>().norm();
  if (horizontal > 0.03) {
    // Straight up out of where the tool is, across in joint space above everything, straight
    // down onto the goal.
    via.push_back(reachable_above(X_WT, std::max(a.z() + 0.10, profile_.safe_height)));
    via.push_back(reachable_above(X_WG, std::max(b.z() + 0.08, profile_.safe_height)));
  }
  via.push_back(X_WG);
  return via;
}

Pose RobotExecutor::reachable_above(const Pose& X, double z) const {
  // Far out with a long tool the safe height can lie at the edge of the workspace: the elbow
  // stretches and the vertical leg from there stalls in the singularity. Lower the via point
  // until the arm reaches it with some dexterity left (never below 3 cm above X).
  constexpr double kStep = 0.02;
  constexpr double kMinSingularValue = 0.03;  // of the TCP Jacobian, m/rad or rad/rad
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_LT = tcp_on_last_link();
  robot::Matrix6X J(6, kin.dof());
  const double z_low = X.translation().z() + 0.03;
  Pose via = X;
  for (double height = z; height >= z_low - 1e-9; height -= kStep) {
    via.translation().z() = height;
    const std::optional<robot::VectorX> q = solve_ik(via);
    if (!q) continue;
    kin.jacobian(*q, X_LT, J);
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, Eigen::Dynamic>> svd(J);
    if (svd.singularValues().minCoeff() >= kMinSingularValue) return via;
  }
  via.translation().z() = z;
  return via;
}

Pose RobotExecutor::tcp_on_last_link() const {
  return robot_.kinematics().frame_on_last_link(robot::ArmFrame::kFlange) *
         robot_.tool_status().X_FT;
}

double wrist_stroke(const robot::Kinematics& kinematics) {
  const robot::JointLimits& limits = kinematics.limits();
  const Eigen::Index last = limits.lower.size() - 1;
  return std::min(limits.upper(last) - limits.lower(last) - 2.0 * kWristMargin, kMaxGripperStroke);
}

double RobotExecutor::wrist_turn_within_range(const Pose& X_WT0, double wanted) const {
  const robot::Kinematics& kin = robot_.kinematics();
  const robot::JointLimits& limits = kin.limits();
  const Eigen::Index last = joints_.q.size() - 1;
  robot::Matrix6X J(6, joints_.q.size());
  kin.jacobian(joints_.q, tcp_on_last_link(), J);
  // How far the TCP turns about its own z per radian of the last joint (±1 when they align).
  const double gain = J.block<3, 1>(3, last).dot(X_WT0.linear().col(2));
  if (std::abs(gain) < 0.9) return wanted;  // the last joint does not turn the tool axis
  const double q_end = std::clamp(joints_.q(last) + wanted / gain,
                                  limits.lower(last) + kWristMargin,
                                  limits.upper(last) - kWristMargin);
  return gain * (q_end - joints_.q(last));
}

Signal RobotExecutor::run_wrist_turn(const SkillPrimitive& ap, control::Setpoint& hm,
                                     const Pose& X_WT0, const std::vector<Predicate>& until,
                                     const std::vector<Predicate>& guard, double deadline,
                                     skills::ModeTimes& times, std::string& detail,
                                     bool& stopped_short, double& turned) {
  constexpr double kMaxLeg = 3.0;           // rad per goal: the rotation error stays below π
  constexpr double kLegAngleTolerance = 0.3;  // rad: a leg hands over before it slows down
  const double wanted = ap.hm.turn != 0.0 ? ap.hm.turn : turn_about_own_z(X_WT0, hm.X_WG);
  const double angle = wrist_turn_within_range(X_WT0, wanted);
  const Vector3 p_goal = hm.X_WG.translation();
  double end_tolerance = 0.01;  // rad: the last leg's, as the stop condition gives it
  for (const Predicate& p : until) {
    if (p.kind == PredicateKind::kPoseReached) end_tolerance = p.angle_tolerance;
  }
  const int legs = std::max(1, static_cast<int>(std::ceil(std::abs(angle) / kMaxLeg)));
  spdlog::debug("wrist turn: {:.2f} rad asked, {:.2f} within the last joint's range, {} goal(s)",
                wanted, angle, legs);
  stopped_short = false;
  turned = 0.0;
  Signal signal = Signal::kNone;
  for (int leg = 1; leg <= legs && signal == Signal::kNone && !stopped_short; ++leg) {
    const double fraction = static_cast<double>(leg) / legs;
    hm.X_WG = rotated_about_own_z(X_WT0, fraction * angle);
    hm.X_WG.translation() = X_WT0.translation() + fraction * (p_goal - X_WT0.translation());
    std::vector<Predicate> stop = until;
    if (leg < legs) {
      for (Predicate& p : stop) {
        if (p.kind == PredicateKind::kPoseReached) p.angle_tolerance = kLegAngleTolerance;
      }
    }
    const Pose X_WT_leg = robot_.tcp_pose();
    signal = run_move(ap, hm, stop, false, guard, deadline, false, times, detail);
    // The turn as the TCP made it (on a redundant arm other joints than the last one share it),
    // leg by leg: each is less than π.
    const Pose X_WT = robot_.tcp_pose();
    turned += turn_about_own_z(X_WT_leg, X_WT);
    // Ended by a force condition short of its leg (e.g. the part met its seat).
    const double turn_left =
        std::abs(X_WT.linear().col(2).dot(pose_error(X_WT, hm.X_WG).tail<3>()));
    stopped_short =
        signal == Signal::kNone && turn_left > (leg < legs ? kLegAngleTolerance : end_tolerance);
  }
  return signal;
}

std::optional<robot::VectorX> RobotExecutor::solve_ik(const Pose& X_WG) const {
  // Two seeds: where the arm is, and its start-up configuration; the solution deeper inside the
  // joint limits wins.
  const robot::JointLimits& limits = robot_.kinematics().limits();
  std::optional<robot::VectorX> best;
  double best_margin = -1e9;
  for (const robot::VectorX& seed : {joints_.q, q_home_}) {
    const std::optional<robot::VectorX> q = solve_ik_from(X_WG, seed);
    if (!q) continue;
    const double margin = std::min((*q - limits.lower).minCoeff(), (limits.upper - *q).minCoeff());
    if (margin > best_margin) {
      best_margin = margin;
      best = q;
    }
  }
  return best;
}

std::optional<robot::VectorX> RobotExecutor::solve_ik_from(const Pose& X_WG,
                                                           robot::VectorX q) const {
  // A transfer target needs no more than a millimetre: the Cartesian legs finish the approach.
  constexpr robot::PoseTolerance kTransferTarget{1e-3, 1e-2};
  robot::IkStep step;
  step.max_iterations = 300;
  step.max_step_rad = 0.3;
  robot::IkResult ik = robot::solve_pose_ik(robot_.kinematics(), tcp_on_last_link(), X_WG,
                                            std::move(q), kTransferTarget, step);
  if (!ik.converged) return std::nullopt;
  return std::move(ik.q);
}

double RobotExecutor::choose_tool_symmetry(const Pose& X_WG) const {
  const std::optional<std::size_t> tool = mounted_tool_index();
  if (!tool) return 0.0;
  const int order = tool_symmetry_order(assembly_.tools()[*tool].kind);
  const robot::JointLimits& limits = robot_.kinematics().limits();
  double best_phi = phi_, best_margin = -1e9;
  for (int k = 0; k < order; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / order;
    const std::optional<robot::VectorX> q = solve_ik(rotated_about_own_z(X_WG, phi));
    if (!q) continue;
    const double margin = std::min((*q - limits.lower).minCoeff(), (limits.upper - *q).minCoeff());
    if (margin > best_margin + 1e-6) {
      best_margin = margin;
      best_phi = phi;
    }
  }
  return best_phi;
}

Signal RobotExecutor::follow(const SkillPrimitive& ap, control::Setpoint hm,
                             const std::vector<Pose>& path, const std::vector<Predicate>& failure,
                             double deadline, skills::ModeTimes& times, std::string& detail) {
  Signal signal = Signal::kNone;
  for (std::size_t k = 0; k < path.size() && signal == Signal::kNone; ++k) {
    const bool last = k + 1 == path.size();
    const Pose X_WT = robot_.tcp_pose();
    // Across the cell, or a large turn of the tool in place (the tool's other symmetry turn): a
    // Cartesian leg would turn the wrist's last joints along a straight rotation that a 7-axis
    // wrist may not be able to follow; a joint-space transfer gets there whatever the posture.
    const bool across = (path[k].translation() - X_WT.translation()).head<2>().norm() > 0.03;
    const double turn = Eigen::AngleAxisd(X_WT.linear().transpose() * path[k].linear()).angle();
    const bool transfer = across || turn > kTurnInJointSpace;
    if (transfer) {
      const std::optional<robot::VectorX> q = solve_ik(path[k]);
      if (q) {
        signal = run_transfer(*q, deadline, times, detail);
        continue;
      }
      const Vector3 g = path[k].translation();
      if (across) {
        // Out of the arm's reach (or its joint limits): a Cartesian leg towards it stalled for
        // the primitive's whole time-out, and every retry again. The plan has to change.
        detail = fmt::format("no joint configuration reaches ({:.3f}, {:.3f}, {:.3f}) m", g.x(),
                             g.y(), g.z());
        return Signal::kNoPath;
      }
      spdlog::debug("transfer: no IK to turn the tool at ({:.3f}, {:.3f}, {:.3f}); a Cartesian leg",
                    g.x(), g.y(), g.z());
    }
    hm.X_WG = path[k];
    const Predicate reached{PredicateKind::kPoseReached, 2, 0.0,
                            last ? profile_.skills.position_tolerance : profile_.via_tolerance,
                            last ? profile_.skills.angle_tolerance : 0.05};
    signal = run_move(ap, hm, {reached}, false, failure, deadline, false, times, detail);
  }
  return signal;
}

Signal RobotExecutor::run_via_leg(const SkillPrimitive& ap, const control::Setpoint& hm,
                                  double deadline, skills::ModeTimes& times, std::string& detail) {
  const Predicate reached{PredicateKind::kPoseReached, 2, 0.0, profile_.via_tolerance, 0.05};
  return run_move(ap, hm, {reached}, false, {}, deadline, false, times, detail);
}

Signal RobotExecutor::run_joint_move(const robot::VectorX& q_goal, double deadline,
                                     skills::ModeTimes& times, std::string& detail) {
  const robot::Kinematics& kin = robot_.kinematics();
  const control::SwitchingControllerParams& params = controller_.params();
  control::SafetyFilter safety;
  safety.configure(params.safety, params.joints, profile_.control_period);
  const Pose X_LT = tcp_on_last_link();
  // Synchronized: every joint arrives together, the slowest at the profile's joint speed.
  const double speed = std::min(1.0, params.position.max_angular_velocity);
  const double gain = 2.0 * params.position.gain_angular;
  const std::uint64_t move = ++moves_;
  while (true) {
    read_state();
    const control::JointVector q = joints_.q;
    const control::JointVector e = q_goal - joints_.q;
    if (e.cwiseAbs().maxCoeff() < 2e-3 && joints_.qd.cwiseAbs().maxCoeff() < 0.02)
      return Signal::kNone;
    control::JointVector qd = gain * e;
    const double peak = qd.cwiseAbs().maxCoeff();
    if (peak > speed) qd *= speed / peak;
    if (sensors_stale(safety, joints_.time_s)) {
      qd.setZero();  // a protective stop until the data is fresh again
      safety.reset();
    }
    (void)safety.limit_joint_velocity(q, qd);
    const Pose X_WT = kin.forward(joints_.q, X_LT);
    if (transfer_force_exceeded(safety, joints_.q)) {
      detail = "contact force above the limit during a transfer";
      return Signal::kForceLimit;
    }
    times.path += profile_.control_period;
    if (observer_) {
      CycleSample sample;
      sample.move = move;
      sample.t = now();
      sample.X_WT = X_WT;
      observer_(sample);
    }
    if (now() >= deadline) {
      detail = "transfer did not arrive in time";
      return Signal::kGoalNotReached;
    }
    step_period(qd);
  }
}

}  // namespace maintbot::execution
