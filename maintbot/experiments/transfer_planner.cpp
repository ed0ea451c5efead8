#include "maintbot/experiments/transfer_planner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "maintbot/core/error.hpp"

namespace maintbot::experiments {

std::string_view to_string(TransferMethod method) {
  switch (method) {
    case TransferMethod::kStraight:
      return "straight";
    case TransferMethod::kSampling:
      return "rrt_connect";
    case TransferMethod::kGlobalSearch:
      return "global_search";
  }
  return "straight";
}

TransferMethod parse_transfer_method(std::string_view name) {
  for (const TransferMethod m :
       {TransferMethod::kStraight, TransferMethod::kSampling, TransferMethod::kGlobalSearch}) {
    if (name == to_string(m)) return m;
  }
  throw InputError({},
                   "unknown path planner '" + std::string(name) +
                       "' (expected rrt_connect, global_search or straight)",
                   std::string(name));
}

Vector3 tool_body_size(const model::Tool& tool, const Pose& X_KT) {
  const double length = X_KT.translation().norm();
  return tool.kind == model::ToolKind::kGripper ? Vector3(0.07, tool.max_opening + 0.02, length)
                                                : Vector3(0.05, 0.05, length);
}

KnownBox parked_tool_box(const model::Tool& tool, const Pose& X_KT) {
  const Pose X_WK = tool.X_WR * X_KT.inverse();
  KnownBox b;
  b.X_WB = translated(X_WK, X_WK.linear() * (0.5 * X_KT.translation()));
  b.size = tool_body_size(tool, X_KT);
  return b;
}

perception::Aabb bounds_of(const KnownBox& box, double margin) {
  const Vector3 half = box.X_WB.linear().cwiseAbs() * (0.5 * box.size) + Vector3::Constant(margin);
  return {box.X_WB.translation() - half, box.X_WB.translation() + half};
}

namespace {

motion::PathPlannerOptions with_method(motion::PathPlannerOptions o, TransferMethod m) {
  o.method = m == TransferMethod::kGlobalSearch ? motion::PathMethod::kGlobalSearch
                                                : motion::PathMethod::kSampling;
  return o;
}

}  // namespace

TransferPlanner::TransferPlanner(const robot::SerialChain& chain,
                                 std::shared_ptr<const octomap::OcTree> map,
                                 TransferPlannerOptions options)
    : options_(std::move(options)),
      chain_(chain),
      checker_(chain_, motion::lwa4p_link_shapes(options_.padding), map),
      // The A* grid is built from the map only when the global search is asked for.
      planner_(checker_, options_.method == TransferMethod::kGlobalSearch ? map : nullptr,
               with_method(options_.path, options_.method)) {}

TransferPlanner::~TransferPlanner() = default;

motion::PathResult TransferPlanner::plan(const robot::VectorX& q_start,
                                         const robot::VectorX& q_goal,
                                         std::vector<motion::LinkShape> attached,
                                         std::span<const KnownBox> boxes) {
  checker_.set_attached(std::move(attached));
  checker_.clear_boxes();
  for (const KnownBox& b : boxes) checker_.add_box(b.X_WB, b.size);
  motion::PathResult r = planner_.plan(q_start, q_goal);
  PathQuery query;
  query.planning_time_ms = r.planning_time_ms;
  query.collision_checks = r.collision_checks;
  std::string reason = r.reason;
  if (!r.success && r.method == motion::PathMethod::kGlobalSearch) {
    spdlog::debug("transfer: global search found no path ({}); RRT-Connect", r.reason);
    motion::PathResult again = planner_.plan(q_start, q_goal, motion::PathMethod::kSampling);
    query.planning_time_ms += again.planning_time_ms;
    query.collision_checks += again.collision_checks;
    reason += "; then " + again.reason;
    r = std::move(again);
  }
  query.success = r.success;
  query.method = r.success ? std::string(motion::to_string(r.method)) : "straight";
  query.reason = r.success ? "" : reason;
  query.duration_s = r.success ? r.path.duration() : 0.0;
  if (!r.success) r.reason = reason;
  queries_.push_back(std::move(query));
  return r;
}

TrackingOutcome track_joint_path(
    robot::RobotInterface& robot, const motion::TimedPath& path, const PathTracking& tracking,
    const std::function<bool(const robot::JointState&, robot::VectorX&)>& on_cycle) {
  const int steps = std::max(
      1, static_cast<int>(std::lround(tracking.control_period / robot.control_period_s())));
  const robot::VectorX q_end = path.waypoints().back();
  robot::JointState js;
  const double t0 = robot.time_s();
  while (true) {
    robot.read_joint_state(js);
    const double t = robot.time_s() - t0;
    if (t >= path.duration() && (q_end - js.q).cwiseAbs().maxCoeff() < tracking.settle_rad &&
        js.qd.cwiseAbs().maxCoeff() < 0.02) {
      (void)robot.command_joint_velocity(robot::VectorX::Zero(js.q.size()));
      return TrackingOutcome::kArrived;
    }
    if (robot.time_s() >= tracking.deadline) {
      (void)robot.command_joint_velocity(robot::VectorX::Zero(js.q.size()));
      return TrackingOutcome::kTimedOut;
    }
    const double tc = std::min(t, path.duration());
    robot::VectorX qd = tracking.gain * (path.position(tc) - js.q);
    if (t < path.duration()) qd += path.velocity(tc);
    if (on_cycle && !on_cycle(js, qd)) {
      (void)robot.command_joint_velocity(robot::VectorX::Zero(js.q.size()));
      return TrackingOutcome::kStopped;
    }
    (void)robot.command_joint_velocity(qd);
    for (int i = 0; i < steps; ++i) robot.step();
  }
}

}  // namespace maintbot::experiments
