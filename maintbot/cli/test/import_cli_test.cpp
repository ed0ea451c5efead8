// `maintbot import` then `maintbot plan` on generated STEP files and STL meshes, as a user runs
// them; bad input exits 2 naming the file; --json prints one document on stdout.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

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

// An ASCII STL of axis-aligned boxes (lo, hi in mm), one `solid` each, 12 triangles a box.
void write_boxes_stl(
    const fs::path& file,
    const std::vector<std::tuple<std::string, Eigen::Vector3d, Eigen::Vector3d>>& boxes,
    std::size_t drop_triangles = 0) {
  std::ofstream out(file);
  for (const auto& [name, lo, hi] : boxes) {
    const auto corner = [&](int i) {
      return Eigen::Vector3d(i & 4 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                             i & 1 ? hi.z() : lo.z());
    };
    // Quads counter-clockwise from outside, corners numbered x·4 + y·2 + z.
    const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
    out << "solid " << name << "\n";
    std::size_t written = 0;
    for (const auto& q : quads) {
      for (const auto& t : {std::array{q[0], q[1], q[2]}, std::array{q[0], q[2], q[3]}}) {
        if (++written > 12 - drop_triangles) break;
        out << "facet normal 0 0 0\nouter loop\n";
        for (const int i : t) {
          const Eigen::Vector3d p = corner(i);
          out << "vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
        }
        out << "endloop\nendfacet\n";
      }
    }
    out << "endsolid " << name << "\n";
  }
}

// A housing 100 × 80 × 50 mm with an 80 × 60 × 10 mm lid on it, as STL: one planar contact
// inferred from the mesh, millimetres assumed, the lid moved off upward.
TEST(ImportCli, ImportThenPlanAnStlMesh) {
  const fs::path file = work_dir() / "housing_lid.stl";
  write_boxes_stl(file,
                  {{"housing", {0, 0, 0}, {100, 80, 50}}, {"lid", {10, 10, 50}, {90, 70, 60}}});
  const fs::path out = work_dir() / "housing_lid";
  const Result imported = run({"import", file.string(), "--out", out.string(), "--json"});
  ASSERT_EQ(imported.code, kSuccess) << imported.err;
  const nlohmann::json report = nlohmann::json::parse(imported.out);
  EXPECT_EQ(report["format"], "STL");
  EXPECT_EQ(report["file_units"], "");
  EXPECT_DOUBLE_EQ(report["metres_per_file_unit"].get<double>(), 0.001);
  ASSERT_EQ(report["solids"].size(), 2u);
  EXPECT_EQ(report["solids"][1]["mesh_triangles"], 12);
  ASSERT_EQ(report["contacts"].size(), 1u);
  const nlohmann::json& contact = report["contacts"][0];
  EXPECT_EQ(contact["type"], "planar");
  EXPECT_TRUE(contact["from_mesh"].get<bool>());
  EXPECT_NEAR(contact["overlap_area_m2"].get<double>(), 0.0048, 1e-9);
  bool mm_guessed = false;
  for (const auto& g : report["guessed"]) {
    mm_guessed |= g["text"].get<std::string>().find("millimetres assumed") != std::string::npos;
  }
  EXPECT_TRUE(mm_guessed);
  EXPECT_EQ(run({"validate", out.string()}).code, kSuccess);
  const Result planned = run({"plan", out.string(), "--json"});
  ASSERT_EQ(planned.code, kSuccess) << planned.err;
  const nlohmann::json plan = nlohmann::json::parse(planned.out);
  const nlohmann::json& d = plan["disassembly"];
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0]["component"], "lid");
  EXPECT_EQ(d[0]["mp"], "move");

  const Result inches = run(
      {"import", file.string(), "--out", (work_dir() / "in").string(), "--units", "in", "--json"});
  ASSERT_EQ(inches.code, kSuccess) << inches.err;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(inches.out)["metres_per_file_unit"].get<double>(), 0.0254);
}

TEST(ImportCli, BadMeshesExitTwoNamingTheFile) {
  const fs::path words = work_dir() / "words.stl";
  std::ofstream(words) << "this is not a mesh\n";
  const fs::path empty = work_dir() / "empty.obj";
  std::ofstream(empty) << "# nothing but a comment\n";
  const fs::path open = work_dir() / "open.stl";
  write_boxes_stl(open, {{"box", {0, 0, 0}, {10, 10, 10}}}, 1);
  for (const auto& [file, why] :
       {std::pair{words, "not a readable STL file"}, std::pair{empty, "empty scene"},
        std::pair{open, "open mesh, not watertight"}}) {
    const Result r = run({"import", file.string(), "--out", (work_dir() / "bad").string()});
    EXPECT_EQ(r.code, kBadInput) << file;
    EXPECT_THAT(r.err, HasSubstr(file.string())) << file;
    EXPECT_THAT(r.err, HasSubstr(why)) << file << ": " << r.err;
    EXPECT_EQ(r.out, "");
  }
}

}  // namespace
}  // namespace maintbot::cli
