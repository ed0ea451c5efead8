// The symbolic task planner of the paper's section IV-A: from the relational assembly model (and
// observations of how reality deviates from it) to a linear, monotone disassembly plan (3)
// ⟨MP(C, τ)⟩, sequenced to minimise tool changes and travel, and the assembly plan as its exact
// inverse. The semantics are documented in docs/planning.md.
//
// Algorithm: the pre-processor queries every present component's disassembly space (eq. (1));
// the components removable at once form a wave; the wave leaves the graph G_sdof together and δ
// updates only the components it touched (SdofGraph), giving the next wave. The disassembly's
// waves and the assembly's (the same, reversed) are ordered together for the fewest tool
// fetches, then travel (block_sequencer.hpp), and every step takes the component's space at its
// own time of removal, so a component freed further by a wave-mate that went before it is
// re-queried.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/disassembly_space.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/planning/sequencer.hpp"
#include "maintbot/planning/sphere.hpp"

namespace maintbot::planning {

// What perception saw that differs from the CAD prior.
struct Observations {
  struct Displaced {
    std::size_t component = 0;
    Pose X_WC = Pose::Identity();  // observed world pose
  };
  std::vector<std::size_t> absent;   // not there: planned without
  std::vector<Displaced> displaced;  // there, elsewhere: its features move with it
};

// Planning from a current state, e.g. to replan around a component that turned out stuck.
struct PlanRequest {
  std::vector<std::size_t> already_removed;     // in storage: not present, not planned
  std::vector<std::size_t> unremovable;         // stays in place and keeps blocking its neighbours
  std::optional<model::ToolKind> current_tool;  // on the flange now; none: no tool yet
  std::optional<Vector3> start_W;               // where the tool centre is now
};

struct PlannerOptions {
  std::size_t samples = kDefaultSamples;  // Fibonacci lattice size n (contact directions added)
  SpaceTolerances tolerances;
  SequencerOptions sequencing;
  // Follow each process MP (twist/pull/move) by an explicit put to storage. Off: one MP per
  // component, the put left to the decomposition (4)-(6) by rule (13).
  bool explicit_put = true;
  // Sequence disassembly and assembly together for the fewest tool fetches over the whole
  // program (block_sequencer.hpp). Off: each disassembly wave on its own, towards the next, and
  // the assembly its exact inverse (the per-wave sequencing, kept as a baseline).
  bool joint_sequencing = true;
};

// A node of G_sdof at the start of planning.
struct ComponentState {
  bool present = false;
  DisassemblySpace space;  // directions, sdof, rotational freedom, chosen direction
};

// A component the plan leaves in place, and the contacts with parts still present that hold it.
struct Blockage {
  std::size_t component = 0;
  bool marked_unremovable = false;  // by the PlanRequest, not by geometry
  std::vector<std::size_t> contacts;
};

struct TaskPlan {
  Plan disassembly;
  // The inverse of the disassembly of `assembly_blocks` read backwards: the same steps when the
  // assembly puts the parts back in the reverse order of their removal.
  Plan assembly{PlanSense::kAssembly, {}};
  // The precedence the sequencing kept: blocks of components in the order they are worked, any
  // order inside one (the waves; a part pulled against its retention ahead of its wave).
  std::vector<std::vector<std::size_t>> disassembly_blocks;
  std::vector<std::vector<std::size_t>> assembly_blocks;
  // getTool APs over the disassembly and then the assembly (rule (9)), from the request's tool.
  std::size_t tool_fetches = 0;
  std::vector<ComponentState> initial;  // per component of the assembly
  // Components not removed (other than base): geometric blockages and marked ones.
  std::vector<Blockage> left;
  SphereSamples samples{1};       // the sphere the space indices refer to
  std::size_t waves = 0;          // δ rounds
  std::size_t rule_updates = 0;   // δ resolved by a rule
  std::size_t query_updates = 0;  // δ resolved by a new query
  double planning_time_ms = 0.0;

  // Everything removable was removed: nothing left but base and marked components.
  [[nodiscard]] bool complete() const;
  // The components left that geometry blocks (not marked unremovable).
  [[nodiscard]] std::vector<Blockage> blocked() const;
};

// The MP that releases a component of this sdof: rot → twist, lin → pull, fits/agpp/free →
// move. Throws std::invalid_argument for fix (nothing releases it).
[[nodiscard]] Mp process_primitive(Sdof sdof);
// τ from the component's semantics and the MP: a screw is twisted by the screwdriver; anything
// else (a cover or cap twisted by hand, every pull and move) by the gripper. A put uses the tool
// that holds the component, i.e. that of the step before it.
[[nodiscard]] model::ToolKind infer_tool(model::ComponentKind kind, Mp mp);

// "interlocked assembly: ..." naming every blocked component and the contacts that hold it; empty
// when nothing is blocked.
[[nodiscard]] std::string describe_blockage(const model::Assembly& assembly, const TaskPlan& plan);

class TaskPlanner {
 public:
  explicit TaskPlanner(PlannerOptions options = {});

  [[nodiscard]] const PlannerOptions& options() const { return options_; }

  // Plans the disassembly of everything removable and the assembly as its inverse. An
  // interlocked remainder is a value (TaskPlan::left, complete() == false), not an exception.
  // Throws InputError for component indices out of range, and ScenarioError when a step needs a
  // tool kind the assembly's rack does not have.
  [[nodiscard]] TaskPlan plan(const model::Assembly& assembly,
                              const Observations& observations = {},
                              const PlanRequest& request = {}) const;

 private:
  PlannerOptions options_;
};

}  // namespace maintbot::planning
