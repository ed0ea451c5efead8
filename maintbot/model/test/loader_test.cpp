#include "maintbot/model/loader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "maintbot/model/summary.hpp"

#include <fmt/format.h>

namespace maintbot::model {
namespace {

namespace fs = std::filesystem;

fs::path scenario(const std::string& name) {
  return fs::path(MAINTBOT_SOURCE_DIR) / "scenarios" / name / "assembly.yaml";
}

// --- Round trips of the four scenarios (paper section VII) ---------------------------------

TEST(Scenarios, AllFourLoadWithTheirComponentsContactsAndTools) {
  struct Expected {
    const char* name;
    std::size_t components, contacts;
  };
  for (const Expected& e : {Expected{"peg_in_hole", 2, 2}, Expected{"panel", 4, 7},
                            Expected{"cooling_lubricant", 2, 2}, Expected{"valve", 5, 9}}) {
    const Assembly a = load_assembly(scenario(e.name));
    EXPECT_EQ(a.name(), e.name);
    EXPECT_EQ(a.components().size(), e.components) << e.name;
    EXPECT_EQ(a.contacts().size(), e.contacts) << e.name;
    EXPECT_TRUE(a.find_tool(ToolKind::kGripper).has_value()) << e.name;
    EXPECT_TRUE(a.find_tool(ToolKind::kScrewdriver).has_value()) << e.name;
    // Every removable component has a storage pose and four servoing markers.
    for (const Component& c : a.components()) {
      if (c.is_base()) continue;
      EXPECT_TRUE(c.X_WS.has_value()) << c.name;
      EXPECT_EQ(c.markers_C.size(), 4u) << c.name;
    }
  }
}

TEST(Scenarios, ValveHasTheApplicationsDimensionsInMetres) {
  const Assembly a = load_assembly(scenario("valve"));
  const auto screw = a.find_component("screw_1");
  ASSERT_TRUE(screw);
  const Component& s = a.component(*screw);
  EXPECT_EQ(s.kind, ComponentKind::kScrew);
  // M4 x 0.7: the thread contact carries the pitch; 8 mm engaged.
  const auto& contacts = a.contacts_of(*screw);
  bool found_thread = false;
  for (std::size_t k : contacts) {
    const Contact& c = a.contact(k);
    if (c.type != ContactType::kScrewed) continue;
    found_thread = true;
    EXPECT_DOUBLE_EQ(c.pitch, 0.0007);
    EXPECT_DOUBLE_EQ(c.thread_length, 0.008);
    EXPECT_EQ(a.component(c.other(*screw)).name, "manifold");
  }
  EXPECT_TRUE(found_thread);
  // Screw head bottom lies on the valve top: both at z = 0.090 m in the world.
  const std::size_t valve = *a.find_component("valve");
  const Vector3 head = a.feature_point_W(*screw, *s.find_feature("head_bottom"));
  const Vector3 top = a.feature_point_W(valve, *a.component(valve).find_feature("top"));
  EXPECT_NEAR(head.z(), 0.090, 1e-12);
  EXPECT_NEAR(top.z(), 0.090, 1e-12);
  // The assembly frame puts the work piece 0.45 m in front of the robot.
  EXPECT_NEAR(a.X_WC(valve).translation().x(), 0.45, 1e-12);
}

TEST(Scenarios, PegClearanceIsSubMillimetre) {
  const Assembly a = load_assembly(scenario("peg_in_hole"));
  const Component& peg = a.component(*a.find_component("peg"));
  const Component& block = a.component(*a.find_component("block"));
  const double clearance = 2.0 * (block.features[*block.find_feature("hole")].radius -
                                  peg.features[*peg.find_feature("shaft")].radius);
  EXPECT_GT(clearance, 0.0);
  EXPECT_LT(clearance, 0.001);
  EXPECT_NEAR(clearance, 0.0004, 1e-12);
}

TEST(Scenarios, CongruentPlanesInEveryScenarioFaceEachOther) {
  for (const char* name : {"peg_in_hole", "panel", "cooling_lubricant", "valve"}) {
    const Assembly a = load_assembly(scenario(name));
    for (const Contact& k : a.contacts()) {
      if (k.type != ContactType::kPlanar) continue;
      const Vector3 pa = a.feature_point_W(k.component_a, k.feature_a);
      const Vector3 pb = a.feature_point_W(k.component_b, k.feature_b);
      const Vector3 nb = a.feature_direction_W(k.component_b, k.feature_b);
      // Coplanar within 1 µm: the planes touch, they do not just point the right way.
      EXPECT_NEAR((pa - pb).dot(nb), 0.0, 1e-6) << name << " " << k.name;
    }
  }
}

TEST(Scenarios, SummaryNamesEveryComponent) {
  const Assembly a = load_assembly(scenario("valve"));
  const std::string text = summarize(a);
  for (const Component& c : a.components()) EXPECT_THAT(text, ::testing::HasSubstr(c.name));
  EXPECT_THAT(text, ::testing::HasSubstr("pitch 0.70 mm"));
  // Masses below a kilogram in grams: the 8 g screws kept their figure, the 3 kg manifold in kg.
  EXPECT_THAT(text, ::testing::HasSubstr(" 8.0 g  cylinder"));
  EXPECT_THAT(text, ::testing::HasSubstr(" 3.000 kg  box"));
  EXPECT_THAT(text, ::testing::Not(::testing::HasSubstr("0.008 kg")));
}

TEST(Loader, StringRoundTripMatchesFile) {
  std::ifstream in(scenario("panel"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Assembly from_string = load_assembly_from_string(text, "panel.yaml");
  const Assembly from_file = load_assembly(scenario("panel"));
  ASSERT_EQ(from_string.components().size(), from_file.components().size());
  for (std::size_t i = 0; i < from_file.components().size(); ++i) {
    EXPECT_TRUE(from_string.X_WC(i).isApprox(from_file.X_WC(i)));
  }
}

TEST(Loader, DirectionsAreNormalizedAndDegreesConverted) {
  const Assembly a = load_assembly_from_string(R"(
name: t
components:
  - name: base
    kind: base
    mass: 1
    pose: {rpy_deg: [0, 0, 90]}
    shape: {type: box, size: [0.1, 0.1, 0.1]}
    features: [{name: top, type: plane, normal: [0, 0, 5]}]
)",
                                               "t.yaml");
  EXPECT_NEAR(a.component(0).features[0].n_C.norm(), 1.0, 1e-15);
  // yaw of 90 degrees turns the component's x-axis onto the world's y-axis.
  EXPECT_NEAR((a.X_WC(0).linear() * Vector3::UnitX() - Vector3::UnitY()).norm(), 0.0, 1e-12);
}

TEST(Loader, LargeFiniteValuesAreNotMistakenForNonFinite) {
  // Each value is finite and positive, so each passes the loader's own checks; each pair sums to
  // above DBL_MAX (1.8e308). The model's validation once summed them and refused the file with a
  // misleading error, for the camera without a line and column. (Lenient: a 1e308 m thread is
  // longer than its 1 m screw, which the geometric checks would refuse.)
  const Assembly a = load_assembly_from_string(R"(
name: t
camera: {fx: 1.0e308, fy: 1.0e308}
uncertainty: {position_m: 1.79e308, rotation_deg: 5.0e307}
tools:
  - {name: g, kind: gripper, rack_pose: {}, mass: 0, max_opening: 1.0e308, grip_force_N: 1.0e308}
components:
  - {name: b, kind: base, mass: 1, shape: {type: box, size: [1, 1, 1]},
     features: [{name: h, type: axis, direction: [0, 0, 1]}]}
  - {name: s, kind: screw, mass: 1, shape: {type: box, size: [1, 1, 1]}, storage: {},
     features: [{name: a, type: axis, direction: [0, 0, -1]}]}
contacts:
  - {name: k, type: screwed, a: s.a, b: b.h, pitch: 1.0e308, thread_length: 1.0e308}
)",
                                               "t.yaml", GeometryPolicy::kLenient);
  EXPECT_EQ(a.camera().intrinsics.fx, 1.0e308);
  EXPECT_EQ(a.contacts().at(0).thread_length, 1.0e308);
}

// --- Malformed inputs: each corpus file says on its first line where and what the error is ---

struct Expectation {
  std::size_t line = 0;
  std::size_t column = 0;
  std::string text;
};

Expectation read_expectation(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  static const std::regex kPattern(R"(# expect: (\d+):(\d+): (.*))");
  std::smatch m;
  if (!std::regex_match(first, m, kPattern)) return {};
  return {std::stoul(m[1]), std::stoul(m[2]), m[3]};
}

class MalformedInput : public ::testing::TestWithParam<std::string> {};

TEST_P(MalformedInput, ReportsFileLineColumnAndCause) {
  const fs::path file = fs::path(MAINTBOT_TEST_DATA_DIR) / (GetParam() + ".yaml");
  const Expectation expected = read_expectation(file);
  ASSERT_GT(expected.line, 0u) << file << " lacks its '# expect: line:col: text' header";
  try {
    (void)load_assembly(file);
    FAIL() << file << " loaded without an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, file.string());
    EXPECT_EQ(e.where().line, expected.line) << e.what();
    EXPECT_EQ(e.where().column, expected.column) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr(expected.text));
    EXPECT_THAT(e.what(), ::testing::StartsWith(fmt::format("{}:{}:{}: ", file.string(),
                                                            expected.line, expected.column)));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, MalformedInput,
    ::testing::Values(
        "syntax_error", "unknown_key", "missing_field", "wrong_type", "duplicate_name",
        "missing_component", "missing_feature", "zero_normal", "nonfinite_axis", "negative_mass",
        "negative_pitch", "empty", "unknown_enum", "not_congruent", "missing_storage",
        "top_level_list", "wrong_feature_for_contact",
        // Every other loader and validation error message (issue 9, "Bad input").
        "box_size_not_positive", "camera_width_zero", "components_not_a_list",
        "concentric_not_parallel", "cylinder_without_radius", "direction_on_plane",
        "duplicate_contact", "duplicate_feature", "duplicate_tool", "empty_component_name",
        "empty_components", "gripper_without_force", "missing_components", "missing_name",
        "name_not_a_string", "negative_retention_force", "negative_uncertainty", "normal_on_axis",
        "pitch_on_planar", "point_contact_between_planes", "radius_on_plane", "ref_without_dot",
        "rpy_two_numbers", "screwdriver_without_torque", "self_contact", "too_few_markers",
        "unknown_tool_kind", "rpy_out_of_range", "huge_direction", "chamfer_without_radius",
        "chamfer_too_large", "gripper_torque_not_positive",
        // The geometric checks (issue 19, item 6; geometry_check.hpp).
        "cover_above_gasket", "screw_off_axis", "thread_longer_than_screw"));

TEST(MalformedInput, EveryCorpusFileIsInTheParameterList) {
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(MAINTBOT_TEST_DATA_DIR)) {
    if (entry.path().extension() == ".yaml") ++files;
  }
  EXPECT_EQ(files, 52u) << "add new corpus files to INSTANTIATE_TEST_SUITE_P above";
}

TEST(Loader, MissingFileIsAnInputErrorNamingIt) {
  try {
    (void)load_assembly("/nonexistent/assembly.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/assembly.yaml: cannot read"));
  }
}

TEST(Loader, ResolvesScenarioNamesFoldersAndFiles) {
  const std::vector<fs::path> dirs{fs::path(MAINTBOT_SOURCE_DIR) / "scenarios"};
  EXPECT_EQ(resolve_scenario("valve", dirs), scenario("valve"));
  EXPECT_EQ(resolve_scenario(scenario("valve").parent_path().string(), dirs), scenario("valve"));
  EXPECT_EQ(resolve_scenario(scenario("valve").string(), dirs), scenario("valve"));
  EXPECT_THROW((void)resolve_scenario("no_such_scenario", dirs), InputError);
}

}  // namespace
}  // namespace maintbot::model
