// `--robot` with arm files (issue 20): a wrong robot file is bad input, exit 2, with the file,
// the line and the element on stderr; the run never starts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_test_support.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

TEST(RobotCli, AWrongRobotFileExitsTwoNamingFileLineAndElement) {
  const fs::path dir = fs::temp_directory_path() / "maintbot_robot_cli_test";
  fs::create_directories(dir);
  const fs::path urdf = dir / "five_axes.urdf";
  {
    std::ofstream out(urdf);
    out << "<robot name=\"r\">\n<link name=\"l0\"/>\n";
    for (int i = 1; i <= 5; ++i) out << "<link name=\"l" << i << "\"/>\n";
    for (int i = 1; i <= 5; ++i) {
      out << "<joint name=\"j" << i << "\" type=\"revolute\"><parent link=\"l" << i - 1
          << "\"/><child link=\"l" << i
          << "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" velocity=\"1\" "
             "effort=\"1\"/></joint>\n";
    }
    out << "</robot>\n";
  }
  const auto run = [&](const std::string& robot) {
    return test::run(
        {"run", "peg_in_hole", "--trials", "1", "--out", (dir / "out").string(), "--robot", robot});
  };
  const test::Result five = run(urdf.string());
  EXPECT_EQ(five.code, 2);
  // The tip link l5 is on line 7.
  EXPECT_NE(five.err.find(urdf.string() + ":7: the chain from 'l0' to 'l5' has 5 moving axes"),
            std::string::npos)
      << five.err;
  const test::Result missing = run((dir / "none.urdf").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("no such robot file"), std::string::npos) << missing.err;
  EXPECT_EQ(run("no_such_arm").code, 2);
  // The arm's drives file beside it: a gain list short of the arm's joints is refused at its line.
  const fs::path arm_dir = dir / "my_arm";
  fs::create_directories(arm_dir);
  fs::copy_file(fs::path(MAINTBOT_SOURCE_DIR) / "robots/lwa4p/lwa4p.xml", arm_dir / "my_arm.xml");
  std::ofstream(arm_dir / "my_arm.drives.yaml")
      << "velocity_bandwidth: 60\ngains:\n  kp_position: [1, 2, 3]\n";
  const test::Result drives = run(arm_dir.string());
  EXPECT_EQ(drives.code, 2);
  EXPECT_NE(drives.err.find((arm_dir / "my_arm.drives.yaml").string() +
                            ":3:16: gains.kp_position: 3 values for an arm of 6 joints"),
            std::string::npos)
      << drives.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace maintbot::cli
