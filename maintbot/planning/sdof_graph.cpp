#include "maintbot/planning/sdof_graph.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace maintbot::planning {

SdofGraph::SdofGraph(const model::Assembly& assembly, const SphereSamples& samples,
                     std::vector<Pose> X_WC, std::vector<bool> present, SpaceTolerances tolerances)
    : assembly_(&assembly),
      X_WC_(std::move(X_WC)),
      present_(std::move(present)),
      query_(samples, tolerances),
      spaces_(assembly.components().size()),
      touched_mark_(assembly.components().size(), 0) {
  const std::size_t n = assembly.components().size();
  if (X_WC_.size() != n || present_.size() != n) {
    throw std::invalid_argument("SdofGraph: one pose and one presence flag per component");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (assembly.component(i).is_base()) {
      spaces_[i].sdof = Sdof::kFix;
    } else if (present_[i]) {
      spaces_[i] = query(i);
    }
  }
}

std::vector<std::size_t> SdofGraph::live_contacts(std::size_t i) const {
  std::vector<std::size_t> live;
  for (const std::size_t k : assembly_->contacts_of(i)) {
    if (present_[assembly_->contact(k).other(i)]) live.push_back(k);
  }
  return live;
}

std::vector<ContactConstraint> SdofGraph::constraints(std::size_t i) const {
  std::vector<ContactConstraint> out;
  for (const std::size_t k : live_contacts(i))
    out.push_back(constraint_of(*assembly_, X_WC_, k, i));
  return out;
}

DisassemblySpace SdofGraph::query(std::size_t i) {
  constraint_buffer_.clear();
  for (const std::size_t k : assembly_->contacts_of(i)) {
    if (present_[assembly_->contact(k).other(i)]) {
      constraint_buffer_.push_back(constraint_of(*assembly_, X_WC_, k, i));
    }
  }
  return query_.compute(constraint_buffer_);
}

void SdofGraph::update(std::size_t i) {
  DisassemblySpace& s = spaces_[i];
  // Rule: removing a part only ever takes constraints away, so a free component stays free.
  if (s.sdof == Sdof::kFree) {
    ++rule_updates_;
    return;
  }
  const bool any_left =
      std::any_of(assembly_->contacts_of(i).begin(), assembly_->contacts_of(i).end(),
                  [&](std::size_t k) { return present_[assembly_->contact(k).other(i)]; });
  // Rule: no contact left, nothing blocks: free, W_D = S.
  if (!any_left) {
    s = DisassemblySpace{all_directions(samples()), Sdof::kFree, std::nullopt, Vector3::UnitZ()};
    ++rule_updates_;
    return;
  }
  s = query(i);  // no rule applies: a new query of the pre-processor
  ++query_updates_;
}

const std::vector<std::size_t>& SdofGraph::remove(std::size_t i) {
  return remove(std::span<const std::size_t>(&i, 1));
}

const std::vector<std::size_t>& SdofGraph::remove(std::span<const std::size_t> leaving) {
  for (const std::size_t i : leaving) {
    if (!present_.at(i)) throw std::invalid_argument("SdofGraph::remove: component already gone");
    present_[i] = false;
  }
  touched_.clear();
  for (const std::size_t i : leaving) {
    for (const std::size_t k : assembly_->contacts_of(i)) {
      const std::size_t j = assembly_->contact(k).other(i);
      if (!present_[j] || assembly_->component(j).is_base()) continue;
      if (touched_mark_[j]) continue;
      touched_mark_[j] = 1;
      touched_.push_back(j);
    }
  }
  for (const std::size_t j : touched_) {
    touched_mark_[j] = 0;
    update(j);
  }
  return touched_;
}

DisassemblySpace SdofGraph::take_space(std::size_t i) {
  if (present_.at(i)) throw std::invalid_argument("SdofGraph::take_space: component present");
  return std::move(spaces_[i]);
}

}  // namespace maintbot::planning
