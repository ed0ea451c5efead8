// Sample assemblies written as STEP by OCCT, imported, written as scenarios, loaded back and
// planned: the extracted contacts checked against the dimensions the samples were built with
// (samples.cpp), and the plans against what the geometry allows.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cad_test_support.hpp"
#include "maintbot/planning/task_planner.hpp"

namespace maintbot::cad {
namespace {

using test::count_type;
using test::import_and_load;
using test::measured;
constexpr double kPi = std::numbers::pi;

// Index of the first disassembly step that moves the component.
std::size_t first_step(const model::Assembly& a, const planning::Plan& plan, const std::string& c) {
  const std::size_t i = *a.find_component(c);
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    if (plan.steps[k].component == i) return k;
  }
  return plan.steps.size();
}

const planning::PlanStep& step_of(const model::Assembly& a, const planning::Plan& plan,
                                  const std::string& c) {
  return plan.steps.at(first_step(a, plan, c));
}

// (a) Housing 200 × 100 × 40 mm with four M5 holes 15 mm deep, a 6 mm plate with 5.5 mm
// clearance holes, four M5 screws (16 mm shank, 8.5 × 5 mm head) 10 mm into the housing.
TEST(CadImport, HousingPlateFourScrewsInRealHoles) {
  const auto [result, a, dir] = import_and_load(Sample::kHousingPlate, "housing");
  ASSERT_EQ(a.components().size(), 6u);
  EXPECT_TRUE(a.component(*a.find_component("housing")).is_base());
  EXPECT_EQ(result.report.file_units, "millimetre");
  EXPECT_DOUBLE_EQ(result.report.metres_per_file_unit, 0.001);

  // Exact volumes: the box less four holes; the screw's shank and head.
  const SolidReport& housing = result.report.solids[*a.find_component("housing")];
  EXPECT_NEAR(housing.volume_m3, (200.0 * 100 * 40 - 4 * kPi * 2.5 * 2.5 * 15) * 1e-9, 1e-12);
  EXPECT_NEAR(housing.mass_kg, 7850 * housing.volume_m3, 1e-12);
  const SolidReport& screw = result.report.solids[*a.find_component("screw_1")];
  EXPECT_NEAR(screw.volume_m3, kPi * (2.5 * 2.5 * 16 + 4.25 * 4.25 * 5) * 1e-9, 1e-13);
  // The plate's centre and its inertia about z: the box's ρV(a² + b²)/12 less the four holes'
  // V_h (r²/2 + d²).
  const SolidReport& plate = result.report.solids[*a.find_component("plate")];
  EXPECT_NEAR(plate.centre_of_mass_A.z(), 0.043, 1e-9);
  const double hole = kPi * 2.75 * 2.75 * 6;
  const double Izz_mm5 = 200.0 * 100 * 6 * (200.0 * 200 + 100 * 100) / 12 -
                         4 * hole * (2.75 * 2.75 / 2 + 80.0 * 80 + 35 * 35);
  EXPECT_NEAR(plate.inertia_kg_m2(2, 2), 7850 * Izz_mm5 * 1e-15, 1e-3 * 7850 * Izz_mm5 * 1e-15);

  EXPECT_EQ(count_type(a, model::ContactType::kScrewed), 4u);
  EXPECT_EQ(count_type(a, model::ContactType::kConcentric), 4u);
  EXPECT_EQ(count_type(a, model::ContactType::kPlanar), 5u);
  EXPECT_EQ(count_type(a, model::ContactType::kPoint), 0u);
  for (int s = 1; s <= 4; ++s) {
    const std::string name = "screw_" + std::to_string(s);
    const std::size_t i = *a.find_component(name);
    EXPECT_EQ(a.component(i).kind, model::ComponentKind::kScrew);
    const auto& k = *std::find_if(a.contacts().begin(), a.contacts().end(), [&](const auto& c) {
      return c.type == model::ContactType::kScrewed && c.component_a == i;
    });
    EXPECT_EQ(a.component(k.component_b).name, "housing");
    EXPECT_DOUBLE_EQ(k.pitch, 0.0008);          // ISO 261 coarse M5
    EXPECT_NEAR(k.thread_length, 0.010, 1e-9);  // shank 30..46 mm, hole 25..40 mm
    // Out of the thread, towards the head.
    EXPECT_NEAR(a.feature_direction_W(i, k.feature_a).z(), 1.0, 1e-12);
    EXPECT_NEAR(measured(result, name + "_plate_axis").clearance_m, 0.00025, 1e-9);
    EXPECT_NEAR(measured(result, name + "_plate_axis").axial_overlap_m, 0.006, 1e-9);
    // The head's annulus on the plate, outside the 2.75 mm hole: π (4.25² − 2.75²).
    EXPECT_NEAR(measured(result, "plate_" + name + "_plane").overlap_area_m2,
                kPi * (4.25 * 4.25 - 2.75 * 2.75) * 1e-6, 0.02 * 33e-6);
  }
  // The plate on the housing: 200 × 100 less the four clearance holes, within the quadrature's
  // resolution (a 40 × 40 grid on the face: 1 %).
  EXPECT_NEAR(measured(result, "housing_plate_plane").overlap_area_m2,
              (20000 - 4 * kPi * 2.75 * 2.75) * 1e-6, 0.01 * 0.02);
  EXPECT_NEAR(std::abs(measured(result, "housing_plate_plane").direction_A.z()), 1.0, 1e-12);

  // The plan: every screw twisted out (screwdriver, +z) before the plate moves.
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  const std::size_t plate_step = first_step(a, plan.disassembly, "plate");
  ASSERT_LT(plate_step, plan.disassembly.steps.size());
  for (int s = 1; s <= 4; ++s) {
    const std::string name = "screw_" + std::to_string(s);
    EXPECT_LT(first_step(a, plan.disassembly, name), plate_step);
    const planning::PlanStep& twist = step_of(a, plan.disassembly, name);
    EXPECT_EQ(twist.mp, planning::Mp::kTwist);
    EXPECT_EQ(twist.tool, model::ToolKind::kScrewdriver);
    EXPECT_NEAR(twist.direction_W.z(), 1.0, 1e-9);
  }
  EXPECT_EQ(plan.disassembly.steps.size(), 10u);  // 4 × (twist, put) + plate (move, put)
}

// (b) A shaft along x (r 10, 200 mm, a collar r 15 at x 80..90), a gear (r 30, bore r 10)
// against the collar, a retaining ring (r 15, bore r 10) against the gear; lifted 30 mm.
TEST(CadImport, ShaftAlongXWithGearAndRetainingRing) {
  const auto [result, a, dir] = import_and_load(Sample::kShaftGear, "shaft");
  ASSERT_EQ(a.components().size(), 3u);
  EXPECT_TRUE(a.component(*a.find_component("shaft")).is_base());
  // The shaft's centre: its cylinder and collar weighted by volume, on the lifted axis.
  const SolidReport& shaft = result.report.solids[*a.find_component("shaft")];
  const double v_shaft = kPi * 100 * 200, v_collar = kPi * (225 - 100) * 10;
  EXPECT_NEAR(shaft.centre_of_mass_A.x(),
              1e-3 * (v_shaft * 100 + v_collar * 85) / (v_shaft + v_collar), 1e-8);
  EXPECT_NEAR(shaft.centre_of_mass_A.z(), 0.030, 1e-9);

  EXPECT_EQ(count_type(a, model::ContactType::kConcentric), 2u);
  EXPECT_EQ(count_type(a, model::ContactType::kPlanar), 2u);
  EXPECT_EQ(count_type(a, model::ContactType::kScrewed), 0u);
  const ContactReport& gear = measured(result, "shaft_gear_axis");
  EXPECT_NEAR(gear.clearance_m, 0.0, 1e-9);
  EXPECT_NEAR(gear.axial_overlap_m, 0.015, 1e-9);
  EXPECT_NEAR(std::abs(gear.direction_A.x()), 1.0, 1e-12);
  const ContactReport& ring = measured(result, "shaft_retaining_ring_axis");
  EXPECT_NEAR(ring.axial_overlap_m, 0.007, 1e-9);
  // Collar against gear and gear against ring: annuli π (15² − 10²) mm², normals along x.
  for (const char* c : {"shaft_gear_plane", "gear_retaining_ring_plane"}) {
    EXPECT_NEAR(measured(result, c).overlap_area_m2, kPi * 125e-6, 0.02 * kPi * 125e-6) << c;
    EXPECT_NEAR(std::abs(measured(result, c).direction_A.x()), 1.0, 1e-12) << c;
  }
  // The ring comes off first, along +x (the collar side is blocked), then the gear.
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  EXPECT_LT(first_step(a, plan.disassembly, "retaining_ring"),
            first_step(a, plan.disassembly, "gear"));
  for (const char* c : {"retaining_ring", "gear"}) {
    const planning::PlanStep& s = step_of(a, plan.disassembly, c);
    EXPECT_EQ(s.mp, planning::Mp::kPull) << c;
    EXPECT_NEAR(s.direction_W.x(), 1.0, 1e-9) << c;
  }
}

// (c) A bracket (8 mm) on a base plate (10 mm), an M8 hexagon bolt through 9 mm holes in both,
// its nut (13 mm across flats, 6.5 mm) under the base plate.
TEST(CadImport, BracketFastenedWithBoltAndNut) {
  const auto [result, a, dir] = import_and_load(Sample::kBracketBoltNut, "bracket");
  ASSERT_EQ(a.components().size(), 4u);
  EXPECT_TRUE(a.component(*a.find_component("base_plate")).is_base());
  const std::size_t nut = *a.find_component("nut"), bolt = *a.find_component("bolt");
  EXPECT_EQ(a.component(nut).kind, model::ComponentKind::kScrew);
  EXPECT_EQ(a.component(bolt).kind, model::ComponentKind::kScrew);
  ASSERT_EQ(count_type(a, model::ContactType::kScrewed), 1u);
  const model::Contact& thread =
      *std::find_if(a.contacts().begin(), a.contacts().end(),
                    [](const auto& c) { return c.type == model::ContactType::kScrewed; });
  EXPECT_EQ(thread.component_a, nut);  // the nut turns on the bolt
  EXPECT_EQ(thread.component_b, bolt);
  EXPECT_DOUBLE_EQ(thread.pitch, 0.00125);          // ISO 261 coarse M8 (the name says M8)
  EXPECT_NEAR(thread.thread_length, 0.0065, 1e-9);  // the nut's height
  EXPECT_NEAR(a.feature_direction_W(nut, thread.feature_a).z(), -1.0, 1e-12);  // towards the tip
  EXPECT_EQ(count_type(a, model::ContactType::kConcentric), 2u);
  EXPECT_NEAR(measured(result, "bolt_base_plate_axis").clearance_m, 0.0005, 1e-9);
  EXPECT_NEAR(measured(result, "bolt_bracket_axis").axial_overlap_m, 0.008, 1e-9);
  // The nut's face on the base plate: the hexagon (√3/2 · 13²) less the 9 mm hole.
  EXPECT_NEAR(measured(result, "base_plate_nut_plane").overlap_area_m2,
              (std::sqrt(3.0) / 2 * 169 - kPi * 4.5 * 4.5) * 1e-6, 0.02 * 83e-6);

  // Nut twisted off (down), bolt pulled up, then the bracket.
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  const planning::PlanStep& twist = step_of(a, plan.disassembly, "nut");
  EXPECT_EQ(twist.mp, planning::Mp::kTwist);
  EXPECT_NEAR(twist.direction_W.z(), -1.0, 1e-9);
  EXPECT_LT(first_step(a, plan.disassembly, "nut"), first_step(a, plan.disassembly, "bolt"));
  EXPECT_LT(first_step(a, plan.disassembly, "bolt"), first_step(a, plan.disassembly, "bracket"));
  EXPECT_EQ(step_of(a, plan.disassembly, "bolt").mp, planning::Mp::kPull);
  EXPECT_NEAR(step_of(a, plan.disassembly, "bolt").direction_W.z(), 1.0, 1e-9);
  // The report says the nut's tool is a guess.
  EXPECT_TRUE(std::any_of(result.report.guessed.begin(), result.report.guessed.end(),
                          [](const ReportItem& i) {
                            return i.subject == "nut" && i.text.find("socket") != std::string::npos;
                          }));
}

// (d) The housing of (a) as a converter writes it: every face a B-spline surface, lengths in
// inches, the screws two sub-assemblies' instances all named "1001".
TEST(CadImport, BsplineInchFileWithRepeatedNumberNames) {
  const auto [result, a, dir] = import_and_load(Sample::kConvertedHousing, "converted");
  const auto [plain, plain_a, plain_dir] = import_and_load(Sample::kHousingPlate, "housing");
  EXPECT_EQ(result.report.file_units, "INCH");
  EXPECT_DOUBLE_EQ(result.report.metres_per_file_unit, 0.0254);
  std::vector<std::string> names;
  for (const model::Component& c : a.components()) names.push_back(c.name);
  EXPECT_THAT(names, ::testing::UnorderedElementsAre("housing", "plate", "1001_3_1", "1001_3_2",
                                                     "1001_4_1", "1001_4_2"));
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const SolidReport& s = result.report.solids[i];
    EXPECT_GT(s.bspline_planes, 0) << s.component;
    EXPECT_GT(s.bspline_cylinders, 0) << s.component;
    EXPECT_LT(s.worst_cylinder_fit_m, 1e-6) << s.component;
    // The same solids as the analytic file's (GProp integrates B-splines to within 1 %).
    const std::size_t j = i < 2 ? i : *plain_a.find_component("screw_1");
    EXPECT_NEAR(s.volume_m3, plain.report.solids[j].volume_m3,
                0.01 * plain.report.solids[j].volume_m3);
  }
  // Screws named only by number, found by shape: the same contacts as the analytic file.
  for (const char* s : {"1001_3_1", "1001_3_2", "1001_4_1", "1001_4_2"}) {
    EXPECT_EQ(a.component(*a.find_component(s)).kind, model::ComponentKind::kScrew) << s;
  }
  for (const model::ContactType t : {model::ContactType::kScrewed, model::ContactType::kConcentric,
                                     model::ContactType::kPlanar, model::ContactType::kPoint}) {
    EXPECT_EQ(count_type(a, t), count_type(plain_a, t)) << model::to_string(t);
  }
  for (const model::Contact& k : a.contacts()) {
    if (k.type != model::ContactType::kScrewed) continue;
    EXPECT_DOUBLE_EQ(k.pitch, 0.0008);
    EXPECT_NEAR(k.thread_length, 0.010, 1e-7);
  }
  EXPECT_NEAR(measured(result, "housing_plate_plane").overlap_area_m2,
              measured(plain, "housing_plate_plane").overlap_area_m2, 0.01 * 0.02);
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  for (const char* s : {"1001_3_1", "1001_3_2", "1001_4_1", "1001_4_2"}) {
    EXPECT_LT(first_step(a, plan.disassembly, s), first_step(a, plan.disassembly, "plate")) << s;
    EXPECT_EQ(step_of(a, plan.disassembly, s).mp, planning::Mp::kTwist) << s;
  }
}

}  // namespace
}  // namespace maintbot::cad
