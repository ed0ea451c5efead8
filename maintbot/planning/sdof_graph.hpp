// The relational graph G_sdof(C, sdof) of the paper's section IV-A: components are the nodes,
// contacts the edges, and every component present carries its disassembly space and sdof with
// respect to the parts still present. remove() is the state transition δ: the removed
// component's neighbours are updated by a rule where one applies, else by a new query of the
// pre-processor (eq. (1)); nothing else is recomputed.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/disassembly_space.hpp"
#include "maintbot/planning/sphere.hpp"

namespace maintbot::planning {

class SdofGraph {
 public:
  // X_WC: one pose per component (the model's, or observed); present: which components are
  // there. Queries every present component once. Base components belong to the machine: their
  // sdof is fix and their space empty by definition. `samples` must outlive the graph.
  SdofGraph(const model::Assembly& assembly, const SphereSamples& samples, std::vector<Pose> X_WC,
            std::vector<bool> present, SpaceTolerances tolerances = {});

  [[nodiscard]] const model::Assembly& assembly() const { return *assembly_; }
  [[nodiscard]] const SphereSamples& samples() const { return query_.samples(); }
  [[nodiscard]] const SpaceTolerances& tolerances() const { return query_.tolerances(); }
  [[nodiscard]] std::span<const Pose> X_WC() const { return X_WC_; }
  [[nodiscard]] bool present(std::size_t i) const { return present_.at(i); }
  [[nodiscard]] const DisassemblySpace& space(std::size_t i) const { return spaces_.at(i); }
  [[nodiscard]] Sdof sdof(std::size_t i) const { return spaces_.at(i).sdof; }

  // Contacts of component i whose partner is still present.
  [[nodiscard]] std::vector<std::size_t> live_contacts(std::size_t i) const;
  // The constraints of those contacts on i.
  [[nodiscard]] std::vector<ContactConstraint> constraints(std::size_t i) const;
  // A fresh query of i against the parts present, without changing the graph.
  [[nodiscard]] DisassemblySpace query(std::size_t i);

  // δ: component i leaves. Returns the components whose state was updated (present neighbours).
  const std::vector<std::size_t>& remove(std::size_t i);
  // δ for several components leaving together (one wave): each neighbour still present is
  // updated once, against the state after all of them left.
  const std::vector<std::size_t>& remove(std::span<const std::size_t> leaving);
  // Moves i's space out (the graph no longer needs it once i is gone). Only for removed i.
  [[nodiscard]] DisassemblySpace take_space(std::size_t i);

  // How often δ was resolved by a rule and by a query, since construction.
  [[nodiscard]] std::size_t rule_updates() const { return rule_updates_; }
  [[nodiscard]] std::size_t query_updates() const { return query_updates_; }

 private:
  void update(std::size_t i);

  const model::Assembly* assembly_;
  std::vector<Pose> X_WC_;
  std::vector<bool> present_;
  DisassemblySpaceQuery query_;
  std::vector<DisassemblySpace> spaces_;
  std::vector<ContactConstraint> constraint_buffer_;
  std::vector<std::size_t> touched_;
  std::vector<char> touched_mark_;
  std::size_t rule_updates_ = 0;
  std::size_t query_updates_ = 0;
};

}  // namespace maintbot::planning
