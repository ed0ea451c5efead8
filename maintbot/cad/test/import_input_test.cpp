// What the import refuses (with the file named), what a user's overrides change on re-import,
// --units and --density, and the fastener rules by name and ISO 261.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "cad_test_support.hpp"
#include "maintbot/cad/fasteners.hpp"

namespace maintbot::cad {
namespace {

using test::import_and_load;
using test::import_error;
using test::temp_dir;
using test::text_file;
using ::testing::HasSubstr;

// A STEP file that step_fuzz made (fuzz/corpus/step/occt_fault_null_direction.step): OCCT's STEP
// translator dereferences a null DIRECTION in it (SIGSEGV in StepGeom_Direction::
// NbDirectionRatios, maintbot import ended with 139). With OCCT's signals turned into its
// exceptions while reading, the bad entity is dropped and the import refuses the file, exit 2.
TEST(CadImportInput, AFileThatFaultsInsideOcctIsRefusedNotACrash) {
  const std::filesystem::path file = std::filesystem::path(MAINTBOT_SOURCE_DIR) / "fuzz" /
                                     "corpus" / "step" / "occt_fault_null_direction.step";
  EXPECT_THAT(import_error(file), HasSubstr("not a closed solid"));
  // Reading it twice works as once: the handlers go back after each read.
  EXPECT_THAT(import_error(file), HasSubstr("not a closed solid"));
}

TEST(CadImportInput, BadFilesAreRefusedNamingTheFile) {
  EXPECT_THAT(import_error(test::sample_file(Sample::kOpenShell, "open")),
              HasSubstr("open shell, not a closed solid"));
  EXPECT_THAT(import_error(text_file("words.step", "this is not STEP\n")),
              HasSubstr("not a readable STEP file"));
  EXPECT_THAT(import_error(text_file("empty.step",
                                     "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION((''),'2;1');\n"
                                     "FILE_NAME('','',(''),(''),'','','');\n"
                                     "FILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\nENDSEC;\nDATA;\n"
                                     "ENDSEC;\nEND-ISO-10303-21;\n")),
              HasSubstr("empty assembly"));
  EXPECT_THAT(import_error(text_file("part.dwg", "x")), HasSubstr("unsupported format '.dwg'"));
  EXPECT_THAT(import_error(text_file("part.dwg", "x")), HasSubstr(".stl, .obj, .gltf, .glb"));
  EXPECT_THAT(import_error(temp_dir() / "missing.step"), HasSubstr("cannot read the file"));
}

// IGES: the same housing, plate and screws as solids; IGES keeps no assembly structure, so only
// the geometry is compared.
TEST(CadImportInput, IgesHousingGivesTheSameContacts) {
  const auto file = temp_dir() / "housing.igs";
  write_sample_step(Sample::kHousingPlate, file);
  const ImportResult iges = import_cad(file);
  const ImportResult step = import_cad(test::sample_file(Sample::kHousingPlate, "housing"));
  EXPECT_EQ(iges.report.format, "IGES");
  ASSERT_EQ(iges.report.solids.size(), 6u);
  double v_iges = 0, v_step = 0;
  for (const SolidReport& s : iges.report.solids) v_iges += s.volume_m3;
  for (const SolidReport& s : step.report.solids) v_step += s.volume_m3;
  EXPECT_NEAR(v_iges, v_step, 1e-6 * v_step);
  for (const model::ContactType t : {model::ContactType::kScrewed, model::ContactType::kConcentric,
                                     model::ContactType::kPlanar}) {
    std::size_t n_iges = 0, n_step = 0;
    for (const auto& k : iges.data.contacts) n_iges += k.type == t ? 1 : 0;
    for (const auto& k : step.data.contacts) n_step += k.type == t ? 1 : 0;
    EXPECT_EQ(n_iges, n_step) << model::to_string(t);
  }
}

// A user's decisions in import-overrides.yaml survive the re-import: pitch, thread length,
// storage, density, the base, the tool.
TEST(CadImportInput, OverridesAreAppliedOnReimport) {
  const Overrides o = parse_overrides(
      "components:\n"
      "  screw_1: {pitch: 0.0007, thread_length: 0.009}\n"
      "  plate: {density_kg_m3: 2700, storage: {xyz: [0.3, -0.4, 0.003], rpy_deg: [0, 0, 90]}}\n"
      "  screw_2: {tool: gripper}\n"
      "  ghost: {base: true}\n",
      "import-overrides.yaml");
  ImportOptions options;
  options.overrides = o;
  const auto [r, a, dir] = import_and_load(Sample::kHousingPlate, "housing_overridden", options);
  const auto& k = *std::find_if(a.contacts().begin(), a.contacts().end(),
                                [](const auto& c) { return c.name == "screw_1_thread"; });
  EXPECT_DOUBLE_EQ(k.pitch, 0.0007);
  EXPECT_DOUBLE_EQ(k.thread_length, 0.009);
  const model::Component& plate = a.component(*a.find_component("plate"));
  // assembly.yaml keeps masses to the microgram.
  EXPECT_NEAR(plate.mass, 2700 * r.report.solids[*a.find_component("plate")].volume_m3, 1e-9);
  EXPECT_TRUE(plate.X_WS->translation().isApprox(Vector3(0.3, -0.4, 0.003)));
  EXPECT_EQ(a.component(*a.find_component("screw_2")).kind, model::ComponentKind::kPart);
  EXPECT_GE(r.report.overrides_applied.size(), 4u);
  // An override for a component the file does not have is reported, not silently dropped.
  EXPECT_TRUE(
      std::any_of(r.report.to_decide.begin(), r.report.to_decide.end(),
                  [](const ReportItem& i) { return i.text.find("ghost") != std::string::npos; }));
}

TEST(CadImportInput, MalformedOverridesSayWhere) {
  try {
    static_cast<void>(parse_overrides("components:\n  screw_1: {pich: 0.0007}\n", "o.yaml"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("o.yaml:2:"));
    EXPECT_THAT(e.what(), HasSubstr("unknown key 'pich'"));
  }
}

// --units m on a millimetre file: every length 1000 times, every volume 10⁹ times; --density.
TEST(CadImportInput, UnitsAndDensityFlags) {
  ImportOptions metres;
  metres.units = LengthUnit::kMetre;
  metres.density_kg_m3 = 1000.0;
  const ImportResult big = import_cad(test::sample_file(Sample::kHousingPlate, "housing"), metres);
  const ImportResult mm = import_cad(test::sample_file(Sample::kHousingPlate, "housing"));
  EXPECT_DOUBLE_EQ(big.report.metres_per_file_unit, 1.0);
  EXPECT_NEAR(big.report.solids[0].volume_m3, 1e9 * mm.report.solids[0].volume_m3,
              1e-6 * 1e9 * mm.report.solids[0].volume_m3);
  EXPECT_NEAR(big.report.solids[0].mass_kg, 1000.0 * big.report.solids[0].volume_m3, 1e-6);
  EXPECT_EQ(parse_length_unit("in"), LengthUnit::kInch);
  EXPECT_EQ(parse_length_unit("ft"), std::nullopt);
}

TEST(CadFasteners, NamesInEnglishAndGerman) {
  EXPECT_EQ(fastener_from_name("Zylinderschraube ISO 4762"), FastenerName::kScrew);
  EXPECT_EQ(fastener_from_name("Sechskantmutter M8"), FastenerName::kNut);
  EXPECT_EQ(fastener_from_name("Hex Nut"), FastenerName::kNut);
  EXPECT_EQ(fastener_from_name("Bolzen"), FastenerName::kBolt);
  EXPECT_EQ(fastener_from_name("hexagon bolt"), FastenerName::kBolt);
  EXPECT_EQ(fastener_from_name("bracket"), FastenerName::kNone);
  EXPECT_EQ(fastener_from_name("1001"), FastenerName::kNone);
}

// ISO 261 coarse: M5 0.8, M8 1.25; a pitch written in the name wins, a length does not.
TEST(CadFasteners, IsoCoarsePitchesAndThreadsInNames) {
  EXPECT_DOUBLE_EQ(iso_coarse_by_nominal(5.02, 0.1)->pitch_mm, 0.8);
  EXPECT_DOUBLE_EQ(iso_coarse_by_nominal(8.0, 0.1)->pitch_mm, 1.25);
  EXPECT_FALSE(iso_coarse_by_nominal(5.5, 0.1));
  EXPECT_DOUBLE_EQ(iso_coarse_by_tap_drill(4.2, 0.1)->nominal_diameter_mm, 5.0);
  EXPECT_DOUBLE_EQ(thread_from_name("ISO4762-M5x16")->nominal_diameter_mm, 5.0);
  EXPECT_FALSE(thread_from_name("ISO4762-M5x16")->pitch_mm);
  EXPECT_DOUBLE_EQ(*thread_from_name("m10x1.25")->pitch_mm, 1.25);
  EXPECT_FALSE(thread_from_name("20 mm spacer"));
  EXPECT_EQ(iso_coarse_threads().size(), 32u);
}

}  // namespace
}  // namespace maintbot::cad
