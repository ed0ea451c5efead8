// One full cycle of the switching controller (switching law + DLS IK for 6 joints + safety
// filter), the figure the issue asks for: < 20 µs median, i.e. ready for 1 kHz. Inputs are
// precomputed from the LWA4p-like test kinematics so only update() is timed.
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "maintbot/control/differential_ik.hpp"
#include "maintbot/control/ibvs_controller.hpp"
#include "maintbot/control/switching_controller.hpp"
#include "maintbot/control/test/arm_kinematics.hpp"

namespace {

using maintbot::Pose;
using maintbot::Twist;
using maintbot::Vector3;
using maintbot::Wrench;
namespace control = maintbot::control;

// 256 consecutive states of a slow joint-space motion, with camera features and a contact wrench.
std::vector<control::ControllerInput> make_inputs() {
  const control::testing::ArmKinematics arm;
  control::JointVector q(control::kNumJoints);
  q << 0.3, 0.7, 0.2, 1.1, -0.4, 0.9;
  const Pose X_WT0 = arm.forward(q);
  const std::array<Vector3, 4> points = control::testing::marker_square(X_WT0);
  std::vector<control::ControllerInput> inputs(256);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    control::ControllerInput& in = inputs[k];
    const double t = 0.001 * static_cast<double>(k);
    in.q = q + control::JointVector::Constant(control::kNumJoints, 0.05 * t);
    in.time = t;
    in.joint_state_stamp = t;
    in.wrench_stamp = t;
    in.features_stamp = t;
    in.X_WT = arm.forward(in.q);
    in.J = arm.jacobian(in.q);
    in.F_S = Wrench::Zero();
    in.F_S(2) = 8.0 + 0.01 * static_cast<double>(k % 16);
    for (const Vector3& p : points) {
      const Vector3 p_C = in.X_WT.inverse() * p;
      in.features.push_back({Eigen::Vector2d(p_C.x() / p_C.z(), p_C.y() / p_C.z()), p_C.z()});
    }
  }
  return inputs;
}

control::Setpoint hybrid_move(const control::ControllerInput& first, bool visual) {
  control::Setpoint move;
  move.frame = control::TaskFrame::kTcp;
  move.X_WG = first.X_WT * control::testing::translation(0.02, 0.01, 0.0);
  move.F_des_K(2) = 10.0;
  move.axes[2] = control::AxisControl::kForce;
  if (visual) {
    // x, y visual servoing, z force, rotations position: all three laws in one cycle.
    move.axes[0] = control::AxisControl::kVisual;
    move.axes[1] = control::AxisControl::kVisual;
    move.desired_features = first.features;
    for (std::size_t i = 0; i < move.desired_features.count; ++i) {
      move.desired_features.points[i].s.x() += 0.01;
    }
  }
  return move;
}

void run_cycles(benchmark::State& state, bool visual) {
  const std::vector<control::ControllerInput> inputs = make_inputs();
  control::SwitchingControllerParams params;
  params.period = 0.001;
  control::SwitchingController controller;
  controller.configure(params);
  controller.set_move(hybrid_move(inputs.front(), visual));
  control::ControllerOutput out;
  std::size_t k = 0;
  for (auto _ : state) {
    const control::ControlStatus status = controller.update(inputs[k], out);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(out.qd.data());
    k = (k + 1) % inputs.size();
  }
}

// The figure: pos (rotations) + ftc (z) + vsc (x, y), IK, safety filter.
void BM_ControllerCycle(benchmark::State& state) { run_cycles(state, true); }
BENCHMARK(BM_ControllerCycle)->Repetitions(10)->ReportAggregatesOnly(true);

// Without the IBVS law (its 8x6 SVD): z force, the rest position.
void BM_ControllerCycleForcePosition(benchmark::State& state) { run_cycles(state, false); }
BENCHMARK(BM_ControllerCycleForcePosition)->Repetitions(10)->ReportAggregatesOnly(true);

void BM_DifferentialIk(benchmark::State& state) {
  const std::vector<control::ControllerInput> inputs = make_inputs();
  control::DifferentialIk ik;
  ik.configure(control::DifferentialIkParams{}, control::JointLimits{}, 0.001);
  Twist V;
  V << 0.05, -0.02, 0.03, 0.1, 0.05, -0.2;
  control::JointVector qd(control::kNumJoints);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ik.update(inputs[k].J, inputs[k].q, V, qd));
    benchmark::DoNotOptimize(qd.data());
    k = (k + 1) % inputs.size();
  }
}
BENCHMARK(BM_DifferentialIk)->Repetitions(10)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
