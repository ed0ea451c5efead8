#include "maintbot/motion/path_planner.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <queue>

#include "maintbot/core/error.hpp"
#include "maintbot/robot/inverse_kinematics.hpp"

namespace maintbot::motion {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// A voxel grid over the workspace: a cell is blocked when an occupied voxel lies within the
// clearance of its centre.
struct PathPlanner::Grid {
  Vector3 origin = Vector3::Zero();
  double cell = 0.02;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  std::vector<bool> blocked;

  [[nodiscard]] std::size_t index(const Eigen::Vector3i& c) const {
    return (static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(size.y()) +
            static_cast<std::size_t>(c.y())) *
               static_cast<std::size_t>(size.x()) +
           static_cast<std::size_t>(c.x());
  }
  [[nodiscard]] bool inside(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < size.array()).all();
  }
  [[nodiscard]] Eigen::Vector3i cell_of(const Vector3& p) const {
    return ((p - origin) / cell).array().floor().cast<int>();
  }
  [[nodiscard]] Vector3 centre(const Eigen::Vector3i& c) const {
    return origin + (c.cast<double>().array() + 0.5).matrix() * cell;
  }
  [[nodiscard]] bool free(const Eigen::Vector3i& c) const {
    return inside(c) && !blocked[index(c)];
  }
};

namespace {

// Each waypoint of a tool-centre path starts from the one before, a few millimetres away: a few
// steps reach it.
constexpr robot::IkStep kPathStep{.max_iterations = 20};

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void configure_ompl_once(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL's info goes to stdout otherwise
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  });
}

// OMPL's generators draw their seeds from one process-wide sequence: a query's path would depend
// on every query the process made before it (on other threads too), and a resumed trial would not
// move as the run it continues. The sampler and the simplifier of a query are seeded by the query.
class SeededSampler final : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed)
      : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededSimplifier final : public og::PathSimplifier {
 public:
  SeededSimplifier(ob::SpaceInformationPtr si, const ob::GoalPtr& goal, std::uint_fast32_t seed)
      : og::PathSimplifier(std::move(si), goal) {
    rng_.setLocalSeed(seed);
  }
};

// FNV-1a over the planner's seed and the bits of the query's end points.
std::uint_fast32_t query_seed(std::uint64_t seed, const robot::VectorX& a,
                              const robot::VectorX& b) {
  std::uint64_t h = 14695981039346656037ull;
  const auto mix = [&](const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  };
  mix(&seed, sizeof seed);
  mix(a.data(), sizeof(double) * static_cast<std::size_t>(a.size()));
  mix(b.data(), sizeof(double) * static_cast<std::size_t>(b.size()));
  const auto folded = static_cast<std::uint32_t>(h ^ (h >> 32));
  return folded == 0 ? 1u : folded;  // OMPL takes 0 as "no seed"
}

// Greedy shortcut: from each kept waypoint jump to the farthest later one reachable in a
// collision-free straight segment.
std::vector<robot::VectorX> shortcut(const std::vector<robot::VectorX>& path,
                                     const CollisionChecker& checker, double step) {
  if (path.size() <= 2) return path;
  std::vector<robot::VectorX> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !checker.segment_free(path[i], path[j], step)) --j;
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

}  // namespace

std::string_view to_string(PathMethod method) {
  return method == PathMethod::kSampling ? "rrt_connect" : "global_search";
}

PathPlanner::PathPlanner(const CollisionChecker& checker,
                         std::shared_ptr<const octomap::OcTree> map, PathPlannerOptions options)
    : checker_(checker), options_(options) {
  if (!(options_.grid_cell > 0.0) || !(options_.check_step_rad > 0.0) ||
      !(options_.max_acceleration > 0.0) || !(options_.velocity_scale > 0.0)) {
    throw InputError({}, "path planner options must be positive");
  }
  configure_ompl_once(options_.seed);
  if (map) rebuild_grid(*map);
}

void PathPlanner::rebuild_grid(const octomap::OcTree& map) {
  grid_ = std::make_unique<Grid>();
  Grid& g = *grid_;
  g.origin = options_.workspace.lower;
  g.cell = options_.grid_cell;
  g.size = ((options_.workspace.upper - options_.workspace.lower) / g.cell)
               .array()
               .ceil()
               .cast<int>()
               .max(1);
  g.blocked.assign(static_cast<std::size_t>(g.size.prod()), false);
  const double r = options_.clearance;
  const int reach = static_cast<int>(std::ceil(r / g.cell)) + 1;
  for (auto it = map.begin_leafs(), end = map.end_leafs(); it != end; ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    const Vector3 p(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3i c = g.cell_of(p);
    for (int dz = -reach; dz <= reach; ++dz) {
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if (!g.inside(n) || g.blocked[g.index(n)]) continue;
          if ((g.centre(n) - p).norm() <= r + 0.5 * it.getSize()) g.blocked[g.index(n)] = true;
        }
      }
    }
  }
  // Below the clearance the tool centre would touch the table or anything standing on it.
  for (int z = 0; z < g.size.z(); ++z) {
    if (g.centre(Eigen::Vector3i(0, 0, z)).z() >= r) break;
    for (int y = 0; y < g.size.y(); ++y) {
      for (int x = 0; x < g.size.x(); ++x) g.blocked[g.index(Eigen::Vector3i(x, y, z))] = true;
    }
  }
}

PathPlanner::~PathPlanner() = default;

PathResult PathPlanner::plan(const robot::VectorX& q_start, const robot::VectorX& q_goal) const {
  return plan(q_start, q_goal, options_.method);
}

PathResult PathPlanner::plan(const robot::VectorX& q_start, const robot::VectorX& q_goal,
                             PathMethod method) const {
  const auto t0 = Clock::now();
  const std::size_t checks0 = checker_.checks();
  PathResult result;
  const int dof = checker_.chain().dof();
  if (q_start.size() != dof || q_goal.size() != dof) {
    throw InputError({}, "path query with " + std::to_string(q_start.size()) + " and " +
                             std::to_string(q_goal.size()) + " joints for a " +
                             std::to_string(dof) + "-joint arm");
  }
  const robot::JointLimits& limits = checker_.chain().limits();
  auto within = [&](const robot::VectorX& q) {
    return (q.array() >= limits.lower.array()).all() && (q.array() <= limits.upper.array()).all();
  };
  if (!within(q_start) || !within(q_goal)) {
    result.reason = "start or goal configuration outside the joint limits";
  } else if (checker_.in_collision(q_start)) {
    result.reason = "start configuration in collision";
  } else if (checker_.in_collision(q_goal)) {
    result.reason = "goal configuration in collision";
  } else {
    result = method == PathMethod::kSampling ? plan_sampling(q_start, q_goal)
                                             : plan_global(q_start, q_goal);
  }
  result.method = method;
  result.planning_time_ms = ms_since(t0);
  result.collision_checks = checker_.checks() - checks0;
  return result;
}

PathResult PathPlanner::finish(std::vector<robot::VectorX> waypoints, PathMethod method) const {
  PathResult result;
  result.method = method;
  const robot::JointLimits& limits = checker_.chain().limits();
  result.path =
      TimedPath(std::move(waypoints), options_.velocity_scale * limits.velocity,
                robot::VectorX::Constant(limits.velocity.size(), options_.max_acceleration));
  result.success = true;
  return result;
}

PathResult PathPlanner::plan_sampling(const robot::VectorX& q_start,
                                      const robot::VectorX& q_goal) const {
  const int dof = checker_.chain().dof();
  const robot::JointLimits& limits = checker_.chain().limits();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(dof));
  ob::RealVectorBounds bounds(static_cast<unsigned>(dof));
  for (int i = 0; i < dof; ++i) {
    bounds.setLow(static_cast<unsigned>(i), limits.lower[i]);
    bounds.setHigh(static_cast<unsigned>(i), limits.upper[i]);
  }
  space->setBounds(bounds);
  const std::uint_fast32_t seed = query_seed(options_.seed, q_start, q_goal);
  space->setStateSamplerAllocator([seed](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, seed);
  });
  og::SimpleSetup setup(space);
  robot::VectorX q(dof);
  setup.setStateValidityChecker([&, dof](const ob::State* state) {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    robot::VectorX qs(dof);
    for (int i = 0; i < dof; ++i) qs[i] = s->values[i];
    return !checker_.in_collision(qs);
  });
  // OMPL's resolution is a fraction of the space's extent (its L2 diameter).
  setup.getSpaceInformation()->setStateValidityCheckingResolution(options_.check_step_rad /
                                                                  space->getMaximumExtent());
  auto planner = std::make_shared<og::RRTConnect>(setup.getSpaceInformation());
  planner->setRange(options_.rrt_range_rad);
  setup.setPlanner(planner);
  ob::ScopedState<ob::RealVectorStateSpace> start(space);
  ob::ScopedState<ob::RealVectorStateSpace> goal(space);
  for (int i = 0; i < dof; ++i) {
    start[static_cast<unsigned>(i)] = q_start[i];
    goal[static_cast<unsigned>(i)] = q_goal[i];
  }
  setup.setStartAndGoalStates(start, goal);
  const ob::PlannerStatus status = setup.solve(options_.time_limit_s);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    PathResult failed;
    failed.reason = "RRT-Connect found no path within " + std::to_string(options_.time_limit_s) +
                    " s (" + status.asString() + ")";
    return failed;
  }
  setup.getPathSimplifier() = std::make_shared<SeededSimplifier>(
      setup.getSpaceInformation(), setup.getProblemDefinition()->getGoal(), seed + 1);
  setup.simplifySolution();
  std::vector<robot::VectorX> waypoints;
  for (const ob::State* state : setup.getSolutionPath().getStates()) {
    const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    for (int i = 0; i < dof; ++i) q[i] = s->values[i];
    waypoints.push_back(q);
  }
  return finish(std::move(waypoints), PathMethod::kSampling);
}

PathResult PathPlanner::plan_global(const robot::VectorX& q_start,
                                    const robot::VectorX& q_goal) const {
  PathResult failed;
  if (!grid_) {
    failed.reason = "global search needs a voxel map";
    return failed;
  }
  const Grid& g = *grid_;
  const robot::SerialChain& chain = checker_.chain();
  const Pose X_start = chain.forward(q_start, options_.X_LT);
  const Pose X_goal = chain.forward(q_goal, options_.X_LT);
  const Eigen::Vector3i s = g.cell_of(X_start.translation());
  const Eigen::Vector3i e = g.cell_of(X_goal.translation());
  if (!g.free(s) || !g.free(e)) {
    failed.reason = "tool centre at the start or goal is within the clearance of an obstacle";
    return failed;
  }
  // A* on the 26-neighbourhood, Euclidean costs and heuristic.
  const std::size_t n = g.blocked.size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(n, n);
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  auto cell_of_index = [&](std::size_t i) {
    const auto sx = static_cast<std::size_t>(g.size.x());
    const auto sy = static_cast<std::size_t>(g.size.y());
    return Eigen::Vector3i(static_cast<int>(i % sx), static_cast<int>((i / sx) % sy),
                           static_cast<int>(i / (sx * sy)));
  };
  const std::size_t start = g.index(s);
  const std::size_t goal = g.index(e);
  cost[start] = 0.0;
  open.emplace((e - s).cast<double>().norm(), start);
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (i == goal) break;
    const Eigen::Vector3i c = cell_of_index(i);
    if (f - (e - c).cast<double>().norm() > cost[i] + 1e-9) continue;  // stale entry
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i d(dx, dy, dz);
          if (d.isZero()) continue;
          const Eigen::Vector3i m = c + d;
          if (!g.free(m)) continue;
          const std::size_t j = g.index(m);
          const double c_new = cost[i] + d.cast<double>().norm();
          if (c_new < cost[j]) {
            cost[j] = c_new;
            parent[j] = i;
            open.emplace(c_new + (e - m).cast<double>().norm(), j);
          }
        }
      }
    }
  }
  if (parent[goal] == n && goal != start) {
    failed.reason = "A* found no tool-centre path through the voxel grid";
    return failed;
  }
  std::vector<Vector3> cells;
  for (std::size_t i = goal; i != n; i = parent[i]) cells.push_back(g.centre(cell_of_index(i)));
  std::reverse(cells.begin(), cells.end());
  cells.front() = X_start.translation();
  cells.back() = X_goal.translation();
  // Resample the polyline every ik_step and follow it with damped least-squares IK, turning the
  // tool from its start to its goal orientation in proportion to the distance travelled.
  double total = 0.0;
  for (std::size_t k = 1; k < cells.size(); ++k) total += (cells[k] - cells[k - 1]).norm();
  const Eigen::Quaterniond r0(X_start.linear());
  const Eigen::Quaterniond r1(X_goal.linear());
  std::vector<robot::VectorX> joints{q_start};
  robot::VectorX q = q_start;
  double travelled = 0.0;
  for (std::size_t k = 1; k < cells.size(); ++k) {
    const Vector3 a = cells[k - 1];
    const Vector3 b = cells[k];
    const double len = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(len / options_.ik_step)));
    for (int m = 1; m <= steps; ++m) {
      const double u = static_cast<double>(m) / steps;
      Pose target = Pose::Identity();
      target.translation() = a + u * (b - a);
      const double w = total > 0.0 ? (travelled + u * len) / total : 1.0;
      target.linear() = r0.slerp(w, r1).toRotationMatrix();
      q = robot::solve_ik(
              chain, options_.X_LT, std::move(q),
              [&target](const Pose& X_WT) { return pose_error(X_WT, target); },
              [](const Vector6& error) { return error.norm() < 1e-6; }, kPathStep)
              .q;
      joints.push_back(q);
    }
    travelled += len;
  }
  if (pose_error(chain.forward(q, options_.X_LT), X_goal).norm() > 1e-3) {
    failed.reason = "IK along the tool-centre path did not reach the goal pose";
    return failed;
  }
  joints.push_back(q_goal);  // the same pose; the query's own joint solution
  for (std::size_t k = 1; k < joints.size(); ++k) {
    if (!checker_.segment_free(joints[k - 1], joints[k], options_.check_step_rad)) {
      failed.reason = "the arm collides following the tool-centre path (step " + std::to_string(k) +
                      " of " + std::to_string(joints.size()) + ")";
      return failed;
    }
  }
  return finish(shortcut(joints, checker_, options_.check_step_rad), PathMethod::kGlobalSearch);
}

}  // namespace maintbot::motion
