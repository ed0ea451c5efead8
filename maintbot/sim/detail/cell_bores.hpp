// Bores of a generated cell (cell.cpp): where the model's concentric contacts put a hole through
// a part, and the convex pieces MuJoCo collides instead of the holed solid (MuJoCo collides a
// geom as its convex hull, so a hole has to be built around, not cut). Sim-private.
#pragma once

#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::sim {

// A round hole in a component C. Frame B on C: z along the bore axis, pointing out of the mouth
// (the end a pin enters from), the axis through (x0, y0) of B; B's origin is C's.
struct Bore {
  Pose X_CB = Pose::Identity();
  Vector3 axis_B = Vector3::Zero();  // (x0, y0, 0): where the axis crosses B's xy plane
  double radius = 0.0;               // of the hole, clearance included
  double bottom_z = 0.0;             // in B: the floor of a blind hole, or the far face (through)
  double top_z = 0.0;                // in B: the mouth's face
  double chamfer = 0.0;
  bool through = true;
};

// The least radial clearance the cell gives a pin in its bore: a nominal line-on-line fit (CAD
// draws the shaft and the bore at one diameter) is simulated with this play, since a zero-play
// fit of polygonal pieces locks.
inline constexpr double kMinimumBoreClearance = 5e-5;  // m

// The bores of component `c`: one for each concentric contact in which c's feature is a hole that
// a round pin of the other component passes through. Screw shanks and hose plugs are no pins
// here (they do not collide; a thread or latch holds them), and two base components never touch
// in the cell, so neither makes a bore. Throws InputError at the contact for a hole the cell
// cannot build (not along one of a box's or cylinder's own axes, a pin wider than the hole, or
// neither part a pin).
[[nodiscard]] std::vector<Bore> bores_of(const model::Assembly& a, std::size_t c);

// The convex geoms of C with its bores (at most one), in C's body frame, with the geom
// attributes `cls`. A box gets an octagonal bore, a cylinder a twelve-sided ring.
[[nodiscard]] std::string bored_geoms(const std::string& body, const model::Component& c,
                                      const std::vector<Bore>& bores, const std::string& cls);

}  // namespace maintbot::sim
