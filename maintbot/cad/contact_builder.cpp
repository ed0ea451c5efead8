// Features and contacts from the touches, the assembly's place, storage poses and tools
// (detail/model_builder.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "maintbot/cad/detail/model_builder.hpp"
#include "maintbot/core/units.hpp"

namespace maintbot::cad::internal {
namespace {

// Where the import puts the assembly and the removed parts (guesses the report names).
constexpr double kAssemblyX = 0.45;      // m, the assembly's centre in front of the arm
constexpr double kStorageRowY = -0.30;   // m, the first storage row
constexpr double kStorageStartX = 0.20;  // m
constexpr double kStorageEndX = 0.60;    // m, a row wraps after this
constexpr double kStorageGap = 0.02;     // m between stored parts

}  // namespace

std::size_t ModelBuilder::feature(std::size_t i, const std::string& key,
                                  const std::string& name_stem, model::FeatureType type,
                                  const Vector3& p_F, const Vector3& n_F, double radius_mm) {
  Part& part = parts_[i];
  if (const auto it = part.features.find(key); it != part.features.end()) return it->second;
  model::Component& c = result_.data.components[i];
  model::Feature f;
  f.type = type;
  f.name = name_stem;
  for (int k = 2; c.find_feature(f.name); ++k) f.name = fmt::format("{}_{}", name_stem, k);
  const Eigen::Matrix3d& R = c.X_AC.linear();
  f.p_CF = R.transpose() * (p_F - part.origin_F) * 1e-3;
  f.n_C = (R.transpose() * n_F).normalized();
  f.radius = radius_mm * 1e-3;
  c.features.push_back(f);
  return part.features[key] = c.features.size() - 1;
}

void ModelBuilder::add_contact(model::Contact k, const std::string& stem, ContactReport measured) {
  k.name = stem;
  const auto taken = [&](const std::string& n) {
    return std::any_of(result_.data.contacts.begin(), result_.data.contacts.end(),
                       [&](const model::Contact& c) { return c.name == n; });
  };
  for (int n = 2; taken(k.name); ++n) k.name = fmt::format("{}_{}", stem, n);
  measured.contact = k.name;
  measured.type = k.type;
  result_.report.contacts.push_back(measured);
  result_.data.contacts.push_back(std::move(k));
}

void ModelBuilder::add_contacts() {
  add_coaxial_contacts();
  add_planar_contacts();
  add_point_contacts();
}

void ModelBuilder::add_planar_contacts() {
  // Faces of one plane between the same two solids (a face split by holes or by a converter)
  // make one contact.
  struct Group {
    std::size_t a, b, plane_a, plane_b;
    double area = 0.0;
    Vector3 weighted = Vector3::Zero();
  };
  std::vector<Group> groups;
  const double cos_angle = std::cos(model::kModelAngleTolerance);
  for (const PlanarTouch& t : touches_.planar) {
    const PlanarFace& pa = solids_[t.a].geometry.planes[t.plane_a];
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
      const PlanarFace& q = solids_[g.a].geometry.planes[g.plane_a];
      return g.a == t.a && g.b == t.b && q.normal.dot(pa.normal) > cos_angle &&
             std::abs((pa.centroid - q.centroid).dot(q.normal)) < 0.01 + pa.tolerance;
    });
    if (it == groups.end()) it = groups.insert(groups.end(), {t.a, t.b, t.plane_a, t.plane_b});
    it->area += t.area;
    it->weighted += t.area * t.centroid;
  }
  for (const Group& g : groups) {
    const PlanarFace& pa = solids_[g.a].geometry.planes[g.plane_a];
    const PlanarFace& pb = solids_[g.b].geometry.planes[g.plane_b];
    const Vector3 centroid = g.weighted / g.area;
    model::Contact k;
    k.type = model::ContactType::kPlanar;
    k.component_a = g.a;
    k.component_b = g.b;
    k.feature_a = feature(g.a, fmt::format("plane:{}", g.plane_a), "plane",
                          model::FeatureType::kPlane, centroid, pa.normal);
    k.feature_b = feature(g.b, fmt::format("plane:{}", g.plane_b), "plane",
                          model::FeatureType::kPlane, centroid, pb.normal);
    const std::string stem = fmt::format("{}_{}_plane", solids_[g.a].name, solids_[g.b].name);
    ContactReport m;
    m.overlap_area_m2 = g.area * 1e-6;
    m.direction_A = pa.normal;
    m.from_bspline = pa.from_bspline || pb.from_bspline;
    m.from_mesh = pa.from_mesh || pb.from_mesh;
    m.fit_residual_m = std::max(pa.fit_residual, pb.fit_residual) * 1e-3;
    add_contact(k, stem, m);
    std::string how =
        pa.from_bspline || pb.from_bspline ? " (a B-spline face taken as a plane)" : "";
    if (m.from_mesh) {
      how = fmt::format(
          " (inferred from the mesh: coplanar triangles merged, flat within "
          "{:.2g} mm)",
          m.fit_residual_m * 1e3);
    }
    found(result_.data.contacts.back().name,
          fmt::format("planar: opposite coplanar faces, {:.1f} mm² of overlap{}", g.area, how));
  }
}

void ModelBuilder::add_coaxial_contacts() {
  for (const CoaxialTouch& t : touches_.coaxial) {
    const CylinderFeature& cs = solids_[t.shaft].geometry.cylinders[t.shaft_cylinder];
    const CylinderFeature& cb = solids_[t.bore].geometry.cylinders[t.bore_cylinder];
    const Part& shaft = parts_[t.shaft];
    const Part& holder = parts_[t.bore];
    const bool thread = shaft.fastener && shaft.shank == t.shaft_cylinder && engaged(t);
    const bool nut = thread && holder.fastener == FastenerName::kNut && holder.bolt == t.shaft;
    // The direction an axis feature points: the way its fastener leaves; no preferred sense
    // for a plain shaft in a bore.
    const Vector3 d = nut ? holder.z : shaft.fastener ? shaft.z : canonical(cs.direction);
    const std::size_t fs =
        feature(t.shaft, fmt::format("cylinder:{}", t.shaft_cylinder),
                shaft.fastener ? "shaft" : "axis", model::FeatureType::kAxis,
                cs.at(0.5 * (cs.t_min + cs.t_max)), shaft.fastener ? shaft.z : d, cs.radius);
    const std::size_t fb =
        feature(t.bore, fmt::format("cylinder:{}", t.bore_cylinder),
                nut      ? "thread"
                : thread ? "thread"
                         : "bore",
                model::FeatureType::kAxis, cb.at(0.5 * (cb.t_min + cb.t_max)), d, cb.radius);
    model::Contact k;
    ContactReport m;
    m.clearance_m = t.clearance * 1e-3;
    m.axial_overlap_m = t.overlap * 1e-3;
    m.direction_A = d;
    m.from_bspline = cs.from_bspline || cb.from_bspline;
    m.from_mesh = cs.from_mesh || cb.from_mesh;
    m.fit_residual_m = std::max(cs.fit_residual, cb.fit_residual) * 1e-3;
    const std::string how = m.from_mesh
                                ? fmt::format(
                                      " (inferred from the mesh: cylinders fitted to its facets, "
                                      "residual {:.2g} mm)",
                                      m.fit_residual_m * 1e3)
                                : "";
    if (!thread) {
      k.type = model::ContactType::kConcentric;
      k.component_a = t.shaft, k.feature_a = fs;
      k.component_b = t.bore, k.feature_b = fb;
      add_contact(k, fmt::format("{}_{}_axis", solids_[t.shaft].name, solids_[t.bore].name), m);
      found(result_.data.contacts.back().name,
            fmt::format("concentric: a {:.2f} mm shaft in a {:.2f} mm bore, radial clearance "
                        "{:.3f} mm, {:.1f} mm long{}",
                        2 * cs.radius, 2 * cb.radius, t.clearance, t.overlap, how));
      continue;
    }
    k.type = model::ContactType::kScrewed;
    // The turning one is `a`: the screw in a tapped part, the nut on a bolt.
    const std::size_t turner = nut ? t.bore : t.shaft;
    const std::size_t other = nut ? t.shaft : t.bore;
    k.component_a = turner, k.feature_a = nut ? fb : fs;
    k.component_b = other, k.feature_b = nut ? fs : fb;
    const Part& f = parts_[turner];
    const ComponentOverride* o = override_of(turner);
    if (!o || !o->pitch_m)
      o = override_of(other) && override_of(other)->pitch_m ? override_of(other) : o;
    const std::string name_stem = fmt::format("{}_thread", solids_[turner].name);
    std::string pitch_note;
    if (o && o->pitch_m) {
      k.pitch = *o->pitch_m;
      pitch_note = "pitch from the overrides";
    } else if (f.thread) {
      k.pitch = f.thread->pitch_mm * 1e-3;
      pitch_note = f.pitch_from_name || parts_[other].pitch_from_name ? "pitch from the name" : "";
      if (pitch_note.empty()) {
        guessed(name_stem, fmt::format("pitch {:g} mm: ISO 261 coarse for M{:g} (the file gives "
                                       "no pitch)",
                                       f.thread->pitch_mm, f.thread->nominal_diameter_mm));
      }
    } else {
      const double d_mm = 2 * cs.radius;
      IsoThread nearest = iso_coarse_threads().front();
      for (const IsoThread& iso : iso_coarse_threads()) {
        if (std::abs(iso.nominal_diameter_mm - d_mm) <
            std::abs(nearest.nominal_diameter_mm - d_mm)) {
          nearest = iso;
        }
      }
      k.pitch = nearest.pitch_mm * 1e-3;
      to_decide(name_stem, fmt::format("a {:.2f} mm shank is no ISO 261 size: pitch {:g} mm of "
                                       "the nearest (M{:g}) assumed; give the real one",
                                       d_mm, nearest.pitch_mm, nearest.nominal_diameter_mm));
    }
    if (o && o->thread_length_m) {
      k.thread_length = *o->thread_length_m;
    } else {
      k.thread_length = t.overlap * 1e-3;
    }
    if (o) applied(turner, "pitch / thread length");
    add_contact(k, name_stem, m);
    found(result_.data.contacts.back().name,
          fmt::format("screwed: {} '{}' {} '{}', {:.1f} mm of thread engaged (radial clearance "
                      "{:.3f} mm){}{}",
                      nut ? "nut" : "screw", solids_[turner].name, nut ? "on" : "in",
                      solids_[other].name, t.overlap, t.clearance,
                      pitch_note.empty() ? "" : ", " + pitch_note, how));
  }
}

void ModelBuilder::add_point_contacts() {
  for (std::size_t n = 0; n < touches_.point.size(); ++n) {
    const PointTouch& t = touches_.point[n];
    model::Contact k;
    k.type = model::ContactType::kPoint;
    k.component_a = t.a, k.component_b = t.b;
    k.feature_a =
        feature(t.a, fmt::format("point:{}", n), "point", model::FeatureType::kPoint, t.p, t.n_a);
    k.feature_b =
        feature(t.b, fmt::format("point:{}", n), "point", model::FeatureType::kPoint, t.p, -t.n_a);
    ContactReport m;
    m.direction_A = t.n_a;
    add_contact(k, fmt::format("{}_{}_point", solids_[t.a].name, solids_[t.b].name), m);
    found(result_.data.contacts.back().name,
          "point: the solids touch only along an edge or at a point");
    if (!t.normal_from_face) {
      guessed(result_.data.contacts.back().name,
              "normal: edge on edge, taken along the line between the centres of mass");
    }
  }
}

void ModelBuilder::place_assembly_and_storage() {
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const MeasuredSolid& s : solids_) {
    lo = lo.cwiseMin(s.geometry.box_min), hi = hi.cwiseMax(s.geometry.box_max);
  }
  // On the table (z = 0), centred kAssemblyX in front of the arm.
  result_.data.X_WA = Pose::Identity();
  result_.data.X_WA.translation() =
      Vector3(kAssemblyX - 0.5e-3 * (lo.x() + hi.x()), -0.5e-3 * (lo.y() + hi.y()), -1e-3 * lo.z());
  guessed("", fmt::format("assembly pose: on the table (z = 0), centred at x = {} m, y = 0 in "
                          "front of the arm",
                          kAssemblyX));

  double x = kStorageStartX, y = kStorageRowY, row_depth = 0.0;
  for (std::size_t i = 0; i < solids_.size(); ++i) {
    model::Component& c = result_.data.components[i];
    if (c.is_base()) continue;
    if (const ComponentOverride* o = override_of(i); o && o->storage) {
      c.X_WS = *o->storage;
      applied(i, "storage");
      continue;
    }
    const SolidGeometry& g = solids_[i].geometry;
    const Vector3 size = (g.box_max - g.box_min) * 1e-3;
    if (x > kStorageStartX && x + size.x() > kStorageEndX) {
      x = kStorageStartX, y -= row_depth + kStorageGap, row_depth = 0.0;
    }
    const Vector3 o_F = parts_[i].origin_F;
    Pose X_WS = Pose::Identity();
    X_WS.linear() = result_.data.X_WA.linear() * c.X_AC.linear();  // as it sits in the assembly
    X_WS.translation() = Vector3(x + 1e-3 * (o_F.x() - g.box_min.x()),
                                 y - 0.5 * size.y() + 1e-3 * (o_F.y() - g.box_min.y()),
                                 1e-3 * (o_F.z() - g.box_min.z()));
    c.X_WS = X_WS;
    x += size.x() + kStorageGap;
    row_depth = std::max(row_depth, size.y());
  }
  guessed("", fmt::format("storage poses: removed parts stand on the table as they sit in the "
                          "assembly, in rows from x = {} m, y = {} m; check the arm reaches them",
                          kStorageStartX, kStorageRowY));
}

void ModelBuilder::add_tools() {
  // The default cell's rack (scenarios/panel): slot x and yaw, mass.
  const auto rack_tool = [](const char* name, model::ToolKind kind, double x, double yaw_deg,
                            double mass) {
    model::Tool t;
    t.name = name;
    t.kind = kind;
    t.X_WR = pose_from_xyz_rpy({x, 0.42, 0.05}, {deg_to_rad(180), 0, deg_to_rad(yaw_deg)});
    t.mass = mass;
    return t;
  };
  model::Tool gripper = rack_tool("gripper", model::ToolKind::kGripper, 0.10, -103, 0.80);
  gripper.max_opening = 0.10;
  gripper.grip_force = 60;
  model::Tool driver = rack_tool("screwdriver", model::ToolKind::kScrewdriver, 0.22, -118, 0.60);
  driver.max_torque = 3.0;
  result_.data.tools = {gripper, driver};
  guessed("",
          "tools: the default cell's gripper (100 mm opening, 60 N) and screwdriver (3 N·m) "
          "in their rack slots");
  to_decide("",
            "grasp frames and visual-servoing markers are not generated: add them for "
            "`maintbot run`");
}

}  // namespace maintbot::cad::internal
