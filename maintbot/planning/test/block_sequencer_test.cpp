// Joint sequencing of a chain of blocks: the fewest tool fetches over the whole chain (checked
// against brute force over every order the blocks allow), and where looking one block ahead is
// not enough.
#include "maintbot/planning/block_sequencer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <random>

namespace maintbot::planning {
namespace {

using model::ToolKind;
constexpr ToolKind G = ToolKind::kGripper;
constexpr ToolKind S = ToolKind::kScrewdriver;

std::uint64_t cases() {
  const char* env = std::getenv("MAINTBOT_PROPERTY_CASES");
  return env ? std::max<std::uint64_t>(1, std::strtoull(env, nullptr, 10)) : 40;
}

SequenceNode at(double x, ToolKind tool) { return {Vector3(x, 0.0, 0.0), tool}; }

// The fewest fetches over every order the blocks allow (each block permuted on its own).
std::size_t brute_force_fetches(const BlockChain& chain) {
  std::vector<std::vector<std::size_t>> orders;
  for (const auto& block : chain.blocks) {
    orders.emplace_back(block.size());
    std::iota(orders.back().begin(), orders.back().end(), 0);
  }
  std::size_t best = std::numeric_limits<std::size_t>::max();
  // Odometer over the blocks' permutations.
  while (true) {
    best = std::min(best, tool_fetches(chain, orders));
    std::size_t b = 0;
    while (b < orders.size() && !std::next_permutation(orders[b].begin(), orders[b].end())) ++b;
    if (b == orders.size()) return best;
  }
}

// Random blocks: 1..max_blocks of min_nodes..3 nodes at random points in the unit cube, each
// with a random one of the two tools; sometimes a start tool.
BlockChain random_chain(std::mt19937_64& rng, std::size_t max_blocks, std::size_t min_nodes) {
  std::uniform_real_distribution<double> coord(0.0, 1.0);
  BlockChain chain;
  const std::size_t blocks = 1 + rng() % max_blocks;
  for (std::size_t b = 0; b < blocks; ++b) {
    chain.blocks.emplace_back();
    const std::size_t n = min_nodes + rng() % (4 - min_nodes);
    for (std::size_t k = 0; k < n; ++k) {
      chain.blocks.back().push_back(
          {Vector3(coord(rng), coord(rng), coord(rng)), rng() % 2 ? G : S});
    }
  }
  if (rng() % 3 == 0) chain.start_tool = rng() % 2 ? G : S;
  return chain;
}

bool is_permutation_of_block(const std::vector<std::size_t>& order, std::size_t n) {
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  return sorted == all;
}

// Block 1 {G at 0, S at 10}, block 2 {S at 10.1, G at 20}, block 3 {S at 20.1}. Looking one
// block ahead, block 1 ends with S (block 2 has both tools, and its S is 0.1 m away), so block 2
// needs S, G, S or ends with G: 4 fetches. The optimum leaves block 1 with G and takes block 2
// G then S into block 3: S, G | G, S | S = 3 fetches.
TEST(BlockSequencer, JointBeatsLookingOneBlockAhead) {
  BlockChain chain;
  chain.blocks = {{at(0.0, G), at(10.0, S)}, {at(10.1, S), at(20.0, G)}, {at(20.1, S)}};
  const Sequencer sequencer;
  const BlockOrders greedy = sequence_per_block(sequencer, chain);
  const BlockOrders joint = sequence_jointly(sequencer, chain);
  EXPECT_EQ(greedy.tool_fetches, 4u);
  EXPECT_EQ(joint.tool_fetches, 3u);
  EXPECT_EQ(joint.orders[0], (std::vector<std::size_t>{1, 0}));  // S, then G
  EXPECT_EQ(joint.orders[1], (std::vector<std::size_t>{1, 0}));  // G, then S
  EXPECT_EQ(brute_force_fetches(chain), 3u);
}

// A disassembly that ends with the gripper and an assembly that starts with it (the valve's
// shape): the tool held across the boundary is not fetched again.
TEST(BlockSequencer, TheNextBlockStartsWithTheToolHeld) {
  BlockChain chain;
  chain.blocks = {{at(0.0, S), at(0.1, S)}, {at(0.2, G)}, {at(0.2, G)}, {at(0.0, S), at(0.1, S)}};
  const BlockOrders joint = sequence_jointly(Sequencer(), chain);
  EXPECT_EQ(joint.tool_fetches, 3u);  // S, G, S
  chain.start_tool = S;
  EXPECT_EQ(sequence_jointly(Sequencer(), chain).tool_fetches, 2u);  // G, S
}

// Exact: on random chains of up to 5 blocks of up to 3 nodes (two tools, random start tool,
// plain or mirrored),
// joint sequencing reaches the brute-force minimum, never more than block by block, and each
// order is a permutation of its block.
TEST(BlockSequencer, FetchesAreTheBruteForceMinimum) {
  const Sequencer sequencer;
  for (std::uint64_t seed = 1; seed <= cases(); ++seed) {
    std::mt19937_64 rng(seed);
    BlockChain chain = random_chain(rng, 5, 0);  // empty blocks too
    if (rng() % 2 == 0) chain.start_W = Vector3(0.5, 0.5, 0.0);
    chain.mirrored = rng() % 2 == 0;
    const BlockOrders joint = sequence_jointly(sequencer, chain);
    ASSERT_EQ(joint.orders.size(), chain.blocks.size()) << "seed " << seed;
    for (std::size_t b = 0; b < chain.blocks.size(); ++b) {
      EXPECT_TRUE(is_permutation_of_block(joint.orders[b], chain.blocks[b].size()))
          << "seed " << seed << ", block " << b;
    }
    EXPECT_EQ(joint.tool_fetches, tool_fetches(chain, joint.orders)) << "seed " << seed;
    EXPECT_EQ(joint.tool_fetches, brute_force_fetches(chain)) << "seed " << seed;
    EXPECT_LE(joint.tool_fetches, sequence_per_block(sequencer, chain).tool_fetches)
        << "seed " << seed;
  }
}

// A mirrored chain (the assembly the exact inverse) reaches the optimum of the whole chain
// written out, the blocks and then the same blocks reversed: reversing is optimal when the
// assembly's blocks are the disassembly's reversed (block_sequencer.hpp).
TEST(BlockSequencer, MirroredIsTheOptimumOfTheChainWrittenOut) {
  const Sequencer sequencer;
  for (std::uint64_t seed = 1; seed <= cases(); ++seed) {
    std::mt19937_64 rng(seed);
    BlockChain mirrored = random_chain(rng, 4, 1);
    mirrored.mirrored = true;
    BlockChain written = mirrored;
    written.mirrored = false;
    written.blocks.insert(written.blocks.end(), mirrored.blocks.rbegin(), mirrored.blocks.rend());
    EXPECT_EQ(sequence_jointly(sequencer, mirrored).tool_fetches,
              sequence_jointly(sequencer, written).tool_fetches)
        << "seed " << seed;
    EXPECT_EQ(sequence_jointly(sequencer, written).tool_fetches, brute_force_fetches(written))
        << "seed " << seed;
  }
}

// Beyond the Held-Karp limit the heuristic groups by tool and still reaches the minimum. Entered
// with S, block 1 and block 2 (30 mixed nodes each) and block 3 {G}: leaving block 1 with G costs
// 1 (S held, then G), and block 2 from G then 2 (S, G); leaving it with S costs 2 (S, G, S), and
// block 2 from S then 1 (G). Either way 3, by hand, as block_fetches() reasons.
TEST(BlockSequencer, LargeBlocksReachTheMinimumToo) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> coord(0.0, 2.0);
    BlockChain chain;
    chain.start_tool = S;
    for (int b = 0; b < 2; ++b) {
      chain.blocks.emplace_back();
      for (int k = 0; k < 30; ++k) {
        chain.blocks.back().push_back({Vector3(coord(rng), coord(rng), 0.0), k % 2 ? G : S});
      }
    }
    chain.blocks.push_back({at(0.0, G)});
    const BlockOrders joint = sequence_jointly(Sequencer(), chain);
    EXPECT_EQ(joint.tool_fetches, 3u) << "seed " << seed;
    EXPECT_LE(joint.tool_fetches, sequence_per_block(Sequencer(), chain).tool_fetches);
  }
}

}  // namespace
}  // namespace maintbot::planning
