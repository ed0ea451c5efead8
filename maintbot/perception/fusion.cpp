#include "maintbot/perception/fusion.hpp"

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
  for (const model::Contact& contact : in.contacts) {
    const auto a = fused.index_of[contact.component_a];
    const auto b = fused.index_of[contact.component_b];
    if (!a || !b) continue;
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
