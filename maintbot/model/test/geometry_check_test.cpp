// The geometric checks of issue 19, item 6: each figure below is the displacement the test puts
// into an otherwise touching model, so the measured gap, offset or length must be that figure.
#include "maintbot/model/geometry_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "maintbot/model/loader.hpp"

namespace maintbot::model {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kTol = GeometryTolerances{}.distance;

Feature feature(const char* name, FeatureType type, const Vector3& p_CF, const Vector3& n_C) {
  Feature f;
  f.name = name;
  f.type = type;
  f.p_CF = p_CF;
  f.n_C = n_C;
  return f;
}

// A 100 mm cube with a 10 mm lid lying on its top (z = 0.05 m), in code as generators build it.
AssemblyData lid_on_base() {
  AssemblyData d;
  d.name = "lid_on_base";
  Component base;
  base.name = "base";
  base.kind = ComponentKind::kBase;
  base.mass = 1.0;
  base.shape.box_size = Vector3(0.1, 0.1, 0.1);
  base.features.push_back(
      feature("top", FeatureType::kPlane, Vector3(0, 0, 0.05), Vector3::UnitZ()));
  Component lid;
  lid.name = "lid";
  lid.kind = ComponentKind::kCover;
  lid.mass = 0.1;
  lid.shape.box_size = Vector3(0.1, 0.1, 0.01);
  lid.X_AC.translation() = Vector3(0, 0, 0.055);
  lid.X_WS = Pose::Identity();
  lid.features.push_back(
      feature("bottom", FeatureType::kPlane, Vector3(0, 0, -0.005), -Vector3::UnitZ()));
  d.components = {base, lid};
  Contact k;
  k.name = "lid_on_base";
  k.type = ContactType::kPlanar;
  k.component_a = 1;
  k.component_b = 0;
  d.contacts = {k};
  return d;
}

fs::path corpus(const std::string& name) {
  return fs::path(MAINTBOT_TEST_DATA_DIR) / (name + ".yaml");
}

fs::path scenario(const std::string& name) {
  return fs::path(MAINTBOT_SOURCE_DIR) / "scenarios" / name / "assembly.yaml";
}

GeometryIssue only_issue(const Assembly& a) {
  const std::vector<GeometryIssue> issues = check_geometry(a);
  EXPECT_EQ(issues.size(), 1u);
  return issues.empty() ? GeometryIssue{} : issues.front();
}

// --- The three cases of the issue, from files: located at the contact, with the figures -------

TEST(GeometryCheck, CoverTenMillimetresAboveItsGasketIsAGapAtTheContactsLine) {
  const fs::path file = corpus("cover_above_gasket");
  const GeometryIssue issue = only_issue(load_assembly(file, GeometryPolicy::kLenient));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kPlanesApart);
  EXPECT_EQ(issue.contact, "cover_on_gasket");
  EXPECT_EQ(issue.where.line, 29u);
  EXPECT_EQ(issue.where.column, 5u);
  // Cover bottom at 0.015 - 0.003 = 0.012 m, gasket top at 0.001 + 0.001 = 0.002 m.
  EXPECT_NEAR(issue.measured, 0.010, 1e-12);
  EXPECT_EQ(issue.limit, kTol);
  EXPECT_THAT(issue.message, HasSubstr("'cover' and 'gasket'"));
  EXPECT_THAT(issue.message, HasSubstr("10.000 mm apart"));
  EXPECT_THAT(issue.message, HasSubstr("tolerance 0.500 mm"));
}

TEST(GeometryCheck, ScrewFiveMillimetresOffItsHolesAxisIsAnOffset) {
  const GeometryIssue issue =
      only_issue(load_assembly(corpus("screw_off_axis"), GeometryPolicy::kLenient));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kAxesOffset);
  EXPECT_EQ(issue.where.line, 22u);
  EXPECT_NEAR(issue.measured, 0.005, 1e-12);  // screw at x = 5 mm, the hole's axis at x = 0
  EXPECT_THAT(issue.message, HasSubstr("'screw.shaft' is 5.000 mm off the axis of 'block.thread'"));
}

TEST(GeometryCheck, HalfAMetreOfThreadOnA26MillimetreScrewIsTooLong) {
  const GeometryIssue issue =
      only_issue(load_assembly(corpus("thread_longer_than_screw"), GeometryPolicy::kLenient));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kThreadTooLong);
  EXPECT_EQ(issue.where.line, 20u);
  EXPECT_DOUBLE_EQ(issue.measured, 0.5);
  EXPECT_NEAR(issue.limit, 0.026, 1e-12);  // the screw's cylinder length, shorter than the block
  EXPECT_THAT(issue.message, HasSubstr("thread_length 500.000 mm is longer than screw 'screw'"));
  EXPECT_THAT(issue.message, HasSubstr("(26.000 mm; tolerance 0.500 mm)"));
}

TEST(GeometryCheck, StrictLoadingThrowsTheFirstIssueAtItsLineAndColumn) {
  const fs::path file = corpus("cover_above_gasket");
  try {
    (void)load_assembly(file);
    FAIL() << "a 10 mm gap loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 29u);
    EXPECT_EQ(e.where().column, 5u);
    EXPECT_EQ(e.subject(), "cover_on_gasket");
    EXPECT_THAT(e.what(),
                ::testing::StartsWith(file.string() + ":29:5: contact 'cover_on_gasket'"));
  }
}

// --- Each relation, built in code -----------------------------------------------------------

TEST(GeometryCheck, TouchingLidPassesAndTheToleranceIsHalfAMillimetre) {
  EXPECT_TRUE(check_geometry(Assembly(lid_on_base())).empty());
  AssemblyData d = lid_on_base();
  d.components[1].X_AC.translation().z() += 0.0004;  // within 0.5 mm
  EXPECT_TRUE(check_geometry(Assembly(d)).empty());
  d.components[1].X_AC.translation().z() += 0.0002;  // 0.6 mm
  const GeometryIssue issue = only_issue(Assembly(d));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kPlanesApart);
  EXPECT_NEAR(issue.measured, 0.0006, 1e-12);
}

TEST(GeometryCheck, LidSunkTwoMillimetresIntoItsBaseInterpenetrates) {
  AssemblyData d = lid_on_base();
  d.components[1].X_AC.translation().z() -= 0.002;
  const GeometryIssue issue = only_issue(Assembly(d));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kPlanesPenetrate);
  EXPECT_NEAR(issue.measured, 0.002, 1e-12);
  EXPECT_THAT(issue.message, HasSubstr("interpenetrate by 2.000 mm"));
}

TEST(GeometryCheck, PlaneFeatureAwayFromItsShapeIsOffShape) {
  // The planes coincide, but the lid's box floats 10 mm above its own bottom face.
  AssemblyData d = lid_on_base();
  d.components[1].X_AC.translation().z() += 0.010;
  d.components[1].features[0].p_CF.z() -= 0.010;
  const GeometryIssue issue = only_issue(Assembly(d));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kFeatureOffShape);
  EXPECT_NEAR(issue.measured, 0.010, 1e-12);  // 0.015 below the centre, the box reaches 0.005
  EXPECT_THAT(issue.message, HasSubstr("plane 'lid.bottom' lies 10.000 mm outside the box"));
}

TEST(GeometryCheck, CoincidentPlanesOfShapesSideBySideDoNotTouch) {
  // The lid slid 0.3 m sideways: its bottom is still in the base's top plane.
  AssemblyData d = lid_on_base();
  d.components[1].X_AC.translation().x() += 0.3;
  const GeometryIssue issue = only_issue(Assembly(d));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kShapesApart);
  EXPECT_NEAR(issue.measured, 0.2, 1e-12);  // 0.3 between centres less two half-widths of 0.05
}

TEST(GeometryCheck, PegOneMillimetreOffItsBoreIsNotCoaxial) {
  AssemblyData d = load_assembly(scenario("peg_in_hole")).data();
  const std::size_t peg = 1;
  ASSERT_EQ(d.components[peg].name, "peg");
  d.components[peg].X_AC.translation().x() += 0.001;
  const std::vector<GeometryIssue> issues = check_geometry(Assembly(d));
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].kind, GeometryIssueKind::kAxesOffset);
  EXPECT_EQ(issues[0].contact, "peg_in_bore");
  EXPECT_NEAR(issues[0].measured, 0.001, 1e-12);
  EXPECT_THAT(issues[0].message, HasSubstr("1.000 mm apart, not coaxial"));
}

TEST(GeometryCheck, PointContactOffItsPlaneIsMeasuredAlongTheNormal) {
  AssemblyData d = lid_on_base();
  d.components[1].features.push_back(
      feature("corner", FeatureType::kPoint, Vector3(0.05, 0.05, -0.005), -Vector3::UnitZ()));
  d.contacts[0].type = ContactType::kPoint;
  d.contacts[0].feature_a = 1;
  EXPECT_TRUE(check_geometry(Assembly(d)).empty());
  d.components[1].X_AC.translation().z() += 0.003;
  const GeometryIssue issue = only_issue(Assembly(d));
  EXPECT_EQ(issue.kind, GeometryIssueKind::kPointOffFeature);
  EXPECT_NEAR(issue.measured, 0.003, 1e-12);
}

TEST(GeometryCheck, StrictMessageCountsTheOtherErrors) {
  AssemblyData d = lid_on_base();
  d.components[1].X_AC.translation().z() += 0.010;
  Contact second = d.contacts[0];
  second.name = "again";
  d.contacts.push_back(second);
  try {
    require_geometry(Assembly(d));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "lid_on_base");
    EXPECT_THAT(e.message(), HasSubstr("(and 1 more geometric error)"));
  }
}

// --- Every shipped model passes ---------------------------------------------------------------

TEST(GeometryCheck, EveryShippedScenarioTouchesWhereItsContactsSay) {
  std::size_t scenarios = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MAINTBOT_SOURCE_DIR) / "scenarios")) {
    const fs::path file = entry.path() / "assembly.yaml";
    if (!fs::is_regular_file(file)) continue;
    ++scenarios;
    const Assembly a = load_assembly(file, GeometryPolicy::kLenient);
    for (const GeometryIssue& issue : check_geometry(a)) ADD_FAILURE() << issue.located();
  }
  EXPECT_GE(scenarios, 5u);  // peg_in_hole, panel, cooling_lubricant, valve, shaft_gear
}

TEST(GeometryCheck, ThePlannersInterlockedTestModelTouches) {
  const fs::path file = fs::path(MAINTBOT_SOURCE_DIR) / "maintbot" / "planning" / "test" / "data" /
                        "interlocked.yaml";
  for (const GeometryIssue& issue : check_geometry(load_assembly(file, GeometryPolicy::kLenient))) {
    ADD_FAILURE() << issue.located();
  }
}

}  // namespace
}  // namespace maintbot::model
