#include "maintbot/cad/samples.hpp"

#include <fmt/format.h>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <IGESCAFControl_Writer.hxx>
#include <IGESControl_Controller.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <cmath>
#include <gp_Ax2.hxx>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "maintbot/cad/detail/occt_reader.hpp"

namespace maintbot::cad {
namespace {

TopoDS_Shape box(double x, double y, double z, double dx, double dy, double dz) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x, y, z), dx, dy, dz).Shape();
}

TopoDS_Shape cylinder(const gp_Pnt& base, const gp_Dir& axis, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(base, axis), r, h).Shape();
}

TopoDS_Shape cut(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  return BRepAlgoAPI_Cut(a, b).Shape();
}
TopoDS_Shape fuse(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  return BRepAlgoAPI_Fuse(a, b).Shape();
}

// The solid of a Boolean result (which comes as a compound).
TopoDS_Shape solid_of(const TopoDS_Shape& shape) {
  TopExp_Explorer e(shape, TopAbs_SOLID);
  return e.More() ? e.Current() : shape;
}

const gp_Dir kZ(0, 0, 1);

TopoDS_Shape hex_prism(double across_flats, double height) {
  const double R = across_flats / std::sqrt(3.0);
  BRepBuilderAPI_MakePolygon polygon;
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3.0;
    polygon.Add(gp_Pnt(R * std::cos(a), R * std::sin(a), 0));
  }
  polygon.Close();
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(polygon.Wire()).Face();
  return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, height)).Shape();
}

// An XCAF document being filled: parts (products) and named instances of them.
class Document {
 public:
  Document() {
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc_);
    tool_ = XCAFDoc_DocumentTool::ShapeTool(doc_->Main());
    root_ = tool_->NewShape();
    TDataStd_Name::Set(root_, "assembly");
  }
  ~Document() { XCAFApp_Application::GetApplication()->Close(doc_); }
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;

  TDF_Label part(const TopoDS_Shape& shape, const char* name) {
    const TDF_Label l = tool_->AddShape(shape, false);
    TDataStd_Name::Set(l, name);
    return l;
  }
  TDF_Label sub_assembly(const char* name, const gp_Vec& offset = gp_Vec()) {
    const TDF_Label l = tool_->NewShape();
    TDataStd_Name::Set(l, name);
    pending_.push_back({l, offset, name});
    return l;
  }
  void place(const TDF_Label& parent, const TDF_Label& part, const gp_Vec& offset,
             const char* name) {
    gp_Trsf t;
    t.SetTranslation(offset);
    const TDF_Label inst = tool_->AddComponent(parent, part, TopLoc_Location(t));
    TDataStd_Name::Set(inst, name);
  }
  void place(const TDF_Label& part, const gp_Vec& offset, const char* name) {
    place(root_, part, offset, name);
  }
  void write(const std::filesystem::path& file, const char* unit) {
    for (const Pending& p : pending_) place(root_, p.label, p.offset, p.name.c_str());
    tool_->UpdateAssemblies();
    if (file.extension() == ".igs" || file.extension() == ".iges") return write_iges(file);
    internal::silence_occt();
    STEPCAFControl_Writer writer;
    writer.SetNameMode(true);
    Interface_Static::SetCVal("write.step.unit", unit);
    const bool ok =
        writer.Transfer(doc_, STEPControl_AsIs) && writer.Write(file.c_str()) == IFSelect_RetDone;
    Interface_Static::SetCVal("write.step.unit", "MM");
    if (!ok) throw std::runtime_error("cannot write the sample STEP file " + file.string());
  }

 private:
  // IGES as solids (MSBO, brep mode 1), not as loose trimmed surfaces.
  void write_iges(const std::filesystem::path& file) {
    internal::silence_occt();
    IGESControl_Controller::Init();
    Interface_Static::SetCVal("write.iges.brep.mode", "BRep");
    IGESCAFControl_Writer writer;
    writer.SetNameMode(true);
    const bool ok = writer.Transfer(doc_) && writer.Write(file.c_str());
    if (!ok) throw std::runtime_error("cannot write the sample IGES file " + file.string());
  }

  struct Pending {
    TDF_Label label;
    gp_Vec offset;
    std::string name;
  };
  Handle(TDocStd_Document) doc_;
  Handle(XCAFDoc_ShapeTool) tool_;
  TDF_Label root_;
  std::vector<Pending> pending_;
};

// An M5 socket-head-like screw: 16 mm shank (r 2.5), head r 4.25 × 5 mm; local z up, shank from 0.
TopoDS_Shape m5_screw() {
  return solid_of(
      fuse(cylinder(gp_Pnt(0, 0, 0), kZ, 2.5, 16), cylinder(gp_Pnt(0, 0, 16), kZ, 4.25, 5)));
}

// Housing 200 × 100 × 40 with four M5 holes 15 mm deep (tapped at the nominal diameter), the
// plate 6 mm on it with 5.5 mm clearance holes; screw axes at (±80, ±35).
std::pair<TopoDS_Shape, TopoDS_Shape> housing_and_plate(bool nurbs) {
  TopoDS_Shape housing = box(-100, -50, 0, 200, 100, 40);
  TopoDS_Shape plate = box(-100, -50, 40, 200, 100, 6);
  for (const double x : {-80.0, 80.0}) {
    for (const double y : {-35.0, 35.0}) {
      housing = cut(housing, cylinder(gp_Pnt(x, y, 25), kZ, 2.5, 16));
      plate = cut(plate, cylinder(gp_Pnt(x, y, 39), kZ, 2.75, 8));
    }
  }
  housing = solid_of(housing), plate = solid_of(plate);
  if (nurbs) {
    housing = BRepBuilderAPI_NurbsConvert(housing, true).Shape();
    plate = BRepBuilderAPI_NurbsConvert(plate, true).Shape();
  }
  return {housing, plate};
}

void housing_plate(const std::filesystem::path& file) {
  Document doc;
  const auto [housing, plate] = housing_and_plate(false);
  doc.place(doc.part(housing, "housing"), gp_Vec(), "housing");
  doc.place(doc.part(plate, "plate"), gp_Vec(), "plate");
  const TDF_Label screw = doc.part(m5_screw(), "screw ISO 4762 M5x16");
  int n = 0;
  for (const double x : {-80.0, 80.0}) {
    for (const double y : {-35.0, 35.0}) {
      doc.place(screw, gp_Vec(x, y, 30), fmt::format("screw_{}", ++n).c_str());
    }
  }
  doc.write(file, "MM");
}

// OCCT 7.6's STEPCAFControl_Writer declares write.step.unit but writes the numbers as they are:
// an inch file gets its geometry in inches.
TopoDS_Shape in_inches(const TopoDS_Shape& shape_mm) {
  gp_Trsf scale;
  scale.SetScale(gp_Pnt(0, 0, 0), 1.0 / 25.4);
  return BRepBuilderAPI_Transform(shape_mm, scale, true).Shape();
}

void converted_housing(const std::filesystem::path& file) {
  Document doc;
  const auto [housing, plate] = housing_and_plate(true);
  doc.place(doc.part(in_inches(housing), "housing"), gp_Vec(), "housing");
  doc.place(doc.part(in_inches(plate), "plate"), gp_Vec(), "plate");
  const TDF_Label screw =
      doc.part(in_inches(BRepBuilderAPI_NurbsConvert(m5_screw(), true).Shape()), "1001");
  for (const double x : {-80.0, 80.0}) {
    const TDF_Label side = doc.sub_assembly(x < 0 ? "left" : "right");
    for (const double y : {-35.0, 35.0}) {
      doc.place(side, screw, gp_Vec(x, y, 30) / 25.4, "1001");
    }
  }
  doc.write(file, "INCH");
}

void shaft_gear(const std::filesystem::path& file) {
  Document doc;
  const gp_Dir x(1, 0, 0);
  const TopoDS_Shape shaft =
      solid_of(fuse(cylinder(gp_Pnt(0, 0, 0), x, 10, 200), cylinder(gp_Pnt(80, 0, 0), x, 15, 10)));
  const TopoDS_Shape gear =
      solid_of(cut(cylinder(gp_Pnt(90, 0, 0), x, 30, 15), cylinder(gp_Pnt(89, 0, 0), x, 10, 17)));
  const TopoDS_Shape ring =
      solid_of(cut(cylinder(gp_Pnt(105, 0, 0), x, 15, 7), cylinder(gp_Pnt(104, 0, 0), x, 10, 9)));
  // Lifted so the assembly's frame is not the shaft's (the placements are read, not assumed).
  const gp_Vec lift(0, 0, 30);
  doc.place(doc.part(shaft, "shaft"), lift, "shaft");
  doc.place(doc.part(gear, "gear z40"), lift, "gear");
  doc.place(doc.part(ring, "retaining ring"), lift, "retaining ring");
  doc.write(file, "MM");
}

void bracket_bolt_nut(const std::filesystem::path& file) {
  Document doc;
  const TopoDS_Shape base =
      solid_of(cut(box(-50, -30, 0, 100, 60, 10), cylinder(gp_Pnt(0, 0, -1), kZ, 4.5, 12)));
  const TopoDS_Shape bracket =
      solid_of(cut(box(-30, -30, 10, 60, 60, 8), cylinder(gp_Pnt(0, 0, 9), kZ, 4.5, 10)));
  // M8 hexagon bolt: shank r 4 × 35 mm, head 13 mm across flats × 5.3 mm; nut 13 × 6.5 mm.
  const TopoDS_Shape bolt = solid_of(fuse(cylinder(gp_Pnt(0, 0, 0), kZ, 4, 35), [] {
    gp_Trsf up;
    up.SetTranslation(gp_Vec(0, 0, 35));
    return hex_prism(13, 5.3).Moved(TopLoc_Location(up));
  }()));
  const TopoDS_Shape nut =
      solid_of(cut(hex_prism(13, 6.5), cylinder(gp_Pnt(0, 0, -1), kZ, 4, 8.5)));
  doc.place(doc.part(base, "base plate"), gp_Vec(), "base plate");
  doc.place(doc.part(bracket, "bracket"), gp_Vec(), "bracket");
  doc.place(doc.part(bolt, "hexagon bolt ISO 4017 M8x40"), gp_Vec(0, 0, -17), "bolt");
  doc.place(doc.part(nut, "hexagon nut ISO 4032 M8"), gp_Vec(0, 0, -6.5), "nut");
  doc.write(file, "MM");
}

void open_shell(const std::filesystem::path& file) {
  const TopoDS_Shape closed = box(0, 0, 0, 20, 20, 20);
  BRepBuilderAPI_Sewing sewing;
  int k = 0;
  for (TopExp_Explorer e(closed, TopAbs_FACE); e.More(); e.Next()) {
    if (k++ != 5) sewing.Add(e.Current());
  }
  sewing.Perform();
  Document doc;
  doc.place(doc.part(sewing.SewedShape(), "lid"), gp_Vec(), "lid");
  doc.write(file, "MM");
}

// A base with count/2 cells, each a plate held by one M5 screw: benchmarks the import.
void grid(const std::filesystem::path& file, int solids) {
  const int cells = std::max(1, (solids - 1) / 2);
  const int columns = static_cast<int>(std::ceil(std::sqrt(cells)));
  const int rows = (cells + columns - 1) / columns;
  TopoDS_Shape base = box(0, 0, 0, 30.0 * columns, 30.0 * rows, 20);
  for (int c = 0; c < cells; ++c) {
    base = cut(base, cylinder(gp_Pnt(30.0 * (c % columns) + 15, 30.0 * (c / columns) + 15, 5), kZ,
                              2.5, 16));
  }
  const TopoDS_Shape plate =
      solid_of(cut(box(-12, -12, 0, 24, 24, 6), cylinder(gp_Pnt(0, 0, -1), kZ, 2.75, 8)));
  Document doc;
  doc.place(doc.part(solid_of(base), "base"), gp_Vec(), "base");
  const TDF_Label plate_part = doc.part(plate, "plate");
  const TDF_Label screw = doc.part(m5_screw(), "screw M5");
  for (int c = 0; c < cells; ++c) {
    const double x = 30.0 * (c % columns) + 15, y = 30.0 * (c / columns) + 15;
    doc.place(plate_part, gp_Vec(x, y, 20), fmt::format("plate_{}", c + 1).c_str());
    doc.place(screw, gp_Vec(x, y, 10), fmt::format("screw_{}", c + 1).c_str());
  }
  doc.write(file, "MM");
}

}  // namespace

std::optional<Sample> sample_from_name(std::string_view name) {
  if (name == "housing") return Sample::kHousingPlate;
  if (name == "shaft") return Sample::kShaftGear;
  if (name == "bracket") return Sample::kBracketBoltNut;
  if (name == "converted") return Sample::kConvertedHousing;
  if (name == "open") return Sample::kOpenShell;
  if (name == "grid") return Sample::kGrid;
  return std::nullopt;
}

void write_sample_step(Sample sample, const std::filesystem::path& file, int solids) {
  switch (sample) {
    case Sample::kHousingPlate:
      return housing_plate(file);
    case Sample::kShaftGear:
      return shaft_gear(file);
    case Sample::kBracketBoltNut:
      return bracket_bolt_nut(file);
    case Sample::kConvertedHousing:
      return converted_housing(file);
    case Sample::kOpenShell:
      return open_shell(file);
    case Sample::kGrid:
      return grid(file, solids);
  }
}

}  // namespace maintbot::cad
