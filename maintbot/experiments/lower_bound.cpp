#include "maintbot/experiments/lower_bound.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/motion/timed_path.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"
#include "maintbot/sim/tool_limits.hpp"

namespace maintbot::experiments {

using skills::ApKind;
using skills::ControlMode;
using skills::ToolCmd;

LowerBoundLimits cell_lower_bound_limits(const robot::Kinematics& kinematics,
                                         const model::Assembly& assembly) {
  const execution::ExecutionProfile fast = execution::make_profile("fast");
  const control::JointLimits joints = execution::arm_joint_limits(kinematics, fast);
  const sim::ToolLimits tools = sim::tool_limits();
  LowerBoundLimits limits;
  limits.joint_velocity = joints.velocity_max;
  limits.joint_acceleration = joints.acceleration_max;
  limits.contact_speed = fast.skills.contact_speed;
  limits.put_contact_travel = fast.skills.place_clearance;
  limits.camera_rate = assembly.camera().rate_hz;
  limits.spindle_speed = tools.spindle_speed;
  limits.grasp_time = tools.finger_settle_time;
  limits.tool_change_time = tools.changer_lock_time;
  return limits;
}

LowerBoundExecutor::LowerBoundExecutor(const model::Assembly& assembly,
                                       const robot::Kinematics& kinematics, std::vector<Pose> X_KT,
                                       robot::VectorX q_start, LowerBoundLimits limits)
    : assembly_(assembly),
      kinematics_(kinematics),
      X_KT_(std::move(X_KT)),
      q_(q_start),
      q_home_(std::move(q_start)),
      limits_(std::move(limits)),
      nominal_(assembly) {}

Pose LowerBoundExecutor::tcp_on_last_link(std::optional<std::size_t> tool) const {
  const Pose& X_LF = kinematics_.frame_on_last_link(robot::ArmFrame::kFlange);
  return tool && *tool < X_KT_.size() ? X_LF * X_KT_[*tool] : X_LF;
}

double LowerBoundExecutor::move_time(const Pose& X_LT, const std::vector<Pose>& goals,
                                     std::size_t* chosen) {
  // As loose as the executor's transfer targets: the last millimetre costs next to nothing.
  constexpr robot::PoseTolerance kTarget{1e-3, 1e-2};
  robot::IkStep step;
  step.max_step_rad = 0.3;
  double best = std::numeric_limits<double>::infinity();
  robot::VectorX q_best;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    for (const robot::VectorX* seed : {&q_, &q_home_}) {
      const robot::IkResult ik =
          robot::solve_pose_ik(kinematics_, X_LT, goals[g], *seed, kTarget, step);
      if (!ik.converged) continue;
      const double t =
          motion::rest_to_rest_time(q_, ik.q, limits_.joint_velocity, limits_.joint_acceleration);
      if (t < best) {
        best = t;
        q_best = ik.q;
        if (chosen != nullptr) *chosen = g;
      }
    }
  }
  if (!std::isfinite(best)) {
    ++ik_misses_;
    return 0.0;
  }
  q_ = q_best;
  return best;
}

skills::ApResult LowerBoundExecutor::execute(const skills::SkillPrimitive& ap,
                                             const skills::WorldState& world) {
  skills::ApResult r = nominal_.execute(ap, world);
  r.times = {};
  const std::optional<std::size_t> mounted = world.robot.mounted_tool;
  const bool gripper_holding = world.robot.held_object && mounted &&
                               assembly_.tools()[*mounted].kind == model::ToolKind::kGripper;

  if (ap.kind == ApKind::kGetTool || ap.kind == ApKind::kPutTool) {
    // The flange onto the tool's coupling in its rack (as the executor goes there), then the
    // changer locks or lets go.
    phi_ = 0.0;
    const std::size_t tool = *ap.tau.tool;
    const Pose X_WF = assembly_.tools()[tool].X_WR * X_KT_[tool].inverse();
    r.times.path =
        move_time(kinematics_.frame_on_last_link(robot::ArmFrame::kFlange), {X_WF}, nullptr);
    r.times.idle = limits_.tool_change_time;
    return r;
  }

  if (skills::moves(ap.hm.control)) {
    const Pose X_LT = tcp_on_last_link(mounted);
    std::vector<Pose> goals;
    std::vector<double> turns;
    if (mounted && (ap.kind == ApKind::kRoughPos || ap.kind == ApKind::kRelease) &&
        !gripper_holding) {
      // In free space the executor may take the tool at any of its symmetry turns.
      const int order = execution::tool_symmetry_order(assembly_.tools()[*mounted].kind);
      for (int k = 0; k < order; ++k) turns.push_back(2.0 * std::numbers::pi * k / order);
    } else {
      turns.push_back(phi_);
    }
    const bool stroke = ap.tau.cmd == ToolCmd::kTurnOut || ap.tau.cmd == ToolCmd::kTurnIn;
    std::size_t chosen = 0;
    double motion = 0.0;
    if (stroke) {
      // A gripper's turning stroke is the last joint's turn by the stroke's angle (the IK's
      // goal may lie past the wrist's range: the executor cuts the stroke to it); the wrist
      // turns back before the next one, so the arm is charged as staying where it is.
      const Eigen::Index last = q_.size() - 1;
      robot::VectorX q_end = q_;
      q_end[last] += skills::turn_angle(ap.hm, world.robot.X_WT);
      motion =
          motion::rest_to_rest_time(q_, q_end, limits_.joint_velocity, limits_.joint_acceleration);
    } else {
      for (double phi : turns) goals.push_back(rotated_about_own_z(ap.hm.X_WG, phi));
      motion = move_time(X_LT, goals, &chosen);
      phi_ = turns[chosen];
    }
    // The travel along the force-controlled axes of the task frame (world, or the TCP's as the
    // AP starts; turned by R_FK), which goes at the contact speed.
    Rotation R_WF = Rotation::Identity();
    if (ap.hm.frame != TaskFrame::kWorld) R_WF = world.robot.X_WT.linear();
    const Vector3 d_K = (R_WF * ap.hm.R_FK).transpose() *
                        (ap.hm.X_WG.translation() - world.robot.X_WT.translation());
    double travel2 = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      if (ap.hm.control[axis] == ControlMode::kFtc) travel2 += d_K[axis] * d_K[axis];
    }
    // A put comes down in free space to its place's clearance and meets the support from there.
    double travel = std::sqrt(travel2);
    if (ap.kind == ApKind::kPutObj) travel = std::min(travel, limits_.put_contact_travel);
    const bool threading = ap.tau.cmd == ToolCmd::kUnscrew || ap.tau.cmd == ToolCmd::kScrew;
    if (threading) {
      r.times.ftc = motion;  // the arm follows the screw; the spindle's time is charged below
    } else if (skills::uses_mode(ap.hm.control, ControlMode::kFtc)) {
      r.times.ftc = std::max(motion, travel / limits_.contact_speed);
    } else if (skills::uses_mode(ap.hm.control, ControlMode::kVsc)) {
      r.times.vsc = std::max(motion, 1.0 / limits_.camera_rate);
    } else if (stroke) {
      r.times.ftc = motion;
    } else {
      r.times.path = motion;
    }
  }

  switch (ap.tau.cmd) {
    case ToolCmd::kUnscrew:
    case ToolCmd::kScrew: {
      // The thread's turns at the spindle's rated speed; the arm follows the screw meanwhile.
      const double turns = ap.component ? skills::thread_turns(assembly_, *ap.component) : 0.0;
      r.times.ftc = std::max(r.times.ftc, turns * 2.0 * std::numbers::pi / limits_.spindle_speed);
      break;
    }
    case ToolCmd::kClose:
    case ToolCmd::kOpen:
      r.times.idle += limits_.grasp_time;
      break;
    default:
      break;
  }
  spdlog::debug("lower bound: {} path {:.3f} ftc {:.3f} vsc {:.3f} idle {:.3f}", ap.name,
                r.times.path, r.times.ftc, r.times.vsc, r.times.idle);
  return r;
}

LowerBoundRecord task_lower_bound(const model::Assembly& assembly, const planning::TaskPlan& plan,
                                  robot::RobotInterface& robot, execution::RunOptions options,
                                  int survey_frames) {
  robot::JointState joints;
  robot.read_joint_state(joints);
  const LowerBoundLimits limits = cell_lower_bound_limits(robot.kinematics(), assembly);
  LowerBoundExecutor executor(assembly, robot.kinematics(), options.tool_coupling_offsets, joints.q,
                              limits);
  execution::TaskRun run(assembly, plan, robot, std::move(options));
  const execution::TaskResult result = run.run(&executor);
  LowerBoundRecord bound;
  if (!result.success) return bound;
  bound.survey_s = survey_frames / limits.camera_rate;
  bound.times = result.times;
  bound.times.idle += bound.survey_s;
  bound.t = bound.times.total();
  bound.ik_misses = executor.ik_misses();
  return bound;
}

}  // namespace maintbot::experiments
