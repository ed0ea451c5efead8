// The embedded robot: a MuJoCo cell behind robot::RobotInterface. One instance owns one
// simulation; every control period (1 ms) it runs the joint PI-PI cascade, the tool logic, one
// physics step and the sensors (F/T every step, point features at the camera rate).
//
// Model and data: the compiled cell (mjModel) is copied per instance and only the run-time
// switches MuJoCo 2.2.2 keeps on the model are written after construction: eq_active / eq_data
// (tool mount, grasp, bit and retention welds, thread equalities), jnt_limited and jnt_range of a
// thread's seat and dof_frictionloss of a thread (fault injection). Everything else that changes
// per cycle lives in mjData and in preallocated members.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "maintbot/robot/robot_interface.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/joint_cascade.hpp"
#include "maintbot/sim/ground_truth.hpp"
#include "maintbot/sim/recording.hpp"

namespace maintbot::sim {

class RgbdRenderer;
class ReplayRecorder;

struct ForceTorqueFaults {
  double force_noise_n = 0.0;      // standard deviation per axis
  double torque_noise_nm = 0.0;    // standard deviation per axis
  Wrench bias = Wrench::Zero();    // added to every sample
  double spike_probability = 0.0;  // per sample
  double spike_force_n = 0.0;      // magnitude of a spike along a random axis
};

struct CameraFaults {
  double pixel_noise_px = 0.0;    // standard deviation of u and v
  double drop_probability = 0.0;  // a frame is not delivered
};

// Fault injection hooks (experiments use them to reproduce the paper's failure classes).
struct SimFaults {
  ForceTorqueFaults force_torque;
  CameraFaults camera;
  // Thread friction of named components (N m); above the screwdriver's torque it cannot loosen.
  std::vector<std::pair<std::string, double>> thread_friction_nm;
  // A grasp slips: this long after the pads have taken a part the gripper's squeeze drops to
  // nothing (a pressure drop) until its next command; the part then goes wherever its weight
  // and its contacts take it. Negative: never.
  double grasp_slip_after_s = -1.0;
};

struct SimConfig {
  std::uint64_t seed = 1;
  double velocity_bandwidth = 80.0;  // rad/s of the cascade's velocity loop
  // The drives' own gains, per joint (the arm's drives file, arm_drives.hpp); none: from each
  // joint's inertia and velocity_bandwidth.
  std::optional<CascadeGains> cascade_gains;
  double max_acceleration = 10.0;    // rad/s^2 ramp of commanded joint velocities
  // The arm's drives file states max_acceleration: the arm's kinematics then report it as every
  // joint's acceleration limit (robot::JointLimits::acceleration), which the controller obeys.
  bool acceleration_stated = false;
  // The F/T sensor's own low-pass (first order, on every physics step; industrial sensors filter
  // in their electronics at a few hundred Hz): rigid contacts in the simulation ring for a single
  // step with impulses a real, compliant sensor never reports. 0 turns it off.
  double force_torque_cutoff_hz = 150.0;
  SimFaults faults;
  std::optional<robot::VectorX> q_initial;  // default: the cell's home configuration
  // A tool already on the flange at t = 0 (initial condition, like a tool changed before).
  std::string initial_tool;
};

// Everything that evolves in a SimulatedRobot, serialized: MuJoCo's state (time, qpos, qvel, act,
// ctrl, applied forces, the solver's warm start, and the state before the last step, from which
// the kinematic quantities read between steps are recomputed), the model switches written at run
// time (eq_active, eq_data, jnt_limited, jnt_range, dof_frictionloss), the tool, thread, weld and
// retention logic, the joint cascade, the last sensor readings and the random generators. The fault
// configuration is not in it: it is an input the robot is built with. Opaque outside `sim`.
struct SimSnapshot {
  std::string bytes;
};

class SimulatedRobot final : public robot::RobotInterface {
 public:
  explicit SimulatedRobot(const CellDescription& cell, SimConfig config = {});
  ~SimulatedRobot() override;
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  // RobotInterface.
  [[nodiscard]] const robot::Kinematics& kinematics() const noexcept override;
  [[nodiscard]] std::span<const std::string> component_names() const noexcept override;
  [[nodiscard]] const robot::CameraIntrinsics& camera_intrinsics() const noexcept override;
  [[nodiscard]] double control_period_s() const noexcept override;
  [[nodiscard]] double time_s() const noexcept override;
  void read_joint_state(robot::JointState& out) const override;
  [[nodiscard]] Wrench wrist_wrench() const noexcept override;
  bool read_camera(robot::CameraFrame& out) const override;
  [[nodiscard]] std::optional<robot::RgbdImage> capture_rgbd() override;
  // Wall time spent rendering in capture_rgbd() since construction, and the frames rendered
  // (for benchmarks: rendering is counted apart from physics and control).
  [[nodiscard]] double render_wall_s() const noexcept;
  [[nodiscard]] int frames_rendered() const noexcept;
  [[nodiscard]] robot::CommandResult command_joint_velocity(
      const robot::VectorX& qd) noexcept override;
  [[nodiscard]] robot::CommandResult command_tool(const robot::ToolCommand& command) override;
  [[nodiscard]] robot::ToolStatus tool_status() const override;
  void step() override;

  // Simulation only (ground truth for scoring, fault injection and tests).
  void set_faults(const SimFaults& faults);
  [[nodiscard]] const CellLayout& layout() const noexcept;
  // What the cell really is (ground_truth.hpp); lives as long as the robot.
  [[nodiscard]] const GroundTruth& truth() const noexcept;
  // restore(snapshot()) on a robot built from the same cell and configuration continues bit for
  // bit as the robot the snapshot was taken of (the execution journal resumes a run with it).
  // Throws ScenarioError for a snapshot of another cell or format; the robot is then unchanged.
  [[nodiscard]] SimSnapshot snapshot() const;
  void restore(const SimSnapshot& snapshot);
  // Replays (issue 22): from now on, every body's pose at `rate_hz` of simulated time, after each
  // step. take_recording() hands over what was recorded (empty when not recording).
  void start_recording(double rate_hz = 30.0);
  [[nodiscard]] Recording take_recording();

 protected:
  [[nodiscard]] const robot::VectorX& joint_positions() const noexcept override;

 private:
  friend struct MujocoAccess;  // detail/mujoco_access.hpp: sim's own tests
  struct Impl;
  class Truth;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<Truth> truth_;
};

}  // namespace maintbot::sim
