// Path planning for rough positioning (paper section IV-B: paths from CAD and RGB-D data), two
// selectable methods, both returning a time-parameterized joint path within the limits:
//  - kSampling: OMPL RRT-Connect in joint space, validity by the FCL collision checker, then
//    OMPL's path simplification (shortcutting and smoothing).
//  - kGlobalSearch: the paper's "global search" option: A* over the voxel grid (occupied voxels
//    inflated by a clearance) for the tool-centre path, then damped least-squares IK steps along
//    it, the joint path checked densely and shortcut.
// A query that finds no path is a value with a reason, not an exception.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "maintbot/motion/collision_checker.hpp"
#include "maintbot/motion/timed_path.hpp"
#include "maintbot/perception/voxel_map.hpp"

namespace maintbot::motion {

enum class PathMethod { kSampling, kGlobalSearch };

[[nodiscard]] std::string_view to_string(PathMethod method);

struct PathPlannerOptions {
  PathMethod method = PathMethod::kSampling;
  double time_limit_s = 2.0;     // OMPL solve budget
  double check_step_rad = 0.03;  // collision checks along joint segments (max-norm)
  double rrt_range_rad = 0.6;    // RRT-Connect extension
  std::uint64_t seed = 1;        // with a query's end points, seeds its sampler and simplifier
  // Global search.
  perception::Aabb workspace{Vector3(-0.3, -0.8, 0.0), Vector3(0.9, 0.8, 0.9)};
  double grid_cell = 0.02;  // m
  // m between the tool centre and an occupied voxel: the upper arm's 5 cm radius, 1 cm of
  // padding and the gripper's 4 cm half-width, so the links above the tool centre clear too.
  double clearance = 0.10;
  double ik_step = 0.01;         // m of tool-centre travel per IK target
  Pose X_LT = Pose::Identity();  // the tool centre on the last link
  // Timing.
  double max_acceleration = 4.0;  // rad/s^2, all joints
  double velocity_scale = 1.0;    // of the chain's velocity limits
};

struct PathResult {
  bool success = false;
  std::string reason;  // why not, when !success
  PathMethod method = PathMethod::kSampling;
  TimedPath path;
  double planning_time_ms = 0.0;
  std::size_t collision_checks = 0;
};

class PathPlanner {
 public:
  // The checker (and the chain and map it holds) must outlive the planner. The global search's
  // grid is built here from `map` (may be null: sampling only).
  PathPlanner(const CollisionChecker& checker, std::shared_ptr<const octomap::OcTree> map,
              PathPlannerOptions options = {});
  ~PathPlanner();
  PathPlanner(const PathPlanner&) = delete;
  PathPlanner& operator=(const PathPlanner&) = delete;

  [[nodiscard]] PathResult plan(const robot::VectorX& q_start, const robot::VectorX& q_goal) const;
  [[nodiscard]] PathResult plan(const robot::VectorX& q_start, const robot::VectorX& q_goal,
                                PathMethod method) const;

  [[nodiscard]] const PathPlannerOptions& options() const { return options_; }
  // Builds the global search's grid afresh from `map` (after the map has changed).
  void rebuild_grid(const octomap::OcTree& map);

 private:
  struct Grid;
  [[nodiscard]] PathResult plan_sampling(const robot::VectorX& q_start,
                                         const robot::VectorX& q_goal) const;
  [[nodiscard]] PathResult plan_global(const robot::VectorX& q_start,
                                       const robot::VectorX& q_goal) const;
  [[nodiscard]] PathResult finish(std::vector<robot::VectorX> waypoints, PathMethod method) const;

  const CollisionChecker& checker_;
  PathPlannerOptions options_;
  std::unique_ptr<Grid> grid_;
};

}  // namespace maintbot::motion
