// The relational model from measured solids (detail/assembly_builder.hpp): fasteners, frames,
// shapes and masses here; features, contacts, storage and tools in contact_builder.cpp.
#include "maintbot/cad/detail/assembly_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "maintbot/cad/detail/model_builder.hpp"
#include "maintbot/cad/fasteners.hpp"

namespace maintbot::cad::internal {
namespace {

// A rotation whose z is `z`, x as close to the file's x as it can be (stable across imports).
Eigen::Matrix3d frame_with_z(const Vector3& z) {
  Vector3 x = Vector3::UnitX() - Vector3::UnitX().dot(z) * z;
  if (x.norm() < 0.1) x = Vector3::UnitY() - Vector3::UnitY().dot(z) * z;
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x, R.col(1) = z.cross(x), R.col(2) = z;
  return R;
}

}  // namespace

ModelBuilder::ModelBuilder(const std::vector<MeasuredSolid>& solids, const Touches& touches,
                           const ExtentInFrame& extent, const ImportOptions& options,
                           ImportReport report)
    : solids_(solids), touches_(touches), extent_(extent), options_(options) {
  result_.report = std::move(report);
  parts_.resize(solids.size());
  for (const auto& [name, o] : options.overrides.components) {
    // clang 14 (the fuzz build) captures no structured binding.
    const std::string& wanted = name;
    const bool known = std::any_of(solids.begin(), solids.end(),
                                   [&](const MeasuredSolid& s) { return s.name == wanted; });
    if (!known) {
      to_decide("", fmt::format("{}: the override for '{}' names no component of this import "
                                "(ignored)",
                                o.where.to_string(), name));
    }
  }
}

const ComponentOverride* ModelBuilder::override_of(std::size_t i) const {
  const auto it = options_.overrides.components.find(solids_[i].name);
  return it == options_.overrides.components.end() ? nullptr : &it->second;
}

void ModelBuilder::applied(std::size_t i, std::string_view what) {
  result_.report.overrides_applied.push_back(fmt::format("{}: {}", solids_[i].name, what));
}

void ModelBuilder::choose_bases() {
  std::size_t largest = 0;
  bool any_override = false;
  for (std::size_t i = 0; i < solids_.size(); ++i) {
    if (solids_[i].geometry.volume > solids_[largest].geometry.volume) largest = i;
    if (const ComponentOverride* o = override_of(i); o && o->base) {
      parts_[i].base = *o->base;
      any_override |= *o->base;
      applied(i, *o->base ? "base" : "not the base");
    }
  }
  if (any_override) return;
  parts_[largest].base = true;
  guessed(solids_[largest].name,
          "the base (belongs to the machine, never removed): the largest "
          "solid by volume");
}

std::optional<std::size_t> ModelBuilder::shank_of(std::size_t s) const {
  std::optional<std::size_t> best;
  double best_overlap = 0.0;
  for (std::size_t k = 0; k < touches_.coaxial.size(); ++k) {
    const CoaxialTouch& t = touches_.coaxial[k];
    if (t.shaft != s || t.overlap <= best_overlap) continue;
    best = k, best_overlap = t.overlap;
  }
  return best;
}

bool ModelBuilder::engaged(const CoaxialTouch& t) const {
  const double r = solids_[t.shaft].geometry.cylinders[t.shaft_cylinder].radius;
  return t.clearance <= kThreadClearance && t.clearance >= -0.2 * r - kThreadClearance;
}

void ModelBuilder::classify_fasteners() {
  // Screws and bolts: a shank in a coaxial bore, by name or by shape (one axis, a head wider
  // than the shank at one end, an ISO 261 diameter, a thread engaged somewhere).
  for (std::size_t s = 0; s < solids_.size(); ++s) {
    Part& p = parts_[s];
    const SolidGeometry& g = solids_[s].geometry;
    const FastenerName named = fastener_from_name(solids_[s].name + " " + solids_[s].source);
    if (p.base || named == FastenerName::kNut || !g.axis) continue;
    const std::optional<std::size_t> shank = shank_of(s);
    if (!shank) continue;
    const CylinderFeature& c = g.cylinders[touches_.coaxial[*shank].shaft_cylinder];
    const Eigen::Matrix3d R = frame_with_z(c.direction);
    const auto [lo, hi] = extent_(s, R);
    const Vector3 q = R.transpose() * c.point;
    const double radial =
        std::max({q.x() - lo.x(), hi.x() - q.x(), q.y() - lo.y(), hi.y() - q.y()});
    const bool head = radial > 1.2 * c.radius;
    const std::optional<NamedThread> name_thread =
        thread_from_name(solids_[s].name + " " + solids_[s].source);
    std::optional<IsoThread> iso = iso_coarse_by_nominal(2 * c.radius, kIsoDiameterTolerance);
    bool any_engaged = false;
    for (const CoaxialTouch& t : touches_.coaxial) any_engaged |= t.shaft == s && engaged(t);
    const bool by_shape = head && iso && any_engaged;
    if (named == FastenerName::kNone && !by_shape) continue;
    p.fastener = named == FastenerName::kBolt ? FastenerName::kBolt : FastenerName::kScrew;
    p.shank = touches_.coaxial[*shank].shaft_cylinder;
    // Towards the head: the centre of mass lies on the head's side of the shank's middle.
    const double mid = 0.5 * (c.t_min + c.t_max);
    const double side = (g.centre_of_mass - c.at(mid)).dot(c.direction);
    p.z = side >= 0 ? c.direction : Vector3(-c.direction);
    if (name_thread) {
      p.thread =
          IsoThread{name_thread->nominal_diameter_mm,
                    name_thread->pitch_mm.value_or(
                        iso_coarse_by_nominal(name_thread->nominal_diameter_mm, 1e-9)->pitch_mm)};
      p.pitch_from_name = name_thread->pitch_mm.has_value();
    } else if (iso) {
      p.thread = *iso;
    }
    p.how = named != FastenerName::kNone
                ? fmt::format("by its name ('{}')", solids_[s].source)
                : fmt::format("by shape: a head {:.2f} mm wide on a {:.2f} mm shank, one axis",
                              2 * radial, 2 * c.radius);
    found(solids_[s].name,
          fmt::format("a {} {}{}", p.fastener == FastenerName::kBolt ? "bolt" : "screw", p.how,
                      p.thread ? fmt::format(", M{:g}", p.thread->nominal_diameter_mm) : ""));
  }
  // Nuts: what a screw's shank is engaged in, when it is named a nut or small (at most three
  // shank diameters across) and not the base.
  for (const CoaxialTouch& t : touches_.coaxial) {
    const Part& screw = parts_[t.shaft];
    Part& p = parts_[t.bore];
    if (!screw.fastener || p.fastener || p.base || !engaged(t)) continue;
    const double d = 2 * solids_[t.shaft].geometry.cylinders[t.shaft_cylinder].radius;
    const SolidGeometry& g = solids_[t.bore].geometry;
    const bool named = fastener_from_name(solids_[t.bore].name + " " + solids_[t.bore].source) ==
                       FastenerName::kNut;
    const bool small = (g.box_max - g.box_min).maxCoeff() <= 3.0 * d;
    if (!named && !(small && g.axis)) continue;
    p.fastener = FastenerName::kNut;
    p.bolt = t.shaft;
    p.thread = screw.thread;
    const Vector3 axis = solids_[t.shaft].geometry.cylinders[t.shaft_cylinder].direction;
    const double side = (g.centre_of_mass - solids_[t.shaft].geometry.centre_of_mass).dot(axis);
    p.z = side >= 0 ? axis : Vector3(-axis);
    p.how = named ? fmt::format("by its name ('{}')", solids_[t.bore].source)
                  : fmt::format("by shape: small ({:.1f} mm across) and threaded on '{}'",
                                (g.box_max - g.box_min).maxCoeff(), solids_[t.shaft].name);
    found(solids_[t.bore].name, fmt::format("a nut on '{}' {}", solids_[t.shaft].name, p.how));
    guessed(solids_[t.bore].name,
            "tool: a nut is turned by a socket; the model has only a screwdriver, so it is "
            "modelled as a screw (the screwdriver turns it): check the cell has a socket bit");
  }
  for (std::size_t s = 0; s < solids_.size(); ++s) {
    const FastenerName named = fastener_from_name(solids_[s].name + " " + solids_[s].source);
    if (named != FastenerName::kNone && !parts_[s].fastener && !parts_[s].base) {
      to_decide(solids_[s].name,
                "its name says fastener but no shank in a coaxial bore (or, for "
                "a nut, no screw engaged in it) was found: modelled as a part");
    }
  }
}

void ModelBuilder::place_components() {
  const double default_density = options_.density_kg_m3.value_or(kDefaultDensity);
  for (std::size_t i = 0; i < solids_.size(); ++i) {
    const MeasuredSolid& s = solids_[i];
    Part& p = parts_[i];
    model::Component c;
    c.name = s.name;
    c.kind = p.base       ? model::ComponentKind::kBase
             : p.fastener ? model::ComponentKind::kScrew
                          : model::ComponentKind::kPart;
    if (const ComponentOverride* o = override_of(i); o && o->tool && !p.base) {
      c.kind = *o->tool == model::ToolKind::kScrewdriver ? model::ComponentKind::kScrew
                                                         : model::ComponentKind::kPart;
      applied(i, fmt::format("tool {}", model::to_string(*o->tool)));
    } else if (p.fastener && p.fastener != FastenerName::kNut) {
      guessed(s.name,
              "tool: kind screw, so the screwdriver (the model's one turning tool) turns "
              "it where it turns; check the bit fits its head");
    }

    SolidReport r;
    r.component = s.name;
    r.source = s.source;
    r.material = s.material;
    r.volume_m3 = s.geometry.volume * 1e-9;
    double density = default_density;
    if (const ComponentOverride* o = override_of(i); o && o->density_kg_m3) {
      density = *o->density_kg_m3;
      applied(i, fmt::format("density {} kg/m³", density));
    } else if (options_.density_kg_m3) {
    } else if (const auto m = density_of_material(s.material)) {
      density = *m;
    } else {
      guessed(s.name,
              fmt::format("density {:g} kg/m³ (steel){}", density,
                          s.material.empty() ? ": the file names no material"
                                             : fmt::format(": material '{}' unknown", s.material)));
    }
    r.density_kg_m3 = density;
    r.mass_kg = density * r.volume_m3;
    c.mass = r.mass_kg;
    r.centre_of_mass_A = s.geometry.centre_of_mass * 1e-3;
    r.inertia_kg_m2 = density * s.geometry.inertia * 1e-15;
    r.bspline_planes = s.geometry.bspline_planes;
    r.bspline_cylinders = s.geometry.bspline_cylinders;
    r.mesh_triangles = s.geometry.mesh_triangles;
    r.mesh_cylinders = s.geometry.mesh_cylinders;
    r.worst_cylinder_fit_m = s.geometry.worst_fit * 1e-3;

    // The frame: a fastener's z points the way it leaves; a solid with one axis has z on it;
    // anything else keeps the file's axes.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (p.fastener) {
      R = frame_with_z(p.z);
    } else if (s.geometry.axis) {
      R = frame_with_z(canonical(s.geometry.axis->second));
    }
    const auto [lo, hi] = extent_(i, R);
    const Vector3 size = (hi - lo) * 1e-3;
    const Vector3 origin_F = R * (0.5 * (lo + hi));  // mm, file frame
    c.X_AC.linear() = R;
    c.X_AC.translation() = origin_F * 1e-3;
    if (p.fastener || s.geometry.axis) {
      c.shape.type = model::ShapeType::kCylinder;
      c.shape.radius = 0.5 * std::max(size.x(), size.y());
      c.shape.length = size.z();
      r.shape_note = "cylinder bounding the solid about its axis";
    } else {
      c.shape.type = model::ShapeType::kBox;
      c.shape.box_size = size;
      r.shape_note = "box bounding the solid in the file's axes";
    }
    p.origin_F = origin_F;
    result_.data.components.push_back(std::move(c));
    result_.report.solids.push_back(std::move(r));
  }
}

ImportResult ModelBuilder::build() {
  choose_bases();
  classify_fasteners();
  place_components();
  add_contacts();
  place_assembly_and_storage();
  add_tools();
  return std::move(result_);
}

ImportResult build_assembly(const std::vector<MeasuredSolid>& solids, const Touches& touches,
                            const ExtentInFrame& extent, const ImportOptions& options,
                            ImportReport report) {
  return ModelBuilder(solids, touches, extent, options, std::move(report)).build();
}

}  // namespace maintbot::cad::internal
