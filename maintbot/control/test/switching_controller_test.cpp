#include "maintbot/control/switching_controller.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "maintbot/control/test/arm_kinematics.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::control {
namespace {

using testing::ArmKinematics;
using testing::translation;

JointVector start_q() {
  JointVector q(kNumJoints);
  q << 0.3, 0.7, 0.2, 1.1, -0.4, 0.9;
  return q;
}

// Kinematic cell: the arm follows its joint velocity commands exactly (q += q̇·T); an optional
// flat spring surface normal to the initial tool z; a camera at the TCP (C = T, z forward)
// looking at four points 0.4 m ahead on a 0.15 m square.
class Cell {
 public:
  explicit Cell(double period) : period_(period), q_(start_q()) {
    const Pose X_WT = arm_.forward(q_);
    for (int i = 0; i < 4; ++i) {
      const double sx = (i == 1 || i == 2) ? 0.075 : -0.075;
      const double sy = i >= 2 ? 0.075 : -0.075;
      points_[static_cast<std::size_t>(i)] = X_WT * Vector3(sx, sy, 0.4);
    }
  }

  // A surface `distance_ahead` along the initial tool axis `axis_T` (z by default), normal to it.
  void add_surface(double distance_ahead, double stiffness,
                   const Vector3& axis_T = Vector3::UnitZ()) {
    const Pose X_WT = arm_.forward(q_);
    normal_ = X_WT.linear() * axis_T;
    surface_point_ = X_WT.translation() + distance_ahead * *normal_;
    stiffness_ = stiffness;
  }

  [[nodiscard]] FeatureSet features_at(const Pose& X_WC) const {
    FeatureSet set;
    for (const Vector3& p : points_) {
      const Vector3 p_C = X_WC.inverse() * p;
      set.push_back({Eigen::Vector2d(p_C.x() / p_C.z(), p_C.y() / p_C.z()), p_C.z()});
    }
    return set;
  }

  [[nodiscard]] ControllerInput input() const {
    ControllerInput in;
    in.time = time_;
    in.q = q_;
    in.joint_state_stamp = time_;
    in.X_WT = arm_.forward(q_);
    in.J = arm_.jacobian(q_);
    in.wrench_stamp = time_;
    in.F_S = Wrench::Zero();
    if (normal_) {
      const double penetration = normal_->dot(in.X_WT.translation() - surface_point_);
      // The tool pushes the surface along the normal; expressed in S = T.
      const Vector3 f_W = stiffness_ * std::max(0.0, penetration) * *normal_;
      in.F_S.head<3>() = in.X_WT.linear().transpose() * f_W;
    }
    in.features = features_at(in.X_WT);
    in.features_stamp = time_;
    return in;
  }

  void apply(const JointVector& qd) {
    q_ += qd * period_;
    time_ += period_;
  }

  [[nodiscard]] Pose tcp() const { return arm_.forward(q_); }
  [[nodiscard]] double time() const { return time_; }

 private:
  ArmKinematics arm_;
  double period_;
  JointVector q_{JointVector::Zero(kNumJoints)};
  double time_ = 0.0;
  std::array<Vector3, 4> points_;
  std::optional<Vector3> normal_;
  Vector3 surface_point_ = Vector3::Zero();
  double stiffness_ = 0.0;
};

SwitchingController make_controller(double period, double blend_time = 0.2) {
  SwitchingControllerParams params;
  params.period = period;
  params.blend_time = blend_time;
  SwitchingController controller;
  controller.configure(params);
  return controller;
}

TEST(SwitchingController, SetpointHoldsForceAlongZWhileXYTrackPosition) {
  // Paper Fig. 7 setting: tool z force-controlled (F_des = 10 N), x, y and the rotations
  // position-controlled toward a goal 30 mm, 20 mm off in tool x, y; a 5 kN/m surface 5 mm ahead.
  // At 50 Hz. The tool reaches the surface at F_des/c = 20 mm/s, then eq. (15) settles the force
  // (2 % after ≈ 5.3 s, see the admittance test) while R_p moves x, y (3.2 s profile).
  constexpr double kT = 0.02;
  Cell cell(kT);
  cell.add_surface(0.005, 5000.0);
  SwitchingController controller = make_controller(kT);
  Setpoint move;
  move.frame = TaskFrame::kTcp;
  move.axes[2] = AxisControl::kForce;
  move.F_des_K(2) = 10.0;
  const Pose X_WT0 = cell.tcp();
  move.X_WG = X_WT0 * translation(0.03, 0.02, 0.0);
  controller.set_move(move);
  ControllerOutput out;
  double max_force = 0.0;
  for (int k = 0; k < static_cast<int>(15.0 / kT); ++k) {
    const ControllerInput in = cell.input();
    ASSERT_FALSE(is_stop(controller.update(in, out))) << to_string(out.status) << " at " << k;
    max_force = std::max(max_force, out.F_K(2));
    if (cell.time() >= 10.0) {
      EXPECT_NEAR(out.F_K(2), 10.0, 0.2) << "t = " << cell.time();  // 2 % of F_des
      const Vector3 p_T0T = X_WT0.inverse() * in.X_WT.translation();
      EXPECT_NEAR(p_T0T.x(), 0.03, 5e-4);  // x, y within 0.5 mm of the goal
      EXPECT_NEAR(p_T0T.y(), 0.02, 5e-4);
      EXPECT_LT(rotation_angle(in.X_WT, X_WT0), 1e-3);  // orientation held
    }
    cell.apply(out.qd);
  }
  EXPECT_LT(max_force, SafetyLimits{}.max_contact_force);
}

// A task frame turned off the tool axis (Setpoint::R_FK, a part pulled sideways): K z is the
// tool's x, force-controlled at 10 N against a 5 kN/m surface 5 mm along it; the other axes hold
// position. The force settles within 2 % along K z (F_K is the wrench in the turned frame), the
// TCP moves only along tool x, by the surface distance plus F_des/c = 2 mm.
TEST(SwitchingController, TurnedTaskFrameHoldsForceAlongTheWorkAxis) {
  constexpr double kT = 0.02;
  Cell cell(kT);
  cell.add_surface(0.005, 5000.0, Vector3::UnitX());
  SwitchingController controller = make_controller(kT);
  Setpoint move;
  move.frame = TaskFrame::kTcp;
  move.R_FK = Eigen::AngleAxisd(0.5 * std::numbers::pi, Vector3::UnitY()).toRotationMatrix();
  move.axes[2] = AxisControl::kForce;
  move.F_des_K(2) = 10.0;
  const Pose X_WT0 = cell.tcp();
  move.X_WG = X_WT0;
  controller.set_move(move);
  ControllerOutput out;
  for (int k = 0; k < static_cast<int>(12.0 / kT); ++k) {
    const ControllerInput in = cell.input();
    ASSERT_FALSE(is_stop(controller.update(in, out))) << to_string(out.status) << " at " << k;
    cell.apply(out.qd);
  }
  const ControllerInput in = cell.input();
  (void)controller.update(in, out);
  EXPECT_NEAR(out.F_K(2), 10.0, 0.2);
  EXPECT_NEAR(out.F_K(0), 0.0, 0.05);  // the surface pushes along tool x only
  const Vector3 p_T0T = X_WT0.inverse() * in.X_WT.translation();
  EXPECT_NEAR(p_T0T.x(), 0.007, 5e-4);
  EXPECT_NEAR(p_T0T.y(), 0.0, 5e-4);
  EXPECT_NEAR(p_T0T.z(), 0.0, 5e-4);
  EXPECT_LT(rotation_angle(in.X_WT, X_WT0), 1e-3);
}

struct SwitchRun {
  double max_step_at_switches = 0.0;  // m/s or rad/s, largest |ΔV_K| component at a switch
  double step_to_vsc = 0.0;           // the same, at the switch to visual servoing
  double velocity_at_vsc_switch = 0.0;
};

// All-position move along tool x (0.15 m); at 0.6 s, cruising at 0.25 m/s, x becomes
// force-controlled with F_des = 0 in free space (the admittance takes over the motion and lets
// it decay); at 1.2 s x becomes visually servoed toward a view 20 mm further along x.
SwitchRun run_switches(double blend_time) {
  constexpr double kT = 0.02;
  Cell cell(kT);
  SwitchingController controller = make_controller(kT, blend_time);
  Setpoint move;
  move.frame = TaskFrame::kTcp;
  move.X_WG = cell.tcp() * translation(0.15, 0.0, 0.0);
  controller.set_move(move);
  ControllerOutput out;
  Twist previous = Twist::Zero();
  SwitchRun run;
  for (int k = 0; k < 150; ++k) {
    bool switching = false;
    if (k == 30) {
      move.axes[0] = AxisControl::kForce;
      controller.set_move(move);
      switching = true;
    }
    if (k == 60) {
      move.axes[0] = AxisControl::kVisual;
      move.desired_features = cell.features_at(cell.tcp() * translation(0.02, 0.0, 0.0));
      controller.set_move(move);
      switching = true;
      run.velocity_at_vsc_switch = previous(0);
    }
    const ControllerInput in = cell.input();
    EXPECT_FALSE(is_stop(controller.update(in, out))) << to_string(out.status);
    const double step = (out.V_K - previous).cwiseAbs().maxCoeff();
    if (switching) run.max_step_at_switches = std::max(run.max_step_at_switches, step);
    if (k == 60) run.step_to_vsc = step;
    previous = out.V_K;
    cell.apply(out.qd);
  }
  return run;
}

TEST(SwitchingController, SwitchingMidMotionLeavesNoStep) {
  // Bound: 2 mm/s per cycle at a switch, a twentieth of the Cartesian acceleration limit's
  // 40 mm/s per cycle. pos → ftc: the admittance starts at the current 0.25 m/s with u̇ = 0, and
  // its first mean command moves by c·u/m·T²/6 = 1.7 mm/s. ftc → vsc: the IBVS offset to the
  // last command fades out over the blend time, so the first command equals the last one.
  const SwitchRun run = run_switches(0.2);
  EXPECT_LT(run.max_step_at_switches, 0.002);
  // The check can fail: the same switch to IBVS without blending jumps from the admittance's
  // remaining speed to k·error, more than ten times the bound.
  ASSERT_GT(std::abs(run.velocity_at_vsc_switch), 0.03);
  const SwitchRun abrupt = run_switches(0.0);
  EXPECT_GT(abrupt.step_to_vsc, 0.02);
}

TEST(SwitchingController, ToolFrameRotationTurnsAboutTheToolPoint) {
  // Task frame tool_i with the tool point L 0.05 m off the TCP axis and 0.1 m ahead: rotating
  // 0.3 rad about L's z must leave L where it is (up to the IK's first-order integration error,
  // corrected by R_p: below 0.5 mm).
  constexpr double kT = 0.01;
  Cell cell(kT);
  SwitchingController controller = make_controller(kT);
  const Pose X_TL = translation(0.05, 0.0, 0.1);
  controller.set_tool_frame(X_TL);
  const Pose X_WL0 = cell.tcp() * X_TL;
  Setpoint move;
  move.frame = TaskFrame::kTool;
  Pose turn = Pose::Identity();
  turn.linear() = Eigen::AngleAxisd(0.3, Vector3::UnitZ()).matrix();
  move.X_WG = X_WL0 * turn * X_TL.inverse();
  controller.set_move(move);
  ControllerOutput out;
  double drift = 0.0;
  for (int k = 0; k < 400; ++k) {
    ASSERT_FALSE(is_stop(controller.update(cell.input(), out)));
    cell.apply(out.qd);
    drift = std::max(drift, ((cell.tcp() * X_TL).translation() - X_WL0.translation()).norm());
  }
  EXPECT_LT(drift, 5e-4);
  EXPECT_LT(rotation_angle(cell.tcp() * X_TL, X_WL0 * turn), 1e-3);
}

TEST(SwitchingController, ForceLimitStopsAndRestartIsRateLimited) {
  // F_des = 150 N against a stiff surface: the 80 N limit stops the motion before F_des.
  constexpr double kT = 0.02;
  Cell cell(kT);
  cell.add_surface(0.002, 20000.0);
  SwitchingController controller = make_controller(kT);
  Setpoint move;
  move.axes[2] = AxisControl::kForce;
  move.F_des_K(2) = 150.0;
  move.X_WG = cell.tcp();
  controller.set_move(move);
  ControllerOutput out;
  ControlStatus status = ControlStatus::kOk;
  int k = 0;
  for (; k < 2000 && !is_stop(status); ++k) {
    status = controller.update(cell.input(), out);
    cell.apply(out.qd);
  }
  ASSERT_EQ(status, ControlStatus::kStoppedForceLimit);
  EXPECT_TRUE(out.qd.isZero());
  EXPECT_TRUE(out.V_WT.isZero());
  // It stopped on the first reading above 80 N, which one period of approach at most at the
  // 0.25 m/s speed limit can overshoot by k_env·v·T = 100 N.
  EXPECT_GT(out.F_K(2), 80.0);
  EXPECT_LT(out.F_K(2), 80.0 + 20000.0 * 0.25 * kT);
  // Retreat: a position move back; the first command after the stop starts from rest under the
  // acceleration limit of 2 m/s² (40 mm/s per cycle).
  Setpoint back;
  back.X_WG = cell.tcp() * translation(0.0, 0.0, -0.05);
  controller.set_move(back);
  ControllerInput in = cell.input();
  in.F_S.setZero();  // the retreat has already relieved the contact
  ASSERT_FALSE(is_stop(controller.update(in, out)));
  EXPECT_LE(out.V_WT.head<3>().norm(), SafetyLimits{}.max_linear_acceleration * kT + 1e-12);
  EXPECT_GT(out.V_WT.head<3>().norm(), 0.0);
}

TEST(SwitchingController, StopsOnStaleOrNonFiniteInputsAndLostFeatures) {
  constexpr double kT = 0.02;
  Cell cell(kT);
  SwitchingController controller = make_controller(kT);
  ControllerOutput out;
  ControllerInput in = cell.input();
  ASSERT_FALSE(is_stop(controller.update(in, out)));

  ControllerInput stale = in;
  stale.wrench_stamp = in.time - 0.2;  // 200 ms old, 50 ms allowed
  EXPECT_EQ(controller.update(stale, out), ControlStatus::kStoppedStaleSensor);
  EXPECT_TRUE(out.qd.isZero());

  ControllerInput bad = in;
  bad.J(1, 4) = std::nan("");
  EXPECT_EQ(controller.update(bad, out), ControlStatus::kStoppedNonFinite);
  EXPECT_TRUE(out.qd.isZero());

  Setpoint visual;
  visual.axes[0] = AxisControl::kVisual;
  visual.desired_features = cell.features_at(cell.tcp());
  controller.set_move(visual);
  ControllerInput blind = in;
  blind.features.count = 2;
  EXPECT_EQ(controller.update(blind, out), ControlStatus::kInsufficientFeatures);
  EXPECT_TRUE(out.qd.isZero());
  ControllerInput old_image = in;
  old_image.features_stamp = in.time - 0.5;
  EXPECT_EQ(controller.update(old_image, out), ControlStatus::kStoppedStaleSensor);

  SwitchingController unconfigured;
  EXPECT_EQ(unconfigured.update(in, out), ControlStatus::kNotConfigured);
}

TEST(SwitchingController, TareRemovesSensorBias) {
  constexpr double kT = 0.02;
  Cell cell(kT);
  SwitchingController controller = make_controller(kT);
  ControllerInput in = cell.input();
  Wrench offset;
  offset << 2.0, -3.0, 15.0, 0.3, 0.1, -0.2;
  in.F_S = offset;
  ControllerOutput out;
  (void)controller.update(in, out);
  EXPECT_NEAR(out.F_K(2), 15.0, 1e-12);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(controller.wrench_bias().add_sample(offset));
  (void)controller.update(in, out);
  EXPECT_LT(out.F_K.norm(), 1e-12);
}

TEST(SwitchingController, RejectsInvalidConfiguration) {
  SwitchingController controller;
  SwitchingControllerParams params;
  params.admittance.mass(1) = -5.0;
  EXPECT_THROW(controller.configure(params), InputError);
  params = SwitchingControllerParams{};
  params.ibvs.gain = std::nan("");
  EXPECT_THROW(controller.configure(params), InputError);
  params = SwitchingControllerParams{};
  params.X_TC.linear() *= 2.0;  // not a rotation
  EXPECT_THROW(controller.configure(params), InputError);
  params = SwitchingControllerParams{};
  params.period = 0.0;
  EXPECT_THROW(controller.configure(params), InputError);
}

}  // namespace
}  // namespace maintbot::control
