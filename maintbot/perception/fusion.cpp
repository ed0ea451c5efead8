#include "maintbot/perception/fusion.hpp"

#include <algorithm>
#include <cmath>

#include "maintbot/core/error.hpp"

namespace maintbot::perception {

FusedAssembly fuse(const model::Assembly& prior, std::span<const Observation> observations) {
  const std::size_t n = prior.components().size();
  std::vector<bool> drop(n, false);
  std::vector<std::optional<Pose>> moved(n);
  for (const Observation& obs : observations) {
    if (obs.component >= n) {
      throw InputError({}, "observation of a component the prior does not have", obs.name);
    }
    if (obs.status == ComponentStatus::kAbsent && !prior.component(obs.component).is_base()) {
      drop[obs.component] = true;
    } else if (obs.status == ComponentStatus::kDisplaced) {
      moved[obs.component] = obs.X_WC;
    }
  }
  FusedAssembly fused;
  const model::AssemblyData& in = prior.data();
  fused.data = in;
  fused.data.components.clear();
  fused.data.contacts.clear();
  fused.index_of.assign(n, std::nullopt);
  const Pose X_AW = in.X_WA.inverse();
  for (std::size_t i = 0; i < n; ++i) {
    if (drop[i]) continue;
    fused.index_of[i] = fused.data.components.size();
    model::Component c = in.components[i];
    if (moved[i]) c.X_AC = X_AW * *moved[i];
    fused.data.components.push_back(std::move(c));
  }
  for (std::size_t k = 0; k < in.contacts.size(); ++k) {
    const model::Contact& contact = in.contacts[k];
    const auto a = fused.index_of[contact.component_a];
    const auto b = fused.index_of[contact.component_b];
    if (!a || !b) continue;
    if (moved[contact.component_a] || moved[contact.component_b]) {
      const model::Component& ca = fused.data.components[*a];
      const model::Component& cb = fused.data.components[*b];
      const Vector3 na = ca.X_AC.linear() * ca.features.at(contact.feature_a).n_C;
      const Vector3 nb = cb.X_AC.linear() * cb.features.at(contact.feature_b).n_C;
      // The tests of model::Assembly's validation, which the fused data must pass (with a
      // hair of margin against rounding in the work piece's frame).
      if (!model::contact_aligned(contact.type, na, nb, 1e-9)) {
        const double c = std::clamp(model::contact_alignment(contact.type, na, nb), -1.0, 1.0);
        fused.broken.push_back(
            {k, contact.name, contact.component_a, contact.component_b, std::acos(c)});
        continue;
      }
    }
    model::Contact kept = contact;
    kept.component_a = *a;
    kept.component_b = *b;
    fused.data.contacts.push_back(std::move(kept));
  }
  return fused;
}

std::vector<std::size_t> absent_components(std::span<const Observation> observations) {
  std::vector<std::size_t> out;
  for (const Observation& obs : observations) {
    if (obs.status == ComponentStatus::kAbsent) out.push_back(obs.component);
  }
  return out;
}

std::vector<std::pair<std::size_t, Pose>> displaced_components(
    std::span<const Observation> observations) {
  std::vector<std::pair<std::size_t, Pose>> out;
  for (const Observation& obs : observations) {
    if (obs.status == ComponentStatus::kDisplaced) out.emplace_back(obs.component, obs.X_WC);
  }
  return out;
}

}  // namespace maintbot::perception
