#include "maintbot/cad/detail/mesh_solid.hpp"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Shell.hxx>
#include <BRep_Builder.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace maintbot::cad::internal {
namespace {

constexpr double kVertexTolerance = 1e-7;  // mm, OCCT's Precision::Confusion()

bool closed(const TopoDS_Shape& solid) {
  bool any = false;
  for (TopExp_Explorer e(solid, TopAbs_SHELL); e.More(); e.Next()) {
    any = true;
    if (BRepCheck_Shell(TopoDS::Shell(e.Current())).Closed() != BRepCheck_NoError) return false;
  }
  return any;
}

TopoDS_Shape build(const TriangleMesh& mesh) {
  BRep_Builder builder;
  std::vector<TopoDS_Vertex> vertices(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vector3& p = mesh.vertices[i];
    builder.MakeVertex(vertices[i], gp_Pnt(p.x(), p.y(), p.z()), kVertexTolerance);
  }
  std::unordered_map<std::uint64_t, TopoDS_Edge> edges;
  const auto edge = [&](int a, int b) -> const TopoDS_Edge& {
    if (a > b) std::swap(a, b);
    const std::uint64_t key =
        (std::uint64_t{static_cast<std::uint32_t>(a)} << 32) | static_cast<std::uint32_t>(b);
    auto it = edges.find(key);
    if (it == edges.end()) {
      BRepBuilderAPI_MakeEdge make(vertices[static_cast<std::size_t>(a)],
                                   vertices[static_cast<std::size_t>(b)]);
      if (!make.IsDone()) throw std::runtime_error("mesh to solid: an edge could not be built");
      it = edges.emplace(key, make.Edge()).first;
    }
    return it->second;
  };
  TopoDS_Shell shell;
  builder.MakeShell(shell);
  for (const auto& t : mesh.triangles) {
    BRepBuilderAPI_MakeWire wire(edge(t[0], t[1]), edge(t[1], t[2]), edge(t[2], t[0]));
    if (!wire.IsDone()) throw std::runtime_error("mesh to solid: a triangle's wire is not closed");
    BRepBuilderAPI_MakeFace make(wire.Wire(), true);
    if (!make.IsDone()) throw std::runtime_error("mesh to solid: a triangle is not planar");
    TopoDS_Face face = make.Face();
    const Vector3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vector3 n = (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                          .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a);
    const gp_Dir d = BRepAdaptor_Surface(face).Plane().Axis().Direction();
    double along = n.dot(Vector3(d.X(), d.Y(), d.Z()));
    if (face.Orientation() == TopAbs_REVERSED) along = -along;
    if (along < 0.0) face.Reverse();
    builder.Add(shell, face);
  }
  shell.Closed(true);
  TopoDS_Solid solid;
  builder.MakeSolid(solid);
  builder.Add(solid, shell);
  if (!closed(solid)) throw std::runtime_error("mesh to solid: the shell is not closed");

  ShapeUpgrade_UnifySameDomain unify(solid, true, true, false);
  unify.SetLinearTolerance(kMeshPlaneTolerance);
  unify.SetAngularTolerance(kMeshPlaneAngle);
  unify.Build();
  for (TopExp_Explorer e(unify.Shape(), TopAbs_SOLID); e.More(); e.Next()) {
    if (closed(e.Current())) return e.Current();
  }
  return solid;  // unmerged triangles: still the same solid, only more faces
}

}  // namespace

TopoDS_Shape solid_from_mesh(const TriangleMesh& mesh) {
  try {
    return build(mesh);
  } catch (const Standard_Failure& e) {
    throw std::runtime_error(std::string("mesh to solid: ") + e.GetMessageString());
  }
}

}  // namespace maintbot::cad::internal
