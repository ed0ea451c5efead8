// The kinematic lower bound of a task's time (issue 21): each skill primitive charged the least
// time the arm and the cell allow. Checked against closed forms: a motion costs the slowest
// joint's rest-to-rest time, a screw's thread its turns at the spindle's rated speed; a
// force-controlled stroke its travel at the contact speed.
#include "maintbot/experiments/lower_bound.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "maintbot/model/loader.hpp"
#include "maintbot/motion/timed_path.hpp"
#include "maintbot/sim/arm_kinematics.hpp"

namespace maintbot::experiments {
namespace {

const std::string kSource = MAINTBOT_SOURCE_DIR;

struct Bench {
  model::Assembly assembly = model::load_assembly(kSource + "/scenarios/valve/assembly.yaml");
  robot::SerialChain chain = sim::load_arm_kinematics(sim::default_arm_mjcf_path());
  robot::VectorX q_home = sim::home_configuration(sim::default_arm_mjcf_path());
  LowerBoundLimits limits = cell_lower_bound_limits(chain, assembly);
  LowerBoundExecutor executor{assembly, chain, std::vector<Pose>(assembly.tools().size()), q_home,
                              limits};
  skills::WorldState world =
      skills::WorldState::nominal(assembly, chain.forward(q_home, robot::ArmFrame::kFlange));
};

skills::SkillPrimitive move_to(const Pose& X_WG, skills::ControlMode mode) {
  skills::SkillPrimitive ap;
  ap.kind = skills::ApKind::kProcess;
  ap.hm.X_WG = X_WG;
  ap.hm.control.fill(skills::ControlMode::kPos);
  ap.hm.control[2] = mode;
  return ap;
}

TEST(LowerBound, TheCellsLimitsAreTheArmsAndTheTools) {
  const Bench b;
  EXPECT_EQ(b.limits.joint_velocity, b.chain.limits().velocity);
  EXPECT_EQ(b.limits.joint_acceleration.size(), b.chain.dof());
  EXPECT_GT(b.limits.joint_acceleration.minCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(b.limits.spindle_speed, 20.0);
  EXPECT_DOUBLE_EQ(b.limits.camera_rate, b.assembly.camera().rate_hz);
}

TEST(LowerBound, AMotionCostsTheSlowestJointsRestToRestTime) {
  // From home to poses a random joint offset away (small enough that the IK seeded at home
  // finds that same configuration): the bound is the closed form of that offset.
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    SCOPED_TRACE(seed);
    Bench b;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> d(-0.25, 0.25);
    robot::VectorX q_goal = b.q_home;
    for (Eigen::Index i = 0; i < q_goal.size(); ++i) q_goal[i] += d(rng);
    const Pose X_WG = b.chain.forward(q_goal, robot::ArmFrame::kFlange);
    const skills::ApResult r =
        b.executor.execute(move_to(X_WG, skills::ControlMode::kPos), b.world);
    const double exact = motion::rest_to_rest_time(b.q_home, q_goal, b.limits.joint_velocity,
                                                   b.limits.joint_acceleration);
    EXPECT_EQ(b.executor.ik_misses(), 0);
    EXPECT_NEAR(r.times.path, exact, 0.03 * exact);
    EXPECT_EQ(r.times.ftc + r.times.vsc + r.times.idle, 0.0);
  }
}

TEST(LowerBound, AForceControlledStrokeGoesAtTheContactSpeed) {
  Bench b;
  // 30 mm straight down the tool axis: the wrist hardly moves, the contact speed decides.
  const Pose X_WT = b.world.robot.X_WT;
  const Pose X_WG = translated(X_WT, Vector3(0.0, 0.0, -0.03));
  const skills::ApResult r = b.executor.execute(move_to(X_WG, skills::ControlMode::kFtc), b.world);
  EXPECT_NEAR(r.times.ftc, 0.03 / b.limits.contact_speed, 1e-9);
  EXPECT_EQ(r.times.path, 0.0);
}

TEST(LowerBound, AScrewsThreadCostsItsTurnsAtTheSpindlesRatedSpeed) {
  Bench b;
  const std::optional<std::size_t> screw = b.assembly.find_component("screw_1");
  ASSERT_TRUE(screw);
  skills::SkillPrimitive ap;
  ap.kind = skills::ApKind::kProcess;
  ap.component = *screw;
  ap.tau.cmd = skills::ToolCmd::kUnscrew;
  const skills::ApResult r = b.executor.execute(ap, b.world);
  // The valve's M4 x 0.7 screws: thread length / pitch turns at 20 rad/s.
  const double turns = skills::thread_turns(b.assembly, *screw);
  ASSERT_GT(turns, 1.0);
  EXPECT_NEAR(r.times.ftc, turns * 2.0 * std::numbers::pi / 20.0, 1e-12);
}

}  // namespace
}  // namespace maintbot::experiments
