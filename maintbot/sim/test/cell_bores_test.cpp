// The cell's bores (issue 18): a hole along any of a part's own axes, through a base box or a
// free cylinder, built of convex pieces whose faces stand exactly the model's radius off the
// axis; and the holes the cell cannot build refused at their contact in the file.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "maintbot/core/error.hpp"
#include "sim_test_support.hpp"

namespace maintbot::sim {
namespace {

constexpr double kPinRadius = 0.010;
constexpr double kBoreRadius = 0.0102;  // 0.2 mm radial play

// A block (base box) or a collar (free cylinder) with a bore along `direction`, and a free pin on
// the bore's axis. `rpy` turns the pin's own z (and the collar's) onto the direction.
std::string bored_assembly(const std::string& holder_shape, const std::string& direction,
                           const std::string& rpy, double pin_radius = kPinRadius,
                           double pin_shape_radius = 0.0) {
  const std::string holder = holder_shape == "box" ? fmt::format(R"(  - name: holder
    kind: base
    mass: 1.0
    pose: {{xyz: [0, 0, 0.06]}}
    shape: {{type: box, size: [0.08, 0.08, 0.08]}}
    features:
      - {{name: hole, type: axis, point: [0, 0, 0], direction: {}, radius: {}}}
)",
                                                                 direction, kBoreRadius)
                                                   : fmt::format(R"(  - name: holder
    kind: part
    mass: 0.3
    pose: {{xyz: [0, 0, 0.06], rpy_deg: {}}}
    shape: {{type: cylinder, radius: 0.03, length: 0.03}}
    features:
      - {{name: hole, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: {}}}
    storage: {{xyz: [0.3, -0.3, 0.05], rpy_deg: {}}}
)",
                                                                 rpy, kBoreRadius, rpy);
  const std::string pin = fmt::format("{{type: cylinder, radius: {}, length: 0.05}}",
                                      pin_shape_radius > 0.0 ? pin_shape_radius : pin_radius);
  return fmt::format(
      R"(name: bores
assembly_pose: {{xyz: [0.45, 0, 0]}}
camera: {{width: 320, height: 240, fx: 300, fy: 300, cx: 160, cy: 120, rate_hz: 20}}
tools:
  - {{name: gripper, kind: gripper, rack_pose: {{xyz: [0.1, 0.42, 0.05], rpy_deg: [180, 0, -103]}},
     mass: 0.8, max_opening: 0.1, grip_force_N: 60}}
components:
{}  - name: pin
    kind: {}
    mass: 0.1
    pose: {{xyz: [0, 0, 0.06], rpy_deg: {}}}
    shape: {}
    features:
      - {{name: axis, type: axis, point: [0, 0, 0], direction: [0, 0, 1], radius: {}}}
{}contacts:
  - {{name: pin_in_hole, type: concentric, a: pin.axis, b: holder.hole}}
)",
      holder, holder_shape == "box" ? "peg" : "base", rpy, pin, pin_radius,
      holder_shape == "box"
          ? fmt::format("    storage: {{xyz: [0.3, -0.3, 0.05], rpy_deg: {}}}\n", rpy)
          : "");
}

// Deepest penetration (m, positive) between the pin's and the holder's geoms with the pin moved
// by `offset_W` from its model pose (no step: the geometry only).
double penetration(SimulatedRobot& robot, const Vector3& offset_W) {
  const mjModel* m = MujocoAccess::model(robot);
  auto* d = const_cast<mjData*>(MujocoAccess::data(robot));
  const int pin = mj_name2id(m, mjOBJ_BODY, "c_pin");
  const int holder = mj_name2id(m, mjOBJ_BODY, "c_holder");
  const int moved = m->body_jntnum[pin] > 0 ? pin : holder;  // the one with a free joint
  const double sign = moved == pin ? 1.0 : -1.0;
  const int adr = m->jnt_qposadr[m->body_jntadr[moved]];
  const Vector3 start(d->qpos[adr], d->qpos[adr + 1], d->qpos[adr + 2]);
  for (int k = 0; k < 3; ++k) d->qpos[adr + k] = start[k] + sign * offset_W[k];
  mj_forward(m, d);
  double deepest = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1];
    const int b2 = m->geom_bodyid[d->contact[i].geom2];
    if ((b1 == pin && b2 == holder) || (b1 == holder && b2 == pin)) {
      deepest = std::max(deepest, -d->contact[i].dist);
    }
  }
  for (int k = 0; k < 3; ++k) d->qpos[adr + k] = start[k];
  mj_forward(m, d);
  return deepest;
}

struct BoreCase {
  std::string holder;     // box or cylinder
  std::string direction;  // the hole's axis in the holder (box) ...
  std::string rpy;        // ... and the turn that puts the pin (and a collar) on it
  Vector3 axis_W;
};

class CellBore : public ::testing::TestWithParam<BoreCase> {};

// Centred, the pin touches nothing; moved across the axis towards a face of the bore it is free
// up to the 0.2 mm of play and meets the face beyond it, on every face around the axis (eight for
// a box's octagon, twelve for a cylinder's twelve-gon), and a quarter of the play short of it
// nothing touches yet.
TEST_P(CellBore, FacesStandTheBoreRadiusOffTheAxisAllRound) {
  const BoreCase& c = GetParam();
  const model::Assembly a =
      model::load_assembly_from_string(bored_assembly(c.holder, c.direction, c.rpy), "bores.yaml");
  SimulatedRobot robot(build_cell(a, default_arm_mjcf_path()));
  const double play = kBoreRadius - kPinRadius;
  EXPECT_LT(penetration(robot, Vector3::Zero()), 1e-6);
  // The faces' normals of the box's octagon lie at multiples of 45 degrees from the box's own
  // axes, those of the twelve-gon at multiples of 30 degrees from the cylinder's x.
  const int sides = c.holder == "box" ? 8 : 12;
  int along = 0;
  c.axis_W.cwiseAbs().maxCoeff(&along);
  const Vector3 x_face = c.holder == "box" ? Vector3(Vector3::Unit((along + 1) % 3))
                                           : Vector3(a.X_WC(0).linear().col(0));
  const Vector3 y_face = c.axis_W.cross(x_face);
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / sides;
    const Vector3 n = std::cos(angle) * x_face + std::sin(angle) * y_face;
    EXPECT_LT(penetration(robot, 0.75 * play * n), 1e-6) << "face " << k;
    EXPECT_GT(penetration(robot, (play + 2e-4) * n), 1e-4) << "face " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AlongAnyAxis, CellBore,
    ::testing::Values(BoreCase{"box", "[0, 0, 1]", "[0, 0, 0]", Vector3::UnitZ()},
                      BoreCase{"box", "[1, 0, 0]", "[0, 90, 0]", Vector3::UnitX()},
                      BoreCase{"box", "[-1, 0, 0]", "[0, -90, 0]", -Vector3::UnitX()},
                      BoreCase{"box", "[0, 1, 0]", "[-90, 0, 0]", Vector3::UnitY()},
                      BoreCase{"cylinder", "", "[0, 90, 0]", Vector3::UnitX()},
                      BoreCase{"cylinder", "", "[0, 0, 0]", Vector3::UnitZ()}));

// What the cell cannot build is refused at the contact, with what is missing.
void expect_refused(const std::string& yaml, const std::string& says) {
  const model::Assembly a = model::load_assembly_from_string(yaml, "bores.yaml");
  try {
    (void)build_cell(a, default_arm_mjcf_path());
    ADD_FAILURE() << "built a cell that should have been refused (" << says << ")";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find(says), std::string::npos) << e.message();
    EXPECT_EQ(e.where().file, "bores.yaml");
    EXPECT_GT(e.where().line, 0);
  }
}

TEST(CellBoreRefusal, AHoleOffTheBoxAxes) {
  expect_refused(bored_assembly("box", "[0.6, 0, 0.8]", "[0, 36.87, 0]"),
                 "only along one of the box's own axes");
}

TEST(CellBoreRefusal, APinWiderThanItsHole) {
  expect_refused(bored_assembly("box", "[0, 0, 1]", "[0, 0, 0]", 0.0103), "press fit");
}

// A shaft whose shape is wider than its axis feature (a collar's radius, as the CAD import's
// bounding cylinder gives it) is no pin for the gear's bore: the cell would collide the collar
// inside the gear.
TEST(CellBoreRefusal, NeitherPartIsARoundPin) {
  expect_refused(bored_assembly("box", "[0, 0, 1]", "[0, 0, 0]", kPinRadius, 0.015),
                 "neither holder nor pin is a round pin");
}

}  // namespace
}  // namespace maintbot::sim
