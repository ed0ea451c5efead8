#include "maintbot/robot/urdf_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "maintbot/core/error.hpp"

namespace maintbot::robot {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kSource = MAINTBOT_SOURCE_DIR;

// Rows of a DH table.
struct Dh {
  double a, d, alpha;
};

Eigen::Matrix4d rot_z(double t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<2, 2>(0, 0) << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  return T;
}
Eigen::Matrix4d rot_x(double t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<2, 2>(1, 1) << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  return T;
}
Eigen::Matrix4d trans(double x, double y, double z) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 1>(0, 3) = Vector3(x, y, z);
  return T;
}

// Standard DH (UR): T = prod Rz(theta) Tz(d) Tx(a) Rx(alpha).
Eigen::Matrix4d standard_dh(const std::vector<Dh>& rows, const VectorX& q) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    T = T * rot_z(q[static_cast<Eigen::Index>(i)]) * trans(0, 0, rows[i].d) *
        trans(rows[i].a, 0, 0) * rot_x(rows[i].alpha);
  }
  return T;
}

// Modified DH (Craig, Franka): T = prod Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i).
Eigen::Matrix4d modified_dh(const std::vector<Dh>& rows, const VectorX& q) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double theta =
        i < static_cast<std::size_t>(q.size()) ? q[static_cast<Eigen::Index>(i)] : 0.0;
    T = T * rot_x(rows[i].alpha) * trans(rows[i].a, 0, 0) * rot_z(theta) * trans(0, 0, rows[i].d);
  }
  return T;
}

SerialChain chain_of(const RobotDescription& robot) {
  return SerialChain(Pose::Identity(), robot.chain_joints(), robot.limits(),
                     robot.tip_in_last_moving_link(), Pose::Identity(), Pose::Identity());
}

VectorX random_q(const JointLimits& limits, std::mt19937_64& rng) {
  VectorX q(limits.lower.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    q[i] = std::uniform_real_distribution<double>(limits.lower[i], limits.upper[i])(rng);
  }
  return q;
}

// UR5 standard DH parameters as Universal Robots publishes them.
const std::vector<Dh> kUr5{{0, 0.089159, kPi / 2}, {-0.425, 0, 0},         {-0.39225, 0, 0},
                           {0, 0.10915, kPi / 2},  {0, 0.09465, -kPi / 2}, {0, 0.0823, 0}};

TEST(UrdfReader, Ur5FixtureMatchesItsDhClosedFormAtRandomConfigurations) {
  const RobotDescription ur5 = read_urdf_file(kSource + "/examples/robots/ur5/ur5.urdf");
  ASSERT_EQ(ur5.dof(), 6);
  EXPECT_EQ(ur5.name, "ur5");
  EXPECT_EQ(ur5.links.back().name, "tool0");  // the tip found by name
  EXPECT_EQ(ur5.root.name, "world");
  const JointLimits limits = ur5.limits();
  EXPECT_DOUBLE_EQ(limits.velocity[0], 3.15);
  EXPECT_DOUBLE_EQ(limits.effort[0], 150.0);
  EXPECT_DOUBLE_EQ(limits.effort[5], 28.0);
  EXPECT_DOUBLE_EQ(limits.upper[2], 2.0 * kPi);
  ASSERT_TRUE(ur5.links[2].inertia.has_value());  // upper arm (after the fixed world joint)
  EXPECT_DOUBLE_EQ(ur5.links[2].inertia->mass, 8.393);
  ASSERT_EQ(ur5.links[2].collision.size(), 1u);
  EXPECT_EQ(ur5.links[2].collision[0].type, GeometryType::kCylinder);

  const SerialChain chain = chain_of(ur5);
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937_64 rng(seed);
    for (int k = 0; k < 20; ++k) {
      const VectorX q = random_q(limits, rng);
      const Eigen::Matrix4d expected = standard_dh(kUr5, q);
      const Pose X = chain.forward(q, ArmFrame::kFlange);
      EXPECT_LT((X.matrix() - expected).cwiseAbs().maxCoeff(), 1e-12) << "seed " << seed;
    }
  }
}

TEST(UrdfReader, PandaMatchesFrankasModifiedDhWithItsFlange) {
  const RobotDescription panda = read_urdf_file(kSource + "/robots/panda/panda.urdf");
  ASSERT_EQ(panda.dof(), 7);
  EXPECT_EQ(panda.links.back().name, "panda_link8");  // the deepest leaf
  const JointLimits limits = panda.limits();
  // Franka's datasheet limits.
  EXPECT_DOUBLE_EQ(limits.lower[3], -3.0718);
  EXPECT_DOUBLE_EQ(limits.upper[3], -0.0698);
  EXPECT_DOUBLE_EQ(limits.upper[5], 3.7525);
  EXPECT_DOUBLE_EQ(limits.velocity[3], 2.175);
  EXPECT_DOUBLE_EQ(limits.velocity[4], 2.61);
  EXPECT_DOUBLE_EQ(limits.effort[6], 12.0);
  const std::vector<Dh> mdh{{0, 0.333, 0},
                            {0, 0, -kPi / 2},
                            {0, 0.316, kPi / 2},
                            {0.0825, 0, kPi / 2},
                            {-0.0825, 0.384, -kPi / 2},
                            {0, 0, kPi / 2},
                            {0.088, 0, kPi / 2},
                            {0, 0.107, 0}};
  const SerialChain chain = chain_of(panda);
  for (const std::uint64_t seed : {11u, 12u, 13u}) {
    std::mt19937_64 rng(seed);
    for (int k = 0; k < 20; ++k) {
      const VectorX q = random_q(limits, rng);
      const Pose X = chain.forward(q, ArmFrame::kFlange);
      EXPECT_LT((X.matrix() - modified_dh(mdh, q)).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  // The zero pose by hand: upper arm and forearm straight up, the flange 0.088 m in front of the
  // vertical axis pointing down, 0.107 m below the wrist at 0.333 + 0.316 + 0.384 m.
  const Pose X0 = chain.forward(VectorX::Zero(7), ArmFrame::kFlange);
  EXPECT_NEAR(X0.translation().x(), 0.088, 1e-12);
  EXPECT_NEAR(X0.translation().z(), 0.333 + 0.316 + 0.384 - 0.107, 1e-12);
}

// A six-joint chain with hooks for breaking it.
struct Chain {
  std::string joint3_limit = R"(<limit lower="-1" upper="1" velocity="2" effort="10"/>)";
  std::string joint3_type = "revolute";
  std::string joint4_parent = "l3";
  std::string extra;
  std::string mesh = "";
  int joints = 6;

  [[nodiscard]] std::string text() const {
    std::string s = "<robot name=\"t\">\n<link name=\"l0\"/>\n";
    for (int i = 1; i <= joints; ++i) {
      s += "<link name=\"l" + std::to_string(i) + "\">";
      if (i == 2 && !mesh.empty()) {
        s += "<collision><geometry><mesh filename=\"" + mesh + "\"/></geometry></collision>";
      }
      s += "</link>\n";
    }
    for (int i = 1; i <= joints; ++i) {
      const std::string parent = i == 4 ? joint4_parent : "l" + std::to_string(i - 1);
      const std::string type = i == 3 ? joint3_type : "revolute";
      const std::string limit =
          i == 3 ? joint3_limit : R"(<limit lower="-1" upper="1" velocity="2" effort="10"/>)";
      s += "<joint name=\"j" + std::to_string(i) + "\" type=\"" + type + "\"><parent link=\"" +
           parent + "\"/><child link=\"l" + std::to_string(i) +
           "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>" + limit + "</joint>\n";
    }
    return s + extra + "</robot>\n";
  }
};

// The error `text` gives, with its line.
InputError error_of(const std::string& text, const std::string& file = "arm.urdf") {
  try {
    (void)read_urdf_string(text, file);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError({}, "none");
}

TEST(UrdfReader, ReadsAGoodChain) {
  const RobotDescription robot = read_urdf_string(Chain{}.text(), "arm.urdf");
  EXPECT_EQ(robot.dof(), 6);
  EXPECT_EQ(robot.links.back().name, "l6");
}

TEST(UrdfReader, AJointNamingAMissingLinkIsLocated) {
  Chain c;
  c.joint4_parent = "nowhere";
  const InputError e = error_of(c.text());
  EXPECT_EQ(e.where().file, "arm.urdf");
  EXPECT_EQ(e.where().line, 12u);  // <joint name="j4">
  EXPECT_EQ(e.subject(), "j4");
  EXPECT_NE(e.message().find("'nowhere'"), std::string::npos) << e.what();
}

TEST(UrdfReader, FewerThanSixAxesIsRefused) {
  Chain c;
  c.joints = 5;
  const InputError e = error_of(c.text());
  EXPECT_NE(e.message().find("has 5 moving axes"), std::string::npos) << e.what();
  Chain fixed;
  fixed.joint3_type = "fixed";
  EXPECT_NE(error_of(fixed.text()).message().find("has 5 moving axes"), std::string::npos);
}

TEST(UrdfReader, AMovingJointWithoutLimitsIsRefused) {
  Chain c;
  c.joint3_limit = "";
  const InputError e = error_of(c.text());
  EXPECT_EQ(e.subject(), "j3");
  EXPECT_EQ(e.where().line, 11u);
  Chain continuous;
  continuous.joint3_type = "continuous";
  continuous.joint3_limit = "";
  EXPECT_NE(error_of(continuous.text()).message().find("has no <limit>"), std::string::npos);
  Chain zero_velocity;
  zero_velocity.joint3_limit = R"(<limit lower="-1" upper="1" velocity="0" effort="10"/>)";
  EXPECT_NE(error_of(zero_velocity.text()).message().find("positive velocity"), std::string::npos);
}

TEST(UrdfReader, ALinkWithTwoParentsIsRefused) {
  Chain c;
  c.extra = R"(<joint name="again" type="fixed"><parent link="l0"/><child link="l2"/></joint>)";
  const InputError e = error_of(c.text());
  EXPECT_EQ(e.subject(), "l2");
  EXPECT_NE(e.message().find("two parents"), std::string::npos) << e.what();
}

TEST(UrdfReader, ALoopOfLinksIsRefused) {
  const std::string text =
      "<robot name=\"t\"><link name=\"a\"/><link name=\"b\"/>"
      "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
      "<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>";
  EXPECT_NE(error_of(text).message().find("loop"), std::string::npos);
}

TEST(UrdfReader, AnUnexpandedXacroFileIsRefusedWithItsLine) {
  Chain c;
  c.extra = "<xacro:include filename=\"$(find arm)/arm.xacro\"/>\n";
  const InputError e = error_of(c.text(), "arm.urdf.xacro");
  EXPECT_EQ(e.where().line, 15u);
  EXPECT_NE(e.message().find("xacro"), std::string::npos);
}

TEST(UrdfReader, PackageMeshesResolveBesideTheFileOrAreNamed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "maintbot_urdf_test" / "arm_description";
  fs::create_directories(dir / "urdf");
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "l2.stl") << "solid l2\nendsolid l2\n";
  Chain c;
  c.mesh = "package://arm_description/meshes/l2.stl";
  const std::string file = (dir / "urdf" / "arm.urdf").string();
  const RobotDescription robot = read_urdf_string(c.text(), file);
  ASSERT_EQ(robot.links[1].collision.size(), 1u);
  EXPECT_EQ(robot.links[1].collision[0].mesh_file,
            fs::weakly_canonical(dir / "meshes" / "l2.stl").string());
  c.mesh = "package://arm_description/meshes/missing.stl";
  const InputError e = error_of(c.text(), file);
  EXPECT_NE(e.message().find("package://arm_description/meshes/missing.stl"), std::string::npos);
  EXPECT_EQ(e.subject(), "l2");
  fs::remove_all(dir.parent_path());
}

TEST(UrdfReader, NotXmlAndNotARobotAreLocated) {
  EXPECT_EQ(error_of("<robot name=\"t\">\n<link name=\"a\">\n</robot>").where().line, 3u);
  EXPECT_NE(error_of("<model/>").message().find("<robot>"), std::string::npos);
  EXPECT_THROW((void)read_urdf_file("/nonexistent/arm.urdf"), InputError);
}

}  // namespace
}  // namespace maintbot::robot
