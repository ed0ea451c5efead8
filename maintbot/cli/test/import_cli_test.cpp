// `maintbot import` then `maintbot plan` on generated STEP files, as a user runs them; bad input
// exits 2 naming the file; --json prints one document on stdout.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_support.hpp"
#include "maintbot/cad/samples.hpp"

namespace maintbot::cli {
namespace {

namespace fs = std::filesystem;
using test::Result;
using test::run;
using ::testing::HasSubstr;

fs::path work_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("maintbot_import_cli_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path sample(cad::Sample s, const std::string& name) {
  const fs::path file = work_dir() / (name + ".step");
  if (!fs::exists(file)) cad::write_sample_step(s, file);
  return file;
}

TEST(ImportCli, ImportThenPlanTheHousing) {
  const fs::path out = work_dir() / "housing";
  const Result imported = run({"import", sample(cad::Sample::kHousingPlate, "housing").string(),
                               "--out", out.string(), "--json"});
  ASSERT_EQ(imported.code, kSuccess) << imported.err;
  const nlohmann::json report = nlohmann::json::parse(imported.out);  // one document, nothing else
  EXPECT_EQ(report["format"], "STEP");
  EXPECT_EQ(report["solids"].size(), 6u);
  EXPECT_EQ(report["contacts"].size(), 13u);
  EXPECT_FALSE(report["guessed"].empty());
  for (const char* f :
       {"assembly.yaml", "import-report.json", "import-report.txt", "import-overrides.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_EQ(run({"validate", out.string()}).code, kSuccess);

  const Result planned = run({"plan", out.string(), "--json"});
  ASSERT_EQ(planned.code, kSuccess) << planned.err;
  const nlohmann::json plan = nlohmann::json::parse(planned.out);
  const nlohmann::json& d = plan["disassembly"];
  ASSERT_EQ(d.size(), 10u);
  for (int k = 0; k < 8; k += 2) {
    EXPECT_EQ(d[k]["mp"], "twist");
    EXPECT_EQ(d[k]["tool"], "screwdriver");
    EXPECT_THAT(d[k]["component"].get<std::string>(), ::testing::StartsWith("screw_"));
    EXPECT_DOUBLE_EQ(d[k]["pitch"].get<double>(), 0.0008);
    EXPECT_NEAR(d[k]["travel"].get<double>(), 0.010, 1e-9);
  }
  EXPECT_EQ(d[8]["component"], "plate");
  EXPECT_EQ(plan["sdof"]["plate"], "fix");
  EXPECT_EQ(plan["sdof"]["screw_1"], "rot");
}

// A user's edit of the overrides file survives the re-import into the same folder.
TEST(ImportCli, ReimportKeepsTheOverrides) {
  const fs::path file = sample(cad::Sample::kBracketBoltNut, "bracket");
  const fs::path out = work_dir() / "bracket";
  ASSERT_EQ(run({"import", file.string(), "--out", out.string()}).code, kSuccess);
  std::ofstream(out / "import-overrides.yaml") << "components:\n  nut: {pitch: 0.001}\n";
  const Result again = run({"import", file.string(), "--out", out.string(), "--json"});
  ASSERT_EQ(again.code, kSuccess) << again.err;
  const nlohmann::json report = nlohmann::json::parse(again.out);
  bool found = false;
  for (const auto& c : report["contacts"]) {
    if (c["name"] == "nut_thread") found = c["pitch"].get<double>() == 0.001;
  }
  EXPECT_TRUE(found);
  EXPECT_THAT(test::read_text(out / "assembly.yaml"), HasSubstr("pitch: 0.001,"));
  EXPECT_THAT(test::read_text(out / "import-overrides.yaml"), HasSubstr("nut: {pitch: 0.001}"));
  const Result planned = run({"plan", out.string()});
  EXPECT_EQ(planned.code, kSuccess) << planned.err;
  EXPECT_THAT(planned.out, HasSubstr("twist nut"));
}

TEST(ImportCli, BadInputExitsTwoNamingTheFile) {
  const fs::path text = work_dir() / "notes.step";
  std::ofstream(text) << "not a CAD file\n";
  const fs::path open = sample(cad::Sample::kOpenShell, "open");
  for (const auto& [file, why] :
       {std::pair{text, "not a readable STEP file"}, std::pair{open, "not a closed solid"},
        std::pair{work_dir() / "missing.step", "cannot read the file"},
        std::pair{work_dir() / "notes.txt", "unsupported format '.txt'"}}) {
    if (file.extension() == ".txt") std::ofstream(file) << "x";
    const Result r = run({"import", file.string(), "--out", (work_dir() / "bad").string()});
    EXPECT_EQ(r.code, kBadInput) << file;
    EXPECT_THAT(r.err, HasSubstr(file.string())) << file;
    EXPECT_THAT(r.err, HasSubstr(why)) << file;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(run({"import", open.string(), "--units", "furlong"}).code, kBadInput);
  EXPECT_EQ(run({"import", open.string(), "--density", "-3"}).code, kBadInput);
}

}  // namespace
}  // namespace maintbot::cli
