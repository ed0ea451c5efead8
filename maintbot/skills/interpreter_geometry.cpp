// Geometry the interpreter derives from the model and the live belief: grasp frames, assembled
// poses, servo targets, marker projections, and the pre-poses and work starts of a plan step.
#include <algorithm>
#include <numbers>

#include "maintbot/skills/interpreter.hpp"
#include "maintbot/skills/session_internal.hpp"

namespace maintbot::skills {

Pose Interpreter::grasp_frame(std::size_t component) const {
  const model::Component& c = assembly_.component(component);
  if (!c.grasps.empty()) return c.grasps.front().X_CG;
  const double top =
      c.shape.type == model::ShapeType::kBox ? 0.5 * c.shape.box_size.z() : 0.5 * c.shape.length;
  return pose_from_xyz_rpy(Vector3(0, 0, top), Vector3(std::numbers::pi, 0, 0));
}

Pose Interpreter::assembled_pose(std::size_t component, const WorldState& world) const {
  // The partner that locates the component: a threaded or concentric one first, else a plane.
  std::optional<std::size_t> partner;
  for (int pass = 0; pass < 2 && !partner; ++pass) {
    for (std::size_t k : assembly_.contacts_of(component)) {
      const model::Contact& contact = assembly_.contact(k);
      const bool axial = contact.type == model::ContactType::kScrewed ||
                         contact.type == model::ContactType::kConcentric;
      if ((pass == 0) != axial) continue;
      const std::size_t other = contact.other(component);
      // The partner must be one that stays: a base, or a part placed before this one.
      if (assembly_.component(other).is_base() ||
          world.objects[other].status == ObjectStatus::kInPlace) {
        partner = other;
        break;
      }
    }
  }
  if (!partner) return assembly_.X_WC(component);
  const Pose X_PC = assembly_.X_WC(*partner).inverse() * assembly_.X_WC(component);
  return world.objects[*partner].X_WC * X_PC;
}

std::optional<std::size_t> Interpreter::servo_target(std::size_t component,
                                                     planning::PlanSense sense,
                                                     const WorldState& world) const {
  const auto span = [&](std::size_t c) {
    const std::vector<Vector3>& m = assembly_.component(c).markers_C;
    double widest = 0.0;
    for (std::size_t i = 0; i < m.size(); ++i) {
      for (std::size_t j = i + 1; j < m.size(); ++j)
        widest = std::max(widest, (m[i] - m[j]).norm());
    }
    return widest;
  };
  std::optional<std::size_t> best;
  double best_span = 0.0;
  const auto consider = [&](std::size_t c) {
    const double widest = span(c);
    if (widest > best_span) {
      best_span = widest;
      best = c;
    }
  };
  // A component in the gripper hides its own markers and moves with the camera: never servo on
  // it.
  if (sense == planning::PlanSense::kDisassembly &&
      world.objects[component].status != ObjectStatus::kHeld) {
    consider(component);
  }
  for (std::size_t k : assembly_.contacts_of(component)) {
    const std::size_t other = assembly_.contact(k).other(component);
    if (assembly_.component(other).is_base() ||
        world.objects[other].status == ObjectStatus::kInPlace) {
      consider(other);
    }
  }
  return best;
}

const Pose& Interpreter::camera_in_tcp(std::optional<std::size_t> tool) const {
  if (tool && *tool < parameters_.X_TCam_per_tool.size()) {
    return parameters_.X_TCam_per_tool[*tool];
  }
  return parameters_.X_TCam;
}

std::vector<Eigen::Vector2d> Interpreter::project_markers(std::size_t component, const Pose& X_WC,
                                                          const Pose& X_WCam) const {
  const CameraIntrinsics& cam = assembly_.camera().intrinsics;
  std::vector<Eigen::Vector2d> out;
  const Pose X_CamC = X_WCam.inverse() * X_WC;
  for (const Vector3& m : assembly_.component(component).markers_C) {
    const Vector3 p = X_CamC * m;
    out.push_back(project(cam, Vector3(p.x(), p.y(), std::max(p.z(), 1e-6))));
  }
  return out;
}

namespace internal {

Pose Session::work_grasp(std::size_t c) const {
  return world_.objects[c].X_WC * interpreter_.grasp_frame(c);
}

Pose Session::nominal_grasp(std::size_t c) const {
  return assembly_.X_WC(c) * interpreter_.grasp_frame(c);
}

// The pre-pose of the work on the component's current belief. In assembly the component
// comes down through any bore above its thread first.
Pose Session::pre_pose(const PlanStep& step) const {
  const double extra =
      sense_ == PlanSense::kAssembly ? std::max(0.0, step.clear_travel - step.travel) : 0.0;
  return translated(work_start(step),
                    -step_direction_into(step) * (params_.approach_distance + extra));
}

// Unit world direction in which the TCP moves to do the work: into the part.
Vector3 Session::step_direction_into(const PlanStep& step) const {
  // Disassembly: the tool comes in against the removal direction; assembly: along the joining
  // direction.
  return sense_ == PlanSense::kDisassembly ? Vector3(-step.direction_W) : Vector3(step.direction_W);
}

// TCP pose where the work starts: the grasp on the component (disassembly), or the grasp at
// the entrance of the joint (assembly).
Pose Session::work_start(const PlanStep& step) const {
  const std::size_t c = step.component;
  if (sense_ == PlanSense::kDisassembly) return work_grasp(c);
  const Pose X_WGt = interpreter_.assembled_pose(c, world_) * interpreter_.grasp_frame(c);
  return translated(X_WGt, -step.direction_W * step.travel);
}
// The grasp at the component's storage place (a put's goal), and the pre-pose above it.
Pose Session::storage_grasp(std::size_t c) const {
  return *assembly_.component(c).X_WS * interpreter_.grasp_frame(c);
}

Pose Session::storage_pre_pose(std::size_t c) const {
  return translated(storage_grasp(c), Vector3(0, 0, params_.approach_distance));
}

}  // namespace internal
}  // namespace maintbot::skills
