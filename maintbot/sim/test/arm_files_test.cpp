// Arms from files other than the LWA4p's MJCF: URDF arms turned into MJCF, any joint count, the
// home configuration found by the one IK.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "maintbot/motion/arm_geometry.hpp"
#include "maintbot/robot/urdf_reader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/cell.hpp"
#include "maintbot/sim/simulated_robot.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

const std::string kSource = MAINTBOT_SOURCE_DIR;
const std::string kPanda = kSource + "/robots/panda/panda.urdf";
const std::string kUr5 = kSource + "/examples/robots/ur5/ur5.urdf";

// The LWA4p's home seed already has its flange down over the work area within the home
// tolerance, so the IK returns it unchanged: the arm starts where it always has.
TEST(ArmFiles, Lwa4pHomeIsItsSeed) {
  const robot::VectorX home = home_configuration(default_arm_mjcf_path());
  const robot::VectorX seed =
      (robot::VectorX(6) << 0.0, -0.437, -0.993, 0.0, -1.712, 0.0).finished();
  EXPECT_EQ(home, seed);
}

// The MJCF written from a URDF compiles in MuJoCo and its chain (read back the way the LWA4p's
// is) is the URDF's chain: the flange face 20 mm out along the tip link's z, to round-off, at
// random q (the plate's turn about that axis is the writer's choice).
TEST(ArmFiles, MjcfFromUrdfHasTheUrdfChainAndLimits) {
  for (const std::string& file : {kPanda, kUr5}) {
    const robot::RobotDescription robot = robot::read_urdf_file(file);
    const robot::SerialChain from_mjcf = load_arm_kinematics(file);
    Pose X_TF = Pose::Identity();
    X_TF.translation().z() = 0.02;
    const robot::SerialChain from_urdf(Pose::Identity(), robot.chain_joints(), robot.limits(),
                                       robot.tip_in_last_moving_link() * X_TF, Pose::Identity(),
                                       Pose::Identity());
    ASSERT_EQ(from_mjcf.dof(), robot.dof()) << file;
    const robot::JointLimits& a = from_mjcf.limits();
    const robot::JointLimits b = robot.limits();
    EXPECT_LT((a.lower - b.lower).cwiseAbs().maxCoeff(), 1e-9) << file;
    EXPECT_LT((a.upper - b.upper).cwiseAbs().maxCoeff(), 1e-9) << file;
    EXPECT_LT((a.velocity - b.velocity).cwiseAbs().maxCoeff(), 1e-9) << file;
    EXPECT_LT((a.effort - b.effort).cwiseAbs().maxCoeff(), 1e-9) << file;
    for (const unsigned seed : {1u, 2u, 3u}) {
      std::mt19937_64 rng(seed);
      for (int k = 0; k < 20; ++k) {
        robot::VectorX q(robot.dof());
        for (Eigen::Index i = 0; i < q.size(); ++i) {
          q[i] = std::uniform_real_distribution<double>(b.lower[i], b.upper[i])(rng);
        }
        const Pose X_a = from_mjcf.forward(q, robot::ArmFrame::kFlange);
        const Pose X_b = from_urdf.forward(q, robot::ArmFrame::kFlange);
        EXPECT_LT((X_a.translation() - X_b.translation()).norm(), 1e-9) << file;
        EXPECT_LT((X_a.linear().col(2) - X_b.linear().col(2)).norm(), 1e-9) << file;
      }
    }
  }
}

// Every shipped or user arm finds a home with its flange straight down over the work area and
// its joints inside their limits; the camera then looks straight down too.
TEST(ArmFiles, HomeLooksStraightDownForEveryArm) {
  for (const std::string& file : {default_arm_mjcf_path(), kPanda, kUr5}) {
    const robot::SerialChain chain = load_arm_kinematics(file);
    const robot::VectorX q = home_configuration(file);
    ASSERT_EQ(q.size(), chain.dof());
    EXPECT_TRUE((q.array() >= chain.limits().lower.array()).all()) << file;
    EXPECT_TRUE((q.array() <= chain.limits().upper.array()).all()) << file;
    const Pose X_WF = chain.forward(q, robot::ArmFrame::kFlange);
    EXPECT_NEAR(X_WF.translation().x(), 0.45, 0.01) << file;
    EXPECT_NEAR(X_WF.translation().z(), 0.355, 0.01) << file;
    const Pose X_WC = chain.forward(q, robot::ArmFrame::kCamera);
    EXPECT_GT(X_WC.linear().col(2).dot(-Vector3::UnitZ()), 0.9999) << file;
  }
}

// Home keeps every moving link from link 2 on at least 5 cm above the table (the base's plane):
// the UR5's ranges are all centred on its stretched pose, and the IK from there reached over with
// its upper arm on the table, where every transfer started in collision and its cap's and
// valve's surveys ended with the simulation diverging.
TEST(ArmFiles, HomeKeepsEveryLinkAboveTheTable) {
  for (const std::string& file : {kPanda, kUr5}) {
    const robot::SerialChain chain = load_arm_kinematics(file);
    const robot::VectorX q = home_configuration(file);
    EXPECT_GT(motion::lowest_link_clearance(chain, arm_link_shapes(file), q), 0.05) << file;
  }
}

robot::VectorX joints(const SimulatedRobot& robot) {
  robot::JointState state;
  robot.read_joint_state(state);
  return state.q;
}

// The 7-axis arm in a scenario's cell (tools on the rack, the tool changer on its flange) holds
// its home under gravity: the cascade, sized from the file, works for seven joints.
TEST(ArmFiles, PandaCellHoldsItsHome) {
  SimConfig config;
  config.initial_tool = "gripper";
  SimulatedRobot robot(build_cell(test::scenario("peg_in_hole"), kPanda), config);
  ASSERT_EQ(robot.kinematics().dof(), 7);
  const robot::VectorX q0 = joints(robot);
  const Pose X_WF0 = robot.kinematics().forward(q0, robot::ArmFrame::kFlange);
  for (int k = 0; k < 1000; ++k) robot.step();
  const Pose X_WF = robot.kinematics().forward(joints(robot), robot::ArmFrame::kFlange);
  EXPECT_LT((X_WF.translation() - X_WF0.translation()).norm(), 1e-3);
  EXPECT_LT((joints(robot) - q0).cwiseAbs().maxCoeff(), 5e-3);
}

// The path planner's shapes read from lwa4p.xml are the ones written out by hand from it
// (motion::lwa4p_link_shapes): the same seven shapes on the same links, to round-off (a
// capsule's axis either way round).
TEST(ArmFiles, LinkShapesFromTheFileMatchTheLwa4psHandWrittenOnes) {
  std::vector<motion::LinkShape> from_file = arm_link_shapes(default_arm_mjcf_path());
  const std::vector<motion::LinkShape> by_hand = motion::lwa4p_link_shapes(0.0);
  ASSERT_EQ(from_file.size(), by_hand.size());
  for (const motion::LinkShape& h : by_hand) {
    const auto same = [&](const motion::LinkShape& f) {
      return f.link == h.link && f.kind == h.kind && std::abs(f.radius - h.radius) < 1e-9 &&
             std::abs(f.length - h.length) < 1e-9 && (f.box_size - h.box_size).norm() < 1e-9 &&
             (f.X_LS.translation() - h.X_LS.translation()).norm() < 1e-9 &&
             std::abs(f.X_LS.linear().col(2).dot(h.X_LS.linear().col(2))) > 1.0 - 1e-9;
    };
    EXPECT_EQ(std::count_if(from_file.begin(), from_file.end(), same), 1) << "link " << h.link;
  }
  // The Panda's: its collision cylinders and sphere on links 2..7, the plate and the camera.
  const std::vector<motion::LinkShape> panda = arm_link_shapes(kPanda);
  EXPECT_EQ(panda.size(), 8u);
  for (const motion::LinkShape& s : panda) EXPECT_GE(s.link, 2);
}

TEST(ArmFiles, RobotArgumentsResolveToArmFiles) {
  EXPECT_EQ(resolve_arm_file(kPanda), kPanda);
  EXPECT_EQ(resolve_arm_file(kSource + "/robots/panda"), kSource + "/robots/panda/panda.urdf");
  EXPECT_EQ(resolve_arm_file(kSource + "/robots/lwa4p"), kSource + "/robots/lwa4p/lwa4p.xml");
  EXPECT_THROW((void)resolve_arm_file(kSource + "/robots/none.urdf"), InputError);
  EXPECT_THROW((void)resolve_arm_file(kSource + "/scenarios"), InputError);
}

}  // namespace
}  // namespace maintbot::sim
