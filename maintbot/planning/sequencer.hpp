// Sequencing of the paper's section IV-B: the components removable at one step are ordered to
// minimise non-productive effort, as an open travelling-salesman path. The cost of going from
// component i to j is  tool_change_cost · [tool_i ≠ tool_j] + |p_j − p_i|  (metres), so a tool
// change weighs more than any travel in a cell. Up to `exact_limit` nodes the path is optimal
// (Held-Karp dynamic programming, O(2^n n^2)); beyond, the nodes are grouped by tool (the fewest
// tool changes, as the weight demands), and each group is ordered by nearest neighbour
// (grid-accelerated) followed by 2-opt over near-neighbour lists.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::planning {

struct SequenceNode {
  Vector3 p_W = Vector3::Zero();
  model::ToolKind tool = model::ToolKind::kGripper;
};

struct SequenceProblem {
  std::vector<SequenceNode> nodes;
  std::optional<Vector3> start_W;             // where the robot is; none: start anywhere
  std::optional<model::ToolKind> start_tool;  // tool on the flange; none: no change counted
  // What a change from start_tool weighs against one inside the path (0.5 where the changes
  // inside happen twice: a disassembly followed by its exact inverse).
  double start_change_weight = 1.0;
  // The nodes that follow this set (the next wave); the path should end near them, with their
  // tool. Empty: the path may end anywhere.
  std::vector<SequenceNode> next;
  // The tool the path must end with (a plan that looks further ahead chose it): ending with
  // another weighs one tool change, and `next` then counts only by distance.
  std::optional<model::ToolKind> end_tool;
};

struct SequencerOptions {
  double tool_change_cost = 1000.0;    // metres of travel one tool change is worth
  std::size_t exact_limit = 10;        // Held-Karp up to this many nodes
  std::size_t two_opt_neighbours = 8;  // near neighbours tried per edge by 2-opt
  std::size_t two_opt_passes = 8;
};

class Sequencer {
 public:
  explicit Sequencer(SequencerOptions options = {});

  [[nodiscard]] const SequencerOptions& options() const { return options_; }
  // A visiting order: a permutation of 0..nodes.size()-1.
  [[nodiscard]] std::vector<std::size_t> order(const SequenceProblem& problem) const;
  // Held-Karp, whatever the size (exponential: tests and small sets only).
  [[nodiscard]] std::vector<std::size_t> order_exact(const SequenceProblem& problem) const;
  // The heuristic, whatever the size.
  [[nodiscard]] std::vector<std::size_t> order_heuristic(const SequenceProblem& problem) const;
  // The cost of an order: start, edges and the end towards `next`.
  [[nodiscard]] double cost(const SequenceProblem& problem,
                            std::span<const std::size_t> order) const;
  // Number of tool changes along an order (including from start_tool, excluding towards next).
  [[nodiscard]] static std::size_t tool_changes(const SequenceProblem& problem,
                                                std::span<const std::size_t> order);

 private:
  [[nodiscard]] double edge(const SequenceNode& a, const SequenceNode& b) const;
  [[nodiscard]] double start_cost(const SequenceProblem& problem, const SequenceNode& n) const;
  [[nodiscard]] double end_cost(const SequenceProblem& problem, const SequenceNode& n) const;

  SequencerOptions options_;
};

}  // namespace maintbot::planning
