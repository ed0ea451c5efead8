#include "maintbot/cad/detail/occt_reader.hpp"

#include <fmt/format.h>

#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Shell.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESData_IGESModel.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <OSD.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDataStd_TreeNode.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_Material.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <algorithm>
#include <array>
#include <cctype>
#include <csignal>

#include "maintbot/cad/detail/mesh_reader.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::cad::internal {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& why) {
  throw InputError({file.string(), 0, 0}, why);
}

}  // namespace

void silence_occt() {
  static const bool silenced = [] {
    const Handle(Message_Messenger)& messenger = Message::DefaultMessenger();
    messenger->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    return true;
  }();
  (void)silenced;
}

namespace {

std::string label_name(const TDF_Label& label) {
  Handle(TDataStd_Name) name;
  if (!label.FindAttribute(TDataStd_Name::GetID(), name)) return {};
  TCollection_AsciiString text(name->Get());
  std::string s = text.ToCString();
  if (s.rfind("=>", 0) == 0) return {};  // OCCT's placeholder for an unnamed instance
  return s;
}

std::string material_name(const TDF_Label& part) {
  Handle(TDataStd_TreeNode) node;
  if (!part.FindAttribute(XCAFDoc::MaterialRefGUID(), node) || !node->HasFather()) return {};
  Handle(XCAFDoc_Material) material;
  if (!node->Father()->Label().FindAttribute(XCAFDoc_Material::GetID(), material)) return {};
  if (material->GetName().IsNull()) return {};
  return material->GetName()->ToCString();
}

class TreeWalker {
 public:
  TreeWalker(const fs::path& file, Handle(XCAFDoc_ShapeTool) tool, std::vector<SolidInstance>& out)
      : file_(file), tool_(std::move(tool)), out_(out) {}

  void walk(const TDF_Label& label, const TopLoc_Location& parent, const std::string& path,
            std::vector<int> index_path) {
    TDF_Label part = label;
    TopLoc_Location here = parent;
    std::string name = label_name(label);
    if (XCAFDoc_ShapeTool::IsReference(label)) {
      XCAFDoc_ShapeTool::GetReferredShape(label, part);
      here = parent * XCAFDoc_ShapeTool::GetLocation(label);
      if (name.empty()) name = label_name(part);
    }
    const std::string own = path.empty() ? name : path + "/" + name;
    if (XCAFDoc_ShapeTool::IsAssembly(part)) {
      TDF_LabelSequence children;
      XCAFDoc_ShapeTool::GetComponents(part, children, false);
      for (int i = 1; i <= children.Length(); ++i) {
        std::vector<int> child = index_path;
        child.push_back(i);
        walk(children.Value(i), here, own, child);
      }
      return;
    }
    add_part(XCAFDoc_ShapeTool::GetShape(part).Moved(here), name, own, index_path,
             material_name(part), here.Transformation());
  }

 private:
  void add_part(const TopoDS_Shape& shape, const std::string& name, const std::string& path,
                const std::vector<int>& index_path, const std::string& material,
                const gp_Trsf& placement) {
    std::vector<TopoDS_Shape> solids;
    for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) solids.push_back(e.Current());
    // A shell outside any solid: a surface model, a solid only if it is closed.
    for (TopExp_Explorer e(shape, TopAbs_SHELL, TopAbs_SOLID); e.More(); e.Next()) {
      const TopoDS_Shell shell = TopoDS::Shell(e.Current());
      if (BRepCheck_Shell(shell).Closed() != BRepCheck_NoError) {
        fail(file_, fmt::format("'{}' is an open shell, not a closed solid", path));
      }
      solids.push_back(BRepBuilderAPI_MakeSolid(shell).Solid());
    }
    if (TopExp_Explorer(shape, TopAbs_FACE, TopAbs_SHELL).More()) {
      fail(file_, fmt::format("'{}' has faces outside any shell, not a closed solid", path));
    }
    for (std::size_t k = 0; k < solids.size(); ++k) {
      for (TopExp_Explorer e(solids[k], TopAbs_SHELL); e.More(); e.Next()) {
        if (BRepCheck_Shell(TopoDS::Shell(e.Current())).Closed() != BRepCheck_NoError) {
          fail(file_, fmt::format("solid '{}' is not closed (its shell has free edges)", path));
        }
      }
      SolidInstance s;
      s.name = name;
      s.path = path;
      s.index_path = index_path;
      if (solids.size() > 1) {  // several solids in one part: each its own component
        s.name = fmt::format("{}_solid{}", name, k + 1);
        s.index_path.push_back(static_cast<int>(k) + 1);
      }
      s.material = material;
      s.solid = solids[k];
      s.placement = placement;
      out_.push_back(std::move(s));
    }
  }

  const fs::path& file_;
  Handle(XCAFDoc_ShapeTool) tool_;
  std::vector<SolidInstance>& out_;
};

double mm_per_unit(std::string units) {
  for (char& c : units) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (units.find("INCH") != std::string::npos || units == "IN") return 25.4;
  if (units.find("FOOT") != std::string::npos || units == "FT") return 304.8;
  if (units.find("MICRO") != std::string::npos) return 0.001;
  if (units.find("MILLI") != std::string::npos || units == "MM") return 1.0;
  if (units.find("CENTI") != std::string::npos || units == "CM") return 10.0;
  if (units.find("KILO") != std::string::npos || units == "KM") return 1e6;
  if (units.find("METRE") != std::string::npos || units.find("METER") != std::string::npos ||
      units == "M") {
    return 1000.0;
  }
  return 1.0;
}

// While it lives, a fault inside OCCT's readers (SIGSEGV on a null entity of a malformed file,
// found by step_fuzz) is OCCT's own exception at the nearest OCC_CATCH_SIGNALS (Debian's OCCT is
// built with OCC_CONVERT_SIGNALS, and so is this file): OCCT's signal handlers in, and whatever
// handlers were there before (the default, or a sanitizer's) back afterwards.
class OcctSignalsAsExceptions {
 public:
  // Every standard signal's handler is kept (OSD::SetSignal sets several, SIGINT among them).
  OcctSignalsAsExceptions() {
    for (int sig = 1; sig < kSignals; ++sig) sigaction(sig, nullptr, &saved_[sig]);
    OSD::SetSignal(OSD_SignalMode_Set, false);
  }
  ~OcctSignalsAsExceptions() {
    for (int sig = 1; sig < kSignals; ++sig) {
      if (sig != SIGKILL && sig != SIGSTOP) sigaction(sig, &saved_[sig], nullptr);
    }
  }
  OcctSignalsAsExceptions(const OcctSignalsAsExceptions&) = delete;
  OcctSignalsAsExceptions& operator=(const OcctSignalsAsExceptions&) = delete;

 private:
  static constexpr int kSignals = 32;  // the standard ones, 1-31
  std::array<struct sigaction, kSignals> saved_{};
};

}  // namespace

CadFile read_cad_file(const fs::path& file) {
  silence_occt();
  const std::string ext = lower_extension(file);
  const bool step = ext == ".step" || ext == ".stp";
  const bool iges = ext == ".iges" || ext == ".igs";
  if (!step && !iges) {
    fail(file, fmt::format("unsupported format '{}' (maintbot imports .step, .stp, .iges, .igs, "
                           ".stl, .obj, .gltf, .glb)",
                           ext.empty() ? "no extension" : ext));
  }

  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(file, "cannot read the file");
  CadFile out;
  out.format = step ? "STEP" : "IGES";
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  const OcctSignalsAsExceptions signals;
  try {
    OCC_CATCH_SIGNALS
    if (step) {
      STEPCAFControl_Reader reader;
      reader.SetNameMode(true);
      reader.SetMatMode(true);
      const IFSelect_ReturnStatus status = reader.ReadFile(file.c_str());
      if (status == IFSelect_RetVoid) fail(file, "empty assembly: the STEP file holds no data");
      if (status != IFSelect_RetDone) {
        fail(file, "not a readable STEP file (the STEP reader rejected it)");
      }
      TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
      reader.ChangeReader().FileUnits(lengths, angles, solid_angles);
      if (!lengths.IsEmpty()) out.file_units = lengths.First().ToCString();
      if (!reader.Transfer(doc)) fail(file, "empty assembly: the STEP file holds no shape");
    } else {
      IGESCAFControl_Reader reader;
      reader.SetNameMode(true);
      if (reader.ReadFile(file.c_str()) != IFSelect_RetDone) {
        fail(file, "not a readable IGES file (the IGES reader rejected it)");
      }
      const Handle(IGESData_IGESModel) model = Handle(IGESData_IGESModel)::DownCast(reader.Model());
      if (!model.IsNull() && !model->GlobalSection().UnitName().IsNull()) {
        out.file_units = model->GlobalSection().UnitName()->ToCString();
      }
      if (!reader.Transfer(doc)) fail(file, "empty assembly: the IGES file holds no shape");
    }
  } catch (const Standard_Failure& e) {
    fail(file, fmt::format("the CAD reader failed ({}): {}", e.DynamicType()->Name(),
                           e.GetMessageString()));
  }
  out.mm_per_file_unit = mm_per_unit(out.file_units);

  const Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  TDF_LabelSequence roots;
  tool->GetFreeShapes(roots);
  TreeWalker walker(file, tool, out.solids);
  for (int i = 1; i <= roots.Length(); ++i) walker.walk(roots.Value(i), TopLoc_Location(), "", {i});
  XCAFApp_Application::GetApplication()->Close(doc);
  if (out.solids.empty()) fail(file, "empty assembly: the file holds no solid");
  return out;
}

}  // namespace maintbot::cad::internal
