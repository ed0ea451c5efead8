// Rendered scenes for the perception tests: a scenario's cell (possibly edited: a component
// removed or moved), the simulated arm driven to camera views that look at a target, RGB-D frames
// with added depth noise.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/model/loader.hpp"
#include "maintbot/perception/point_cloud.hpp"
#include "maintbot/perception/view_pose.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::perception::test {

inline model::Assembly scenario(const std::string& name) {
  return model::load_assembly(std::string(MAINTBOT_SOURCE_DIR) + "/scenarios/" + name +
                              "/assembly.yaml");
}

// The assembly without component `name` (and its contacts).
inline model::Assembly without(const model::Assembly& a, const std::string& name) {
  model::AssemblyData d = a.data();
  const std::size_t drop = *a.find_component(name);
  d.components.erase(d.components.begin() + static_cast<std::ptrdiff_t>(drop));
  std::vector<model::Contact> kept;
  for (model::Contact c : d.contacts) {
    if (c.involves(drop)) continue;
    if (c.component_a > drop) --c.component_a;
    if (c.component_b > drop) --c.component_b;
    kept.push_back(c);
  }
  d.contacts = kept;
  return model::Assembly(d);
}

// The assembly with component `name` moved by X (applied in the assembly frame, about the
// component's origin).
inline model::Assembly moved(const model::Assembly& a, const std::string& name, const Pose& X) {
  model::AssemblyData d = a.data();
  model::Component& c = d.components[*a.find_component(name)];
  Pose X_AC = c.X_AC;
  X_AC.linear() = X.linear() * c.X_AC.linear();
  X_AC.translation() = c.X_AC.translation() + X.translation();
  c.X_AC = X_AC;
  return model::Assembly(d);
}

using perception::camera_ik;
using perception::look_at;

// A cell with a robot whose camera can be placed at views.
class SceneCamera {
 public:
  explicit SceneCamera(const model::Assembly& scene)
      : robot_(std::make_unique<sim::SimulatedRobot>(
            sim::build_cell(scene, sim::default_arm_mjcf_path()))) {
    // The camera on the last link from a rendered frame: the chain's own camera frame is read
    // from MuJoCo's cam_xpos before mj_camlight ran (sim bug, reported), so it is not used.
    robot::JointState js;
    robot_->read_joint_state(js);
    const auto image = robot_->capture_rgbd();
    if (image) X_LC_ = robot_->kinematics().forward(js.q, Pose::Identity()).inverse() * image->X_WC;
  }

  [[nodiscard]] sim::SimulatedRobot& robot() { return *robot_; }

  // Drives the arm so that the camera sits at X_WC; false if unreachable.
  bool move_camera(const Pose& X_WC) {
    robot::JointState js;
    robot_->read_joint_state(js);
    auto q = camera_ik(robot_->kinematics(), X_LC_, X_WC, js.q);
    if (!q) {  // again from the home posture turned towards the view
      robot::VectorX seed = robot_->layout().q_home;
      seed[0] = std::atan2(X_WC.translation().y(), X_WC.translation().x());
      q = camera_ik(robot_->kinematics(), X_LC_, X_WC, seed);
    }
    if (!q) return false;
    for (int i = 0; i < 4000; ++i) {
      robot_->read_joint_state(js);
      const robot::VectorX e = *q - js.q;
      if (e.norm() < 2e-4 && js.qd.norm() < 2e-3) break;
      (void)robot_->command_joint_velocity((8.0 * e).cwiseMax(-1.5).cwiseMin(1.5));
      robot_->step();
    }
    (void)robot_->command_joint_velocity(robot::VectorX::Zero(6));
    return true;
  }

  // A frame with Gaussian depth noise of sigma_m.
  std::optional<robot::RgbdImage> capture(double sigma_m, std::uint64_t seed) {
    auto image = robot_->capture_rgbd();
    if (image && sigma_m > 0.0) add_depth_noise(*image, sigma_m, seed);
    return image;
  }

 private:
  std::unique_ptr<sim::SimulatedRobot> robot_;
  Pose X_LC_ = Pose::Identity();
};

}  // namespace maintbot::perception::test
