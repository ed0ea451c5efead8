#include "maintbot/sim/cell.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/arm_kinematics.hpp"
#include "maintbot/sim/detail/cell_bores.hpp"
#include "maintbot/sim/detail/cell_tools.hpp"
#include "maintbot/sim/detail/mjcf_text.hpp"
#include "maintbot/sim/detail/mujoco_support.hpp"

namespace maintbot::sim {
namespace {

using model::Assembly;
using model::Component;
using model::ComponentKind;
using model::ContactType;
using model::FeatureType;

// Threaded joints: MuJoCo's soft constraints let a joint creep in proportion to its inverse
// inertia, so the thread equality and the thread friction only hold with armature (DESIGN.md saw
// the equality inert at zero armature). These values keep the thread within 1 % of its pitch and
// a seized thread from creeping under the clutch torque; they add inertia a real screw lacks,
// which only matters for accelerations far above those of a screwdriver.
constexpr double kThreadSlideArmature = 0.05;   // kg
constexpr double kThreadHingeArmature = 0.002;  // kg m^2

// Collision classes: the arm is contype 2 / conaffinity 1 (lwa4p.xml); the cell is 1 / 3, so
// cell-cell and arm-cell pairs collide and arm-arm pairs do not.
constexpr const char* kNoCollision = R"(contype="0" conaffinity="0")";

// Diagonal inertia of a solid box (full size) or cylinder about its centre.
Vector3 shape_inertia(const model::Shape& s, double mass) {
  if (s.type == model::ShapeType::kBox) {
    const Vector3& a = s.box_size;
    return mass / 12.0 *
           Vector3(a.y() * a.y() + a.z() * a.z(), a.x() * a.x() + a.z() * a.z(),
                   a.x() * a.x() + a.y() * a.y());
  }
  const double r2 = s.radius * s.radius;
  const double l2 = s.length * s.length;
  const double side = mass * (3.0 * r2 + l2) / 12.0;
  return {side, side, 0.5 * mass * r2};
}

double half_height(const model::Shape& s) {
  return s.type == model::ShapeType::kBox ? 0.5 * s.box_size.z() : 0.5 * s.length;
}

std::string shape_geom(const std::string& name, const model::Shape& s, double z_low, double z_high,
                       double radius_override, const std::string& extra) {
  const double center = 0.5 * (z_low + z_high);
  const double half = 0.5 * (z_high - z_low);
  if (s.type == model::ShapeType::kBox) {
    return fmt::format(
        R"(<geom name="{}" type="box" size="{:.9g} {:.9g} {:.9g}" pos="0 0 {:.9g}" {}/>)", name,
        0.5 * s.box_size.x(), 0.5 * s.box_size.y(), half, center, extra);
  }
  const double r = radius_override > 0.0 ? radius_override : s.radius;
  return fmt::format(
      R"(<geom name="{}" type="cylinder" size="{:.9g} {:.9g}" pos="0 0 {:.9g}" {}/>)", name, r,
      half, center, extra);
}

// MuJoCo 2.2.2 meets a cylinder and a box in one contact point (libccd) that wanders round the
// rim: parallel fingers closing on a standing cylinder touch it at opposite ends and tip it (a
// hose taken from its storage place came up 46 degrees off its axis). A capsule on the axis, as
// wide as the cylinder and ending a radius short of its end faces, shares the cylinder's side and
// meets a box along a line (two points); the end faces stay the cylinder's. Empty when the
// cylinder is too short for it.
std::string side_spine(const std::string& name, double radius, double z_low, double z_high,
                       const std::string& extra) {
  const double half = 0.5 * (z_high - z_low) - radius;
  if (half < 0.25 * radius) return "";
  const double center = 0.5 * (z_low + z_high);
  return fmt::format(
      R"(<geom name="{}" type="capsule" size="{:.9g}" fromto="0 0 {:.9g} 0 0 {:.9g}" mass="0" {}/>)",
      name, radius, center - half, center + half, extra);
}

// The plane feature of `c` whose outward normal is -z (a head's or shoulder's underside), as its
// z in C; nullopt when there is none.
std::optional<double> downward_plane_z(const Component& c) {
  for (const model::Feature& f : c.features) {
    if (f.type == FeatureType::kPlane && f.n_C.z() < -0.999 && f.p_CF.head<2>().norm() < 1e-9) {
      return f.p_CF.z();
    }
  }
  return std::nullopt;
}

struct Thread {
  std::size_t base = 0;
  const model::Feature* axis = nullptr;  // on the threaded component
  double pitch = 0.0;
  double length = 0.0;
};

std::optional<Thread> thread_of(const Assembly& a, std::size_t c) {
  for (const std::size_t k : a.contacts_of(c)) {
    const model::Contact& contact = a.contact(k);
    if (contact.type != ContactType::kScrewed) continue;
    const std::size_t other = contact.other(c);
    const std::size_t feature = contact.component_a == c ? contact.feature_a : contact.feature_b;
    if (!a.component(other).is_base()) {
      throw InputError(contact.where,
                       "the simulated cell only threads components into base components",
                       contact.name);
    }
    const model::Feature& axis = a.component(c).features[feature];
    if (axis.n_C.z() < 0.999 || axis.p_CF.head<2>().norm() > 1e-9) {
      throw InputError(contact.where,
                       "the simulated cell needs a thread axis along the component's +z through "
                       "its origin",
                       contact.name);
    }
    return Thread{other, &axis, contact.pitch, contact.thread_length};
  }
  return std::nullopt;
}

struct Retention {
  std::size_t holder = 0;
  double force = 0.0;
  Vector3 axis_C = Vector3::UnitZ();
};

// One latch per retaining contact, on the part it latches (Assembly::latched_part). A weld
// from each side doubled the pull it took to get the plug out (30 N at the F/T against the
// model's 15 N) and held the port's block to the hose.
std::optional<Retention> retention_of(const Assembly& a, std::size_t c) {
  for (const std::size_t k : a.contacts_of(c)) {
    if (a.latched_part(k) != c) continue;
    const model::Contact& contact = a.contact(k);
    const std::size_t feature = contact.component_a == c ? contact.feature_a : contact.feature_b;
    return Retention{contact.other(c), contact.retention_force,
                     a.component(c).features[feature].n_C};
  }
  return std::nullopt;
}

std::string inertial(const Component& c, double z_center) {
  const Vector3 I = shape_inertia(c.shape, c.mass);
  return fmt::format(R"(<inertial pos="0 0 {:.9g}" mass="{:.9g}" diaginertia="{}"/>)", z_center,
                     c.mass, vec(I));
}

// Lowest z (in C) of a component's colliding geometry: screws collide with their head only,
// hoses with their sleeve above the shoulder.
double colliding_bottom_z(const Component& c) {
  if (c.kind == ComponentKind::kScrew || c.kind == ComponentKind::kHose) {
    if (const auto z = downward_plane_z(c)) return *z;
  }
  return -half_height(c.shape);
}

// The contact attributes of a free cylinder. MuJoCo 2.2.2's cylinder-box point wanders round the
// rim, and with condim 3 nothing resists a turn about the normal: a free peg resting in its bore
// spins up on its own (0.4 deg/s, then 10 deg/s after 20 s with the arm at rest; fine positioning
// then chases its turning markers). condim 4 adds the torsional friction a flat end face has on
// its seat: (2/3) mu r for a uniformly loaded disc of radius r.
std::string free_cylinder_class(const Component& c) {
  return fmt::format(R"(class="cell" condim="4" friction="1 {:.6g} 0.0001")",
                     2.0 / 3.0 * c.shape.radius);
}

std::string component_geoms(const Assembly& a, std::size_t i, const std::string& body) {
  const Component& c = a.component(i);
  const double h = half_height(c.shape);
  const std::string cls = R"(class="cell")";
  std::string xml;
  if (c.kind == ComponentKind::kScrew || c.kind == ComponentKind::kHose) {
    // Head or sleeve collides; the shank or plug inside the other part does not (the thread
    // equality or the retention weld holds it there instead of a modelled bore).
    const double split = colliding_bottom_z(c);
    double inner_radius = 0.5 * c.shape.radius;
    for (const model::Feature& f : c.features) {
      if (f.type == FeatureType::kAxis && f.radius > 0.0) inner_radius = f.radius;
    }
    if (c.kind == ComponentKind::kHose && c.shape.type == model::ShapeType::kCylinder) {
      // A free round sleeve: held by fingers and stood in storage as a peg is (below).
      const std::string round = free_cylinder_class(c);
      xml += shape_geom(body + "_outer", c.shape, split, h, 0.0, round);
      xml += side_spine(body + "_side", c.shape.radius, split, h, round);
    } else {
      xml += shape_geom(body + "_outer", c.shape, split, h, 0.0, cls);
    }
    if (split > -h) {
      xml += shape_geom(body + "_inner", c.shape, -h, split, inner_radius,
                        std::string(kNoCollision) + R"( rgba="0.6 0.6 0.55 1")");
    }
    return xml;
  }
  const bool free_round =
      c.shape.type == model::ShapeType::kCylinder && !c.is_base() && !thread_of(a, i);
  if (const std::vector<Bore> bores = bores_of(a, i); !bores.empty()) {
    return bored_geoms(body, c, bores, free_round ? free_cylinder_class(c) : cls);
  }
  if (free_round) {
    // (A threaded cap's turn is the thread's, a base does not move.)
    const std::string round = free_cylinder_class(c);
    return shape_geom(body + "_geom", c.shape, -h, h, 0.0, round) +
           side_spine(body + "_side", c.shape.radius, -h, h, round);
  }
  return shape_geom(body + "_geom", c.shape, -h, h, 0.0, cls);
}

// A storage holder where the component's colliding geometry would not reach the table. A round
// part stored lying (its axis level) rests in a V of two slabs, touching it 45 degrees either side
// of its lowest line and meeting under it, on a post: it cannot roll, and the slabs stay below the
// axis' height so fingers that take the part across its axis pass them. Otherwise a post under
// the part's middle: half as wide as a box part (the fingers that take it by its sides reach past
// the post), a small square under a round one.
std::string storage_holder(const Component& c) {
  const Pose& X_WS = *c.X_WS;
  const std::string cls = R"(class="cell" rgba="0.35 0.35 0.4 1")";
  const bool round = c.shape.type == model::ShapeType::kCylinder;
  const Vector3 axis_W = X_WS.linear().col(2);
  if (round && std::abs(axis_W.z()) < 0.05) {
    const double R = c.shape.radius;
    const Vector3 centre = X_WS.translation();
    const Vector3 across = Vector3::UnitZ().cross(axis_W).normalized();
    const double v_bottom = centre.z() - R * std::numbers::sqrt2 * 0.95;
    if (v_bottom < 0.002) {
      throw InputError(c.where,
                       fmt::format("{} is stored lying on its side {:.1f} mm above the table: the "
                                   "cell's V holder needs its axis at least {:.1f} mm high",
                                   c.name, 1e3 * centre.z(), 1e3 * (centre.z() - v_bottom + 0.002)),
                       c.name);
    }
    std::string xml;
    const double half_along = 0.4 * c.shape.length;
    const double half_thickness = 0.0025;
    for (const double side : {1.0, -1.0}) {
      // Tangent point 45 degrees off the lowest line; the slab runs from a tenth of R above it
      // down its face to the V's bottom, its face through the tangent point.
      const Vector3 radial = (side * across - Vector3::UnitZ()).normalized();
      const Vector3 down_face = (-side * across - Vector3::UnitZ()).normalized();
      const Vector3 tangent = centre + R * radial;
      const double from = -0.1 * R;
      const double to = 0.9 * R;
      const Vector3 middle = tangent + 0.5 * (from + to) * down_face + half_thickness * radial;
      Pose X = Pose::Identity();
      X.linear().col(0) = down_face.cross(radial);  // along the part's axis
      X.linear().col(1) = down_face;
      X.linear().col(2) = radial;
      X.translation() = middle;
      xml +=
          fmt::format(R"(<geom name="holder_{}_{}" type="box" size="{:.9g} {:.9g} {:.9g}" {} {}/>)",
                      c.name, side > 0.0 ? "v1" : "v2", half_along, 0.5 * (to - from),
                      half_thickness, pose_attributes(X), cls);
    }
    xml += fmt::format(
        R"(<geom name="holder_{}" type="box" size="0.004 0.004 {:.9g}" pos="{:.9g} {:.9g} {:.9g}" {}/>)",
        c.name, 0.5 * v_bottom, centre.x(), centre.y(), 0.5 * v_bottom, cls);
    return xml;
  }
  const double support_z = (X_WS * Vector3(0.0, 0.0, colliding_bottom_z(c))).z();
  if (support_z <= 0.002) return "";
  const double small = std::max(1.5 * c.shape.radius, 0.008);
  const double half_x = round ? small : 0.25 * c.shape.box_size.x();
  const double half_y = round ? small : 0.25 * c.shape.box_size.y();
  return fmt::format(
      R"(<geom name="holder_{}" type="box" size="{:.9g} {:.9g} {:.9g}" pos="{:.9g} {:.9g} {:.9g}" euler="0 0 {:.9g}" class="cell" rgba="0.35 0.35 0.4 1"/>)",
      c.name, half_x, half_y, 0.5 * support_z, X_WS.translation().x(), X_WS.translation().y(),
      0.5 * support_z,
      std::atan2(X_WS.linear()(1, 0), X_WS.linear()(0, 0)) * 180.0 / std::numbers::pi);
}

// The wrist camera renders single-sampled (offsamples 0): a multisampled depth buffer resolves to
// one of its samples, off the pixel's centre, and every depth image came out shifted by it. And
// cylinders in 128 slices: MuJoCo's 28 put the flats of the 0.12 m tank 0.75 mm inside its
// radius, and the tank was fitted 0.57 mm off (0.04 mm now).
std::string header(const std::string& name, const robot::CameraIntrinsics& cam) {
  return fmt::format(
      R"(<mujoco model="{}"><include file="arm.xml"/>)"
      R"(<size nconmax="400" njmax="1200"/><option jacobian="sparse" cone="elliptic" noslip_iterations="10"/>)"
      R"(<visual><global offwidth="{}" offheight="{}"/><map znear="0.01" zfar="20"/><quality shadowsize="0" offsamples="0" numslices="128"/></visual>)"
      R"(<default><default class="cell"><geom contype="1" conaffinity="3" solref="0.004 1" solimp="0.95 0.99 0.001" rgba="0.7 0.65 0.5 1"/></default></default>)"
      R"(<asset><texture name="sky" type="skybox" builtin="flat" rgb1="0.9 0.9 0.9" rgb2="0.9 0.9 0.9" width="8" height="8"/></asset>)"
      "\n",
      name, std::max(cam.width, 64), std::max(cam.height, 64));
}

std::string table() {
  return R"(<light pos="0.4 0 2" dir="0 0 -1" directional="true"/>)"
         R"(<geom name="table" type="box" size="0.7 0.7 0.02" pos="0.3 0 -0.02" class="cell" rgba="0.55 0.5 0.45 1"/>)"
         "\n";
}

}  // namespace

CellDescription build_cell(const Assembly& a, const std::string& arm_mjcf_path) {
  CellDescription cell;
  CellLayout& layout = cell.layout;
  layout.name = a.name();
  layout.camera = a.camera().intrinsics;
  layout.camera_rate_hz = a.camera().rate_hz;
  layout.q_home = home_configuration(arm_mjcf_path);

  std::string world = table();
  std::string equality;
  std::string actuators;
  std::string contact;
  const double two_pi = 2.0 * std::numbers::pi;

  for (std::size_t i = 0; i < a.components().size(); ++i) {
    const Component& c = a.component(i);
    const std::string body = "c_" + c.name;
    ComponentLayout info;
    info.name = c.name;
    info.kind = c.kind;
    info.markers_C = c.markers_C;
    info.graspable = !c.is_base() && !c.grasps.empty();
    const Pose X_WC = a.X_WC(i);
    if (c.is_base()) {
      info.role = ComponentRole::kStatic;
      world += fmt::format(R"(<body name="{}" {}>)", body, pose_attributes(X_WC));
      world += component_geoms(a, i, body);
      world += "</body>\n";
    } else if (const auto thread = thread_of(a, i)) {
      info.role = ComponentRole::kThreaded;
      info.thread = ThreadLayout{thread->pitch, thread->length, kDefaultThreadFriction};
      info.drivable = c.kind == ComponentKind::kScrew;
      world += fmt::format(R"(<body name="{}" {}>)", body, pose_attributes(X_WC));
      const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
      const char* names[3] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        // The axial slide gets the seat as its lower limit (switched on while threaded).
        const std::string range =
            k == 2 ? fmt::format(R"( range="0 {:.9g}")", thread->length + 0.05) : "";
        world += fmt::format(R"(<joint name="{}_t{}" type="slide" axis="{}" armature="{}"{}/>)",
                             body, names[k], axes[k], kThreadSlideArmature, range);
      }
      for (int k = 0; k < 3; ++k) {
        // The turn gets the seat too. A driver's torque acts on the turn: through the lead it
        // would press on the slide's limit with kilonewtons, and the thread's coupling gives way
        // first (a screw turned on at full speed past its seat). Met by a stop of its own, the
        // turn stalls the clutch. The stop gives like a seal (10 ms), so a wrist turning a part
        // onto it feels the torque rise over a few periods rather than in one.
        const std::string range =
            k == 2 ? fmt::format(R"( range="0 {:.9g}" solreflimit="0.01 1")",
                                 (thread->length + 0.05) * two_pi / thread->pitch)
                   : "";
        world +=
            fmt::format(R"(<joint name="{}_r{}" type="hinge" axis="{}" armature="{}" {}{}/>)", body,
                        names[k], axes[k], kThreadHingeArmature,
                        R"(solreffriction="0.002 1" solimpfriction="0.99 0.999 0.001")", range);
      }
      world += inertial(c, 0.0) + component_geoms(a, i, body);
      world +=
          fmt::format(R"(<site name="{}_head" pos="0 0 {:.9g}"/>)", body, half_height(c.shape));
      world += "</body>\n";
      // DESIGN.md: a joint-equality thread is inert without hinge armature and a stiff solref.
      constexpr const char* kStiff = R"(solref="0.002 1" solimp="0.99 0.999 0.001")";
      equality += fmt::format(
          R"(<joint name="{0}_thread" joint1="{0}_tz" joint2="{0}_rz" polycoef="0 {1:.12g} 0 0 0" {2}/>)",
          body, thread->pitch / two_pi, kStiff);
      for (const char* lock : {"tx", "ty", "rx", "ry"}) {
        equality +=
            fmt::format(R"(<joint name="{0}_lock_{1}" joint1="{0}_{1}" polycoef="0 0 0 0 0" {2}/>)",
                        body, lock, kStiff);
      }
      contact += fmt::format(R"(<exclude body1="{}" body2="c_{}"/>)", body,
                             a.component(thread->base).name);
    } else {
      info.role = ComponentRole::kFree;
      world += fmt::format(R"(<body name="{}" {}><freejoint name="{}_free"/>)", body,
                           pose_attributes(X_WC), body);
      world += inertial(c, 0.0) + component_geoms(a, i, body);
      if (const auto retention = retention_of(a, i)) {
        info.retention_force_n = retention->force;
        info.retention_axis_C = retention->axis_C;
        equality += fmt::format(
            R"(<weld name="{}_retain" body1="c_{}" body2="{}" solref="0.004 1" solimp="0.99 0.999 0.001"/>)",
            body, a.component(retention->holder).name, body);
      }
      world += "</body>\n";
    }
    if (c.X_WS && !c.is_base()) world += storage_holder(c);
    layout.components.push_back(std::move(info));
  }

  for (const model::Tool& tool : a.tools()) {
    ToolLayout info;
    add_tool(world, equality, actuators, contact, tool, info,
             fmt::format("link{}", layout.q_home.size()));
    layout.tools.push_back(info);
  }
  for (const model::Tool& tool : a.tools()) {
    add_tool_welds(equality, tool, layout.components);
  }

  std::string xml = header(a.name(), layout.camera);
  xml += "<worldbody>\n" + world + "</worldbody>\n";
  if (!equality.empty()) xml += "<equality>" + equality + "</equality>\n";
  if (!actuators.empty()) xml += "<actuator>" + actuators + "</actuator>\n";
  if (!contact.empty()) xml += "<contact>" + contact + "</contact>\n";
  xml += "</mujoco>\n";

  cell.mjcf.main_file = "cell.xml";
  cell.mjcf.files = {{"cell.xml", std::move(xml)}, {"arm.xml", arm_mjcf_text(arm_mjcf_path)}};
  return cell;
}

CellDescription build_arm_cell(const std::string& arm_mjcf_path) {
  CellDescription cell;
  cell.layout.name = "arm";
  cell.layout.camera = {300.0, 300.0, 160.0, 120.0, 320, 240};
  cell.layout.q_home = home_configuration(arm_mjcf_path);
  std::string xml = header("arm", cell.layout.camera);
  xml += "<worldbody>\n" + table() + "</worldbody></mujoco>\n";
  cell.mjcf.main_file = "cell.xml";
  cell.mjcf.files = {{"cell.xml", std::move(xml)}, {"arm.xml", arm_mjcf_text(arm_mjcf_path)}};
  return cell;
}

}  // namespace maintbot::sim
