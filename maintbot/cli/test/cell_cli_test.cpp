// A model the cell cannot build is bad input (issue 18): `maintbot run` refuses it before any
// trial with the file, line and column of the contact and what is missing, exit 2, instead of
// simulating it wrongly (a shaft as wide as its collar inside a gear blew the simulation up and
// then hung the run).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_support.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

TEST(CellCli, AShaftWiderThanTheGearsBoreIsRefusedAtTheContact) {
  const fs::path dir = fs::temp_directory_path() / "maintbot_cell_cli_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "scenario");
  std::istringstream source(
      test::read_text(fs::path(MAINTBOT_SOURCE_DIR) / "scenarios/shaft_gear/assembly.yaml"));
  std::ofstream out(dir / "scenario/assembly.yaml");
  std::string line;
  int contact_line = 0;
  for (int n = 1; std::getline(source, line); ++n) {
    // The shaft's shape as its 15 mm collar, its axis feature still 10 mm.
    if (line.find("shape: {type: cylinder, radius: 0.010, length: 0.17}") != std::string::npos) {
      line = "    shape: {type: cylinder, radius: 0.015, length: 0.17}";
    }
    if (line.find("name: gear_on_shaft") != std::string::npos) contact_line = n;
    out << line << '\n';
  }
  out.close();
  ASSERT_GT(contact_line, 0);
  const test::Result r = test::run({"run", (dir / "scenario").string(), "--trials", "1",
                                    "--profile", "fast", "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  const std::string where =
      (dir / "scenario/assembly.yaml").string() + ":" + std::to_string(contact_line) + ":";
  EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("neither shaft nor gear is a round pin"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/report.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace maintbot::cli
