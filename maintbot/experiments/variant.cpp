#include "maintbot/experiments/variant.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "maintbot/core/error.hpp"
#include "maintbot/perception/fusion.hpp"

namespace maintbot::experiments {
namespace {

// The non-base part a screw fastens: the other side of its head's planar contact.
std::optional<std::size_t> fastened_part(const model::Assembly& a, std::size_t screw) {
  for (const std::size_t k : a.contacts_of(screw)) {
    const model::Contact& c = a.contact(k);
    const std::size_t other = c.other(screw);
    if (c.type == model::ContactType::kPlanar && !a.component(other).is_base()) return other;
  }
  return std::nullopt;
}

// The axis (point and direction in A) of a screw's screwed contact.
std::optional<std::pair<Vector3, Vector3>> thread_axis(const model::Assembly& a,
                                                       std::size_t screw) {
  for (const std::size_t k : a.contacts_of(screw)) {
    const model::Contact& c = a.contact(k);
    if (c.type != model::ContactType::kScrewed) continue;
    const std::size_t f = c.component_a == screw ? c.feature_a : c.feature_b;
    const model::Feature& axis = a.component(screw).features[f];
    const Pose& X_AC = a.component(screw).X_AC;
    return std::make_pair(Vector3(X_AC * axis.p_CF), Vector3(X_AC.linear() * axis.n_C));
  }
  return std::nullopt;
}

}  // namespace

ScenarioVariant missing_screw_variant(const model::Assembly& prior, double angle_rad) {
  const std::size_t n = prior.components().size();
  for (std::size_t screw = 0; screw < n; ++screw) {
    if (prior.component(screw).kind != model::ComponentKind::kScrew) continue;
    const std::optional<std::size_t> part = fastened_part(prior, screw);
    if (!part) continue;
    ScenarioVariant v;
    v.name = std::string(kMissingScrewVariant);
    v.absent = {screw};
    v.displaced = *part;
    // Pivot: another screw through the same part; else the part's own vertical axis.
    Vector3 p_A = prior.component(*part).X_AC.translation();
    Vector3 axis_A = prior.component(*part).X_AC.linear().col(2);
    std::string pivot = "its own axis";
    for (std::size_t other = 0; other < n; ++other) {
      if (other == screw || prior.component(other).kind != model::ComponentKind::kScrew) continue;
      if (fastened_part(prior, other) != part) continue;
      if (const auto axis = thread_axis(prior, other)) {
        p_A = axis->first;
        axis_A = axis->second.normalized();
        pivot = prior.component(other).name;
        break;
      }
    }
    Pose R = Pose::Identity();
    R.linear() = Eigen::AngleAxisd(angle_rad, axis_A).toRotationMatrix();
    Pose to = Pose::Identity();
    to.translation() = p_A;
    v.T_A = to * R * to.inverse();
    // The part and every removable component in contact with it travel together.
    v.moved = {*part};
    for (const std::size_t k : prior.contacts_of(*part)) {
      const std::size_t other = prior.contact(k).other(*part);
      if (other == screw || prior.component(other).is_base()) continue;
      if (std::find(v.moved.begin(), v.moved.end(), other) == v.moved.end()) {
        v.moved.push_back(other);
      }
    }
    v.description =
        fmt::format("{} missing; {} turned {:.1f} deg about {}", prior.component(screw).name,
                    prior.component(*part).name, angle_rad * 180.0 / std::numbers::pi, pivot);
    return v;
  }
  throw InputError({},
                   fmt::format("variant '{}' needs a screw that fastens a part; '{}' has none",
                               kMissingScrewVariant, prior.name()),
                   prior.name());
}

ScenarioVariant missing_part_variant(const model::Assembly& prior) {
  for (std::size_t screw = 0; screw < prior.components().size(); ++screw) {
    if (prior.component(screw).kind == model::ComponentKind::kScrew &&
        fastened_part(prior, screw)) {
      ScenarioVariant v = missing_screw_variant(prior);
      v.name = std::string(kMissingPartVariant);
      return v;
    }
  }
  for (std::size_t i = 0; i < prior.components().size(); ++i) {
    if (prior.component(i).is_base()) continue;
    ScenarioVariant v;
    v.name = std::string(kMissingPartVariant);
    v.absent = {i};
    v.description = fmt::format("{} missing", prior.component(i).name);
    return v;
  }
  throw InputError({},
                   fmt::format("variant '{}': '{}' has no removable component", kMissingPartVariant,
                               prior.name()),
                   prior.name());
}

ScenarioVariant make_variant(const model::Assembly& prior, std::string_view name) {
  if (name.empty() || name == "none") return {};
  if (name == kMissingScrewVariant) return missing_screw_variant(prior);
  if (name == kMissingPartVariant) return missing_part_variant(prior);
  throw InputError({},
                   fmt::format("unknown variant '{}' (expected none, {} or {})", name,
                               kMissingScrewVariant, kMissingPartVariant),
                   std::string(name));
}

model::Assembly apply_variant(const model::Assembly& truth, const ScenarioVariant& variant) {
  if (variant.nominal()) return truth;
  // The edits are exactly what perception would report of such a world, so fusion applies them.
  std::vector<perception::Observation> edits;
  for (const std::size_t i : variant.absent) {
    perception::Observation o;
    o.component = i;
    o.status = perception::ComponentStatus::kAbsent;
    edits.push_back(o);
  }
  for (const std::size_t i : variant.moved) {
    perception::Observation o;
    o.component = i;
    o.status = perception::ComponentStatus::kDisplaced;
    o.X_WC = truth.X_WA() * variant.T_A * truth.component(i).X_AC;
    edits.push_back(o);
  }
  return model::Assembly(perception::fuse(truth, edits).data);
}

}  // namespace maintbot::experiments
