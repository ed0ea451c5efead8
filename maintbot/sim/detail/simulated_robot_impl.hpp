// SimulatedRobot's state and the parts that run it, private to sim (detail/: not installed, only
// sim's sources and tests include it). One struct holds every evolving field, so a snapshot can
// name them all in one place (snapshot.cpp); its member functions live by responsibility:
//   simulated_robot.cpp  construction, the arm and the control cycle
//   tools.cpp            tool changer, gripper and screwdriver
//   threads.cpp          thread coupling, thread friction faults and retention
//   sensors.cpp          F/T sensor, camera point features and RGB-D
//   snapshot.cpp         snapshot() and restore()
//   ground_truth.cpp     SimulatedRobot::Truth
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "maintbot/sim/detail/mujoco_support.hpp"
#include "maintbot/sim/detail/replay_recorder.hpp"
#include "maintbot/sim/detail/rgbd_renderer.hpp"
#include "maintbot/sim/ground_truth.hpp"
#include "maintbot/sim/simulated_robot.hpp"

namespace maintbot::sim {

inline Pose pose_of(const double* pos, const double* mat) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(pos[0], pos[1], pos[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

// A weld's relpose in MuJoCo's eq_data (entries 3..9: position, then quaternion w x y z).
inline void write_relpose(double* eq_data, const Pose& X_12) {
  const Eigen::Quaterniond q(X_12.linear());
  eq_data[3] = X_12.translation().x();
  eq_data[4] = X_12.translation().y();
  eq_data[5] = X_12.translation().z();
  eq_data[6] = q.w();
  eq_data[7] = q.x();
  eq_data[8] = q.y();
  eq_data[9] = q.z();
}

inline Pose read_relpose(const double* eq_data) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(eq_data[3], eq_data[4], eq_data[5]);
  X.linear() = Eigen::Quaterniond(eq_data[6], eq_data[7], eq_data[8], eq_data[9])
                   .normalized()
                   .toRotationMatrix();
  return X;
}

struct SimulatedRobot::Impl {
  struct Thread {
    int tz_qpos = -1, rz_qpos = -1;
    int tx_qpos = -1, ty_qpos = -1, rx_qpos = -1, ry_qpos = -1;
    int tz_joint = -1;
    int rz_joint = -1;
    int rz_dof = -1;
    int eq_thread = -1;
    std::array<int, 4> eq_locks{};
    double c1 = 0.0;  // m/rad
    double length = 0.0;
    double pitch = 0.0;
    double friction = 0.0;
    bool engaged = true;
    // Ran out of the thread on the bit and not yet lifted clear (the bit's push would otherwise
    // press it back into its first turn).
    bool ran_out = false;
    // Where the thread caught: the part's offsets from the axis (tx, ty, rx, ry) and its turn.
    // The locks hold those offsets at the catch and draw them to zero over the first turn in, as
    // the flanks centre a part that met its thread slightly off (a lock snapping to zero would
    // throw the part, and whatever holds it, by its whole offset in one step).
    std::array<double, 4> catch_offset{};
    double catch_rz = 0.0;
  };
  struct Component {
    int body = -1;
    int head_site = -1;
    std::optional<Thread> thread;
    int eq_retain = -1;
    int retain_holder_body = -1;
    Pose X_HC_seated = Pose::Identity();  // in the holder's frame
    bool retained = false;
    bool retention_armed = false;
    double latched_at = -1.0;  // simulated time the latch last clicked (s); -1: in the model
  };
  struct Tool {
    ToolLayout layout;
    int body = -1;
    int coupling_site = -1;
    int eq_mount = -1;
    // Gripper.
    std::array<int, 2> finger_qpos{-1, -1};
    std::array<int, 2> finger_dof{-1, -1};
    std::array<int, 2> finger_actuator{-1, -1};
    std::array<int, 2> pad_geom{-1, -1};
    // Screwdriver.
    int bit_body = -1;
    int bit_spin_qpos = -1;
    int bit_spin_dof = -1;
    int bit_actuator = -1;
    int tip_site = -1;
    std::vector<int> eq_bit;   // per component, -1 where not drivable
    std::vector<int> eq_spin;  // per component: the bit turning a threaded screw
  };

  CellLayout layout;
  ModelPtr model;
  DataPtr data;
  std::unique_ptr<ReplayRecorder> recorder;  // replays (issue 22); null unless recording
  std::unique_ptr<robot::SerialChain> chain;
  SimConfig config;
  double dt = 1e-3;

  // Arm: joints j1..jN (arm_kinematics.hpp), N = arm_qpos.size().
  std::vector<int> arm_qpos;
  std::vector<int> arm_dof;
  std::vector<int> arm_actuator;
  JointCascade cascade;
  robot::VectorX q, qd, tau, qd_command;
  int flange_body = -1, flange_site = -1, wrist_body = -1, camera = -1;
  int ft_site = -1;

  // Cell.
  std::vector<std::string> names;
  std::vector<Component> components;
  std::vector<Tool> tools;

  // Tool state.
  int mounted = -1;  // index into tools
  robot::ToolActivity activity = robot::ToolActivity::kIdle;
  std::string message;
  bool gripper_closed = false;
  double finger_setpoint = 0.0;  // each finger's position set-point (they move together)
  double finger_still_time = 0.0;
  double settle_opening = 0.0;
  // Component between both finger pads (held by friction alone: truth, never a sensor) or on
  // the bit (held by the bit's weld or thread coupling).
  int held = -1;
  double held_since = 0.0;
  bool slipped = false;  // the slip fault has struck: no squeeze until the next gripper command
  bool turning = false;
  double turn_sign = 0.0;  // bit velocity sign about the bit z
  double turn_speed = 0.0;
  double turn_torque_limit = 0.0;
  double turn_angle_goal = 0.0;
  double turn_start_angle = 0.0;
  double bit_integral = 0.0;
  double bit_torque = 0.0;
  double stall_time = 0.0;
  bool stalled = false;
  robot::TurnDirection turn_direction = robot::TurnDirection::kLoosen;

  // Sensors.
  std::mt19937_64 rng;
  std::normal_distribution<double> unit_normal{0.0, 1.0};
  std::uniform_real_distribution<double> unit_uniform{0.0, 1.0};
  Wrench wrench = Wrench::Zero();
  Wrench filtered_wrench = Wrench::Zero();  // the sensor's low-pass state
  bool wrench_filtered = false;
  int camera_period_steps = 50;
  long step_count = 0;
  robot::CameraFrame frame;
  bool have_frame = false;
  std::uint64_t frames_taken = 0;
  std::unique_ptr<RgbdRenderer> renderer;
  bool renderer_failed = false;
  double render_wall_s = 0.0;  // wall time in capture_rgbd(), not part of the cell's state
  int frames_rendered = 0;

  // MuJoCo's state before the last step: mj_step leaves the kinematic quantities (body and site
  // poses, contacts) of that state in mjData, and restore() recomputes them from it.
  struct StepInput {
    double time = 0.0;
    std::vector<double> qpos, qvel, act, qacc_warmstart;
  };
  StepInput before_step;
  bool stepped = false;

  // simulated_robot.cpp: construction and the arm.
  void resolve();  // MuJoCo ids of everything the layout names
  void read_arm() noexcept;

  // Poses in the current mjData.
  [[nodiscard]] Pose site_pose(int site) const {
    return pose_of(data->site_xpos + 3 * site, data->site_xmat + 9 * site);
  }
  [[nodiscard]] Pose body_pose(int body) const {
    return pose_of(data->xpos + 3 * body, data->xmat + 9 * body);
  }
  [[nodiscard]] Pose relative_pose(int body1, int body2) const {
    return body_pose(body1).inverse() * body_pose(body2);
  }
  // Switches a weld; `X_12`, if given, becomes its relpose.
  void set_weld(int eq, bool active, const Pose* X_12) noexcept {
    if (eq < 0) return;
    if (active && X_12 != nullptr) write_relpose(model->eq_data + mjNEQDATA * eq, *X_12);
    model->eq_active[eq] = active ? 1 : 0;
  }

  // tools.cpp
  void control_tools() noexcept;  // finger and bit drives, before the physics step
  void update_gripper(Tool& tool) noexcept;
  [[nodiscard]] std::array<int, 2> pad_contacts(const Tool& tool) const noexcept;
  void couple_bit(Tool& tool, std::size_t i) noexcept;
  void uncouple_bit(Tool& tool, std::size_t i) noexcept;
  void update_screwdriver(Tool& tool) noexcept;

  // threads.cpp
  void apply_faults();  // thread friction from config.faults
  [[nodiscard]] bool on_bit(const Component& c) const noexcept;
  [[nodiscard]] bool kept_out_by_bit(const Component& c) const noexcept;
  void update_threads() noexcept;
  void set_thread(Thread& t, bool engaged) noexcept;
  void update_retention() noexcept;

  // sensors.cpp
  [[nodiscard]] Wrench mechanical_load() noexcept;
  void update_force_torque() noexcept;
  void update_camera();

  // snapshot.cpp
  void remember_step_input() noexcept;
};

// The ground truth read straight from the simulation (ground_truth.cpp).
class SimulatedRobot::Truth final : public GroundTruth {
 public:
  explicit Truth(const Impl& s) : s_(s) {}

  int component_index(const std::string& name) const override;
  Pose component_pose(int component) const override;
  bool thread_engaged(int component) const override;
  double thread_travel_m(int component) const override;
  double thread_turn_rad(int component) const override;
  int held_component() const noexcept override;
  bool retained(int component) const override;
  double contact_force_n() const noexcept override;
  Pose site_pose(const std::string& site) const override;
  std::vector<std::string> contacts_of(const std::string& body) const override;

 private:
  const Impl& s_;
};

}  // namespace maintbot::sim
