// The pre-processor of the paper's section IV-A: the relative disassembly space W_D of one
// component from its contacts with the parts still present (eq. (1)), its rotational freedom, and
// its symbolic degree of freedom sdof ∈ {fix, lin, rot, fits, agpp, free}.
//
// Each contact leaves the component a set of translation directions (DESIGN.md):
//  - planar: the open hemisphere on the side of the partner's outward normal m, {d : d·m > sin ε}.
//    Directions within ε of the plane slide on it without separating: they are blocked, so two
//    opposing planes leave nothing.
//  - point: the same half-space, about the partner's normal when the partner is a plane, else
//    about the reversed own normal.
//  - concentric / screwed: ± the partner's axis, {d : |d·a| >= cos ε}.
// ε is 1° (the model's congruence tolerance) unless configured.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/planning/sphere.hpp"

namespace maintbot::planning {

enum class ConstraintKind { kHalfSpace, kAxis };

// What one contact leaves one of its two components.
struct ContactConstraint {
  std::size_t contact = 0;  // index into the Assembly's contacts
  model::ContactType type = model::ContactType::kPlanar;
  ConstraintKind kind = ConstraintKind::kHalfSpace;
  // Half-space: the unit direction the component may leave towards (the partner's normal).
  // Axis: the partner's unit axis, pointing out of the hole.
  Vector3 direction_W = Vector3::UnitZ();
  Vector3 point_W = Vector3::Zero();  // a point of the partner's feature (plane or axis line)
};

// Rotation the contacts leave: about one line, coupled with translation (helical) for a thread.
struct RotationalFreedom {
  Vector3 axis_W = Vector3::UnitZ();
  Vector3 point_W = Vector3::Zero();
  bool helical = false;  // a screwed contact couples rotation and translation by its pitch
};

struct DisassemblySpace {
  DirectionSet directions;  // W_D,j of eq. (1), indices into the SphereSamples
  Sdof sdof = Sdof::kFree;
  std::optional<RotationalFreedom> rotation;  // only when an axis contact is present
  // The direction a disassembly step would take (unit, world): the exact axis for lin and rot,
  // otherwise the sample of W_D nearest to its mean (the most clearance); +z when free.
  Vector3 chosen_W = Vector3::UnitZ();
};

struct SpaceTolerances {
  double plane_rad = model::kModelAngleTolerance;  // "on the plane" band ε
  double axis_rad = model::kModelAngleTolerance;   // cone about a contact axis
  double coaxial_m = 1e-4;                         // axes closer than this are one line
};

// The constraint contact `contact` puts on `component` (which must take part in it), with the
// components at the world poses X_WC (one per component of the assembly).
[[nodiscard]] ContactConstraint constraint_of(const model::Assembly& assembly,
                                              std::span<const Pose> X_WC, std::size_t contact,
                                              std::size_t component);

// Whether one constraint leaves the unit direction d, with the bands eq. (1) uses for it (the
// test, without sampling, of d being in its space).
[[nodiscard]] bool admits(const ContactConstraint& constraint, const Vector3& d,
                          const SpaceTolerances& tolerances = {});

// Every direction a contact constraint may need as an exact sample: contact axes and feature
// normals, both signs, at the model poses (DESIGN.md).
[[nodiscard]] std::vector<Vector3> contact_directions(const model::Assembly& assembly,
                                                      std::span<const Pose> X_WC);

// Evaluates eq. (1) and the sdof for constraint sets over one SphereSamples. Holds scratch
// buffers, so one query allocates nothing once warm; not thread-safe.
class DisassemblySpaceQuery {
 public:
  explicit DisassemblySpaceQuery(const SphereSamples& samples, SpaceTolerances tolerances = {});

  [[nodiscard]] const SphereSamples& samples() const { return *samples_; }
  [[nodiscard]] const SpaceTolerances& tolerances() const { return tolerances_; }

  // The directions one constraint leaves.
  void constraint_space(const ContactConstraint& c, DirectionSet& out) const;
  // eq. (1): the intersection of the constraints' spaces with the initial W_D (all samples),
  // smallest set first; then rotational freedom, sdof and the chosen direction.
  [[nodiscard]] DisassemblySpace compute(std::span<const ContactConstraint> constraints);

 private:
  [[nodiscard]] bool holds_open_hemisphere(const DirectionSet& w) const;
  [[nodiscard]] std::optional<RotationalFreedom> rotation_of(
      std::span<const ContactConstraint> constraints) const;

  const SphereSamples* samples_;
  SpaceTolerances tolerances_;
  std::vector<ContactConstraint> unique_;
  std::vector<DirectionSet> sets_;
  DirectionSet scratch_;
};

// Extent of a component's shape along the unit world direction d: {min, max} of p·d over it.
[[nodiscard]] std::pair<double, double> extent_along(const model::Component& component,
                                                     const Pose& X_WC, const Vector3& d);

}  // namespace maintbot::planning
