// An imported CAD assembly in the simulated cell (issues 18 and 19): the housing with its plate
// and four screws, written as STEP by cad's sample program and imported, is built as a cell,
// surveyed with rendered frames and planned on what was seen. The plate covers the housing's
// whole top, so the housing is seen by its sides only: standing on the table, a fit that tips it
// is made again in the table's plane (perception/localization.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <string>

#include "cli_test_support.hpp"
#include "maintbot/cad/samples.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/sim/arm_kinematics.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;

TEST(ImportedCell, TheHousingIsSurveyedAndPlannedOnWhatWasSeen) {
  const fs::path dir =
      fs::temp_directory_path() / ("maintbot_imported_cell_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  cad::write_sample_step(cad::Sample::kHousingPlate, dir / "housing.step");
  const test::Result imported =
      test::run({"import", (dir / "housing.step").string(), "--out", (dir / "housing").string()});
  ASSERT_EQ(imported.code, kSuccess) << imported.err;
  const model::Assembly prior = model::load_assembly(dir / "housing" / "assembly.yaml");

  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    experiments::TrialOptions options;
    options.arm_mjcf = sim::default_arm_mjcf_path();
    options.seed = seed;
    options.execute = false;  // survey, belief and plan
    const experiments::TrialRecord r = experiments::run_trial(prior, options);
    EXPECT_TRUE(r.success) << r.reason;
    EXPECT_EQ(r.perception.method, "rendered");
    ASSERT_EQ(r.perception.components.size(), 6u);
    // Every component found where it is (the work piece is placed ±3 mm, ±2° at random): the
    // housing by its sides within 2 mm and half a degree (it was 9 mm and 5° tipped before).
    for (const experiments::ComponentPerception& c : r.perception.components) {
      EXPECT_EQ(c.status, "present") << c.component;
      EXPECT_LT(c.position_error, 0.002) << c.component;
      EXPECT_LT(c.angle_error, 0.5 * std::numbers::pi / 180.0) << c.component;
    }
    // The plan on what was seen: the four screws out before the plate.
    ASSERT_EQ(r.plan.size(), 5u);
    EXPECT_EQ(r.plan.back(), "plate");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace maintbot::cli
