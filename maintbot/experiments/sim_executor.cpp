#include "maintbot/experiments/sim_executor.hpp"

#include <Eigen/SVD>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maintbot/control/admittance_controller.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"

namespace maintbot::experiments {
namespace {

using skills::ApKind;
using skills::ApResult;
using skills::ControlMode;
using skills::Predicate;
using skills::PredicateKind;
using skills::SkillPrimitive;
using skills::ToolCmd;
using Signal = skills::ApResult::Signal;

control::TaskFrame to_control(skills::TaskFrame frame) {
  switch (frame) {
    case skills::TaskFrame::kWorld: return control::TaskFrame::kWorld;
    case skills::TaskFrame::kTcp: return control::TaskFrame::kTcp;
    case skills::TaskFrame::kTool: return control::TaskFrame::kTool;
    case skills::TaskFrame::kRgbd: return control::TaskFrame::kRgbd;
  }
  return control::TaskFrame::kWorld;
}

control::AxisControl to_control(ControlMode mode) {
  switch (mode) {
    case ControlMode::kFtc: return control::AxisControl::kForce;
    case ControlMode::kVsc: return control::AxisControl::kVisual;
    case ControlMode::kNone:
    case ControlMode::kPos: break;
  }
  return control::AxisControl::kPosition;
}

bool is_tool_predicate(const Predicate& p) {
  return p.kind == PredicateKind::kToolDone || p.kind == PredicateKind::kToolFault;
}


// The highest point of the work piece, tools and storage, so transfers pass above all of it.
double top_of_cell(const model::Assembly& a) {
  double top = 0.0;
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const model::Shape& s = a.component(i).shape;
    const double half = s.type == model::ShapeType::kBox ? 0.5 * s.box_size.norm()
                                                          : std::hypot(s.radius, 0.5 * s.length);
    top = std::max(top, a.X_WC(i).translation().z() + half);
  }
  return top;
}

}  // namespace

std::vector<Pose> camera_in_tool_frames(const robot::RobotInterface& robot,
                                        const std::vector<Pose>& X_KT) {
  robot::JointState js;
  robot.read_joint_state(js);
  const robot::Kinematics& kin = robot.kinematics();
  const Pose X_FCam = kin.forward(js.q, robot::ArmFrame::kFlange).inverse() *
                      kin.forward(js.q, robot::ArmFrame::kCamera);
  std::vector<Pose> out;
  for (const Pose& X : X_KT) out.push_back(X.inverse() * X_FCam);
  return out;
}

SimExecutor::SimExecutor(const model::Assembly& assembly, robot::RobotInterface& robot,
                         ExecutionProfile profile, std::vector<Pose> tool_coupling_offsets)
    : assembly_(assembly),
      robot_(robot),
      profile_(std::move(profile)),
      X_KT_(std::move(tool_coupling_offsets)) {
  if (X_KT_.size() != assembly_.tools().size()) {
    throw ScenarioError("one coupling offset per tool is needed");
  }
  for (const std::string& name : robot_.component_names()) {
    const auto index = assembly_.find_component(name);
    component_of_robot_.push_back(index ? static_cast<int>(*index) : -1);
  }
  J_.resize(6, robot_.kinematics().dof());
  robot_.read_joint_state(joints_);
  q_home_ = joints_.q;
  // Above the work piece, the storage and the parked tools (their couplings stand X_KT above
  // the rack's TCP pose), so no transfer sweeps through a neighbouring tool.
  double top = top_of_cell(assembly_);
  for (std::size_t t = 0; t < X_KT_.size(); ++t) {
    top = std::max(top, assembly_.tools()[t].X_WR.translation().z() + X_KT_[t].translation().norm());
  }
  profile_.safe_height = top + 0.06;
  read_state();
}

void SimExecutor::read_state() {
  robot_.read_joint_state(joints_);
}

Pose SimExecutor::tcp_pose() const { return robot_.tcp_pose(); }

void SimExecutor::step_period(const Eigen::Matrix<double, 6, 1>& qd) {
  (void)robot_.command_joint_velocity(qd);
  const int steps =
      std::max(1, static_cast<int>(std::lround(profile_.control_period / robot_.control_period_s())));
  for (int i = 0; i < steps; ++i) {
    robot_.step();
    (void)filtered_wrench();
  }
}

Wrench SimExecutor::filtered_wrench() {
  wrench_filter_.add(robot_.wrist_wrench_time_s(), robot_.wrist_wrench());
  return wrench_filter_.value();
}

bool SimExecutor::sensors_stale(const control::SafetyFilter& safety,
                                double joint_state_time) const {
  const control::SensorStamps stamps{now(), joint_state_time, robot_.wrist_wrench_time_s(), now(),
                                     false};
  return safety.check_sensors(stamps) == control::ControlStatus::kStoppedStaleSensor;
}

std::optional<std::size_t> SimExecutor::mounted_tool_index() const {
  const std::string name = robot_.tool_status().mounted_tool;
  if (name.empty()) return std::nullopt;
  return assembly_.find_tool(name);
}

std::optional<std::size_t> SimExecutor::held_index() const {
  const int held = robot_.tool_status().held_component;
  if (held < 0 || held >= static_cast<int>(component_of_robot_.size())) return std::nullopt;
  const int c = component_of_robot_[static_cast<std::size_t>(held)];
  if (c < 0) return std::nullopt;
  return static_cast<std::size_t>(c);
}

std::vector<Pose> SimExecutor::via_points(const Pose& X_WT, const Pose& X_WG) const {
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

Pose SimExecutor::reachable_above(const Pose& X, double z) const {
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

bool SimExecutor::issue_tool(const SkillPrimitive& ap, std::string& detail) {
  robot::ToolCommand cmd;
  const bool screwdriver =
      ap.tau.tool && assembly_.tools()[*ap.tau.tool].kind == model::ToolKind::kScrewdriver;
  switch (ap.tau.cmd) {
    case ToolCmd::kAttach:
      cmd.action = robot::ToolAction::kAttach;
      cmd.tool = assembly_.tools()[*ap.tau.tool].name;
      break;
    case ToolCmd::kDetach: cmd.action = robot::ToolAction::kRelease; break;
    case ToolCmd::kOpen:
      cmd.action = screwdriver ? robot::ToolAction::kDisengage : robot::ToolAction::kOpenGripper;
      break;
    case ToolCmd::kClose:
      if (screwdriver) {
        // Picking a screw with the bit: a short low-torque turn engages the head.
        cmd.action = robot::ToolAction::kTurn;
        cmd.direction = robot::TurnDirection::kTighten;
        cmd.speed_rad_s = 2.0;
        cmd.torque_limit_nm = 0.05;
        cmd.angle_rad = 0.3;
      } else {
        cmd.action = robot::ToolAction::kCloseGripper;
      }
      break;
    case ToolCmd::kUnscrew:
    case ToolCmd::kScrew:
      cmd.action = robot::ToolAction::kTurn;
      cmd.direction = ap.tau.cmd == ToolCmd::kUnscrew ? robot::TurnDirection::kLoosen
                                                      : robot::TurnDirection::kTighten;
      cmd.speed_rad_s = profile_.screwdriver_speed;
      cmd.torque_limit_nm = ap.tau.value;
      cmd.angle_rad = ap.tau.angle;
      break;
    case ToolCmd::kTurnOut:
    case ToolCmd::kTurnIn:
    case ToolCmd::kCalibrate:
    case ToolCmd::kNone: return true;  // wrist motion or nothing for the tool
  }
  if (robot_.command_tool(cmd) == robot::CommandResult::kRejected) {
    detail = robot_.tool_status().message;
    return false;
  }
  return true;
}

Pose SimExecutor::tcp_on_last_link() const {
  return robot_.kinematics().frame_on_last_link(robot::ArmFrame::kFlange) *
         robot_.tool_status().X_FT;
}

Pose SimExecutor::within_wrist_range(const Pose& X_WT0, const Pose& X_WG) const {
  constexpr double kMargin = 0.1;  // rad kept from the last joint's limits
  const robot::Kinematics& kin = robot_.kinematics();
  const robot::JointLimits& limits = kin.limits();
  const Eigen::Index last = joints_.q.size() - 1;
  const Pose X_LT = tcp_on_last_link();
  robot::Matrix6X J(6, joints_.q.size());
  kin.jacobian(joints_.q, X_LT, J);
  // How far the TCP turns about its own z per radian of the last joint (±1 when they align).
  const double gain = J.block<3, 1>(3, last).dot(X_WT0.linear().col(2));
  if (std::abs(gain) < 0.9) return X_WG;  // the last joint does not turn the tool axis
  const Eigen::Matrix3d R = X_WT0.linear().transpose() * X_WG.linear();
  const double wanted = std::atan2(R(1, 0), R(0, 0));
  const double q_end = std::clamp(joints_.q(last) + wanted / gain, limits.lower(last) + kMargin,
                                  limits.upper(last) - kMargin);
  Pose X = rotated_about_own_z(X_WT0, gain * (q_end - joints_.q(last)));
  X.translation() = X_WG.translation();
  return X;
}

std::optional<robot::VectorX> SimExecutor::solve_ik(const Pose& X_WG) const {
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

std::optional<robot::VectorX> SimExecutor::solve_ik_from(const Pose& X_WG,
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

double SimExecutor::choose_tool_symmetry(const Pose& X_WG) const {
  const std::optional<std::size_t> tool = mounted_tool_index();
  if (!tool) return 0.0;
  const int order = assembly_.tools()[*tool].kind == model::ToolKind::kScrewdriver ? 12 : 2;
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

Signal SimExecutor::follow(const SkillPrimitive& ap, control::HybridMove hm,
                          const std::vector<Pose>& path, const std::vector<Predicate>& failure,
                          double deadline, skills::ModeTimes& times, std::string& detail) {
  Signal signal = Signal::kNone;
  for (std::size_t k = 0; k < path.size() && signal == Signal::kNone; ++k) {
    const bool last = k + 1 == path.size();
    const Vector3 from = robot_.tcp_pose().translation();
    const bool transfer = (path[k].translation() - from).head<2>().norm() > 0.03;
    if (transfer) {
      const std::optional<robot::VectorX> q = solve_ik(path[k]);
      if (q) {
        signal = run_transfer(*q, deadline, times, detail);
        continue;
      }
    }
    hm.X_WG = path[k];
    const Predicate reached{PredicateKind::kPoseReached, 2, 0.0,
                            last ? profile_.skills.position_tolerance : profile_.via_tolerance,
                            last ? profile_.skills.angle_tolerance : 0.05};
    signal = run_move(ap, hm, {reached}, false, failure, deadline, false, times, detail);
  }
  return signal;
}

Signal SimExecutor::run_via_leg(const SkillPrimitive& ap, const control::HybridMove& hm,
                                double deadline, skills::ModeTimes& times, std::string& detail) {
  const Predicate reached{PredicateKind::kPoseReached, 2, 0.0, profile_.via_tolerance, 0.05};
  return run_move(ap, hm, {reached}, false, {}, deadline, false, times, detail);
}

Signal SimExecutor::run_joint_move(const robot::VectorX& q_goal, double deadline,
                                  skills::ModeTimes& times, std::string& detail) {
  const robot::Kinematics& kin = robot_.kinematics();
  const control::SwitchingControllerParams& params = controller_.params();
  control::SafetyFilter safety;
  safety.configure(params.safety, params.joints, profile_.control_period);
  const Pose X_LT = tcp_on_last_link();
  // Synchronized: every joint arrives together, the slowest at the profile's joint speed.
  const double speed = std::min(1.0, params.position.max_angular_velocity);
  const double gain = 2.0 * params.position.gain_angular;
  while (true) {
    read_state();
    const Eigen::Matrix<double, 6, 1> q = joints_.q;
    const Eigen::Matrix<double, 6, 1> e = q_goal - joints_.q;
    if (e.cwiseAbs().maxCoeff() < 2e-3 && joints_.qd.cwiseAbs().maxCoeff() < 0.02) return Signal::kNone;
    Eigen::Matrix<double, 6, 1> qd = gain * e;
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

ApResult SimExecutor::execute(const SkillPrimitive& ap, const skills::WorldState& world) {
  ApResult result;
  world_ = &world;
  wrench_filter_.reset();
  read_state();
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_FT = robot_.tool_status().X_FT;
  const Pose X_WF = kin.forward(joints_.q, robot::ArmFrame::kFlange);
  const Pose X_WT0 = X_WF * X_FT;
  Pose X_TC = X_WT0.inverse() * robot_.camera_pose();
  X_TC.linear() = Eigen::Quaterniond(X_TC.linear()).normalized().toRotationMatrix();

  control::SwitchingControllerParams params = profile_.controller;
  params.X_TC = X_TC;
  if (ap.hm.speed > 0.0) {
    params.position.max_linear_velocity = std::min(params.position.max_linear_velocity, ap.hm.speed);
  }
  for (std::size_t axis = 0; axis < 6; ++axis) {
    if (!ap.hm.held[axis]) continue;
    const auto i = static_cast<Eigen::Index>(axis);
    params.admittance.mass[i] = profile_.held_admittance.mass[i];
    params.admittance.damping[i] = profile_.held_admittance.damping[i];
    params.admittance.stiffness[i] = profile_.held_admittance.stiffness[i];
  }
  params.X_TS = Pose::Identity();  // the wrench is handed over in T (see run_move)
  params.X_TL = Pose::Identity();
  // Force/torque tare before a contact move, unless the previous AP ended in contact: then its
  // bias stays (configure() clears it).
  const control::ForceTorqueBias bias = controller_.wrench_bias();
  controller_.configure(params);
  if (in_contact_) controller_.wrench_bias() = bias;
  const bool force_axes = skills::uses_mode(ap.hm.control, ControlMode::kFtc);
  const bool tool_only = !skills::moves(ap.hm.control);

  // The tool's symmetry turn is chosen on free-space transfers only, and kept through everything
  // near or in contact (a wrist that turned while the bit sits in a screw head or the fingers
  // hold a part would drag it along) and while the gripper holds a part (the part turns with it).
  const std::optional<std::size_t> mounted = mounted_tool_index();
  const bool gripper_holding = mounted &&
                               assembly_.tools()[*mounted].kind == model::ToolKind::kGripper &&
                               robot_.tool_status().held_component >= 0;
  if (ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool || !mounted) {
    phi_ = 0.0;
  } else if ((ap.kind == ApKind::kRoughPos || ap.kind == ApKind::kRelease) && !gripper_holding) {
    phi_ = choose_tool_symmetry(ap.hm.X_WG);
  }

  control::HybridMove hm;
  hm.frame = to_control(ap.hm.frame);
  for (std::size_t i = 0; i < 6; ++i) hm.axes[i] = to_control(ap.hm.control[i]);
  hm.X_WG = rotated_about_own_z(ap.hm.X_WG, phi_);
  hm.F_des_K = ap.hm.F_des;

  std::vector<Predicate> success, tool_success;
  for (const Predicate& p : ap.lambda.success) {
    (is_tool_predicate(p) ? tool_success : success).push_back(p);
  }
  const double deadline = now() + ap.lambda.timeout;
  std::string detail;
  Signal signal = Signal::kNone;
  in_contact_ = false;

  const bool transfer = ap.kind == ApKind::kRoughPos || ap.kind == ApKind::kRelease ||
                        ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool;
  if (ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool) {
    // The flange meets the tool's coupling from above.
    const std::size_t tool = *ap.tau.tool;
    Pose X_WG = assembly_.tools()[tool].X_WR;
    if (ap.kind == ApKind::kGetTool) X_WG = X_WG * X_KT_[tool].inverse() * X_FT;
    std::vector<Pose> path = via_points(X_WT0, translated(X_WG, Vector3(0, 0, 0.08)));
    path.push_back(X_WG);
    signal = follow(ap, hm, path, {}, deadline, result.times, detail);
    if (signal == Signal::kNone) {
      if (!issue_tool(ap, detail)) {
        signal = Signal::kToolChangerFault;
      } else {
        hm.X_WG = tcp_pose();
        signal = run_move(ap, hm, {}, false, {}, deadline, true, result.times, detail);
        if (signal != Signal::kNone) signal = Signal::kToolChangerFault;
      }
    }
    if (signal == Signal::kNone && ap.kind == ApKind::kPutTool) {
      // Leave the parked tool upwards.
      hm.X_WG = translated(robot_.tcp_pose(), Vector3(0, 0, 0.08));
      signal = run_via_leg(ap, hm, deadline, result.times, detail);
    }
  } else if (transfer) {
    const std::vector<Pose> path = via_points(X_WT0, hm.X_WG);
    signal = follow(ap, hm, path, ap.lambda.failure, deadline, result.times, detail);
  } else {
    servo_.clear();
    if (ap.kind == ApKind::kFinePos && ap.hm.vsc_component) {
      // Desired features: the markers seen from the pre-pose with the real camera mount, each at
      // its component's believed pose; the servoed component's first, then those of every other
      // component in place, so the servo keeps three points when the tool hides some.
      const Pose X_CamW = (hm.X_WG * X_TC).inverse();
      const auto add = [&](std::size_t c) {
        const std::vector<Vector3>& markers = assembly_.component(c).markers_C;
        for (std::size_t k = 0; k < markers.size(); ++k) {
          const Vector3 p = X_CamW * world.objects[c].X_WC * markers[k];
          if (p.z() <= 0.0) continue;
          ServoMarker m{static_cast<int>(c), static_cast<int>(k), {}};
          m.desired.s = Eigen::Vector2d(p.x() / p.z(), p.y() / p.z());
          m.desired.depth = p.z();
          servo_.push_back(m);
        }
      };
      add(*ap.hm.vsc_component);
      for (std::size_t c = 0; c < world.objects.size(); ++c) {
        const bool in_place = world.objects[c].status == skills::ObjectStatus::kInPlace ||
                              assembly_.component(c).is_base();
        if (c != *ap.hm.vsc_component && in_place) add(c);
      }
    }
    if (!ap.tau.at_end && ap.tau.cmd != ToolCmd::kNone && !issue_tool(ap, detail)) {
      signal = Signal::kToolChangerFault;
    }
    const bool turning = ap.tau.cmd == ToolCmd::kUnscrew || ap.tau.cmd == ToolCmd::kScrew;
    const bool wrist_stroke = ap.tau.cmd == ToolCmd::kTurnOut || ap.tau.cmd == ToolCmd::kTurnIn;
    bool seated = false;
    if (signal == Signal::kNone) {
      if (wrist_stroke) {
        // Gripper turning stroke: the wrist turns to the AP's goal, or as far as its last joint
        // goes; the thread follows.
        hm.X_WG = within_wrist_range(X_WT0, hm.X_WG);
        const Predicate reached{PredicateKind::kPoseReached, 2, 0.0, 0.002, 0.01};
        std::vector<Predicate> until{reached};
        for (const Predicate& p : ap.lambda.success) {
          if (p.kind == PredicateKind::kForceAbove) until.push_back(p);  // e.g. seated
        }
        std::vector<Predicate> guard;  // the wrist's torque limit
        for (const Predicate& p : ap.lambda.failure) {
          if (p.kind == PredicateKind::kForceAbove) guard.push_back(p);
        }
        signal = run_move(ap, hm, until, false, guard, deadline, false, result.times, detail);
        turned_ += std::abs(ap.tau.value) > 0 ? rotation_angle(X_WT0, robot_.tcp_pose()) : 0.0;
        // Ended by a force condition short of its turn: the part met its seat.
        const Pose X_WT = robot_.tcp_pose();
        const double turn_left =
            std::abs(X_WT.linear().col(2).dot(pose_error(X_WT, hm.X_WG).tail<3>()));
        seated = signal == Signal::kNone && until.size() > 1 && turn_left > reached.angle_tolerance;
      } else {
        if (ap.name == "rotate_back") {
          // The wrist turns back for the next stroke as far as its range allows.
          hm.X_WG = within_wrist_range(X_WT0, hm.X_WG);
        }
        if (ap.name == "approach") {
          // Come in along the tool axis: first across it at the current height.
          const Vector3 up = -hm.X_WG.linear().col(2);
          const double along = (X_WT0.translation() - hm.X_WG.translation()).dot(up);
          const Vector3 p_via = hm.X_WG.translation() + std::max(along, 0.0) * up;
          if ((p_via - X_WT0.translation()).norm() > profile_.via_tolerance) {
            control::HybridMove via = hm;
            via.X_WG.translation() = p_via;
            signal = run_via_leg(ap, via, deadline, result.times, detail);
            controller_.set_move(hm);
          }
        }
        if ((ap.kind == ApKind::kPutObj || ap.kind == ApKind::kGetObj) && force_axes &&
            signal == Signal::kNone) {
          // A storage place is a known fixture: position-controlled down to place_clearance
          // above it, so that only the last stretch is the slow force-guarded contact.
          control::HybridMove near = hm;
          near.axes.fill(control::AxisControl::kPosition);
          near.X_WG.translation() -= profile_.skills.place_clearance * hm.X_WG.linear().col(2);
          signal = run_via_leg(ap, near, deadline, result.times, detail);
          controller_.set_move(hm);
        }
        const bool wait_tool = tool_only || turning || !tool_success.empty();
        if (signal == Signal::kNone) signal = run_move(ap, hm, success, ap.lambda.all_of, ap.lambda.failure, deadline,
                          wait_tool && success.empty(), result.times, detail);
      }
    }
    if (signal == Signal::kNone && ap.tau.at_end) {
      if (!issue_tool(ap, detail)) {
        signal = ap.tau.cmd == ToolCmd::kAttach ? Signal::kToolChangerFault : Signal::kGraspLost;
      } else {
        hm.axes.fill(control::AxisControl::kPosition);
        hm.X_WG = robot_.tcp_pose();
        signal = run_move(ap, hm, {}, false, {}, deadline, true, result.times, detail);
      }
    }
    if (signal == Signal::kNone && turning) result.process_done = true;
    if (turning && signal != Signal::kNone &&
        robot_.tool_status().activity == robot::ToolActivity::kBusy) {
      // The turn ended without its tool (a time-out, a guard): the spindle stops with it.
      (void)robot_.command_tool(robot::tool_command(robot::ToolAction::kStopTurn));
    }
    if (wrist_stroke) {
      double thread_angle = 0.0;
      for (std::size_t k : assembly_.contacts_of(*ap.component)) {
        const model::Contact& c = assembly_.contact(k);
        if (c.type == model::ContactType::kScrewed) {
          thread_angle = 2.0 * std::numbers::pi * c.thread_length / c.pitch;
        }
      }
      result.process_done = seated || turned_ >= thread_angle - 0.05;
      if (result.process_done) turned_ = 0.0;
    }
    in_contact_ = signal == Signal::kNone && force_axes && ap.kind != ApKind::kPutObj &&
                  ap.kind != ApKind::kGetObj && ap.tau.cmd != ToolCmd::kOpen;
  }
  // Stop the arm.
  step_period(Eigen::Matrix<double, 6, 1>::Zero());

  result.outcome = signal == Signal::kNone ? skills::ApOutcome::kSuccess
                                           : skills::ApOutcome::kFailed;
  {
    const Vector3 p = robot_.tcp_pose().translation();
    spdlog::debug(
        "{:>8.2f} s {:<10} {:<8} tcp ({:.3f}, {:.3f}, {:.3f}) phi {:.2f} idle {:.2f} s {}", now(),
        ap.name, signal == Signal::kNone ? "ok" : "FAILED", p.x(), p.y(), p.z(), phi_,
        result.times.idle, detail);
  }
  result.signal = signal;
  result.detail = detail;
  result.X_WT = rotated_about_own_z(robot_.tcp_pose(), -phi_);
  result.mounted_tool = mounted_tool_index();
  result.held_object = held_index();
  if (ap.tau.cmd == ToolCmd::kClose && !result.held_object && signal == Signal::kNone) {
    result.outcome = skills::ApOutcome::kFailed;
    result.signal = Signal::kGraspLost;
    result.detail = "the tool closed on nothing";
  }
  if (relocalizer_ && result.outcome != skills::ApOutcome::kSuccess) {
    if (result.signal == Signal::kFeaturesLost && ap.kind == ApKind::kFinePos &&
        ap.hm.vsc_component) {
      // The component whose markers were lost (the widest-spread of the component worked on and
      // the partners it sits in or goes onto): its pose fixes theirs best.
      result.X_WC_observed = relocalizer_(*ap.hm.vsc_component);
    } else if (result.signal == Signal::kGraspLost && ap.component && !result.held_object) {
      // A dropped part is looked for once it has come to rest (standing still: t_n).
      constexpr double kSettleTime = 1.0;  // s
      const double until = now() + kSettleTime;
      while (now() < until) {
        step_period(Eigen::Matrix<double, 6, 1>::Zero());
        result.times.idle += profile_.control_period;
      }
      result.X_WC_observed = relocalizer_(*ap.component);
    }
  }
  return result;
}

std::optional<Pose> SimExecutor::look_again(std::size_t component,
                                            const skills::WorldState& /*world*/) {
  return relocalizer_ ? relocalizer_(component) : std::nullopt;
}

Signal SimExecutor::run_move(const SkillPrimitive& ap, const control::HybridMove& hm,
                             const std::vector<Predicate>& success, bool all_of,
                             const std::vector<Predicate>& failure, double deadline,
                             bool wait_for_tool, skills::ModeTimes& times, std::string& detail) {
  control::HybridMove active = hm;
  controller_.set_move(active);
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_LT = tcp_on_last_link();
  const Pose X_LS = kin.frame_on_last_link(robot::ArmFrame::kForceTorque);
  const robot::CameraIntrinsics& K = robot_.camera_intrinsics();
  const bool vsc = std::any_of(hm.axes.begin(), hm.axes.end(),
                               [](auto a) { return a == control::AxisControl::kVisual; });
  const bool ftc = std::any_of(hm.axes.begin(), hm.axes.end(),
                               [](auto a) { return a == control::AxisControl::kForce; });
  const bool moving = !(success.empty() && wait_for_tool);
  const std::optional<std::size_t> vsc_component = ap.hm.vsc_component;
  servo_members_.clear();
  read_state();
  const Vector3 p_start = (kin.forward(joints_.q, X_LT)).translation();
  const int held_at_start = robot_.tool_status().held_component;
  double peak_force = 0.0;
  int settled_frames = 0;
  std::uint64_t last_sequence = 0;
  double features_missing_since = -1.0;
  control::ControllerInput in;
  control::ControllerOutput out;
  CycleSample sample;
  // A few unloaded samples for the tare, taken standing still.
  if (controller_.wrench_bias().sample_count() == 0) {
    for (int i = 0; i < 10; ++i) {
      read_state();
      const Pose X_WT = kin.forward(joints_.q, X_LT);
      const Pose X_WS = kin.forward(joints_.q, X_LS);
      const Wrench F_T = -control::transform_wrench(X_WS.inverse() * X_WT, filtered_wrench());
      controller_.wrench_bias().add_sample(F_T);
      robot_.step();
      times.idle += robot_.control_period_s();
    }
  }
  while (true) {
    read_state();
    const double t = now();
    const Pose X_WT = kin.forward(joints_.q, X_LT);
    kin.jacobian(joints_.q, X_LT, J_);
    const Pose X_WS = kin.forward(joints_.q, X_LS);
    in.time = t;
    in.q = joints_.q;
    in.joint_state_stamp = joints_.time_s;
    in.X_WT = X_WT;
    in.J = J_;
    // The robot reports what the tool side exerts on the sensor; the controller wants what the
    // tool exerts on its environment (pressing along +z reads +f_z): the opposite, in T.
    in.F_S = -control::transform_wrench(X_WS.inverse() * X_WT, filtered_wrench());
    in.wrench_stamp = robot_.wrist_wrench_time_s();
    double feature_error = 0.0;
    if (vsc && vsc_component && robot_.read_camera(frame_)) {
      in.features = {};
      control::FeatureSet desired;
      std::vector<std::size_t> members;
      for (std::size_t k = 0; k < servo_.size() && desired.count < control::kMaxFeaturePoints;
           ++k) {
        for (const robot::ImagePoint& p : frame_.points) {
          const int c = p.component >= 0 ? component_of_robot_[static_cast<std::size_t>(p.component)]
                                         : -1;
          if (c != servo_[k].component || p.marker != servo_[k].marker) continue;
          control::PointFeature f;
          f.s = normalize(K, p.uv);
          f.depth = p.depth_m;
          in.features.push_back(f);
          const control::PointFeature& d = servo_[k].desired;
          desired.push_back(d);
          members.push_back(k);
          feature_error += std::hypot(K.fx * (f.s.x() - d.s.x()), K.fy * (f.s.y() - d.s.y()));
          break;
        }
      }
      const auto matched = static_cast<int>(members.size());
      feature_error = matched > 0 ? feature_error / matched : 1e9;

      if (matched < 3 && features_missing_since < 0.0) {
        std::string seen;
        for (const robot::ImagePoint& p : frame_.points) {
          seen += fmt::format(" {}.{}@({:.0f},{:.0f})", p.component, p.marker, p.uv.x(), p.uv.y());
        }
        spdlog::debug("finePos: {} of {} markers around component {} visible; frame:{}", matched,
                      servo_.size(), *vsc_component, seen);
      }
      if (matched >= 3) {
        // Servo on the markers seen in both sets (controller_.move() may still be the previous
        // move until the next update, so the active one is kept here).
        if (members != servo_members_) {
          servo_members_ = members;
          active.desired_features = desired;
          controller_.set_move(active);
        }
        features_missing_since = -1.0;
      } else if (features_missing_since < 0.0) {
        features_missing_since = t;
      }
      in.features_stamp = frame_.time_s;
      if (frame_.sequence != last_sequence) {
        last_sequence = frame_.sequence;
        settled_frames = matched >= 3 && feature_error < ap.lambda.success.front().tolerance
                             ? settled_frames + 1
                             : 0;
      }
    } else if (vsc) {
      in.features_stamp = t;
    }
    const control::ControlStatus status = controller_.update(in, out);
    if (status == control::ControlStatus::kStoppedForceLimit) {
      detail = fmt::format(
          "contact wrench above the limit: force {:.1f} N, torque {:.2f} N m (F_K {:.1f} {:.1f} "
          "{:.1f} N, {:.2f} {:.2f} {:.2f} N m)",
          out.F_K.head<3>().norm(), out.F_K.tail<3>().norm(), out.F_K[0], out.F_K[1], out.F_K[2],
          out.F_K[3], out.F_K[4], out.F_K[5]);
      return Signal::kForceLimit;
    }
    // Time by mode for this cycle (DESIGN.md).
    if (!moving) {
      times.idle += profile_.control_period;
    } else if (vsc) {
      times.vsc += profile_.control_period;
    } else if (ftc) {
      times.ftc += profile_.control_period;
    } else {
      times.path += profile_.control_period;
    }
    if (observer_) {
      sample.t = t;
      sample.X_WT = X_WT;
      sample.F_K = out.F_K;
      sample.V_K = out.V_K;
      sample.feature_error_px = feature_error;
      sample.status = status;
      observer_(sample);
    }

    // λ: the stop condition.
    const robot::ToolStatus tool = robot_.tool_status();
    const double force = [&](int axis) { return std::abs(out.F_K[axis]); }(2);
    peak_force = std::max(peak_force, force);
    const auto holds = [&](const Predicate& p) {
      switch (p.kind) {
        case PredicateKind::kPoseReached: {
          // Over the position-controlled axes only: compliant ones go where the contact lets them.
          const Vector6 e_W = pose_error(X_WT, hm.X_WG);
          const Rotation R_WK = hm.frame == control::TaskFrame::kWorld
                                    ? Rotation(Rotation::Identity())
                                    : Rotation(X_WT.linear());
          Vector6 e_K;
          e_K << R_WK.transpose() * e_W.head<3>(), R_WK.transpose() * e_W.tail<3>();
          for (std::size_t i = 0; i < 6; ++i) {
            if (hm.axes[i] != control::AxisControl::kPosition) e_K[static_cast<Eigen::Index>(i)] = 0.0;
          }
          return e_K.head<3>().norm() < std::max(p.tolerance, 1e-4) &&
                 e_K.tail<3>().norm() < std::max(p.angle_tolerance, 1e-3);
        }
        case PredicateKind::kFeatureError:
          return settled_frames >= static_cast<int>(profile_.feature_settle_frames);
        case PredicateKind::kForceAbove: return std::abs(out.F_K[p.axis]) > p.threshold;
        case PredicateKind::kForceBelow: return std::abs(out.F_K[p.axis]) < p.threshold;
        case PredicateKind::kForceDrop: return peak_force - std::abs(out.F_K[p.axis]) > p.threshold;
        case PredicateKind::kTravelled: return (X_WT.translation() - p_start).norm() > p.tolerance;
        case PredicateKind::kToolDone: return tool.activity == robot::ToolActivity::kDone;
        case PredicateKind::kToolFault: return tool.activity == robot::ToolActivity::kFailed;
      }
      return false;
    };
    for (const Predicate& p : failure) {
      if (!holds(p)) continue;
      if (p.kind == PredicateKind::kTravelled) {
        detail = "no contact within the expected travel";
        return Signal::kContactNotFound;
      }
      if (p.kind == PredicateKind::kForceAbove && p.axis >= 3) {
        detail = fmt::format("torque {:.2f} N·m about {} above the limit {:.2f} N·m",
                             out.F_K[p.axis], "xyz"[p.axis - 3], p.threshold);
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
    if (wait_for_tool) {
      if (tool.activity == robot::ToolActivity::kDone) return Signal::kNone;
      if (tool.activity == robot::ToolActivity::kFailed) {
        detail = tool.message;
        return tool.bit_stalled ? Signal::kTorqueLimit : Signal::kToolChangerFault;
      }
    }
    if (held_at_start >= 0 && tool.held_component < 0 && ap.tau.cmd != ToolCmd::kOpen) {
      detail = "the held component slipped out";
      return Signal::kGraspLost;
    }
    if (!success.empty()) {
      bool done = all_of;
      for (const Predicate& p : success) done = all_of ? (done && holds(p)) : (done || holds(p));
      if (done) return Signal::kNone;
    }
    if (vsc && features_missing_since >= 0.0 && t - features_missing_since > 1.0) {
      detail = "fewer than three markers visible";
      return Signal::kFeaturesLost;
    }
    if (t >= deadline) {
      detail = fmt::format("time-out after {:.1f} s", ap.lambda.timeout);
      if (vsc) return Signal::kFeaturesLost;
      for (const Predicate& p : success) {
        if (p.kind == PredicateKind::kForceAbove) return Signal::kContactNotFound;
      }
      if (wait_for_tool) {
        return ap.tau.cmd == ToolCmd::kUnscrew ? Signal::kCamOut : Signal::kToolChangerFault;
      }
      return Signal::kGoalNotReached;
    }
    step_period(out.qd);
  }
}

SimExecutor::CarriedState SimExecutor::carried_state() const {
  return {phi_, turned_, in_contact_, controller_.wrench_bias().bias(),
          controller_.wrench_bias().sample_count()};
}

void SimExecutor::restore(const CarriedState& state) {
  phi_ = state.phi;
  turned_ = state.turned;
  in_contact_ = state.in_contact;
  controller_.wrench_bias().reset();
  if (state.ft_bias_samples > 0) (void)controller_.wrench_bias().add_sample(state.ft_bias);
}

}  // namespace maintbot::experiments
