// Rough positioning on planned paths (paper section IV-B, issue 8): collision-free joint paths
// for the transfers between places, planned on the voxel map of the perceived cell and the arm's
// link shapes (motion::PathPlanner: RRT-Connect + simplification, or the A* global search), and
// followed on the robot along their time parameterization.
//
// One planner serves a whole trial. The voxel map of the survey follows the world the run makes:
// before a query, every component that has left its place since the last query has its voxels
// cleared and every one put down somewhere has them filled (sync_world). What the arm carries
// (the mounted tool, a held part) is attached to it per query, and the parked tools, whose rack
// slots are cleared from the map, come as known boxes.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/motion/path_planner.hpp"
#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::execution {

// How transfers move: straight joint-space lines (no planning), or planned paths.
enum class TransferMethod { kStraight, kSampling, kGlobalSearch };

[[nodiscard]] std::string_view to_string(TransferMethod method);
// "straight", "rrt_connect" or "global_search"; throws InputError otherwise.
[[nodiscard]] TransferMethod parse_transfer_method(std::string_view name);

struct KnownBox {
  Pose X_WB = Pose::Identity();
  Vector3 size = Vector3::Zero();
};

// The body of a tool between its coupling and its TCP (X_KT), across a gripper's fully open
// fingers (sim/cell_tools.cpp's tool geometry, to the centimetre): on the flange when mounted ...
[[nodiscard]] Vector3 tool_body_size(const model::Tool& tool, const Pose& X_KT);
// ... and parked in its rack slot.
[[nodiscard]] KnownBox parked_tool_box(const model::Tool& tool, const Pose& X_KT);
// The axis-aligned bounds of a box, grown by margin (m).
[[nodiscard]] perception::Aabb bounds_of(const KnownBox& box, double margin);
// A component's bounding box at X_WC (a cylinder's along its z).
[[nodiscard]] KnownBox component_box(const model::Component& component, const Pose& X_WC);

// One path query, for the report.
struct PathQuery {
  // What planned the path; "straight" when planning failed and the caller moves in a straight
  // joint line instead.
  std::string method;
  bool success = false;
  std::string reason;             // why planning failed, when it did
  double planning_time_ms = 0.0;  // all attempts
  std::size_t collision_checks = 0;
  double duration_s = 0.0;  // of the timed path
};

struct TransferPlannerOptions {
  TransferMethod method = TransferMethod::kSampling;
  // m added around the arm's links and what it carries: a voxel (the map's edges erode by up to
  // one where rays graze them) and the path tracking's millimetres.
  double padding = 0.03;
  // The arm's collision shapes before padding (sim::arm_link_shapes reads them from the arm's
  // file); empty: the LWA4p's (motion::lwa4p_link_shapes).
  std::vector<motion::LinkShape> link_shapes;
  // Collision checks every 0.01 rad along joint segments: the tool tip, 0.7 m out, moves 7 mm
  // between checks (motion's 0.03 rad default lets it cut 2 cm into a corner).
  motion::PathPlannerOptions path = [] {
    motion::PathPlannerOptions o;
    o.check_step_rad = 0.01;
    return o;
  }();
};

class TransferPlanner {
 public:
  // `map` may be null (known boxes only); sync_world() changes it. The chain is copied.
  TransferPlanner(const robot::SerialChain& chain, std::shared_ptr<perception::VoxelMap> map,
                  TransferPlannerOptions options);
  ~TransferPlanner();
  TransferPlanner(const TransferPlanner&) = delete;
  TransferPlanner& operator=(const TransferPlanner&) = delete;

  // A path from q_start to q_goal with `attached` shapes on the last link, avoiding the map and
  // `boxes`. The global search falls back to RRT-Connect when it finds nothing (both recorded).
  [[nodiscard]] motion::PathResult plan(const robot::VectorX& q_start, const robot::VectorX& q_goal,
                                        std::vector<motion::LinkShape> attached,
                                        std::span<const KnownBox> boxes);
  // Brings the map up to the world state: the first call takes `world` as the world the map
  // shows (the one perceived); later ones clear the voxels of every component that has left its
  // place (held, gone) or moved since, keeping those of the components still standing, and fill
  // those of every component now standing somewhere new (stored, put back, dropped). Returns
  // how many components changed the map.
  std::size_t sync_world(const model::Assembly& assembly, const skills::WorldState& world);
  [[nodiscard]] bool has_map() const { return map_ != nullptr; }
  [[nodiscard]] std::size_t map_updates() const { return map_updates_; }
  [[nodiscard]] const motion::CollisionChecker& checker() const { return checker_; }
  [[nodiscard]] const std::vector<PathQuery>& queries() const { return queries_; }
  // A resumed trial's queries before it was interrupted (from the journal).
  void restore_queries(std::vector<PathQuery> queries) { queries_ = std::move(queries); }
  [[nodiscard]] const TransferPlannerOptions& options() const { return options_; }
  [[nodiscard]] const robot::SerialChain& chain() const { return chain_; }

 private:
  TransferPlannerOptions options_;
  robot::SerialChain chain_;
  std::shared_ptr<perception::VoxelMap> map_;
  // Per component, where the map has it standing (nullopt: nowhere); empty before the first
  // sync_world().
  std::vector<std::optional<Pose>> standing_;
  std::size_t map_updates_ = 0;
  motion::CollisionChecker checker_;
  motion::PathPlanner planner_;
  std::vector<PathQuery> queries_;
};

// Follows a timed joint path on `robot`: the path's velocity fed forward plus `gain` times the
// position error, one command every control_period (a multiple of the robot's period), until
// the path's end is held within settle_rad. `on_cycle` sees the joint state and the command
// before it is sent, may limit the command, and ends the motion by returning false.
struct PathTracking {
  double control_period = 0.001;
  double gain = 8.0;         // 1/s
  double settle_rad = 2e-3;  // max-norm at the end
  double deadline = 1e300;   // robot time
};
enum class TrackingOutcome { kArrived, kStopped, kTimedOut };
[[nodiscard]] TrackingOutcome track_joint_path(
    robot::RobotInterface& robot, const motion::TimedPath& path, const PathTracking& tracking,
    const std::function<bool(const robot::JointState&, robot::VectorX&)>& on_cycle = {});

}  // namespace maintbot::execution
