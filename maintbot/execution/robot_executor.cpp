#include "maintbot/execution/robot_executor.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maintbot/execution/grip.hpp"
#include "maintbot/execution/setpoints.hpp"

namespace maintbot::execution {
namespace {

using skills::ApKind;
using skills::ApResult;
using skills::Predicate;
using skills::PredicateKind;
using skills::SkillPrimitive;
using skills::ToolCmd;
using Signal = skills::ApResult::Signal;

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

RobotExecutor::RobotExecutor(const model::Assembly& assembly, robot::RobotInterface& robot,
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
  profile_.controller.joints = arm_joint_limits(robot_.kinematics(), profile_);
  J_.resize(6, robot_.kinematics().dof());
  qd_command_ = robot::VectorX::Zero(robot_.kinematics().dof());
  robot_.read_joint_state(joints_);
  q_home_ = joints_.q;
  // Above the work piece, the storage and the parked tools (their couplings stand X_KT above
  // the rack's TCP pose), so no transfer sweeps through a neighbouring tool.
  double top = top_of_cell(assembly_);
  for (std::size_t t = 0; t < X_KT_.size(); ++t) {
    top =
        std::max(top, assembly_.tools()[t].X_WR.translation().z() + X_KT_[t].translation().norm());
  }
  profile_.safe_height = top + 0.06;
  read_state();
}

void RobotExecutor::read_state() { robot_.read_joint_state(joints_); }

Pose RobotExecutor::tcp_pose() const { return robot_.tcp_pose(); }

void RobotExecutor::step_period(const control::JointVector& qd) {
  qd_command_ = qd;  // sized at construction: the robot takes a VectorX, made without allocating
  (void)robot_.command_joint_velocity(qd_command_);
  const int steps = std::max(
      1, static_cast<int>(std::lround(profile_.control_period / robot_.control_period_s())));
  for (int i = 0; i < steps; ++i) {
    robot_.step();
    (void)filtered_wrench();
  }
}

Wrench RobotExecutor::filtered_wrench() {
  wrench_filter_.add(robot_.wrist_wrench_time_s(), robot_.wrist_wrench());
  return wrench_filter_.value();
}

bool RobotExecutor::sensors_stale(const control::SafetyFilter& safety,
                                  double joint_state_time) const {
  const control::SensorStamps stamps{now(), joint_state_time, robot_.wrist_wrench_time_s(), now(),
                                     false};
  return safety.check_sensors(stamps) == control::ControlStatus::kStoppedStaleSensor;
}

std::optional<std::size_t> RobotExecutor::mounted_tool_index() const {
  const std::string name = robot_.tool_status().mounted_tool;
  if (name.empty()) return std::nullopt;
  return assembly_.find_tool(name);
}

std::optional<std::size_t> RobotExecutor::held_index() const { return held_; }

bool RobotExecutor::gripper_mounted() const {
  const std::optional<std::size_t> tool = mounted_tool_index();
  return tool && assembly_.tools()[*tool].kind == model::ToolKind::kGripper;
}

// What the arm holds after `ap`: the interpreter's belief before it, changed by what the tool
// did as its sensors tell (the fingers' width and squeeze), as the nominal executor assumes it
// (skills/dry_run.cpp) when everything goes to plan.
void RobotExecutor::update_held(const SkillPrimitive& ap, Signal signal) {
  switch (ap.tau.cmd) {
    case ToolCmd::kClose:
      if (gripper_mounted()) {
        const double force = assembly_.tools()[*mounted_tool_index()].grip_force;
        held_ = grips_part(robot_.tool_status(), force) ? ap.component : std::nullopt;
      } else if (signal == Signal::kNone) {
        held_ = ap.component;  // the bit took the screw's head
      }
      break;
    case ToolCmd::kOpen:
      held_.reset();
      break;
    case ToolCmd::kUnscrew:
    case ToolCmd::kScrew:
      // A turn that ran its angle, or stalled at the clutch, loaded the bit: it sits in the
      // screw's head (and carries the screw once it is out of its thread) until it lets go.
      if (signal == Signal::kNone || signal == Signal::kTorqueLimit) held_ = ap.component;
      break;
    default:
      break;
  }
}

bool RobotExecutor::issue_tool(const SkillPrimitive& ap, std::string& detail) {
  robot::ToolCommand cmd;
  if (!tool_command_of(ap, assembly_, profile_.screwdriver_speed, cmd)) return true;
  if (robot_.command_tool(cmd) == robot::CommandResult::kRejected) {
    detail = robot_.tool_status().message;
    return false;
  }
  return true;
}

ApResult RobotExecutor::execute(const SkillPrimitive& ap, const skills::WorldState& world) {
  ApResult result;
  // Looks between the APs (look_again) are charged here.
  result.times = look_times_;
  look_times_ = {};
  world_ = &world;
  held_ = world.robot.held_object;
  wrench_filter_.reset();
  read_state();
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_FT = robot_.tool_status().X_FT;
  const Pose X_WF = kin.forward(joints_.q, robot::ArmFrame::kFlange);
  const Pose X_WT0 = X_WF * X_FT;
  Pose X_TC = X_WT0.inverse() * robot_.camera_pose();
  X_TC.linear() = Eigen::Quaterniond(X_TC.linear()).normalized().toRotationMatrix();

  // Force/torque tare before a contact move, unless the previous AP ended in contact: then its
  // bias stays (configure() clears it).
  const control::ForceTorqueBias bias = controller_.wrench_bias();
  controller_.configure(controller_params(profile_, ap.hm, X_TC));
  if (in_contact_) controller_.wrench_bias() = bias;

  // The tool's symmetry turn is chosen on free-space transfers only, and kept through everything
  // near or in contact (a wrist that turned while the bit sits in a screw head or the fingers
  // hold a part would drag it along) and while the gripper holds a part (the part turns with it).
  const std::optional<std::size_t> mounted = mounted_tool_index();
  const bool gripper_holding = held_ && gripper_mounted();
  if (ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool || !mounted) {
    phi_ = 0.0;
  } else if (ap.kind == ApKind::kRoughPos && !gripper_holding) {
    phi_ = choose_tool_symmetry(ap.hm.X_WG);
  } else if (ap.kind == ApKind::kRelease && !gripper_holding &&
             !solve_ik(rotated_about_own_z(ap.hm.X_WG, phi_))) {
    // Leaving a place starts as a straight retract: the wrist keeps its turn (a half turn about
    // the tool axis there is a Cartesian leg a 7-axis wrist may not follow) unless the goal is
    // out of reach with it.
    phi_ = choose_tool_symmetry(ap.hm.X_WG);
  }

  control::Setpoint hm = setpoint_of(ap.hm, phi_);
  const double deadline = now() + ap.lambda.timeout;
  std::string detail;
  Signal signal = Signal::kNone;
  in_contact_ = false;

  if (ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool) {
    signal = run_tool_change(ap, hm, X_WT0, X_FT, deadline, result.times, detail);
  } else if (ap.kind == ApKind::kRoughPos || ap.kind == ApKind::kRelease) {
    const std::vector<Pose> path = via_points(X_WT0, hm.X_WG);
    signal = follow(ap, hm, path, ap.lambda.failure, deadline, result.times, detail);
  } else {
    signal = run_at_place(ap, hm, X_WT0, X_TC, world, deadline, result, detail);
  }
  // Stop the arm.
  step_period(control::JointVector::Zero(qd_command_.size()));

  result.outcome =
      signal == Signal::kNone ? skills::ApOutcome::kSuccess : skills::ApOutcome::kFailed;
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
  if (signal != Signal::kGraspLost) update_held(ap, signal);
  result.held_object = held_index();
  if (ap.tau.cmd == ToolCmd::kClose && !result.held_object && signal == Signal::kNone) {
    result.outcome = skills::ApOutcome::kFailed;
    result.signal = Signal::kGraspLost;
    result.detail = "the tool closed on nothing";
  }
  if (result.outcome != skills::ApOutcome::kSuccess) relocalize_after(ap, result);
  return result;
}

Signal RobotExecutor::run_tool_change(const SkillPrimitive& ap, control::Setpoint& hm,
                                      const Pose& X_WT0, const Pose& X_FT, double deadline,
                                      skills::ModeTimes& times, std::string& detail) {
  // The flange meets the tool's coupling from above.
  const std::size_t tool = *ap.tau.tool;
  Pose X_WG = assembly_.tools()[tool].X_WR;
  if (ap.kind == ApKind::kGetTool) X_WG = X_WG * X_KT_[tool].inverse() * X_FT;
  std::vector<Pose> path = via_points(X_WT0, translated(X_WG, Vector3(0, 0, 0.08)));
  path.push_back(X_WG);
  Signal signal = follow(ap, hm, path, {}, deadline, times, detail);
  if (signal == Signal::kNone) {
    if (!issue_tool(ap, detail)) {
      signal = Signal::kToolChangerFault;
    } else {
      hm.X_WG = tcp_pose();
      signal = run_move(ap, hm, {}, false, {}, deadline, true, times, detail);
      if (signal != Signal::kNone) signal = Signal::kToolChangerFault;
    }
  }
  if (signal == Signal::kNone && ap.kind == ApKind::kPutTool) {
    // Leave the parked tool upwards.
    hm.X_WG = translated(robot_.tcp_pose(), Vector3(0, 0, 0.08));
    signal = run_via_leg(ap, hm, deadline, times, detail);
  }
  return signal;
}

Signal RobotExecutor::run_at_place(const SkillPrimitive& ap, control::Setpoint& hm,
                                   const Pose& X_WT0, const Pose& X_TC,
                                   const skills::WorldState& world, double deadline,
                                   ApResult& result, std::string& detail) {
  const bool force_axes = skills::uses_mode(ap.hm.control, skills::ControlMode::kFtc);
  const bool tool_only = !skills::moves(ap.hm.control);
  std::vector<Predicate> success, tool_success;
  for (const Predicate& p : ap.lambda.success) {
    (is_tool_predicate(p) ? tool_success : success).push_back(p);
  }
  servo_.clear();
  if (ap.kind == ApKind::kFinePos && ap.hm.vsc_component) {
    servo_ = servo_markers(assembly_, world, *ap.hm.vsc_component, hm.X_WG * X_TC);
  }
  Signal signal = Signal::kNone;
  if (!ap.tau.at_end && ap.tau.cmd != ToolCmd::kNone && !issue_tool(ap, detail)) {
    signal = Signal::kToolChangerFault;
  }
  const bool turning = ap.tau.cmd == ToolCmd::kUnscrew || ap.tau.cmd == ToolCmd::kScrew;
  const bool wrist_stroke = ap.tau.cmd == ToolCmd::kTurnOut || ap.tau.cmd == ToolCmd::kTurnIn;
  bool stroke_done = false;
  if (signal == Signal::kNone) {
    if (wrist_stroke) {
      signal = run_wrist_stroke(ap, hm, X_WT0, deadline, result.times, detail, stroke_done,
                                result.turned);
    } else if (ap.name == "rotate_back") {
      // The wrist turns back for the next stroke as far as its range allows.
      bool stopped_short = false;
      double turned_back = 0.0;
      signal = run_wrist_turn(ap, hm, X_WT0, success, ap.lambda.failure, deadline, result.times,
                              detail, stopped_short, turned_back);
    } else {
      if (ap.name == "approach") {
        // Come in along the tool axis: first across it at the current height.
        const Vector3 up = -hm.X_WG.linear().col(2);
        const double along = (X_WT0.translation() - hm.X_WG.translation()).dot(up);
        const Vector3 p_via = hm.X_WG.translation() + std::max(along, 0.0) * up;
        if ((p_via - X_WT0.translation()).norm() > profile_.via_tolerance) {
          control::Setpoint via = hm;
          via.X_WG.translation() = p_via;
          signal = run_via_leg(ap, via, deadline, result.times, detail);
          controller_.set_move(hm);
        }
      }
      if ((ap.kind == ApKind::kPutObj || ap.kind == ApKind::kGetObj) && force_axes &&
          signal == Signal::kNone) {
        // A storage place is a known fixture: position-controlled down to place_clearance
        // above it, so that only the last stretch is the slow force-guarded contact.
        control::Setpoint near = hm;
        near.axes.fill(control::AxisControl::kPosition);
        near.X_WG.translation() -= profile_.skills.place_clearance * hm.X_WG.linear().col(2);
        signal = run_via_leg(ap, near, deadline, result.times, detail);
        controller_.set_move(hm);
      }
      const bool wait_tool = tool_only || turning || !tool_success.empty();
      if (signal == Signal::kNone) {
        signal = run_move(ap, hm, success, ap.lambda.all_of, ap.lambda.failure, deadline,
                          wait_tool && success.empty(), result.times, detail);
      }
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
    result.process_done = stroke_done || turned_ >= thread_angle - 0.05;
    if (result.process_done) turned_ = 0.0;
  }
  in_contact_ = signal == Signal::kNone && force_axes && ap.kind != ApKind::kPutObj &&
                ap.kind != ApKind::kGetObj && ap.tau.cmd != ToolCmd::kOpen;
  return signal;
}

Signal RobotExecutor::run_wrist_stroke(const SkillPrimitive& ap, control::Setpoint& hm,
                                       const Pose& X_WT0, double deadline, skills::ModeTimes& times,
                                       std::string& detail, bool& done, double& turned) {
  // Gripper turning stroke: the wrist turns by the AP's turn, or as far as its last joint goes;
  // the thread follows.
  const Predicate reached{PredicateKind::kPoseReached, 2, 0.0, 0.002, 0.01};
  std::vector<Predicate> until{reached};
  for (const Predicate& p : ap.lambda.success) {
    // Seated (a torque), or free of the thread (the part moved off its line).
    if (p.kind == PredicateKind::kForceAbove || p.kind == PredicateKind::kTravelled) {
      until.push_back(p);
    }
  }
  std::vector<Predicate> guard;  // the wrist's torque limit
  for (const Predicate& p : ap.lambda.failure) {
    if (p.kind == PredicateKind::kForceAbove) guard.push_back(p);
  }
  bool stopped_short = false;
  const Signal signal =
      run_wrist_turn(ap, hm, X_WT0, until, guard, deadline, times, detail, stopped_short, turned);
  turned = std::abs(turned);
  if (std::abs(ap.tau.value) > 0) turned_ += turned;
  // Ended by one of those short of its turn: the part met its seat or came free.
  done = stopped_short && until.size() > 1;
  return signal;
}

RobotExecutor::CarriedState RobotExecutor::carried_state() const {
  return {phi_, turned_, in_contact_, controller_.wrench_bias().bias(),
          controller_.wrench_bias().sample_count()};
}

void RobotExecutor::restore(const CarriedState& state) {
  phi_ = state.phi;
  turned_ = state.turned;
  in_contact_ = state.in_contact;
  controller_.wrench_bias().reset();
  if (state.ft_bias_samples > 0) (void)controller_.wrench_bias().add_sample(state.ft_bias);
}

}  // namespace maintbot::execution
