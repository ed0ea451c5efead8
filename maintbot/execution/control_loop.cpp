// RobotExecutor's control loop: one hybrid move run cycle by cycle through the switching
// controller until λ ends it. Every cycle reads the sensors, evaluates the laws, checks λ and
// commands the joints; the loop itself never allocates, logs or formats (a test counts).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "maintbot/execution/grip.hpp"
#include "maintbot/execution/mode_clock.hpp"
#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/execution/stop_condition.hpp"

namespace maintbot::execution {

using skills::Predicate;
using skills::PredicateKind;
using skills::SkillPrimitive;
using skills::ToolCmd;
using Signal = skills::ApResult::Signal;

namespace {

// The frame's markers as text, for the log when a servo lost its features (after the loop).
std::string describe(const robot::CameraFrame& frame) {
  std::string seen;
  for (const robot::ImagePoint& p : frame.points) {
    seen += fmt::format(" {}.{}@({:.0f},{:.0f})", p.component, p.marker, p.uv.x(), p.uv.y());
  }
  return seen;
}

bool any_axis(const control::Setpoint& s, control::AxisControl law) {
  return std::any_of(s.axes.begin(), s.axes.end(), [law](auto a) { return a == law; });
}

}  // namespace

void RobotExecutor::tare(skills::ModeTimes& times) {
  // A few unloaded samples, taken standing still.
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_LT = tcp_on_last_link();
  const Pose X_LS = kin.frame_on_last_link(robot::ArmFrame::kForceTorque);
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

int RobotExecutor::match_servo_features(control::ControllerInput& in, control::FeatureSet& desired,
                                        ServoMembers& members, double& feature_error) const {
  const robot::CameraIntrinsics& K = robot_.camera_intrinsics();
  in.features = {};
  feature_error = 0.0;
  members.count = 0;
  for (std::size_t k = 0; k < servo_.size() && desired.count < control::kMaxFeaturePoints; ++k) {
    for (const robot::ImagePoint& p : frame_.points) {
      const int c =
          p.component >= 0 ? component_of_robot_[static_cast<std::size_t>(p.component)] : -1;
      if (c != servo_[k].component || p.marker != servo_[k].marker) continue;
      control::PointFeature f;
      f.s = normalize(K, p.uv);
      f.depth = p.depth_m;
      in.features.push_back(f);
      const control::PointFeature& d = servo_[k].desired;
      desired.push_back(d);
      members.index[members.count++] = k;
      feature_error += std::hypot(K.fx * (f.s.x() - d.s.x()), K.fy * (f.s.y() - d.s.y()));
      break;
    }
  }
  const auto matched = static_cast<int>(members.count);
  feature_error = matched > 0 ? feature_error / matched : 1e9;
  return matched;
}

Signal RobotExecutor::run_move(const SkillPrimitive& ap, const control::Setpoint& hm,
                               const std::vector<Predicate>& success, bool all_of,
                               const std::vector<Predicate>& failure, double deadline,
                               bool wait_for_tool, skills::ModeTimes& times, std::string& detail) {
  control::Setpoint active = hm;
  controller_.set_move(active);
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_LT = tcp_on_last_link();
  const Pose X_LS = kin.frame_on_last_link(robot::ArmFrame::kForceTorque);
  const bool vsc = any_axis(hm, control::AxisControl::kVisual);
  const bool ftc = any_axis(hm, control::AxisControl::kForce);
  const CycleMode mode = cycle_mode(!(success.empty() && wait_for_tool), vsc, ftc);
  const bool servo = vsc && ap.hm.vsc_component.has_value();
  const int settle_frames = static_cast<int>(profile_.feature_settle_frames);
  servo_members_.count = 0;
  read_state();
  CycleReadings r;
  r.p_start = kin.forward(joints_.q, X_LT).translation();
  // A part in the fingers at the start: watch their width for it slipping out.
  const robot::ToolStatus tool_at_start = robot_.tool_status();
  const bool gripping_at_start = held_ && gripper_mounted() && tool_at_start.gripper_closed;
  const double opening_at_start = tool_at_start.gripper_opening_m;
  const double grip_force =
      gripping_at_start ? assembly_.tools()[*mounted_tool_index()].grip_force : 0.0;
  std::uint64_t last_sequence = 0;
  double features_missing_since = -1.0;
  control::ControllerInput in;
  control::ControllerOutput out;
  CycleSample sample;
  sample.move = ++moves_;
  if (controller_.wrench_bias().sample_count() == 0) tare(times);

  // The control cycle: from here to the end of the move nothing allocates (a test counts).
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
    if (servo && robot_.read_camera(frame_)) {
      control::FeatureSet desired;
      ServoMembers members;
      const int matched = match_servo_features(in, desired, members, feature_error);
      if (matched >= 3) {
        // Servo on the markers seen in both sets (controller_.move() may still be the previous
        // move until the next update, so the active one is kept here).
        if (!members.same_as(servo_members_)) {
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
        r.settled_frames = matched >= 3 && feature_error < ap.lambda.success.front().tolerance
                               ? r.settled_frames + 1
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
    charge(times, mode, profile_.control_period);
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
    r.X_WT = X_WT;
    r.F_K = out.F_K;
    r.peak_force_n = std::max(r.peak_force_n, std::abs(out.F_K[2]));
    r.tool = tool.activity;
    for (const Predicate& p : failure) {
      if (predicate_holds(p, r, hm, settle_frames)) return failure_signal(p, out.F_K, tool, detail);
    }
    if (wait_for_tool) {
      if (tool.activity == robot::ToolActivity::kDone) return Signal::kNone;
      if (tool.activity == robot::ToolActivity::kFailed) {
        detail = tool.message;
        return tool.bit_stalled ? Signal::kTorqueLimit : Signal::kToolChangerFault;
      }
    }
    if (gripping_at_start && ap.tau.cmd != ToolCmd::kOpen &&
        grip_lost(tool, opening_at_start, grip_force)) {
      held_.reset();
      detail = "the held component slipped out (the fingers closed further or lost their squeeze)";
      return Signal::kGraspLost;
    }
    if (success_holds(success, all_of, r, hm, settle_frames)) return Signal::kNone;
    if (vsc && features_missing_since >= 0.0 && t - features_missing_since > 1.0) {
      detail = "fewer than three markers visible";
      spdlog::debug("finePos: markers of component {} lost; last frame:{}",
                    ap.hm.vsc_component ? static_cast<int>(*ap.hm.vsc_component) : -1,
                    describe(frame_));
      return Signal::kFeaturesLost;
    }
    if (t >= deadline) return timeout_signal(ap, success, vsc, wait_for_tool, detail);
    step_period(out.qd);
  }
}

}  // namespace maintbot::execution
