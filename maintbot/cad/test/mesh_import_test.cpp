// Meshes the tests write (mesh_samples.hpp) as STL, OBJ and glTF, imported, written as scenarios,
// loaded back and planned: planar contacts from merged coplanar triangles, concentric contacts
// from cylinders fitted to facets, checked against the dimensions the meshes were made with at
// several resolutions; and what the mesh import refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "cad_test_support.hpp"
#include "maintbot/planning/task_planner.hpp"
#include "mesh_samples.hpp"

namespace maintbot::cad {
namespace {

using test::count_type;
using test::import_error;
using test::measured;
using test::Mesh;
using test::temp_dir;
using test::text_file;
using ::testing::HasSubstr;

enum class Format { kStl, kObj, kGltf, kGlb };

std::filesystem::path write_mesh(const std::string& name, Format format,
                                 const std::vector<Mesh>& meshes) {
  const char* ext = format == Format::kStl   ? ".stl"
                    : format == Format::kObj ? ".obj"
                    : format == Format::kGlb ? ".glb"
                                             : ".gltf";
  const std::filesystem::path file = temp_dir() / (name + ext);
  if (format == Format::kStl) test::write_stl(file, meshes);
  if (format == Format::kObj) test::write_obj(file, meshes);
  if (format == Format::kGltf) test::write_gltf(file, meshes);
  if (format == Format::kGlb) test::write_glb(file, meshes);
  return file;
}

struct Loaded {
  ImportResult result;
  model::Assembly assembly;
};

Loaded import_mesh(const std::filesystem::path& file, const ImportOptions& options = {}) {
  ImportResult result = import_cad(file, options);
  const ScenarioFiles files =
      write_scenario(result, temp_dir() / (file.filename().string() + "_scenario"));
  model::Assembly assembly = model::load_assembly(files.assembly);
  return {std::move(result), std::move(assembly)};
}

bool has_item(const std::vector<ReportItem>& items, const std::string& text) {
  return std::any_of(items.begin(), items.end(),
                     [&](const ReportItem& i) { return i.text.find(text) != std::string::npos; });
}

const planning::PlanStep& step_of(const model::Assembly& a, const planning::Plan& plan,
                                  const std::string& c) {
  const std::size_t i = *a.find_component(c);
  for (const planning::PlanStep& s : plan.steps) {
    if (s.component == i) return s;
  }
  throw std::runtime_error("no step for " + c);
}

// A housing 100 × 80 × 50 mm and a lid 80 × 60 × 10 mm centred on it, every face of both cut into
// k × k squares (2 k² triangles): the lid's bottom lies on the housing's top, 80 × 60 = 4800 mm²,
// and nothing else touches. Same in STL and OBJ (mm) and glTF and GLB (metres, +Y up).
class CadMeshHousingLid : public ::testing::TestWithParam<std::tuple<Format, int>> {};

TEST_P(CadMeshHousingLid, PlanarContactFoundAndLidLiftedOff) {
  const auto [format, k] = GetParam();
  const std::vector<Mesh> meshes{test::box("housing", {0, 0, 0}, {100, 80, 50}, k),
                                 test::box("lid", {10, 10, 50}, {90, 70, 60}, k)};
  const auto [r, a] = import_mesh(write_mesh(
      "housing_lid_" + std::to_string(static_cast<int>(format)) + "_" + std::to_string(k), format,
      meshes));
  ASSERT_EQ(a.components().size(), 2u);
  EXPECT_EQ(r.report.format, format == Format::kStl   ? "STL"
                             : format == Format::kObj ? "OBJ"
                                                      : "glTF");
  EXPECT_TRUE(a.component(*a.find_component("housing")).is_base());
  const SolidReport& housing = r.report.solids[*a.find_component("housing")];
  const SolidReport& lid = r.report.solids[*a.find_component("lid")];
  // The polyhedra's exact volumes; float coordinates (and glTF's metres) keep 1e-6.
  EXPECT_NEAR(housing.volume_m3, 100.0 * 80 * 50 * 1e-9, 1e-6 * 4e-4);
  EXPECT_NEAR(lid.volume_m3, 80.0 * 60 * 10 * 1e-9, 1e-6 * 4.8e-5);
  EXPECT_EQ(lid.mesh_triangles, 12 * k * k);
  EXPECT_EQ(lid.mesh_cylinders, 0);
  EXPECT_NEAR(lid.centre_of_mass_A.z(), 0.055, 1e-8);

  ASSERT_EQ(a.contacts().size(), 1u);
  EXPECT_EQ(count_type(a, model::ContactType::kPlanar), 1u);
  const ContactReport& c = measured(r, "housing_lid_plane");
  EXPECT_TRUE(c.from_mesh);
  EXPECT_LT(c.fit_residual_m, 1e-9);          // flat to float precision
  EXPECT_NEAR(c.direction_A.z(), 1.0, 1e-9);  // the housing's top faces up
  // The lid's bottom, a rectangle, lies wholly in the housing's top. The merged face's plane has
  // the box's axes, so the 40 × 40 quadrature grid covers it exactly (float coordinates: 1e-6).
  EXPECT_NEAR(c.overlap_area_m2, 4800e-6, 1e-6 * 4800e-6);
  EXPECT_TRUE(has_item(r.report.found, "inferred from the mesh"));

  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  ASSERT_EQ(plan.disassembly.steps.size(), 2u);  // the lid moved off and put down
  const planning::PlanStep& off = step_of(a, plan.disassembly, "lid");
  EXPECT_NEAR(off.direction_W.z(), 1.0, 1e-9);
  EXPECT_NE(off.mp, planning::Mp::kTwist);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, CadMeshHousingLid,
                         ::testing::Combine(::testing::Values(Format::kStl, Format::kObj,
                                                              Format::kGltf, Format::kGlb),
                                            ::testing::Values(1, 3, 8)));

// The housing and lid turned 25° about (1, 2, 3) and moved: the triangles' planes now come from
// float coordinates that are not round, and must still merge (within kMeshPlaneTolerance). The
// quadrature grid no longer has the lid's axes: cells cut by its edges bound the error (1 %).
TEST(CadMeshHousingLid, TiltedAssemblyKeepsItsPlanarContact) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(25 * std::numbers::pi / 180, Vector3(1, 2, 3).normalized())
          .toRotationMatrix();
  std::vector<Mesh> meshes{test::box("housing", {0, 0, 0}, {100, 80, 50}, 4),
                           test::box("lid", {10, 10, 50}, {90, 70, 60}, 4)};
  for (Mesh& m : meshes) {
    for (Vector3& p : m.v) p = R * p + Vector3(12.5, -7.25, 3.0);
  }
  const auto [r, a] = import_mesh(write_mesh("tilted", Format::kStl, meshes));
  ASSERT_EQ(a.contacts().size(), 1u);
  const ContactReport& c = measured(r, "housing_lid_plane");
  EXPECT_NEAR(c.overlap_area_m2, 4800e-6, 0.01 * 4800e-6);  // 0.25 % measured
  EXPECT_NEAR(c.direction_A.dot(R.col(2)), 1.0, 1e-9);
  // Flat to float precision: half an ulp at 128 mm is 3.8e-6 mm per coordinate, and the merged
  // face's plane is one triangle's, tilted by its corners' rounding.
  EXPECT_LT(c.fit_residual_m, 3e-8);
  EXPECT_NEAR(r.report.solids[*a.find_component("lid")].volume_m3, 4.8e-5, 1e-6 * 4.8e-5);
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  // The lid leaves along its own up (the planner's sampled directions: within 3°).
  const Vector3 up_W = a.X_WA().linear() * R.col(2);
  EXPECT_GT(step_of(a, plan.disassembly, "lid").direction_W.dot(up_W), std::cos(0.05));
}

// A shaft r = 10 mm, 80 mm long, in a 60 × 60 × 40 mm block with a bore r = 10.2 mm, both regular
// polygons of n sides with their vertices on the circles (in phase, so the shaft's corners stay
// clear of the bore's facets: 10.2 cos(π/n) > 10 for n ≥ 16): the fit must give the vertex circles'
// radii, hence the clearance 0.2 mm and the 40 mm the two share, to float precision (1e-4 mm).
class CadMeshShaftInBore : public ::testing::TestWithParam<std::tuple<Format, int>> {};

TEST_P(CadMeshShaftInBore, CylindersFittedAndConcentricContactFound) {
  const auto [format, n] = GetParam();
  const std::vector<Mesh> meshes{test::bored_block("block", 60, 40, 10.2, n),
                                 test::cylinder("shaft", 0, 0, 10, -20, 60, n, 2)};
  const auto [r, a] = import_mesh(
      write_mesh("shaft_bore_" + std::to_string(static_cast<int>(format)) + "_" + std::to_string(n),
                 format, meshes));
  ASSERT_EQ(a.components().size(), 2u);
  EXPECT_TRUE(a.component(*a.find_component("block")).is_base());
  const std::size_t shaft = *a.find_component("shaft");
  EXPECT_EQ(r.report.solids[shaft].mesh_cylinders, 1);
  EXPECT_EQ(r.report.solids[*a.find_component("block")].mesh_cylinders, 1);
  // The n-gon's area, not the circle's: n r² sin(2π/n) / 2 × 80 mm.
  EXPECT_NEAR(r.report.solids[shaft].volume_m3,
              0.5 * n * 100 * std::sin(2 * std::numbers::pi / n) * 80e-9, 1e-6 * 2.5e-5);

  ASSERT_EQ(a.contacts().size(), 1u);
  const ContactReport& c = measured(r, "shaft_block_axis");
  EXPECT_EQ(c.type, model::ContactType::kConcentric);
  EXPECT_TRUE(c.from_mesh);
  EXPECT_NEAR(c.clearance_m, 0.2e-3, 1e-7);
  EXPECT_NEAR(c.axial_overlap_m, 0.040, 1e-7);
  EXPECT_NEAR(std::abs(c.direction_A.z()), 1.0, 1e-9);
  EXPECT_LT(c.fit_residual_m, 1e-7);  // the vertices lie on the circles
  const model::Contact& k = a.contacts().front();
  EXPECT_NEAR(a.component(k.component_a).features[k.feature_a].radius, 0.010, 1e-7);
  EXPECT_NEAR(a.component(k.component_b).features[k.feature_b].radius, 0.0102, 1e-7);
  // No facet of the shaft is taken for a plane of a contact.
  EXPECT_EQ(count_type(a, model::ContactType::kPlanar), 0u);
  EXPECT_TRUE(has_item(r.report.found, "cylinders fitted to its facets"));

  // Pulled out along the axis (either way: the bore is through).
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  const planning::PlanStep& out = step_of(a, plan.disassembly, "shaft");
  EXPECT_EQ(out.mp, planning::Mp::kPull);
  EXPECT_NEAR(std::abs(out.direction_W.z()), 1.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, CadMeshShaftInBore,
                         ::testing::Combine(::testing::Values(Format::kStl, Format::kObj),
                                            ::testing::Values(16, 24, 48, 96)));

TEST(CadMeshShaftInBore, GltfInMetresGivesTheSameFit) {
  const auto [r, a] = import_mesh(write_mesh("shaft_bore_gltf", Format::kGltf,
                                             {test::bored_block("block", 60, 40, 10.2, 48),
                                              test::cylinder("shaft", 0, 0, 10, -20, 60, 48, 1)}));
  EXPECT_EQ(r.report.file_units, "METRE");
  EXPECT_DOUBLE_EQ(r.report.metres_per_file_unit, 1.0);
  EXPECT_TRUE(has_item(r.report.found, "+Y up turned to the model's +Z up"));
  const ContactReport& c = measured(r, "shaft_block_axis");
  EXPECT_NEAR(c.clearance_m, 0.2e-3, 1e-7);
  EXPECT_NEAR(c.axial_overlap_m, 0.040, 1e-7);
  EXPECT_NEAR(std::abs(c.direction_A.z()), 1.0, 1e-9);  // glTF's y is the model's z
}

// Eight sides (45° between facets) is too coarse to call a cylinder: nothing is fitted, and the
// shaft, clear of the bore everywhere, has no contact at all.
TEST(CadMeshShaftInBore, CoarseMeshIsNoCylinder) {
  const auto [r, a] = import_mesh(write_mesh("shaft_bore_coarse", Format::kStl,
                                             {test::bored_block("block", 60, 40, 10.2, 8),
                                              test::cylinder("shaft", 0, 0, 10, -20, 60, 8, 1)}));
  EXPECT_EQ(r.report.solids[*a.find_component("shaft")].mesh_cylinders, 0);
  EXPECT_EQ(count_type(a, model::ContactType::kConcentric), 0u);
}

// An elliptic shaft (10 × 11 mm semi-axes, 96 sides) is no cylinder: its vertices miss any circle
// by about 0.5 mm, far beyond the tolerance.
TEST(CadMeshShaftInBore, EllipseIsNoCylinder) {
  Mesh shaft = test::cylinder("shaft", 0, 0, 10, -20, 60, 96, 1);
  for (Vector3& p : shaft.v) p.y() *= 1.1;
  const auto [r, a] = import_mesh(
      write_mesh("ellipse", Format::kStl, {test::bored_block("block", 60, 40, 12, 96), shaft}));
  EXPECT_EQ(r.report.solids[*a.find_component("shaft")].mesh_cylinders, 0);
  EXPECT_EQ(r.report.solids[*a.find_component("block")].mesh_cylinders, 1);
}

// An M5 screw as a mesh, named by number only: a 16 mm shank r 2.5 through a 10 mm block's hole of
// the same radius (a thread modelled at its nominal diameter) and a 5 mm head r 4.25 on the block,
// both 32-gons in phase. By shape (a head wider than 1.2 shanks, ISO 261 M5, the thread engaged)
// it is a screw: screwed contact, pitch 0.8 mm (ISO coarse), 10 mm of thread, twisted out upward.
TEST(CadMeshScrew, MeshedScrewIsFoundByShapeAndTwistedOut) {
  constexpr int n = 32;
  const Mesh screw =
      test::revolved("1001", {{0, -6}, {2.5, -6}, {2.5, 10}, {4.25, 10}, {4.25, 15}, {0, 15}}, n);
  const auto [r, a] = import_mesh(
      write_mesh("screw", Format::kStl, {test::bored_block("block", 30, 10, 2.5, n), screw}));
  ASSERT_EQ(a.components().size(), 2u);
  const std::size_t s = *a.find_component("1001");
  EXPECT_EQ(a.component(s).kind, model::ComponentKind::kScrew);
  EXPECT_EQ(r.report.solids[s].mesh_cylinders, 2);  // shank and head
  ASSERT_EQ(count_type(a, model::ContactType::kScrewed), 1u);
  const model::Contact& thread =
      *std::find_if(a.contacts().begin(), a.contacts().end(),
                    [](const model::Contact& k) { return k.type == model::ContactType::kScrewed; });
  EXPECT_EQ(thread.component_a, s);
  EXPECT_DOUBLE_EQ(thread.pitch, 0.0008);
  EXPECT_NEAR(thread.thread_length, 0.010, 1e-7);
  EXPECT_TRUE(measured(r, "1001_thread").from_mesh);
  EXPECT_NEAR(measured(r, "1001_thread").clearance_m, 0.0, 1e-7);
  // The head's underside on the block: the annulus between the two 32-gons, n/2 sin(2π/n)
  // (4.25² − 2.5²) = 36.87 mm², a quadrature on a ring (0.06 % measured, 1 % allowed).
  ASSERT_EQ(count_type(a, model::ContactType::kPlanar), 1u);
  const double annulus = 0.5 * n * std::sin(2 * std::numbers::pi / n) * (4.25 * 4.25 - 2.5 * 2.5);
  EXPECT_NEAR(measured(r, "block_1001_plane").overlap_area_m2, annulus * 1e-6,
              0.01 * annulus * 1e-6);
  const planning::TaskPlan plan = planning::TaskPlanner().plan(a);
  const planning::PlanStep& out = step_of(a, plan.disassembly, "1001");
  EXPECT_EQ(out.mp, planning::Mp::kTwist);
  EXPECT_EQ(out.tool, model::ToolKind::kScrewdriver);
  EXPECT_NEAR(out.direction_W.z(), 1.0, 1e-9);
  EXPECT_NEAR(out.travel, 0.010, 1e-7);
}

TEST(CadMeshInput, BadMeshesAreRefusedNamingTheFile) {
  EXPECT_THAT(import_error(text_file("words.stl", "this is not a mesh at all\n")),
              HasSubstr("not a readable STL file"));
  EXPECT_THAT(import_error(text_file("words.gltf", "{\"not\": \"gltf\"}\n")),
              HasSubstr("not a readable glTF file"));
  EXPECT_THAT(import_error(text_file("empty.stl", "solid nothing\nendsolid nothing\n")),
              HasSubstr("empty scene"));
  EXPECT_THAT(import_error(text_file("zero.obj", "")), HasSubstr("empty scene"));
  EXPECT_THAT(import_error(text_file("no_faces.obj", "o lonely\nv 0 0 0\nv 1 0 0\nv 0 1 0\n")),
              HasSubstr("empty scene"));
  EXPECT_THAT(import_error(temp_dir() / "missing.stl"), HasSubstr("cannot read the file"));

  Mesh open = test::box("open_box", {0, 0, 0}, {10, 10, 10}, 2);
  open.t.resize(open.t.size() - 8);  // the last face's 2 × 2 squares gone
  EXPECT_THAT(import_error(write_mesh("open", Format::kStl, {open})),
              HasSubstr("open mesh, not watertight: 8 edges belong to one triangle only"));
  EXPECT_THAT(import_error(write_mesh("open", Format::kObj, {open})), HasSubstr("open_box'"));

  Mesh flipped = test::box("flipped", {0, 0, 0}, {10, 10, 10}, 1);
  std::swap(flipped.t[0][1], flipped.t[0][2]);
  EXPECT_THAT(import_error(write_mesh("flipped", Format::kObj, {flipped})),
              HasSubstr("not consistently oriented"));
}

// STL and OBJ carry no unit: millimetres, said to be a guess; --units in scales every length by
// 25.4 and the report says the unit came from the flag.
TEST(CadMeshInput, UnitsOfStlAreAssumedOrGiven) {
  const auto file =
      write_mesh("cube", Format::kStl, {test::box("cube", {0, 0, 0}, {10, 10, 10}, 1)});
  const ImportResult mm = import_cad(file);
  EXPECT_EQ(mm.report.file_units, "");
  EXPECT_DOUBLE_EQ(mm.report.metres_per_file_unit, 0.001);
  EXPECT_TRUE(has_item(mm.report.guessed, "units: millimetres assumed (STL files carry no unit)"));
  EXPECT_NEAR(mm.report.solids[0].volume_m3, 1e-6, 1e-12);

  ImportOptions inches;
  inches.units = LengthUnit::kInch;
  const ImportResult in = import_cad(file, inches);
  EXPECT_DOUBLE_EQ(in.report.metres_per_file_unit, 0.0254);
  EXPECT_TRUE(has_item(in.report.found, "units: inches as --units says"));
  EXPECT_FALSE(has_item(in.report.guessed, "millimetres assumed"));
  EXPECT_NEAR(in.report.solids[0].volume_m3, std::pow(0.254, 3), 1e-6 * std::pow(0.254, 3));
}

// A mesh whose triangles all face inward is turned outward (positive volume, the lid's planar
// contact as before) and the report says so.
TEST(CadMeshInput, InwardMeshIsTurnedOutward) {
  Mesh lid = test::box("lid", {10, 10, 50}, {90, 70, 60}, 1);
  for (auto& t : lid.t) std::swap(t[1], t[2]);
  const auto [r, a] = import_mesh(
      write_mesh("inward", Format::kObj, {test::box("housing", {0, 0, 0}, {100, 80, 50}, 1), lid}));
  EXPECT_TRUE(has_item(r.report.found, "face inward; turned outward"));
  EXPECT_NEAR(r.report.solids[*a.find_component("lid")].volume_m3, 4.8e-5, 1e-11);
  EXPECT_EQ(count_type(a, model::ContactType::kPlanar), 1u);
}

}  // namespace
}  // namespace maintbot::cad
