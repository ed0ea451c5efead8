// update() must never allocate (STYLE.md, real-time rules); the counter interposes the test
// binary's allocator (core/test/allocation_counter.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <limits>
#include <vector>

#include "maintbot/control/differential_ik.hpp"
#include "maintbot/control/ibvs_controller.hpp"
#include "maintbot/control/safety_filter.hpp"
#include "maintbot/control/safety_monitor.hpp"
#include "maintbot/control/switching_controller.hpp"
#include "maintbot/control/test/arm_kinematics.hpp"
#include "maintbot/control/wrench_spike_filter.hpp"
#include "maintbot/core/test/allocation_counter.hpp"

namespace maintbot::control {
namespace {

using maintbot::testing::AllocationGuard;

TEST(Realtime, GuardSeesStandardLibraryAndEigenAllocations) {
  // The check can fail: both kinds of allocation are counted.
  {
    AllocationGuard guard;
    std::vector<double> v(64, 1.0);
    EXPECT_GE(guard.count(), 1);
  }
  {
    AllocationGuard guard;
    Eigen::MatrixXd m = Eigen::MatrixXd::Ones(12, 12);
    EXPECT_GE(guard.count(), 1);
    EXPECT_EQ(m.sum(), 144.0);
  }
}

TEST(Realtime, SwitchingControllerUpdateNeverAllocates) {
  const testing::ArmKinematics arm;
  constexpr double kT = 0.001;
  SwitchingControllerParams params;
  params.period = kT;
  SwitchingController controller;
  controller.configure(params);  // allocation is allowed here

  JointVector q(kNumJoints);
  q << 0.3, 0.7, 0.2, 1.1, -0.4, 0.9;
  const Pose X_WT0 = arm.forward(q);
  const std::array<Vector3, 4> points = testing::marker_square(X_WT0);
  auto features_at = [&](const Pose& X_WC) {
    FeatureSet set;
    for (const Vector3& p : points) {
      const Vector3 p_C = X_WC.inverse() * p;
      set.push_back({Eigen::Vector2d(p_C.x() / p_C.z(), p_C.y() / p_C.z()), p_C.z()});
    }
    return set;
  };
  Setpoint hybrid;  // x, y visual; z force; rotations position: all three laws at once
  hybrid.axes = {AxisControl::kVisual,   AxisControl::kVisual,   AxisControl::kForce,
                 AxisControl::kPosition, AxisControl::kPosition, AxisControl::kPosition};
  hybrid.F_des_K(2) = 10.0;
  hybrid.X_WG = X_WT0;
  hybrid.desired_features = features_at(X_WT0 * testing::translation(0.02, -0.01, 0.0));
  Setpoint world_move;
  world_move.frame = TaskFrame::kWorld;
  world_move.X_WG = X_WT0 * testing::translation(0.1, 0.05, -0.05);

  ControllerInput in;
  ControllerOutput out;
  int stops = 0;
  AllocationGuard guard;
  for (int k = 0; k < 3000; ++k) {
    // Switch moves and frames, inject faults, run into the force limit.
    if (k == 0) controller.set_move(hybrid);
    if (k == 1000) controller.set_move(world_move);
    if (k == 2000) {
      controller.set_tool_frame(testing::translation(0.0, 0.05, 0.1));
      hybrid.frame = TaskFrame::kTool;
      controller.set_move(hybrid);
    }
    if (k == 1500) (void)controller.wrench_bias().add_sample(Wrench::Constant(0.5));
    in.time = k * kT;
    in.q = q;
    in.joint_state_stamp = in.time;
    in.X_WT = arm.forward(q);
    in.J = arm.jacobian(q);
    in.F_S = Wrench::Zero();
    in.F_S(2) = k % 700 == 699 ? 200.0 : 5.0 + 0.001 * (k % 100);
    in.wrench_stamp = k % 900 == 899 ? in.time - 1.0 : in.time;
    in.features = features_at(in.X_WT);
    in.features_stamp = in.time;
    if (k % 1100 == 1099) in.J(0, 0) = std::numeric_limits<double>::quiet_NaN();
    const ControlStatus status = controller.update(in, out);
    if (is_stop(status)) ++stops;
    q += out.qd * kT;
  }
  const long allocations = guard.count();
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(stops, 6);  // the faults really were exercised
}

TEST(Realtime, ComponentUpdatesNeverAllocate) {
  const testing::ArmKinematics arm;
  DifferentialIk ik;
  ik.configure(DifferentialIkParams{}, JointLimits{}, 0.02);
  IbvsController ibvs;
  ibvs.configure(IbvsParams{});
  SafetyFilter safety;
  safety.configure(SafetyLimits{}, JointLimits{}, 0.02);
  FeatureSet current;
  FeatureSet desired;
  for (std::size_t i = 0; i < kMaxFeaturePoints; ++i) {
    const double a = 0.7 * static_cast<double>(i);
    current.push_back({Eigen::Vector2d(0.1 * std::cos(a), 0.1 * std::sin(a)), 0.5});
    desired.push_back({Eigen::Vector2d(0.12 * std::cos(a), 0.1 * std::sin(a)), 0.45});
  }
  JointVector q(kNumJoints);
  q << 0.0, 1e-4, 0.0, 1e-4, 0.0, 2.05;  // singular and at a joint limit
  const JointMatrix J = arm.jacobian(q);

  AllocationGuard guard;
  for (int k = 0; k < 200; ++k) {
    JointVector qd(kNumJoints);
    (void)ik.update(J, q, Twist::Constant(0.2), qd);
    Twist V_C;
    current.count = 4 + static_cast<std::size_t>(k % 5);
    desired.count = current.count;
    (void)ibvs.update(current, desired, V_C);
    (void)safety.limit_twist(V_C);
    (void)safety.limit_joint_velocity(q, qd);
  }
  EXPECT_EQ(guard.count(), 0);
}

// The monitor runs in every simulated step and the spike filter in every F/T read: neither may
// allocate.
TEST(Realtime, SafetyMonitorCheckAndSpikeFilterNeverAllocate) {
  SafetyMonitor monitor;
  monitor.configure(SafetyMonitorLimits{});
  WrenchSpikeFilter filter;
  SafetySample s;
  AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) {
    s.t = 0.001 * k;
    s.contact_force = k % 100 == 0 ? 120.0 : 10.0;
    s.data_age = k % 300 == 0 ? 0.1 : 0.0;
    s.qd_cmd[0] = k % 200 == 0 ? 3.0 : 0.1;  // above the 2 rad/s limit now and then
    (void)monitor.check(s);
    Wrench F = Wrench::Constant(k % 50 == 0 ? 150.0 : 1.0);
    filter.add(s.t, F);
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_GT(monitor.report().total_violations(), 0);  // the stream did breach
  EXPECT_GT(filter.spikes(), 0);
}

}  // namespace
}  // namespace maintbot::control
