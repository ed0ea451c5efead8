// RobotExecutor's planned transfers (issue 8): the rough positioning between places on a
// collision-free joint path (TransferPlanner) instead of a straight joint-space line.
#include <spdlog/spdlog.h>

#include <algorithm>

#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/motion/arm_geometry.hpp"

namespace maintbot::execution {
namespace {

using Signal = skills::ApResult::Signal;

}  // namespace

bool RobotExecutor::transfer_force_exceeded(control::SafetyFilter& safety,
                                            const robot::VectorX& q) {
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_WT = kin.forward(q, tcp_on_last_link());
  const Pose X_WS = kin.forward(q, robot::ArmFrame::kForceTorque);
  const Wrench F_T = -control::transform_wrench(X_WS.inverse() * X_WT, filtered_wrench());
  return safety.check_contact(controller_.wrench_bias().remove(F_T)) ==
         control::ControlStatus::kStoppedForceLimit;
}

std::vector<motion::LinkShape> RobotExecutor::carried_shapes() const {
  std::vector<motion::LinkShape> shapes;
  const robot::Kinematics& kin = robot_.kinematics();
  const double padding = transfer_planner_->options().padding;
  const std::optional<std::size_t> tool = mounted_tool_index();
  if (!tool) return shapes;
  shapes.push_back(motion::held_box(kin, tool_body_size(assembly_.tools()[*tool], X_KT_[*tool]),
                                    0.0, padding, kin.dof()));
  const std::optional<std::size_t> held = held_index();
  if (held && world_ != nullptr) {
    // The part where the interpreter holds it relative to its TCP (the real TCP is turned by
    // phi_ about z; the box is turned with it).
    motion::LinkShape part;
    part.link = kin.dof();
    part.kind = motion::ShapeKind::kBox;
    part.box_size = component_box(assembly_.component(*held), Pose::Identity()).size +
                    Vector3::Constant(2.0 * padding);
    const Pose X_LT = tcp_on_last_link();
    part.X_LS = X_LT * rotated_about_own_z(Pose::Identity(), -phi_) * world_->robot.X_TO;
    shapes.push_back(part);
  }
  return shapes;
}

std::vector<KnownBox> RobotExecutor::known_boxes() const {
  std::vector<KnownBox> boxes;
  const std::optional<std::size_t> mounted = mounted_tool_index();
  for (std::size_t t = 0; t < assembly_.tools().size(); ++t) {
    if (mounted != t) boxes.push_back(parked_tool_box(assembly_.tools()[t], X_KT_[t]));
  }
  // Stored parts are in the map once sync_world() has seen them put down; without a map (the
  // noise model perceives none) they are boxes too.
  if (world_ != nullptr && !transfer_planner_->has_map()) {
    for (std::size_t i = 0; i < world_->objects.size(); ++i) {
      if (world_->objects[i].status != skills::ObjectStatus::kStored) continue;
      boxes.push_back(component_box(assembly_.component(i), world_->objects[i].X_WC));
    }
  }
  return boxes;
}

Signal RobotExecutor::run_transfer(const robot::VectorX& q_goal, double deadline,
                                   skills::ModeTimes& times, std::string& detail) {
  if (!transfer_planner_) return run_joint_move(q_goal, deadline, times, detail);
  read_state();
  if (world_ != nullptr) (void)transfer_planner_->sync_world(assembly_, *world_);
  const std::vector<KnownBox> boxes = known_boxes();
  const motion::PathResult r = transfer_planner_->plan(joints_.q, q_goal, carried_shapes(), boxes);
  if (!r.success) {
    // Counted in the planner's records as a straight query; the contact guard still watches.
    spdlog::warn("transfer: no planned path ({}); moving in a straight joint line", r.reason);
    return run_joint_move(q_goal, deadline, times, detail);
  }
  const double t0 = now();
  const Signal signal = run_timed_path(r.path, deadline, times, detail);
  spdlog::debug("transfer: {} waypoints, timed {:.2f} s, tracked in {:.2f} s",
                r.path.waypoints().size(), r.path.duration(), now() - t0);
  return signal;
}

Signal RobotExecutor::run_timed_path(const motion::TimedPath& path, double deadline,
                                     skills::ModeTimes& times, std::string& detail) {
  const control::SwitchingControllerParams& params = controller_.params();
  control::SafetyFilter safety;
  safety.configure(params.safety, params.joints, profile_.control_period);
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_LT = tcp_on_last_link();
  PathTracking tracking;
  tracking.control_period = profile_.control_period;
  tracking.gain = 2.0 * params.position.gain_angular;
  tracking.deadline = deadline;
  bool force_stop = false;
  const std::uint64_t move = ++moves_;
  const TrackingOutcome outcome = track_joint_path(
      robot_, path, tracking, [&](const robot::JointState& js, robot::VectorX& qd) {
        control::JointVector q6 = js.q;
        control::JointVector qd6 = qd;
        if (sensors_stale(safety, js.time_s)) {
          qd6.setZero();  // a protective stop until the data is fresh again
          safety.reset();
        }
        (void)safety.limit_joint_velocity(q6, qd6);
        qd = qd6;
        if (transfer_force_exceeded(safety, js.q)) {
          force_stop = true;
          return false;
        }
        times.path += profile_.control_period;
        if (observer_) {
          CycleSample sample;
          sample.move = move;
          sample.t = now();
          sample.X_WT = kin.forward(js.q, X_LT);
          observer_(sample);
        }
        return true;
      });
  read_state();
  if (force_stop) {
    detail = "contact force above the limit during a transfer";
    return Signal::kForceLimit;
  }
  if (outcome == TrackingOutcome::kTimedOut) {
    detail = "transfer did not arrive in time";
    return Signal::kGoalNotReached;
  }
  return Signal::kNone;
}

}  // namespace maintbot::execution
