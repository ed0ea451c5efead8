// RobotExecutor's re-localization by perception (issue 17): a side trip to views of a component,
// an RGB-D frame at each, back the way it went, and the component found in the frames by
// perception (robot_executor.hpp: RelocalizationOptions).
#include <spdlog/spdlog.h>

#include <chrono>

#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/perception/point_cloud.hpp"
#include "maintbot/perception/relocalization.hpp"
#include "maintbot/perception/view_pose.hpp"

namespace maintbot::execution {

using skills::ApKind;
using skills::ApResult;
using skills::ObjectStatus;
using skills::SkillPrimitive;
using Signal = skills::ApResult::Signal;

namespace {

// Time the way to the views may take before the look gives up (s); the way back has as long again.
constexpr double kLookTimeout = 60.0;

// A free-space position move in the world frame: the look's legs.
SkillPrimitive look_primitive() {
  SkillPrimitive ap;
  ap.name = "look";
  ap.kind = ApKind::kRoughPos;
  ap.hm.frame = skills::TaskFrame::kWorld;
  ap.hm.control.fill(skills::ControlMode::kPos);
  ap.lambda.timeout = kLookTimeout;
  return ap;
}

}  // namespace

void RobotExecutor::relocalize_after(const SkillPrimitive& ap, ApResult& result) {
  if (!relocalization_.enabled || world_ == nullptr) return;
  if (result.signal == Signal::kFeaturesLost && ap.kind == ApKind::kFinePos &&
      ap.hm.vsc_component) {
    // The component whose markers were lost (the widest-spread of the component worked on and
    // the partners it sits in or goes onto): its pose fixes theirs best.
    const std::size_t c = *ap.hm.vsc_component;
    const double t0 = now();
    result.X_WC_observed =
        look_for(c, world_->objects[c].X_WC, false, "features_lost", result.times);
    result.look_s = now() - t0;
  } else if (result.signal == Signal::kGraspLost && ap.component && !result.held_object) {
    // Where the part was when the fingers lost it (the interpreter's TCP with the grasp), or,
    // when they closed on nothing, where it was believed.
    const std::size_t c = *ap.component;
    const Pose X_WC_held = world_->robot.held_object == c ? result.X_WT * world_->robot.X_TO
                                                          : world_->objects[c].X_WC;
    // A dropped part is looked for once it has come to rest (standing still: t_n).
    constexpr double kSettleTime = 1.0;  // s
    const double until = now() + kSettleTime;
    while (now() < until) {
      step_period(control::JointVector::Zero(qd_command_.size()));
      result.times.idle += profile_.control_period;
    }
    const double t0 = now();
    result.X_WC_observed = look_for(c, X_WC_held, true, "grasp_lost", result.times);
    result.look_s = now() - t0;
  }
}

std::optional<Pose> RobotExecutor::look_again(std::size_t component,
                                              const skills::WorldState& world) {
  if (!relocalization_.enabled) return std::nullopt;
  const skills::WorldState* const before = world_;
  world_ = &world;
  std::optional<Pose> found =
      look_for(component, world.objects[component].X_WC, false, "look_again", look_times_);
  world_ = before;
  // A look asked for refines a pose the interpreter has just corrected (a survey found far off):
  // a fit beyond the displacement thresholds is a mismatch (a screw head fitted onto another
  // part's face; frames as far off as the survey was), not a refinement.
  if (found && relocalizations_.back().status != "present") found.reset();
  return found;
}

std::vector<perception::PlacedShape> RobotExecutor::known_shapes(std::size_t except) const {
  std::vector<perception::PlacedShape> known;
  for (std::size_t i = 0; i < world_->objects.size(); ++i) {
    const skills::ObjectState& o = world_->objects[i];
    if (i == except || o.status == ObjectStatus::kAbsent) continue;
    if (o.status != ObjectStatus::kHeld) {
      known.push_back({assembly_.component(i).shape, o.X_WC});
    } else if (held_ == i) {
      // In the fingers, where the interpreter holds it (the real TCP is turned by phi_).
      known.push_back({assembly_.component(i).shape,
                       rotated_about_own_z(tcp_pose(), -phi_) * world_->robot.X_TO});
    }  // a part held at the AP's start and lost since: where it is, is what is looked for
  }
  return known;
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<robot::RgbdImage> RobotExecutor::take_views(const Vector3& target,
                                                        skills::ModeTimes& times,
                                                        double& compute_ms) {
  const auto t_views = std::chrono::steady_clock::now();
  read_state();
  const robot::Kinematics& kin = robot_.kinematics();
  const Pose X_LC = kin.frame_on_last_link(robot::ArmFrame::kCamera);
  const Pose X_WT_start = tcp_pose();
  // The reachable views, the camera's roll about its axis left to the arm.
  std::vector<robot::VectorX> q_views;
  for (const Pose& X_WC : perception::views_around(target)) {
    if (q_views.size() >= relocalization_.views) break;
    std::optional<robot::VectorX> q =
        perception::camera_ik(kin, X_LC, X_WC, joints_.q, 1e-4, 1e-3, 0.3);
    if (!q) q = perception::camera_ik(kin, X_LC, X_WC, q_home_, 1e-4, 1e-3, 0.3);
    if (q) q_views.push_back(*q);
  }
  compute_ms += ms_since(t_views);
  std::vector<robot::RgbdImage> images;
  if (q_views.empty()) return images;
  const SkillPrimitive look = look_primitive();
  Pose X_TC = X_WT_start.inverse() * robot_.camera_pose();
  X_TC.linear() = Eigen::Quaterniond(X_TC.linear()).normalized().toRotationMatrix();
  controller_.configure(controller_params(profile_, look.hm, X_TC));
  in_contact_ = false;
  control::Setpoint hm = setpoint_of(look.hm, 0.0);
  std::string detail;
  // Straight up out of where the tool is, as a transfer leaves; in joint space to each view and
  // back above the start; straight down onto it.
  const double deadline = now() + kLookTimeout;
  hm.X_WG = reachable_above(X_WT_start, std::max(X_WT_start.translation().z() + 0.10,
                                                 profile_.safe_height));
  Signal signal = run_via_leg(look, hm, deadline, times, detail);
  read_state();
  const robot::VectorX q_above = joints_.q;
  for (std::size_t k = 0; k < q_views.size() && signal == Signal::kNone; ++k) {
    signal = run_transfer(q_views[k], deadline, times, detail);
    if (signal != Signal::kNone) break;
    const auto t_frame = std::chrono::steady_clock::now();
    std::optional<robot::RgbdImage> image = robot_.capture_rgbd();
    if (!image) break;
    if (relocalization_.depth_noise_m > 0.0) {
      perception::add_depth_noise(*image, relocalization_.depth_noise_m,
                                  relocalization_.seed * 7919ULL + relocalizations_.size() * 31ULL +
                                      images.size());
    }
    images.push_back(std::move(*image));
    compute_ms += ms_since(t_frame);
  }
  if (signal != Signal::kNone) spdlog::warn("look: the way to a view ended ({})", detail);
  Signal back = run_transfer(q_above, deadline + kLookTimeout, times, detail);
  if (back == Signal::kNone) {
    hm.X_WG = X_WT_start;
    const skills::Predicate reached{skills::PredicateKind::kPoseReached, 2, 0.0,
                                    profile_.skills.position_tolerance,
                                    profile_.skills.angle_tolerance};
    back = run_move(look, hm, {reached}, false, {}, deadline + kLookTimeout, false, times, detail);
  }
  if (back != Signal::kNone) spdlog::warn("look: the way back ended ({})", detail);
  step_period(control::JointVector::Zero(qd_command_.size()));
  return images;
}

std::optional<Pose> RobotExecutor::look_for(std::size_t component, const Pose& X_WC_belief,
                                            bool search, const char* reason,
                                            skills::ModeTimes& times) {
  Relocalization record;
  record.t = now();
  record.component = component;
  record.reason = reason;
  if (look_scene_t_ != now()) {
    // A dropped part is looked for on the table under where it was held.
    const Vector3 p = X_WC_belief.translation();
    const Vector3 target = search ? Vector3(p.x(), p.y(), relocalization_.table_z + 0.03) : p;
    std::vector<robot::RgbdImage> images = take_views(target, times, record.compute_ms);
    record.frames = static_cast<int>(images.size());
    record.motion_s = now() - record.t;
    const auto t_scene = std::chrono::steady_clock::now();
    look_scene_ = perception::make_scene(std::move(images));
    record.compute_ms += ms_since(t_scene);
    look_scene_t_ = now();
  }
  if (look_scene_.images.empty()) {
    record.status = "no view";
    relocalizations_.push_back(record);
    return std::nullopt;
  }
  const auto t0 = std::chrono::steady_clock::now();
  perception::RelocalizationQuery query;
  query.component = component;
  query.name = assembly_.component(component).name;
  query.shape = assembly_.component(component).shape;
  // The frames register as the survey did: in their world, the belief is where the run's
  // correction of the survey says the looks see it (WorldState::X_look_correction); the pose
  // found goes back as the look reported it, and the interpreter corrects it.
  const Pose X_raw = world_->X_look_correction.inverse();
  query.X_WC_belief = X_raw * X_WC_belief;
  query.known = known_shapes(component);
  for (perception::PlacedShape& k : query.known) k.X_WC = X_raw * k.X_WC;
  query.search_radius = search ? relocalization_.search_radius : 0.0;
  query.table_z = relocalization_.table_z;
  const perception::Localizer localizer(relocalization_.localizer);
  const perception::Observation seen = perception::relocalize(localizer, query, look_scene_);
  record.compute_ms += ms_since(t0);
  record.status = std::string(perception::to_string(seen.status));
  record.inlier_fraction = seen.inlier_fraction;
  const bool found = seen.status == perception::ComponentStatus::kPresent ||
                     seen.status == perception::ComponentStatus::kDisplaced;
  if (found) record.X_WC = seen.X_WC;
  spdlog::debug("look ({}): {} {} at {:.1f} % inliers, {} frames, {:.2f} s", reason, query.name,
                record.status, 100.0 * seen.inlier_fraction, record.frames, record.motion_s);
  relocalizations_.push_back(record);
  return record.X_WC;
}

}  // namespace maintbot::execution
