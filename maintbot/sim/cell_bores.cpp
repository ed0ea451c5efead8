#include "maintbot/sim/detail/cell_bores.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "maintbot/core/error.hpp"
#include "maintbot/sim/detail/mjcf_text.hpp"

namespace maintbot::sim {
namespace {

using model::Assembly;
using model::Component;
using model::ComponentKind;
using model::ContactType;
using model::Feature;
using model::FeatureType;
using model::ShapeType;

constexpr double kAxisTolerance = 1e-3;  // |1 - cos| of an axis along a principal direction
constexpr int kRingSides = 12;           // of a bore through a cylinder

// A pin: a cylinder whose own axis is the feature's axis and whose radius is the feature's
// (a shaft, a peg). Its radius, or nothing.
std::optional<double> pin_radius(const Component& c, const Feature& axis) {
  if (c.shape.type != ShapeType::kCylinder) return std::nullopt;
  if (std::abs(axis.n_C.z()) < 1.0 - kAxisTolerance || axis.p_CF.head<2>().norm() > 1e-6) {
    return std::nullopt;
  }
  if (c.shape.radius > axis.radius + 1e-6) return std::nullopt;
  return c.shape.radius;
}

// The principal axis of C (0, 1, 2 for x, y, z) that `n` lies along, or -1.
int principal_axis(const Vector3& n) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(n[i]) >= 1.0 - kAxisTolerance) return i;
  }
  return -1;
}

// R_CB with z_B = sign * e_i and x_B the next principal axis (the identity for +z).
Rotation bore_rotation(int i, double sign) {
  Rotation R;
  const Vector3 z = sign * Vector3::Unit(i);
  const Vector3 x = Vector3::Unit((i + 1) % 3);
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

// Half extents of C's shape along B's axes.
Vector3 half_extents_B(const Component& c, const Rotation& R_CB) {
  const Vector3 h_C = c.shape.type == ShapeType::kBox
                          ? Vector3(0.5 * c.shape.box_size)
                          : Vector3(c.shape.radius, c.shape.radius, 0.5 * c.shape.length);
  return (R_CB.transpose().cwiseAbs() * h_C).eval();
}

// The plane of C in a planar contact with `pin`, as a height along `n` from C's origin.
std::optional<double> floor_along(const Assembly& a, std::size_t c, std::size_t pin,
                                  const Vector3& n) {
  for (const std::size_t j : a.contacts_of(c)) {
    const model::Contact& contact = a.contact(j);
    if (contact.type != ContactType::kPlanar || contact.other(c) != pin) continue;
    const std::size_t f = contact.component_a == c ? contact.feature_a : contact.feature_b;
    const Feature& plane = a.component(c).features[f];
    if (std::abs(plane.n_C.dot(n)) >= 1.0 - kAxisTolerance) return plane.p_CF.dot(n);
  }
  return std::nullopt;
}

Bore make_bore(const Assembly& a, std::size_t c, std::size_t pin, const model::Contact& contact,
               const Feature& hole, double pin_r) {
  const Component& holed = a.component(c);
  const int i = principal_axis(hole.n_C);
  const bool round = holed.shape.type == ShapeType::kCylinder;
  if (i < 0 || (round && (i != 2 || hole.p_CF.head<2>().norm() > 1e-6))) {
    throw InputError(
        contact.where,
        fmt::format("the simulated cell bores {} only along {}; this hole's axis is "
                    "({:.3f}, {:.3f}, {:.3f}) in {}",
                    holed.name, round ? "the cylinder's own axis" : "one of the box's own axes",
                    hole.n_C.x(), hole.n_C.y(), hole.n_C.z(), holed.name),
        contact.name);
  }
  if (hole.radius < pin_r - 1e-6) {
    throw InputError(contact.where,
                     fmt::format("{}'s pin (radius {:.2f} mm) is wider than the hole in {} (radius "
                                 "{:.2f} mm): a press fit is not simulated",
                                 a.component(pin).name, 1e3 * pin_r, holed.name, 1e3 * hole.radius),
                     contact.name);
  }
  // The mouth faces away from a blind hole's floor (the pin stands on it).
  double sign = hole.n_C[i] > 0.0 ? 1.0 : -1.0;
  const auto floor = floor_along(a, c, pin, sign * Vector3::Unit(i));
  if (floor && *floor > 0.0) sign = -sign;
  Bore bore;
  bore.X_CB.linear() = bore_rotation(i, sign);
  const Vector3 h = half_extents_B(holed, bore.X_CB.linear());
  const Vector3 p_B = bore.X_CB.linear().transpose() * hole.p_CF;
  bore.axis_B = Vector3(p_B.x(), p_B.y(), 0.0);
  bore.radius = std::max(hole.radius, pin_r + kMinimumBoreClearance);
  bore.top_z = h.z();
  bore.bottom_z = floor ? -std::abs(*floor) : -h.z();
  bore.through = !floor;
  bore.chamfer = hole.chamfer;
  const double wall = round ? holed.shape.radius - bore.radius
                            : std::min(h.x() - std::abs(p_B.x()), h.y() - std::abs(p_B.y())) -
                                  bore.radius - bore.chamfer;
  if (wall < 1e-3) {
    throw InputError(contact.where,
                     fmt::format("the hole for {} breaks out of {} (its wall would be {:.2f} mm)",
                                 a.component(pin).name, holed.name, 1e3 * wall),
                     contact.name);
  }
  if (round && bore.chamfer > 0.0) {
    throw InputError(contact.where,
                     fmt::format("the simulated cell builds a chamfer only at a bore in a box; "
                                 "{} is a cylinder",
                                 holed.name),
                     contact.name);
  }
  return bore;
}

// Named boxes in C, given in B: half-extents h and centre p, turned by yaw about z_B and then by
// tilt about the box's own y.
class BoxWriter {
 public:
  BoxWriter(std::string& xml, std::string body, const Pose& X_CB, std::string cls)
      : xml_(xml), body_(std::move(body)), X_CB_(X_CB), cls_(std::move(cls)) {}

  void operator()(const std::string& name, const Vector3& h, const Vector3& p, double yaw,
                  double tilt) const {
    if ((h.array() <= 0.0).any()) return;
    Pose X_BG = Pose::Identity();
    X_BG.translation() = p;
    X_BG.linear() =
        (Eigen::AngleAxisd(yaw, Vector3::UnitZ()) * Eigen::AngleAxisd(tilt, Vector3::UnitY()))
            .toRotationMatrix();
    xml_ += fmt::format(R"(<geom name="{}_{}" type="box" size="{:.9g} {:.9g} {:.9g}" {} {}/>)",
                        body_, name, h.x(), h.y(), h.z(), pose_attributes(X_CB_ * X_BG), cls_);
  }

 private:
  std::string& xml_;
  std::string body_;
  Pose X_CB_;
  std::string cls_;
};

// A box with an octagonal bore: a floor slab under a blind bore, a square frame around the bore's
// square opening of half-width r, and four corner blocks turned 45 degrees whose inner faces
// complete the octagon circumscribing the bore circle (every face at distance r from the axis, so
// the clearance is exact on all eight faces). A chamfer w makes the top w of the bore an octagon
// of radius r + w, with eight slabs tilted 45 degrees as the lead-in from r + w at the top face
// down to r.
std::string bored_box(const std::string& body, const Component& c, const Bore& bore,
                      const std::string& cls) {
  const Vector3 half = half_extents_B(c, bore.X_CB.linear());
  const double top = bore.top_z;
  const double r = bore.radius;
  const double w = bore.chamfer;
  const double x0 = bore.axis_B.x();
  const double y0 = bore.axis_B.y();
  std::string xml;
  const BoxWriter box(xml, body, bore.X_CB, cls);
  box("floor", {half.x(), half.y(), 0.5 * (bore.bottom_z + half.z())},
      {0.0, 0.0, 0.5 * (bore.bottom_z - half.z())}, 0.0, 0.0);
  // The walls of an octagonal opening of radius rho between heights z0 and z1.
  const auto octagon = [&](const std::string& tag, double rho, double z0, double z1) {
    const double hz = 0.5 * (z1 - z0);
    const double z = 0.5 * (z0 + z1);
    box(tag + "wall_px", {0.5 * (half.x() - x0 - rho), half.y(), hz},
        {0.5 * (x0 + rho + half.x()), 0.0, z}, 0.0, 0.0);
    box(tag + "wall_nx", {0.5 * (half.x() + x0 - rho), half.y(), hz},
        {0.5 * (x0 - rho - half.x()), 0.0, z}, 0.0, 0.0);
    box(tag + "wall_py", {rho, 0.5 * (half.y() - y0 - rho), hz},
        {x0, 0.5 * (y0 + rho + half.y()), z}, 0.0, 0.0);
    box(tag + "wall_ny", {rho, 0.5 * (half.y() + y0 - rho), hz},
        {x0, 0.5 * (y0 - rho - half.y()), z}, 0.0, 0.0);
    const double thickness_half = 0.5 * (std::numbers::sqrt2 - 1.0) * rho;
    const double tangent_half = (std::numbers::sqrt2 - 1.0) * rho;
    for (int k = 0; k < 4; ++k) {
      const double angle = std::numbers::pi / 4.0 + k * std::numbers::pi / 2.0;
      const double d = rho + thickness_half;
      box(fmt::format("{}corner{}", tag, k), {thickness_half, tangent_half, hz},
          {x0 + d * std::cos(angle), y0 + d * std::sin(angle), z}, angle, 0.0);
    }
  };
  octagon("", r, bore.bottom_z, top - w);
  if (w > 0.0) {
    octagon("mouth_", r + w, top - w, top);
    // Lead-in slabs: the inner face of each runs from (r, top - w) to (r + w, top) in the
    // face's radial-vertical plane; 1.2 times the depth needed to fill the triangle behind it,
    // and wide enough to meet its neighbours at the mouth's corners.
    const double along_half = 0.5 * std::numbers::sqrt2 * w;
    const double depth_half = 0.6 * w / std::numbers::sqrt2;
    const double tangent_half = std::tan(std::numbers::pi / 8.0) * (r + w);
    for (int k = 0; k < 8; ++k) {
      const double angle = k * std::numbers::pi / 4.0;
      // Mid-point of the face, moved half a slab depth into the material (outwards, downwards).
      const double radial = r + 0.5 * w + depth_half / std::numbers::sqrt2;
      const double z = top - 0.5 * w - depth_half / std::numbers::sqrt2;
      // The slab's x is the radial direction tilted up by 45 degrees: turned about its own y.
      box(fmt::format("lead_in{}", k), {along_half, tangent_half, depth_half},
          {x0 + radial * std::cos(angle), y0 + radial * std::sin(angle), z}, angle,
          -std::numbers::pi / 4.0);
    }
  }
  return xml;
}

// A cylinder of radius R with a coaxial bore of radius r: twelve slabs round the axis, each inner
// face at r (the twelve-gon circumscribing the bore circle, so the play is exact on every face)
// and each outer face at R (the twelve-gon circumscribing the cylinder, 3.5 % wider at its
// corners); a disc under a blind bore.
std::string bored_cylinder(const std::string& body, const Component& c, const Bore& bore,
                           const std::string& cls) {
  const double R = c.shape.radius;
  const double r = bore.radius;
  std::string xml;
  const BoxWriter box(xml, body, bore.X_CB, cls);
  const double half_length = 0.5 * c.shape.length;
  if (!bore.through) {
    const double h = 0.5 * (bore.bottom_z + half_length);
    const Vector3 centre = bore.X_CB * Vector3(0.0, 0.0, 0.5 * (bore.bottom_z - half_length));
    xml +=
        fmt::format(R"(<geom name="{}_floor" type="cylinder" size="{:.9g} {:.9g}" pos="{}" {}/>)",
                    body, R, h, vec(centre), cls);
  }
  const double hz = 0.5 * (bore.top_z - bore.bottom_z);
  const double z = 0.5 * (bore.top_z + bore.bottom_z);
  const double tangent_half = R * std::tan(std::numbers::pi / kRingSides);
  for (int k = 0; k < kRingSides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / kRingSides;
    const double radial = 0.5 * (R + r);
    box(fmt::format("ring{}", k), {0.5 * (R - r), tangent_half, hz},
        {radial * std::cos(angle), radial * std::sin(angle), z}, angle, 0.0);
  }
  return xml;
}

}  // namespace

std::vector<Bore> bores_of(const Assembly& a, std::size_t c) {
  std::vector<Bore> bores;
  const Component& holed = a.component(c);
  if (holed.kind == ComponentKind::kScrew || holed.kind == ComponentKind::kHose) return bores;
  for (const std::size_t k : a.contacts_of(c)) {
    const model::Contact& contact = a.contact(k);
    if (contact.type != ContactType::kConcentric) continue;
    const std::size_t other = contact.other(c);
    const Component& pin = a.component(other);
    if (pin.kind == ComponentKind::kScrew || pin.kind == ComponentKind::kHose) continue;
    if (holed.is_base() && pin.is_base()) continue;
    const std::size_t own = contact.component_a == c ? contact.feature_a : contact.feature_b;
    const std::size_t theirs = contact.component_a == c ? contact.feature_b : contact.feature_a;
    const Feature& hole = holed.features[own];
    if (pin_radius(holed, hole)) continue;  // c is the pin of this contact
    const auto pin_r = pin_radius(pin, pin.features[theirs]);
    if (!pin_r) {
      throw InputError(
          contact.where,
          fmt::format("neither {} nor {} is a round pin in the other's bore (a cylinder as wide as "
                      "its axis feature): the simulated cell collides each part as its shape",
                      holed.name, pin.name),
          contact.name);
    }
    bores.push_back(make_bore(a, c, other, contact, hole, *pin_r));
  }
  if (bores.size() > 1) {
    throw InputError(holed.where, "the simulated cell bores at most one hole through a part",
                     holed.name);
  }
  return bores;
}

std::string bored_geoms(const std::string& body, const Component& c, const std::vector<Bore>& bores,
                        const std::string& cls) {
  if (bores.empty()) return "";
  return c.shape.type == ShapeType::kBox ? bored_box(body, c, bores.front(), cls)
                                         : bored_cylinder(body, c, bores.front(), cls);
}

}  // namespace maintbot::sim
