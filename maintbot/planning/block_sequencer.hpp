// Sequencing a whole program (disassembly and assembly together) within its precedence: a chain
// of blocks that go in order, the nodes of one block in any order among themselves. The paper's
// non-productive time counts every tool fetch (rule (9): a getTool each time the tool differs
// from the one on the flange) and the travel between components.
//
// Joint sequencing finds the fewest tool fetches over the whole chain exactly: which tools a
// block needs fixes how many fetches it costs given the tool it is entered with and the one it is
// left with, so a dynamic programme over the tool on the flange between blocks, O(blocks ·
// tools²), gives the optimum. When the assembly's blocks are the disassembly's reversed, putting
// back in the exact reverse order is optimal (with c the changes inside one half, any pair costs
// at least 1 + c_dis + c_as >= 1 + 2 min(c_dis, c_as), which the better half mirrored reaches), so
// only the disassembly is sequenced, as a mirrored chain. Each block's path is then the Sequencer's
// (Held-Karp or NN + 2-opt) from the tool and place the previous block left, ending with the tool
// the optimum chose.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/sequencer.hpp"

namespace maintbot::planning {

struct BlockChain {
  std::vector<std::vector<SequenceNode>> blocks;  // in the order they are worked
  std::optional<Vector3> start_W;                 // where the robot is; none: anywhere
  std::optional<model::ToolKind> start_tool;      // on the flange; none: the first tool is fetched
  // Worked forwards and then backwards (an assembly that is the exact inverse): each tool change
  // inside the chain happens twice. The orders are those of the forward pass.
  bool mirrored = false;
};

struct BlockOrders {
  std::vector<std::vector<std::size_t>> orders;  // per block, a permutation of its nodes
  std::size_t tool_fetches = 0;                  // getTools over the whole chain
};

// The fewest tool fetches over the whole chain, then the shortest travel block by block.
[[nodiscard]] BlockOrders sequence_jointly(const Sequencer& sequencer, const BlockChain& chain);

// Block by block, each looking only at the next (the per-wave sequencing; a baseline).
[[nodiscard]] BlockOrders sequence_per_block(const Sequencer& sequencer, const BlockChain& chain);

// Tool fetches along the chain worked in these orders: one each time a node's tool differs from
// the one on the flange, the first included when the chain starts without a tool; a mirrored
// chain's way back adds its changes again.
[[nodiscard]] std::size_t tool_fetches(const BlockChain& chain,
                                       const std::vector<std::vector<std::size_t>>& orders);

}  // namespace maintbot::planning
