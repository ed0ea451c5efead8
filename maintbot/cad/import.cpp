#include "maintbot/cad/import.hpp"

#include <fmt/format.h>

#include <BRepBuilderAPI_Transform.hxx>

#include "maintbot/cad/detail/assembly_builder.hpp"
#include "maintbot/cad/detail/mesh_import.hpp"
#include "maintbot/cad/detail/mesh_reader.hpp"
#include "maintbot/cad/detail/occt_reader.hpp"
#include "maintbot/cad/detail/solid_geometry.hpp"
#include "maintbot/cad/detail/touches.hpp"
#include "maintbot/model/geometry_check.hpp"
#include "maintbot/model/loader.hpp"

namespace maintbot::cad {

std::optional<LengthUnit> parse_length_unit(std::string_view text) {
  if (text == "mm") return LengthUnit::kMillimetre;
  if (text == "m") return LengthUnit::kMetre;
  if (text == "in") return LengthUnit::kInch;
  return std::nullopt;
}

double metres_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre:
      return 0.001;
    case LengthUnit::kMetre:
      return 1.0;
    case LengthUnit::kInch:
      return 0.0254;
  }
  return 1.0;
}

ImportResult import_cad(const std::filesystem::path& file, const ImportOptions& options) {
  if (options.density_kg_m3 && !(*options.density_kg_m3 > 0.0)) {
    throw InputError({file.string(), 0, 0}, "--density must be positive");
  }
  const bool mesh = internal::is_mesh_extension(internal::lower_extension(file));
  internal::MeshImport mesh_import;
  if (mesh) mesh_import = internal::read_mesh_import(file, options);
  internal::CadFile cad = mesh ? std::move(mesh_import.cad) : internal::read_cad_file(file);
  ImportReport report;
  report.file = file.string();
  report.format = cad.format;
  report.file_units = cad.file_units;
  report.metres_per_file_unit = cad.mm_per_file_unit * 1e-3;
  report.found = std::move(mesh_import.found);
  report.guessed = std::move(mesh_import.guessed);

  // --units: the file's numbers read in another unit than it declares (a mesh's are scaled as
  // they are read).
  if (options.units && !mesh) {
    const double scale = metres_per(*options.units) * 1e3 / cad.mm_per_file_unit;
    if (std::abs(scale - 1.0) > 1e-12) {
      gp_Trsf scaling;
      scaling.SetScale(gp_Pnt(0, 0, 0), scale);
      for (internal::SolidInstance& s : cad.solids) {
        s.solid = BRepBuilderAPI_Transform(s.solid, scaling, true).Shape();
      }
    }
    report.metres_per_file_unit = metres_per(*options.units);
    report.guessed.push_back({"", fmt::format("units: {} m per unit as --units says (the file "
                                              "declares '{}')",
                                              metres_per(*options.units), cad.file_units)});
  }

  std::vector<std::string> names;
  std::vector<std::vector<int>> index_paths;
  for (const internal::SolidInstance& s : cad.solids) {
    names.push_back(s.name);
    index_paths.push_back(s.index_path);
  }
  const std::vector<std::string> unique = internal::unique_component_names(names, index_paths);

  std::vector<TopoDS_Shape> shapes;
  std::vector<internal::SolidGeometry> geometry;
  std::vector<internal::SolidFaces> faces(cad.solids.size());
  std::vector<internal::MeasuredSolid> measured;
  for (std::size_t i = 0; i < cad.solids.size(); ++i) {
    shapes.push_back(cad.solids[i].solid);
    geometry.push_back(internal::analyse_solid(shapes.back(), faces[i]));
    if (mesh) {
      internal::add_mesh_features(geometry.back(), faces[i], mesh_import.cylinders[i],
                                  mesh_import.triangles[i]);
    }
    if (!(geometry.back().volume > 0.0)) {
      throw InputError({file.string(), 0, 0},
                       fmt::format("solid '{}' has no volume", cad.solids[i].path), unique[i]);
    }
    if (geometry.back().inverted) {
      report.found.push_back({unique[i],
                              "the file's solid is inside out (negative volume); "
                              "its volume is taken positive"});
    }
    measured.push_back({unique[i], cad.solids[i].path, cad.solids[i].material, geometry.back()});
  }
  const internal::Touches touches = internal::find_touches(shapes, geometry, faces);
  const internal::ExtentInFrame extent = [&](std::size_t i, const Eigen::Matrix3d& R) {
    return internal::extent_in_frame(shapes[i], R);
  };
  ImportResult result =
      internal::build_assembly(measured, touches, extent, options, std::move(report));
  result.data.name = file.stem().string();
  result.data.description = fmt::format("imported from {}", file.filename().string());
  // The model's own validation: what the import wrote must load as it is. A contact whose
  // features the bounding shapes leave apart is the user's to judge (validate --lenient).
  const model::Assembly assembly(result.data);
  for (const model::GeometryIssue& issue : model::check_geometry(assembly)) {
    result.report.to_decide.push_back(
        {issue.contact, issue.message + ": `maintbot validate` refuses it without --lenient"});
  }
  return result;
}

}  // namespace maintbot::cad
