// The face classifier of the planar-overlap quadrature (detail/solid_geometry.hpp): a plane with
// many holes is classified as its outer wire and then only the holes around the point; on a grid
// of points it says what OCCT's classifier of the whole face says, holes and all.
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <Geom_Plane.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Ax2.hxx>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "maintbot/cad/detail/solid_geometry.hpp"

namespace maintbot::cad::internal {
namespace {

// A 100 × 60 × 5 mm plate with `holes` holes of 4 mm radius, apart, in rows of up to ten along
// x (y = 30, then 15 and 45); its top face (z = 5).
TopoDS_Face plate_top(int holes) {
  TopoDS_Shape plate = BRepPrimAPI_MakeBox(100.0, 60.0, 5.0).Shape();
  const int rows = (holes + 9) / 10;
  for (int k = 0; k < holes; ++k) {
    const int row = k / 10, in_row = std::min(holes - 10 * row, 10);
    const double x = 10.0 + 80.0 * (k % 10) / std::max(in_row - 1, 1);
    const double y = rows == 1 ? 30.0 : 15.0 + 30.0 * row / (rows - 1);
    const gp_Ax2 axis(gp_Pnt(x, y, -1.0), gp_Dir(0, 0, 1));
    plate = BRepAlgoAPI_Cut(plate, BRepPrimAPI_MakeCylinder(axis, 4.0, 7.0).Shape()).Shape();
  }
  for (TopExp_Explorer e(plate, TopAbs_FACE); e.More(); e.Next()) {
    const TopoDS_Face face = TopoDS::Face(e.Current());
    const auto plane = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(face));
    if (!plane.IsNull() && std::abs(plane->Location().Z() - 5.0) < 1e-9) return face;
  }
  ADD_FAILURE() << "no top face";
  return {};
}

TEST(FaceClassifier, AgreesWithTheWholeFaceOnAPlateWithManyHoles) {
  for (const int holes : {0, 3, 8, 20}) {
    SCOPED_TRACE(holes);
    const TopoDS_Face face = plate_top(holes);
    const FaceClassifier classifier(face);
    const BRepTopAdaptor_FClass2d whole(face, BRep_Tool::Tolerance(face));
    const gp_Pln plane = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(face))->Pln();
    int inside = 0, disagree = 0, points = 0;
    // A 0.7 mm grid over the plate and 5 mm around it (off the holes' rims but for chance).
    for (double x = -5.0; x <= 105.0; x += 0.7) {
      for (double y = -5.0; y <= 65.0; y += 0.7) {
        double u = 0, v = 0;
        ElSLib::Parameters(plane, gp_Pnt(x, y, 5.0), u, v);
        const TopAbs_State s = whole.Perform(gp_Pnt2d(u, v));
        const bool expected = s == TopAbs_IN || s == TopAbs_ON;
        const bool got = classifier.contains(Vector3(x, y, 5.0));
        inside += got ? 1 : 0;
        disagree += got != expected ? 1 : 0;
        ++points;
      }
    }
    EXPECT_EQ(disagree, 0) << "of " << points;
    // The inside is the plate less its holes: 6000 − 16π mm² a hole, at 0.49 mm² a point.
    EXPECT_NEAR(inside * 0.49, 6000.0 - holes * 16.0 * 3.14159265, 0.01 * 6000.0);
  }
  // A point in a hole is not in the face, one between holes is.
  const FaceClassifier eight(plate_top(8));
  EXPECT_FALSE(eight.contains(Vector3(10.0, 30.0, 5.0)));
  EXPECT_TRUE(eight.contains(Vector3(10.0, 40.0, 5.0)));
  EXPECT_FALSE(eight.contains(Vector3(10.0, 70.0, 5.0)));  // off the plate
}

}  // namespace
}  // namespace maintbot::cad::internal
