#include "maintbot/cad/detail/mesh_import.hpp"

#include <fmt/format.h>

#include <BRep_Tool.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Vertex.hxx>
#include <algorithm>
#include <cmath>

#include "maintbot/cad/detail/mesh_reader.hpp"
#include "maintbot/cad/detail/mesh_solid.hpp"
#include "maintbot/core/error.hpp"

namespace maintbot::cad::internal {
namespace {

std::string unit_name(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMillimetre:
      return "millimetres";
    case LengthUnit::kMetre:
      return "metres";
    case LengthUnit::kInch:
      return "inches";
  }
  return "";
}

// Is the planar face one facet (or a merged row of facets) of the fitted cylinder?
bool is_facet_of(const PlanarFace& p, const MeshCylinder& c) {
  if (std::abs(p.normal.dot(c.direction)) > kMeshAxisTolerance) return false;
  const Vector3 d = p.centroid - c.point;
  const double t = d.dot(c.direction);
  const Vector3 radial = d - t * c.direction;
  const double r = radial.norm();
  const double slack = c.tolerance + kMeshMinFitTolerance;
  // A facet's middle lies between the circle and the chord at the strip's largest facet angle.
  if (r > c.radius + slack || r < c.radius * std::cos(0.5 * c.facet_angle) - slack) return false;
  if (t < c.t_min - slack || t > c.t_max + slack) return false;
  const double along = p.normal.dot(radial / r);
  return c.convex ? along > 0.9 : along < -0.9;
}

}  // namespace

MeshImport read_mesh_import(const std::filesystem::path& file, const ImportOptions& options) {
  const MeshFile mesh = read_mesh_file(file);
  MeshImport out;
  out.cad.format = mesh.format;
  double metres_per_unit = 0.001;
  if (mesh.metres_per_unit) {
    out.cad.file_units = "METRE";
    metres_per_unit = *mesh.metres_per_unit;
    if (options.units) {
      metres_per_unit = metres_per(*options.units);
      out.guessed.push_back({"", fmt::format("units: {} as --units says ({} is in metres by its "
                                             "specification)",
                                             unit_name(*options.units), mesh.format)});
    }
  } else if (options.units) {
    metres_per_unit = metres_per(*options.units);
    out.found.push_back({"", fmt::format("units: {} as --units says ({} files carry no unit)",
                                         unit_name(*options.units), mesh.format)});
  } else {
    out.guessed.push_back({"", fmt::format("units: millimetres assumed ({} files carry no unit): "
                                           "give --units m or --units in if they are not",
                                           mesh.format)});
  }
  out.cad.mm_per_file_unit = metres_per_unit * 1e3;
  if (mesh.y_up) {
    out.found.push_back({"",
                         "axes: glTF's +Y up turned to the model's +Z up "
                         "((x, y, z) in the file is (x, -z, y) here)"});
  } else {
    out.guessed.push_back(
        {"", fmt::format("axes: as in the {} file, +z taken as up", mesh.format)});
  }

  for (const MeshPart& part : mesh.parts) {
    std::vector<Vector3> corners;
    corners.reserve(part.corners.size());
    for (const Vector3& p : part.corners) {
      const Vector3 q = mesh.y_up ? Vector3(p.x(), -p.z(), p.y()) : p;
      corners.push_back(q * out.cad.mm_per_file_unit);
    }
    std::vector<TriangleMesh> shells = split_shells(weld(corners));
    const std::string where = part.path.empty() ? std::string("(unnamed)") : part.path;
    if (shells.empty()) {
      throw InputError({file.string(), 0, 0},
                       fmt::format("mesh '{}': every triangle has a repeated corner", where));
    }
    for (std::size_t k = 0; k < shells.size(); ++k) {
      TriangleMesh& shell = shells[k];
      if (const auto problem = closed_surface_problem(shell)) {
        throw InputError({file.string(), 0, 0}, fmt::format("mesh '{}': {}", where, *problem));
      }
      SolidInstance s;
      s.name = part.name;
      s.path = part.path;
      s.index_path = part.index_path;
      s.material = part.material;
      if (shells.size() > 1) {  // several closed shells in one node: each its own component
        s.name = fmt::format("{}_solid{}", part.name, k + 1);
        s.index_path.push_back(static_cast<int>(k) + 1);
      }
      if (signed_volume(shell) < 0.0) {
        flip(shell);
        out.found.push_back(
            {s.name.empty() ? where : s.name, "the mesh's triangles face inward; turned outward"});
      }
      out.cylinders.push_back(fit_mesh_cylinders(shell, kMinCylinderCoverage));
      out.triangles.push_back(static_cast<int>(shell.triangles.size()));
      try {
        s.solid = solid_from_mesh(shell);
      } catch (const std::runtime_error& e) {
        throw InputError({file.string(), 0, 0},
                         fmt::format("mesh '{}': not made a solid ({})", where, e.what()));
      }
      out.cad.solids.push_back(std::move(s));
    }
  }
  return out;
}

void add_mesh_features(SolidGeometry& g, const SolidFaces& faces,
                       const std::vector<MeshCylinder>& cylinders, int triangles) {
  g.mesh_triangles = triangles;
  std::erase_if(g.planes, [&](const PlanarFace& p) {
    return std::any_of(cylinders.begin(), cylinders.end(),
                       [&](const MeshCylinder& c) { return is_facet_of(p, c); });
  });
  for (PlanarFace& p : g.planes) {
    p.from_mesh = true;
    const TopoDS_Face& face = faces.faces[static_cast<std::size_t>(p.face)];
    for (TopExp_Explorer e(face, TopAbs_VERTEX); e.More(); e.Next()) {
      const gp_Pnt q = BRep_Tool::Pnt(TopoDS::Vertex(e.Current()));
      const Vector3 v(q.X(), q.Y(), q.Z());
      p.fit_residual = std::max(p.fit_residual, std::abs((v - p.centroid).dot(p.normal)));
    }
  }
  for (const MeshCylinder& c : cylinders) {
    CylinderFeature f;
    f.point = c.point;
    f.direction = c.direction;
    f.radius = c.radius;
    f.convex = c.convex;
    f.t_min = c.t_min, f.t_max = c.t_max;
    f.coverage = c.coverage;
    f.from_mesh = true;
    f.fit_residual = c.residual;
    g.cylinders.push_back(f);
    ++g.mesh_cylinders;
    g.worst_fit = std::max(g.worst_fit, c.residual);
  }
  g.axis = common_axis(g.cylinders);
}

}  // namespace maintbot::cad::internal
