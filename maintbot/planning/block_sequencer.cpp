#include "maintbot/planning/block_sequencer.hpp"

#include <algorithm>
#include <limits>

namespace maintbot::planning {
namespace {

constexpr std::size_t kUnreachable = std::numeric_limits<std::size_t>::max() / 4;

// The tool kinds of a chain as small indices; index tools.size() stands for "no tool".
struct ToolIndex {
  std::vector<model::ToolKind> tools;

  explicit ToolIndex(const BlockChain& chain) {
    const auto add = [&](model::ToolKind t) {
      if (std::find(tools.begin(), tools.end(), t) == tools.end()) tools.push_back(t);
    };
    if (chain.start_tool) add(*chain.start_tool);
    for (const auto& block : chain.blocks) {
      for (const SequenceNode& n : block) add(n.tool);
    }
  }
  [[nodiscard]] std::size_t none() const { return tools.size(); }
  [[nodiscard]] std::size_t of(model::ToolKind t) const {
    return static_cast<std::size_t>(std::find(tools.begin(), tools.end(), t) - tools.begin());
  }
  [[nodiscard]] std::optional<model::ToolKind> kind(std::size_t s) const {
    return s == none() ? std::nullopt : std::optional(tools[s]);
  }
};

// Fetches a block costs, entered with tool `in`, left with tool `out`, weighing the change on
// entering by w_entry and each inside by w_inside: each of its tools once (grouped by tool); the
// one on the flange already counts when the block starts with it, which it may unless it must
// also end with it while needing another in between (then it is there twice, or changed first).
std::size_t block_fetches(const std::vector<bool>& uses, std::size_t in, std::size_t out,
                          std::size_t w_entry, std::size_t w_inside) {
  if (out >= uses.size() || !uses[out]) return kUnreachable;
  const auto needed = static_cast<std::size_t>(std::count(uses.begin(), uses.end(), true));
  const std::size_t changed_first = w_entry + w_inside * (needed - 1);
  if (in >= uses.size() || !uses[in]) return changed_first;
  if (in != out || needed == 1) return w_inside * (needed - 1);
  return std::min(w_inside * needed, changed_first);
}

std::optional<std::size_t> next_nonempty(const BlockChain& chain, std::size_t b) {
  for (std::size_t k = b + 1; k < chain.blocks.size(); ++k) {
    if (!chain.blocks[k].empty()) return k;
  }
  return std::nullopt;
}

}  // namespace

std::size_t tool_fetches(const BlockChain& chain,
                         const std::vector<std::vector<std::size_t>>& orders) {
  std::size_t fetches = 0, inside = 0;
  std::optional<model::ToolKind> tool = chain.start_tool;
  bool first = true;
  for (std::size_t b = 0; b < chain.blocks.size(); ++b) {
    for (const std::size_t k : orders[b]) {
      if (tool != chain.blocks[b][k].tool) ++fetches, inside += first ? 0 : 1;
      tool = chain.blocks[b][k].tool;
      first = false;
    }
  }
  return fetches + (chain.mirrored ? inside : 0);
}

BlockOrders sequence_jointly(const Sequencer& sequencer, const BlockChain& chain) {
  const ToolIndex index(chain);
  const std::size_t states = index.tools.size() + 1;  // the tools and "none"
  const std::size_t nb = chain.blocks.size();
  std::vector<std::vector<bool>> uses(nb, std::vector<bool>(index.tools.size(), false));
  for (std::size_t b = 0; b < nb; ++b) {
    for (const SequenceNode& n : chain.blocks[b]) uses[b][index.of(n.tool)] = true;
  }
  // A mirrored chain makes every change inside it twice; only the first fetch happens once.
  const std::size_t w_inside = chain.mirrored ? 2 : 1;
  std::optional<std::size_t> first_block;
  for (std::size_t b = 0; b < nb && !first_block; ++b) {
    if (!chain.blocks[b].empty()) first_block = b;
  }
  const auto cost = [&](std::size_t b, std::size_t in, std::size_t out) {
    return block_fetches(uses[b], in, out, b == first_block ? 1 : w_inside, w_inside);
  };
  // to_go[b][s]: the fewest fetches from block b on, entering it with tool state s.
  std::vector<std::vector<std::size_t>> to_go(nb + 1, std::vector<std::size_t>(states, 0));
  for (std::size_t b = nb; b-- > 0;) {
    for (std::size_t s = 0; s < states; ++s) {
      if (chain.blocks[b].empty()) {
        to_go[b][s] = to_go[b + 1][s];
        continue;
      }
      std::size_t best = kUnreachable;
      for (std::size_t out = 0; out < index.tools.size(); ++out) {
        best = std::min(best, cost(b, s, out) + to_go[b + 1][out]);
      }
      to_go[b][s] = best;
    }
  }

  BlockOrders result;
  result.orders.resize(nb);
  std::size_t state = chain.start_tool ? index.of(*chain.start_tool) : index.none();
  std::optional<Vector3> at = chain.start_W;
  for (std::size_t b = 0; b < nb; ++b) {
    if (chain.blocks[b].empty()) continue;
    SequenceProblem problem;
    problem.nodes = chain.blocks[b];
    problem.start_W = at;
    problem.start_tool = index.kind(state);
    // The first fetch of a mirrored chain happens once, the changes inside it twice.
    problem.start_change_weight = chain.mirrored && b == first_block ? 0.5 : 1.0;
    const std::optional<std::size_t> following = next_nonempty(chain, b);
    double best_cost = std::numeric_limits<double>::infinity();
    std::size_t best_out = state;
    // Every exit tool the optimum allows (rarely more than one), the shortest path among them.
    for (std::size_t out = 0; out < index.tools.size(); ++out) {
      if (cost(b, state, out) + to_go[b + 1][out] != to_go[b][state]) continue;
      problem.end_tool = index.tools[out];
      problem.next.clear();
      if (following) {
        for (const SequenceNode& n : chain.blocks[*following]) {
          if (n.tool == index.tools[out]) problem.next.push_back(n);
        }
        if (problem.next.empty()) problem.next = chain.blocks[*following];
      }
      std::vector<std::size_t> order = sequencer.order(problem);
      const double c = sequencer.cost(problem, order);
      if (c < best_cost) best_cost = c, best_out = out, result.orders[b] = std::move(order);
    }
    state = best_out;
    at = chain.blocks[b][result.orders[b].back()].p_W;
  }
  result.tool_fetches = tool_fetches(chain, result.orders);
  return result;
}

BlockOrders sequence_per_block(const Sequencer& sequencer, const BlockChain& chain) {
  BlockOrders result;
  result.orders.resize(chain.blocks.size());
  std::optional<Vector3> at = chain.start_W;
  std::optional<model::ToolKind> tool = chain.start_tool;
  for (std::size_t b = 0; b < chain.blocks.size(); ++b) {
    if (chain.blocks[b].empty()) continue;
    SequenceProblem problem;
    problem.nodes = chain.blocks[b];
    if (const auto following = next_nonempty(chain, b)) problem.next = chain.blocks[*following];
    problem.start_W = at;
    problem.start_tool = tool;
    result.orders[b] = sequencer.order(problem);
    at = problem.nodes[result.orders[b].back()].p_W;
    tool = problem.nodes[result.orders[b].back()].tool;
  }
  result.tool_fetches = tool_fetches(chain, result.orders);
  return result;
}

}  // namespace maintbot::planning
