#include "maintbot/planning/disassembly_space.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace maintbot::planning {
namespace {

Vector3 feature_direction(const model::Assembly& assembly, std::span<const Pose> X_WC,
                          std::size_t c, std::size_t f) {
  return (X_WC[c].linear() * assembly.component(c).features[f].n_C).normalized();
}

Vector3 feature_point(const model::Assembly& assembly, std::span<const Pose> X_WC, std::size_t c,
                      std::size_t f) {
  return X_WC[c] * assembly.component(c).features[f].p_CF;
}

// Two constraints leave the same directions (their sets would be equal).
bool same_space(const ContactConstraint& a, const ContactConstraint& b) {
  if (a.kind != b.kind) return false;
  const double dot = a.direction_W.dot(b.direction_W);
  return a.kind == ConstraintKind::kHalfSpace ? dot > 1.0 - 1e-12 : std::abs(dot) > 1.0 - 1e-12;
}

}  // namespace

ContactConstraint constraint_of(const model::Assembly& assembly, std::span<const Pose> X_WC,
                                std::size_t contact, std::size_t component) {
  const model::Contact& k = assembly.contact(contact);
  if (!k.involves(component)) {
    throw std::invalid_argument("constraint_of: the component does not take part in the contact");
  }
  const bool is_a = k.component_a == component;
  const std::size_t own_feature = is_a ? k.feature_a : k.feature_b;
  const std::size_t partner = is_a ? k.component_b : k.component_a;
  const std::size_t partner_feature = is_a ? k.feature_b : k.feature_a;

  ContactConstraint c;
  c.contact = contact;
  c.type = k.type;
  c.point_W = feature_point(assembly, X_WC, partner, partner_feature);
  switch (k.type) {
    case model::ContactType::kPlanar:
      c.kind = ConstraintKind::kHalfSpace;
      c.direction_W = feature_direction(assembly, X_WC, partner, partner_feature);
      break;
    case model::ContactType::kPoint: {
      c.kind = ConstraintKind::kHalfSpace;
      const bool partner_is_plane =
          assembly.component(partner).features[partner_feature].type == model::FeatureType::kPlane;
      c.direction_W = partner_is_plane
                          ? feature_direction(assembly, X_WC, partner, partner_feature)
                          : Vector3(-feature_direction(assembly, X_WC, component, own_feature));
      break;
    }
    case model::ContactType::kConcentric:
    case model::ContactType::kScrewed:
      c.kind = ConstraintKind::kAxis;
      c.direction_W = feature_direction(assembly, X_WC, partner, partner_feature);
      break;
  }
  return c;
}

std::vector<Vector3> contact_directions(const model::Assembly& assembly,
                                        std::span<const Pose> X_WC) {
  std::vector<Vector3> out;
  out.reserve(assembly.contacts().size() * 4);
  for (const model::Contact& k : assembly.contacts()) {
    for (const auto& [c, f] :
         {std::pair{k.component_a, k.feature_a}, std::pair{k.component_b, k.feature_b}}) {
      const Vector3 d = feature_direction(assembly, X_WC, c, f);
      out.push_back(d);
      out.push_back(-d);
    }
  }
  return out;
}

DisassemblySpaceQuery::DisassemblySpaceQuery(const SphereSamples& samples,
                                             SpaceTolerances tolerances)
    : samples_(&samples), tolerances_(tolerances) {
  if (!(tolerances.plane_rad >= 0.0 && tolerances.axis_rad >= 0.0 && tolerances.coaxial_m >= 0.0)) {
    throw std::invalid_argument("disassembly space tolerances must be >= 0");
  }
}

bool admits(const ContactConstraint& c, const Vector3& d, const SpaceTolerances& tolerances) {
  return c.kind == ConstraintKind::kHalfSpace
             ? d.dot(c.direction_W) > std::sin(tolerances.plane_rad)
             : std::abs(d.dot(c.direction_W)) >= std::cos(tolerances.axis_rad);
}

void DisassemblySpaceQuery::constraint_space(const ContactConstraint& c, DirectionSet& out) const {
  if (c.kind == ConstraintKind::kHalfSpace) {
    half_space(*samples_, c.direction_W, std::sin(tolerances_.plane_rad), out);
  } else {
    double_cone(*samples_, c.direction_W, std::cos(tolerances_.axis_rad), out);
  }
}

DisassemblySpace DisassemblySpaceQuery::compute(std::span<const ContactConstraint> constraints) {
  DisassemblySpace space;
  if (constraints.empty()) {  // no contact left: the initial W_D, everything
    space.directions = all_directions(*samples_);
    space.sdof = Sdof::kFree;
    return space;
  }

  unique_.clear();
  for (const ContactConstraint& c : constraints) {
    const bool seen = std::any_of(unique_.begin(), unique_.end(),
                                  [&](const ContactConstraint& u) { return same_space(u, c); });
    if (!seen) unique_.push_back(c);
  }
  if (sets_.size() < unique_.size()) sets_.resize(unique_.size());
  for (std::size_t i = 0; i < unique_.size(); ++i) constraint_space(unique_[i], sets_[i]);
  // eq. (1), smallest set first so every later comparison runs over few candidates.
  std::sort(sets_.begin(), sets_.begin() + static_cast<std::ptrdiff_t>(unique_.size()),
            [](const DirectionSet& a, const DirectionSet& b) { return a.size() < b.size(); });
  DirectionSet& w = space.directions;
  w = sets_[0];
  for (std::size_t i = 1; i < unique_.size() && !w.empty(); ++i) {
    intersect_into(w, sets_[i], scratch_);
    w.swap(scratch_);
  }

  const bool has_axis = std::any_of(constraints.begin(), constraints.end(),
                                    [](const auto& c) { return c.kind == ConstraintKind::kAxis; });
  const bool has_thread = std::any_of(constraints.begin(), constraints.end(), [](const auto& c) {
    return c.type == model::ContactType::kScrewed;
  });
  if (has_axis) space.rotation = rotation_of(constraints);

  if (w.empty()) {
    space.sdof = Sdof::kFix;
  } else if (has_thread) {
    // A thread only lets go by turning: rot when the turn is possible, else it holds (fix).
    space.sdof = space.rotation ? Sdof::kRot : Sdof::kFix;
  } else if (has_axis) {
    space.sdof = Sdof::kLin;
  } else {
    space.sdof = holds_open_hemisphere(w) ? Sdof::kAgpp : Sdof::kFits;
  }

  if (space.sdof == Sdof::kFix) return space;
  if (has_axis) {
    const auto axis_it = std::find_if(constraints.begin(), constraints.end(), [](const auto& c) {
      return c.kind == ConstraintKind::kAxis;
    });
    const Vector3 a = axis_it->direction_W;
    bool plus = false, minus = false;
    for (const std::uint32_t i : w) {
      const double dot = samples_->direction(i).dot(a);
      plus |= dot > 0.0;
      minus |= dot < 0.0;
    }
    // Out of the hole (+a) unless only -a is open; both open: the one going up.
    const bool use_plus = plus && (!minus || a.z() >= -1e-9);
    space.chosen_W = use_plus ? a : Vector3(-a);
    return space;
  }
  Vector3 mean = Vector3::Zero();
  for (const std::uint32_t i : w) mean += samples_->direction(i);
  std::uint32_t best = w.front();
  if (mean.norm() < 1e-9 * static_cast<double>(w.size())) {
    for (const std::uint32_t i : w) {
      if (samples_->z()[i] > samples_->z()[best]) best = i;
    }
  } else {
    double best_dot = -2.0;
    for (const std::uint32_t i : w) {
      const double dot = samples_->direction(i).dot(mean);
      if (dot > best_dot) best_dot = dot, best = i;
    }
  }
  space.chosen_W = samples_->direction(best);
  return space;
}

bool DisassemblySpaceQuery::holds_open_hemisphere(const DirectionSet& w) const {
  const std::size_t n = samples_->lattice_size();
  Vector3 mean = Vector3::Zero();
  std::size_t in_lattice = 0;
  for (const std::uint32_t i : w) {
    if (i >= n) break;
    mean += samples_->direction(i);
    ++in_lattice;
  }
  if (in_lattice == 0) return false;
  if (mean.norm() < 1e-9 * static_cast<double>(in_lattice)) return in_lattice == n;
  const Vector3 m = mean.normalized();
  // The open hemisphere about the mean, shrunk by the plane band and half a lattice spacing
  // (the mean of a sampled hemisphere is off its pole by far less than that), must lie in W.
  const double threshold = std::sin(tolerances_.plane_rad) + 0.5 * samples_->spacing();
  const double* x = samples_->x().data();
  const double* y = samples_->y().data();
  const double* z = samples_->z().data();
  std::size_t p = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] * m.x() + y[i] * m.y() + z[i] * m.z() <= threshold) continue;
    while (p < w.size() && w[p] < i) ++p;
    if (p == w.size() || w[p] != i) return false;
  }
  return true;
}

std::optional<RotationalFreedom> DisassemblySpaceQuery::rotation_of(
    std::span<const ContactConstraint> constraints) const {
  const auto first = std::find_if(constraints.begin(), constraints.end(),
                                  [](const auto& c) { return c.kind == ConstraintKind::kAxis; });
  if (first == constraints.end()) return std::nullopt;
  RotationalFreedom r;
  r.axis_W = first->direction_W;
  r.point_W = first->point_W;
  const double cos_axis = std::cos(tolerances_.axis_rad);
  const double cos_plane = std::cos(tolerances_.plane_rad);
  for (const ContactConstraint& c : constraints) {
    const double dot = std::abs(c.direction_W.dot(r.axis_W));
    if (c.kind == ConstraintKind::kAxis) {
      // Another axis blocks the turn unless it is the same line.
      const Vector3 offset = c.point_W - r.point_W;
      const double distance = (offset - offset.dot(r.axis_W) * r.axis_W).norm();
      if (dot < cos_axis || distance > tolerances_.coaxial_m) return std::nullopt;
    } else if (dot < cos_plane) {
      return std::nullopt;  // a plane not square to the axis would be lifted by the turn
    }
    r.helical |= c.type == model::ContactType::kScrewed;
  }
  return r;
}

std::pair<double, double> extent_along(const model::Component& component, const Pose& X_WC,
                                       const Vector3& d) {
  const double centre = X_WC.translation().dot(d);
  const Eigen::Matrix3d R = X_WC.linear();
  double half = 0.0;
  if (component.shape.type == model::ShapeType::kBox) {
    for (int i = 0; i < 3; ++i)
      half += 0.5 * component.shape.box_size[i] * std::abs(d.dot(R.col(i)));
  } else {
    const double along = std::abs(d.dot(R.col(2)));
    half = 0.5 * component.shape.length * along +
           component.shape.radius * std::sqrt(std::max(0.0, 1.0 - along * along));
  }
  return {centre - half, centre + half};
}

}  // namespace maintbot::planning
