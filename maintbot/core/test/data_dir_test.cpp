// Where maintbot finds its scenarios and robots at run time (no source path compiled in).
#include "maintbot/core/data_dir.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "maintbot/core/error.hpp"

namespace maintbot {
namespace {

namespace fs = std::filesystem;

TEST(DataDir, ABuildTreeInsideTheSourceTreeFindsTheSourcesData) {
  ::unsetenv("MAINTBOT_DATA_DIR");
  const fs::path dir = data_dir();
  // This test runs from build/maintbot/core/: the folder above it with both folders is the
  // repository's root.
  EXPECT_TRUE(fs::exists(dir / "scenarios" / "valve" / "assembly.yaml")) << dir;
  EXPECT_EQ(fs::weakly_canonical(dir), fs::weakly_canonical(MAINTBOT_SOURCE_DIR));
  EXPECT_EQ(default_arm_file(), dir / "robots" / "lwa4p" / "lwa4p.xml");
  EXPECT_TRUE(fs::exists(default_arm_file()));
}

TEST(DataDir, TheEnvironmentVariableWinsAndAWrongOneIsNamed) {
  const fs::path elsewhere = fs::temp_directory_path() / "maintbot_data_dir_test";
  fs::create_directories(elsewhere / "robots");
  ::setenv("MAINTBOT_DATA_DIR", elsewhere.c_str(), 1);
  EXPECT_EQ(data_dir(), elsewhere);
  ::setenv("MAINTBOT_DATA_DIR", "/nonexistent/maintbot", 1);
  try {
    (void)data_dir();
    FAIL() << "a data folder without robots/ was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/maintbot"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("MAINTBOT_DATA_DIR"));
  }
  ::unsetenv("MAINTBOT_DATA_DIR");
  fs::remove_all(elsewhere);
}

}  // namespace
}  // namespace maintbot
