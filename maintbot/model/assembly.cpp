#include "maintbot/model/assembly.hpp"

#include <fmt/format.h>

#include <cmath>
#include <initializer_list>
#include <set>
#include <utility>

#include "maintbot/core/enum_names.hpp"

namespace maintbot::model {

std::string_view to_string(ComponentKind kind) {
  static constexpr std::array<std::string_view, 6> kNames{"base",  "part", "peg",
                                                          "screw", "hose", "cover"};
  return name_of(kind, kNames);
}

std::string_view to_string(FeatureType type) {
  static constexpr std::array<std::string_view, 3> kNames{"plane", "axis", "point"};
  return name_of(type, kNames);
}

std::string_view to_string(ContactType type) {
  static constexpr std::array<std::string_view, 4> kNames{"planar", "concentric", "screwed",
                                                          "point"};
  return name_of(type, kNames);
}

std::string_view to_string(ToolKind kind) {
  static constexpr std::array<std::string_view, 2> kNames{"gripper", "screwdriver"};
  return name_of(kind, kNames);
}

std::string_view to_string(ShapeType type) {
  static constexpr std::array<std::string_view, 2> kNames{"box", "cylinder"};
  return name_of(type, kNames);
}

std::optional<std::size_t> Component::find_feature(std::string_view feature_name) const {
  for (std::size_t i = 0; i < features.size(); ++i) {
    if (features[i].name == feature_name) return i;
  }
  return std::nullopt;
}

namespace {

bool is_finite(const Pose& X) { return X.matrix().allFinite(); }

bool is_unit(const Vector3& n) { return n.allFinite() && std::abs(n.norm() - 1.0) < 1e-9; }

// Each value on its own: a sum of large finite values overflows to infinity.
bool all_finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// The SSR a contact type needs on each side.
bool feature_fits(ContactType contact, FeatureType feature) {
  switch (contact) {
    case ContactType::kPlanar:
      return feature == FeatureType::kPlane;
    case ContactType::kConcentric:
    case ContactType::kScrewed:
      return feature == FeatureType::kAxis;
    case ContactType::kPoint:
      return feature == FeatureType::kPoint || feature == FeatureType::kPlane;
  }
  return false;
}

template <typename T>
void require_unique_names(const std::vector<T>& items, std::string_view what) {
  std::set<std::string, std::less<>> seen;
  for (const T& item : items) {
    if (item.name.empty()) throw InputError(item.where, fmt::format("{} without a name", what));
    if (!seen.insert(item.name).second) {
      throw InputError(item.where, fmt::format("duplicate {} name '{}'", what, item.name),
                       item.name);
    }
  }
}

}  // namespace

Assembly::Assembly(AssemblyData data) : data_(std::move(data)) {
  validate();
  contacts_of_.resize(data_.components.size());
  for (std::size_t k = 0; k < data_.contacts.size(); ++k) {
    contacts_of_[data_.contacts[k].component_a].push_back(k);
    contacts_of_[data_.contacts[k].component_b].push_back(k);
  }
}

void Assembly::validate() const {
  const SourceLocation file{data_.source_file, 0, 0};
  if (!is_finite(data_.X_WA)) throw InputError(file, "assembly_pose is not finite");
  require_unique_names(data_.components, "component");
  require_unique_names(data_.tools, "tool");
  require_unique_names(data_.contacts, "contact");

  for (const Component& c : data_.components) {
    const auto fail = [&](const std::string& why) {
      throw InputError(c.where, fmt::format("component '{}': {}", c.name, why), c.name);
    };
    if (!(c.mass >= 0.0) || !std::isfinite(c.mass)) fail("mass must be finite and >= 0");
    if (!is_finite(c.X_AC)) fail("pose is not finite");
    if (c.shape.type == ShapeType::kBox && !(c.shape.box_size.minCoeff() > 0.0)) {
      fail("box size must be positive along every axis");
    }
    if (c.shape.type == ShapeType::kCylinder && !(c.shape.radius > 0.0 && c.shape.length > 0.0)) {
      fail("cylinder radius and length must be positive");
    }
    require_unique_names(c.features, "feature");
    for (const Feature& f : c.features) {
      if (!f.p_CF.allFinite()) {
        throw InputError(
            f.where, fmt::format("feature '{}.{}': point is not finite", c.name, f.name), f.name);
      }
      if (!is_unit(f.n_C)) {
        throw InputError(
            f.where,
            fmt::format("feature '{}.{}': direction must be a finite unit vector", c.name, f.name),
            f.name);
      }
    }
    if (!c.markers_C.empty() && c.markers_C.size() < 4) {
      fail(fmt::format("{} marker points given; visual servoing needs at least four",
                       c.markers_C.size()));
    }
    for (const Vector3& m : c.markers_C) {
      if (!m.allFinite()) fail("marker point is not finite");
    }
    if (!c.is_base() && !c.X_WS) fail("a removable component needs a storage pose");
    if (c.X_WS && !is_finite(*c.X_WS)) fail("storage pose is not finite");
  }

  const std::size_t n = data_.components.size();
  for (const Contact& k : data_.contacts) {
    const auto fail = [&](const std::string& why) {
      throw InputError(k.where, fmt::format("contact '{}': {}", k.name, why), k.name);
    };
    if (k.component_a >= n || k.component_b >= n)
      fail("references a component that does not exist");
    if (k.component_a == k.component_b) fail("a component cannot be in contact with itself");
    const Component& a = data_.components[k.component_a];
    const Component& b = data_.components[k.component_b];
    if (k.feature_a >= a.features.size() || k.feature_b >= b.features.size()) {
      fail("references a feature that does not exist");
    }
    const Feature& fa = a.features[k.feature_a];
    const Feature& fb = b.features[k.feature_b];
    for (const Feature* f : {&fa, &fb}) {
      if (!feature_fits(k.type, f->type)) {
        fail(fmt::format("a {} contact cannot use the {} feature '{}'", to_string(k.type),
                         to_string(f->type), f->name));
      }
    }
    if (k.type == ContactType::kPoint && fa.type == FeatureType::kPlane &&
        fb.type == FeatureType::kPlane) {
      fail("a point contact needs a point feature on at least one side");
    }
    if (!(k.pitch >= 0.0) || !(k.thread_length >= 0.0) || !(k.retention_force >= 0.0) ||
        !all_finite({k.pitch, k.thread_length, k.retention_force})) {
      fail("pitch, thread_length and retention_force must be finite and >= 0");
    }
    if (k.type == ContactType::kScrewed && !(k.pitch > 0.0 && k.thread_length > 0.0)) {
      fail("a screwed contact needs a positive pitch and thread_length");
    }
    const Vector3 na = (X_WA() * a.X_AC).linear() * fa.n_C;
    const Vector3 nb = (X_WA() * b.X_AC).linear() * fb.n_C;
    if (!contact_aligned(k.type, na, nb)) {
      fail(k.type == ContactType::kPlanar
               ? fmt::format("planes '{}.{}' and '{}.{}' are not congruent (normals must be "
                             "opposite)",
                             a.name, fa.name, b.name, fb.name)
               : fmt::format("axes '{}.{}' and '{}.{}' are not parallel", a.name, fa.name, b.name,
                             fb.name));
    }
  }

  for (const Tool& t : data_.tools) {
    const auto fail = [&](const std::string& why) {
      throw InputError(t.where, fmt::format("tool '{}': {}", t.name, why), t.name);
    };
    if (!is_finite(t.X_WR)) fail("rack pose is not finite");
    if (!(t.mass >= 0.0) || !std::isfinite(t.mass)) fail("mass must be finite and >= 0");
    if (t.kind == ToolKind::kScrewdriver && !(t.max_torque > 0.0 && std::isfinite(t.max_torque))) {
      fail("a screwdriver needs a positive max_torque_Nm");
    }
    if (t.kind == ToolKind::kGripper &&
        !(t.max_opening > 0.0 && t.grip_force > 0.0 && all_finite({t.max_opening, t.grip_force}))) {
      fail("a gripper needs a positive max_opening and grip_force_N");
    }
  }

  const CameraIntrinsics& cam = data_.camera.intrinsics;
  const double rate = data_.camera.rate_hz;
  if (cam.width <= 0 || cam.height <= 0 || !(cam.fx > 0.0) || !(cam.fy > 0.0) || !(rate > 0.0) ||
      !all_finite({cam.cx, cam.cy, cam.fx, cam.fy, rate})) {
    throw InputError(file, "camera: width, height, fx, fy and rate_hz must be positive");
  }
  const Uncertainty& u = data_.uncertainty;
  if (!(u.position >= 0.0) || !(u.rotation >= 0.0) || !all_finite({u.position, u.rotation})) {
    throw InputError(file, "uncertainty: position_m and rotation_deg must be finite and >= 0");
  }
}

std::optional<std::size_t> Assembly::find_component(std::string_view name) const {
  for (std::size_t i = 0; i < data_.components.size(); ++i) {
    if (data_.components[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Assembly::latched_part(std::size_t contact_index) const {
  const Contact& k = contact(contact_index);
  if (k.retention_force <= 0.0) return std::nullopt;
  return component(k.component_a).is_base() ? k.component_b : k.component_a;
}

std::optional<std::size_t> Assembly::find_tool(std::string_view name) const {
  for (std::size_t i = 0; i < data_.tools.size(); ++i) {
    if (data_.tools[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Assembly::find_tool(ToolKind kind) const {
  for (std::size_t i = 0; i < data_.tools.size(); ++i) {
    if (data_.tools[i].kind == kind) return i;
  }
  return std::nullopt;
}

Vector3 Assembly::feature_point_W(std::size_t c, std::size_t f) const {
  return X_WC(c) * component(c).features.at(f).p_CF;
}

Vector3 Assembly::feature_direction_W(std::size_t c, std::size_t f) const {
  return X_WC(c).linear() * component(c).features.at(f).n_C;
}

double contact_alignment(ContactType type, const Vector3& n_a, const Vector3& n_b) noexcept {
  switch (type) {
    case ContactType::kPlanar:
      return -n_a.dot(n_b);
    case ContactType::kConcentric:
    case ContactType::kScrewed:
      return std::abs(n_a.dot(n_b));
    case ContactType::kPoint:
      break;
  }
  return 1.0;
}

bool contact_aligned(ContactType type, const Vector3& n_a, const Vector3& n_b,
                     double margin) noexcept {
  return contact_alignment(type, n_a, n_b) >= std::cos(kModelAngleTolerance) + margin;
}

}  // namespace maintbot::model
