// Camera poses for views: an optical frame looking at a target, and the arm configuration that
// puts the eye-in-hand camera there (its roll about the optical axis left free).
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/robot/kinematics.hpp"

namespace maintbot::perception {

// Optical-frame pose at `eye` looking at `target`, image x horizontal.
[[nodiscard]] Pose look_at(const Vector3& eye, const Vector3& target);

// Views that localize what lies at `target`, 0.28-0.34 m from it: first the oblique pair from the
// robot's side (two of these see the top and three sides of a block: perception's tested pair),
// then from the sides and from above. The survey's views of the work piece and a re-localization's
// of one component.
[[nodiscard]] std::vector<Pose> views_around(const Vector3& target);

// Damped least squares from q on the camera's origin and optical axis at X_WC, the camera being
// X_LC on the last link, each step at most max_step_rad on any joint; the result holds the
// origin within position_tolerance (m) and the axis within axis_tolerance (rad), or nullopt.
[[nodiscard]] std::optional<robot::VectorX> camera_ik(
    const robot::Kinematics& kinematics, const Pose& X_LC, const Pose& X_WC, robot::VectorX q,
    double position_tolerance = 1e-5, double axis_tolerance = 1.4e-4,
    double max_step_rad = std::numeric_limits<double>::infinity());

}  // namespace maintbot::perception
