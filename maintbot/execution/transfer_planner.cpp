#include "maintbot/execution/transfer_planner.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "maintbot/core/enum_names.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::execution {

std::string_view to_string(TransferMethod method) {
  static constexpr std::array<std::string_view, 3> kNames{"straight", "rrt_connect",
                                                          "global_search"};
  return name_of(method, kNames);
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

KnownBox component_box(const model::Component& component, const Pose& X_WC) {
  const model::Shape& s = component.shape;
  KnownBox b;
  b.X_WB = X_WC;
  b.size = s.type == model::ShapeType::kBox ? s.box_size
                                            : Vector3(2.0 * s.radius, 2.0 * s.radius, s.length);
  return b;
}

namespace {

// Where a component stands in the cell, if it does (held ones ride on the arm, absent ones are
// not there).
std::optional<Pose> standing_pose(const skills::ObjectState& object) {
  switch (object.status) {
    case skills::ObjectStatus::kInPlace:
    case skills::ObjectStatus::kStored:
    case skills::ObjectStatus::kLoose:
      return object.X_WC;
    case skills::ObjectStatus::kHeld:
    case skills::ObjectStatus::kAbsent:
      return std::nullopt;
  }
  return std::nullopt;
}

motion::PathPlannerOptions with_method(motion::PathPlannerOptions o, TransferMethod m) {
  o.method = m == TransferMethod::kGlobalSearch ? motion::PathMethod::kGlobalSearch
                                                : motion::PathMethod::kSampling;
  return o;
}

}  // namespace

TransferPlanner::TransferPlanner(const robot::SerialChain& chain,
                                 std::shared_ptr<perception::VoxelMap> map,
                                 TransferPlannerOptions options)
    : options_(std::move(options)),
      chain_(chain),
      map_(std::move(map)),
      // fcl::OcTree reads the octree at every check, so the map's changes reach the checker.
      checker_(chain_,
               options_.link_shapes.empty()
                   ? motion::lwa4p_link_shapes(options_.padding)
                   : motion::padded(options_.link_shapes, options_.padding),
               map_ ? map_->octree() : nullptr),
      // The A* grid is built from the map only when the global search is asked for.
      planner_(checker_,
               options_.method == TransferMethod::kGlobalSearch && map_ ? map_->octree() : nullptr,
               with_method(options_.path, options_.method)) {}

TransferPlanner::~TransferPlanner() = default;

std::size_t TransferPlanner::sync_world(const model::Assembly& assembly,
                                        const skills::WorldState& world) {
  const std::size_t n = std::min(assembly.components().size(), world.objects.size());
  if (standing_.empty()) {
    standing_.resize(n);
    for (std::size_t i = 0; i < n; ++i) standing_[i] = standing_pose(world.objects[i]);
    return 0;
  }
  if (!map_) return 0;
  // A voxel's worth of margin: surface voxels stick out of a box by up to half a voxel, and a
  // plate thinner than a voxel still gets a layer.
  const double margin = 0.5 * map_->resolution();
  std::vector<perception::Aabb> left, arrived, keep;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<Pose> now = standing_pose(world.objects[i]);
    const std::optional<Pose>& before = standing_[i];
    const bool moved =
        before.has_value() != now.has_value() ||
        (before && now &&
         (translation_distance(*before, *now) > margin || rotation_angle(*before, *now) > 0.1));
    const model::Component& c = assembly.component(i);
    if (!moved) {
      if (now) keep.push_back(bounds_of(component_box(c, *now), margin));
      continue;
    }
    if (before) left.push_back(bounds_of(component_box(c, *before), margin));
    if (now) arrived.push_back(bounds_of(component_box(c, *now), margin));
    const char* what = !now ? "left its place" : before ? "moved" : "put down";
    spdlog::debug("transfer map: {} {}", c.name, what);
    standing_[i] = now;
    ++changed;
  }
  if (changed == 0) return 0;
  map_updates_ += changed;
  keep.insert(keep.end(), arrived.begin(), arrived.end());
  for (const perception::Aabb& area : left) map_->clear(area, keep);
  for (const perception::Aabb& area : arrived) map_->fill(area);
  if (options_.method == TransferMethod::kGlobalSearch) planner_.rebuild_grid(*map_->octree());
  return changed;
}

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
  const robot::VectorX stop = robot::VectorX::Zero(q_end.size());
  // Sized once: the loop allocates nothing.
  robot::VectorX q_path = q_end, qd_path = stop, qd = stop;
  robot::JointState js;
  const double t0 = robot.time_s();
  while (true) {
    robot.read_joint_state(js);
    const double t = robot.time_s() - t0;
    if (t >= path.duration() && (q_end - js.q).cwiseAbs().maxCoeff() < tracking.settle_rad &&
        js.qd.cwiseAbs().maxCoeff() < 0.02) {
      (void)robot.command_joint_velocity(stop);
      return TrackingOutcome::kArrived;
    }
    if (robot.time_s() >= tracking.deadline) {
      (void)robot.command_joint_velocity(stop);
      return TrackingOutcome::kTimedOut;
    }
    const double tc = std::min(t, path.duration());
    path.sample(tc, q_path, qd_path);
    qd.noalias() = tracking.gain * (q_path - js.q);
    if (t < path.duration()) qd += qd_path;
    if (on_cycle && !on_cycle(js, qd)) {
      (void)robot.command_joint_velocity(stop);
      return TrackingOutcome::kStopped;
    }
    (void)robot.command_joint_velocity(qd);
    for (int i = 0; i < steps; ++i) robot.step();
  }
}

}  // namespace maintbot::execution
