#include "maintbot/experiments/survey.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <span>

#include "maintbot/execution/transfer_planner.hpp"
#include "maintbot/motion/collision_checker.hpp"
#include "maintbot/motion/path_planner.hpp"
#include "maintbot/perception/point_cloud.hpp"
#include "maintbot/perception/view_pose.hpp"

namespace maintbot::experiments {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

Vector3 centroid(const std::vector<Vector3>& points) {
  Vector3 sum = Vector3::Zero();
  for (const Vector3& p : points) sum += p;
  return points.empty() ? sum : Vector3(sum / static_cast<double>(points.size()));
}

}  // namespace

SurveyPlan plan_survey(const model::Assembly& prior) {
  std::vector<Vector3> parts, tools, storage;
  for (std::size_t i = 0; i < prior.components().size(); ++i) {
    if (!prior.component(i).is_base()) parts.push_back(prior.X_WC(i).translation());
    if (prior.component(i).X_WS) storage.push_back(prior.component(i).X_WS->translation());
  }
  for (const model::Tool& t : prior.tools()) tools.push_back(t.X_WR.translation());
  if (parts.empty()) parts.push_back(prior.X_WA().translation());
  const Vector3 work = centroid(parts);
  SurveyPlan plan;
  // Around the work piece from 0.3 m above it; the first two localize.
  plan.candidates_X_WC = perception::views_around(work);
  plan.localization_views = 2;
  // The places transfers go through: the rack, the corridor to it, the storage.
  std::vector<Vector3> places;
  if (!tools.empty()) {
    const Vector3 rack = centroid(tools);
    places.push_back(rack);
    places.push_back(0.5 * (rack + work));
  }
  if (!storage.empty()) places.push_back(centroid(storage));
  for (const Vector3& p : places) {
    const Vector3 target(p.x(), p.y(), 0.05);
    const Vector3 inwards = Vector3(-p.x(), -p.y(), 0.0).normalized();
    for (const Vector3& eye : {Vector3(target + 0.12 * inwards + Vector3(0, 0, 0.35)),
                               Vector3(target - 0.08 * inwards + Vector3(0, 0, 0.38))}) {
      plan.candidates_X_WC.push_back(perception::look_at(eye, target));
    }
  }
  // The work area: the work piece, the rack, the storage and what lies between, up to 0.3 m.
  Vector3 lo = work, hi = work;
  for (const auto* set : {&parts, &tools, &storage}) {
    for (const Vector3& p : *set) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  plan.area.lower = Vector3(lo.x() - 0.08, lo.y() - 0.08, 0.005);
  plan.area.upper = Vector3(hi.x() + 0.08, hi.y() + 0.08, 0.30);
  return plan;
}

SurveyResult survey(robot::RobotInterface& robot, const robot::SerialChain& chain,
                    const model::Assembly& prior, const SurveyPlan& plan,
                    const SurveyOptions& options) {
  // Computation is the wall time less the simulated motion's.
  const auto t_survey = Clock::now();
  double simulation_ms = 0.0;
  SurveyResult result;
  result.map = std::make_shared<perception::VoxelMap>();
  perception::VoxelMap& map = *result.map;
  std::vector<robot::RgbdImage> images;
  std::uint64_t seed = options.seed;
  const auto take_frame = [&]() -> std::optional<perception::PointCloud> {
    std::optional<robot::RgbdImage> image = robot.capture_rgbd();
    if (!image) return std::nullopt;
    if (options.depth_noise_m > 0.0) {
      perception::add_depth_noise(*image, options.depth_noise_m, seed++);
    }
    perception::PointCloud cloud = perception::depth_to_cloud(*image);
    images.push_back(std::move(*image));
    return cloud;
  };

  robot::JointState js;
  robot.read_joint_state(js);
  const robot::VectorX q_start = js.q;
  const double t_start = robot.time_s();
  // Moves on paths planned in the map as far as it is known (unknown space counts as free:
  // the views are above everything the arm could meet); a straight joint line if none is found.
  const auto move_to = [&](const robot::VectorX& q_goal) {
    robot.read_joint_state(js);
    const execution::TransferPlannerOptions defaults;
    motion::CollisionChecker checker(chain,
                                     options.link_shapes.empty()
                                         ? motion::lwa4p_link_shapes(defaults.padding)
                                         : motion::padded(options.link_shapes, defaults.padding),
                                     map.octree());
    motion::PathPlannerOptions path_options = defaults.path;
    path_options.velocity_scale = options.joint_speed / chain.limits().velocity.maxCoeff();
    const motion::PathPlanner planner(checker, nullptr, path_options);
    motion::PathResult r = planner.plan(js.q, q_goal);
    if (!r.success) {
      spdlog::debug("survey: no planned path to the view ({}); straight", r.reason);
      r.path =
          motion::TimedPath({js.q, q_goal}, path_options.velocity_scale * chain.limits().velocity,
                            robot::VectorX::Constant(chain.dof(), path_options.max_acceleration));
    }
    execution::PathTracking tracking;
    tracking.control_period = robot.control_period_s();
    tracking.deadline = robot.time_s() + r.path.duration() + 5.0;
    const auto t0 = Clock::now();
    const bool arrived = execution::track_joint_path(robot, r.path, tracking) ==
                         execution::TrackingOutcome::kArrived;
    simulation_ms += ms_since(t0);
    return arrived;
  };

  // The frame from where the arm stands (the cell's home looks down at the work piece).
  if (auto cloud = take_frame()) map.insert(*cloud);
  // Reachable candidates only (IK from the start and from the start turned towards the view).
  std::vector<Pose> reachable;
  std::vector<robot::VectorX> q_views;
  std::vector<std::size_t> index_of;
  std::size_t fixed = 0;  // reachable localization views
  for (std::size_t i = 0; i < plan.candidates_X_WC.size(); ++i) {
    const Pose& X_WC = plan.candidates_X_WC[i];
    // A view needs a tenth of a millimetre and a milliradian; steps of at most 0.3 rad keep the
    // solver from winding a wrist joint into its limit on the way.
    const Pose& X_LC = chain.frame_on_last_link(robot::ArmFrame::kCamera);
    std::optional<robot::VectorX> q =
        perception::camera_ik(chain, X_LC, X_WC, q_start, 1e-4, 1e-3, 0.3);
    if (!q) {
      robot::VectorX seed_q = q_start;
      seed_q[0] = std::atan2(X_WC.translation().y(), X_WC.translation().x());
      q = perception::camera_ik(chain, X_LC, X_WC, seed_q, 1e-4, 1e-3, 0.3);
    }
    if (!q) continue;
    reachable.push_back(X_WC);
    q_views.push_back(*q);
    index_of.push_back(i);
    if (i < plan.localization_views) ++fixed;
  }
  const auto capture_from = [&](std::size_t offset) {
    return [&, offset](std::size_t k) -> std::optional<perception::PointCloud> {
      if (!move_to(q_views[offset + k])) return std::nullopt;
      return take_frame();
    };
  };
  perception::ViewPlanOptions sweep = options.views;
  sweep.strategy = perception::ViewStrategy::kFixedSweep;
  sweep.coverage_goal = 1.0;
  sweep.max_views = fixed;
  const std::span<const Pose> all(reachable);
  const perception::ViewPlanResult first = perception::cover_work_area(
      map, all.first(fixed), robot.camera_intrinsics(), plan.area, capture_from(0), sweep);
  perception::ViewPlanOptions rest = options.views;
  rest.max_views -= std::min(rest.max_views, first.views.size());
  const perception::ViewPlanResult then = perception::cover_work_area(
      map, all.subspan(fixed), robot.camera_intrinsics(), plan.area, capture_from(fixed), rest);
  for (const std::size_t k : first.views) result.views.push_back(index_of[k]);
  for (const std::size_t k : then.views) result.views.push_back(index_of[fixed + k]);
  result.frames = map.frames();
  result.coverage = map.count(plan.area).known_fraction();
  (void)move_to(q_start);
  result.motion_time_s = robot.time_s() - t_start;
  if (images.empty()) {
    result.failure = "no depth frame could be taken";
  } else if (options.localize) {
    const auto t_loc = Clock::now();
    const perception::Scene scene = perception::make_scene(std::move(images));
    result.observations = perception::Localizer(options.localizer).localize(prior, scene);
    result.localization_ms = ms_since(t_loc);
  }
  result.compute_ms = ms_since(t_survey) - simulation_ms;
  return result;
}

}  // namespace maintbot::experiments
