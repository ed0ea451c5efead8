// The TSP sequencer: Held-Karp against brute force, the heuristic against known optima and the
// Beardwood-Halton-Hammersley length of random tours, and the fewest tool changes.
#include "maintbot/planning/sequencer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numeric>
#include <random>

namespace maintbot::planning {
namespace {

using model::ToolKind;

SequenceProblem random_problem(std::mt19937& rng, std::size_t n, bool with_start, bool with_next) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto node = [&] {
    return SequenceNode{Vector3(u(rng), u(rng), 0.1 * u(rng)),
                        u(rng) < 0.5 ? ToolKind::kGripper : ToolKind::kScrewdriver};
  };
  SequenceProblem p;
  for (std::size_t i = 0; i < n; ++i) p.nodes.push_back(node());
  if (with_start) {
    p.start_W = Vector3(u(rng), u(rng), 0.0);
    p.start_tool = u(rng) < 0.5 ? ToolKind::kGripper : ToolKind::kScrewdriver;
  }
  if (with_next) {
    for (int k = 0; k < 3; ++k) p.next.push_back(node());
  }
  return p;
}

bool is_permutation_of_n(std::vector<std::size_t> order, std::size_t n) {
  std::sort(order.begin(), order.end());
  std::vector<std::size_t> iota(n);
  std::iota(iota.begin(), iota.end(), 0);
  return order == iota;
}

// Held-Karp is exact: its cost equals the minimum over all n! orders.
TEST(Sequencer, HeldKarpEqualsBruteForce) {
  std::mt19937 rng(11);
  const Sequencer seq;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = 1 + trial % 7;
    const SequenceProblem p = random_problem(rng, n, trial % 2, trial % 3 == 0);
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    double best = std::numeric_limits<double>::infinity();
    do best = std::min(best, seq.cost(p, perm));
    while (std::next_permutation(perm.begin(), perm.end()));
    const std::vector<std::size_t> order = seq.order_exact(p);
    ASSERT_TRUE(is_permutation_of_n(order, n));
    EXPECT_NEAR(seq.cost(p, order), best, 1e-9) << "trial " << trial;
  }
}

// The heuristic can only be as good as the optimum, and with a tool change worth 1000 m it must
// reach the optimum's number of tool changes (grouping by tool is exact for that part).
TEST(Sequencer, HeuristicNeverBeatsExactAndMatchesItsToolChanges) {
  std::mt19937 rng(12);
  const Sequencer seq;
  for (int trial = 0; trial < 100; ++trial) {
    const SequenceProblem p = random_problem(rng, 9, trial % 2, trial % 3 == 0);
    const auto exact = seq.order_exact(p);
    const auto heuristic = seq.order_heuristic(p);
    ASSERT_TRUE(is_permutation_of_n(heuristic, 9));
    EXPECT_LE(seq.cost(p, exact), seq.cost(p, heuristic) + 1e-9);
    EXPECT_EQ(Sequencer::tool_changes(p, exact), Sequencer::tool_changes(p, heuristic));
  }
}

// Points on a line in shuffled order, starting left of them: the optimum walks the line, length
// 1 + 99·0.01 from the start at x = −1 (nearest neighbour finds it, 2-opt must keep it).
TEST(Sequencer, HeuristicWalksALineInOrder) {
  std::mt19937 rng(13);
  SequenceProblem p;
  std::vector<int> xs(100);
  std::iota(xs.begin(), xs.end(), 0);
  std::shuffle(xs.begin(), xs.end(), rng);
  for (const int x : xs) p.nodes.push_back({Vector3(0.01 * x, 0, 0), ToolKind::kGripper});
  p.start_W = Vector3(-1, 0, 0);
  const Sequencer seq;
  EXPECT_NEAR(seq.cost(p, seq.order_heuristic(p)), 1.0 + 0.99, 1e-9);
}

// Uniform random points in the unit square: an optimal tour has length ≈ 0.7124·√(n·A)
// (Beardwood-Halton-Hammersley, a little more at finite n from the boundary). Nearest neighbour
// alone is known to run about 25% above the optimum; 2-opt must shorten it by at least 5%, and
// the result stay within 15% of the tour constant.
TEST(Sequencer, HeuristicPathIsNearTheRandomTourConstant) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 3000;
  SequenceProblem p;
  for (std::size_t i = 0; i < n; ++i)
    p.nodes.push_back({Vector3(u(rng), u(rng), 0), ToolKind::kGripper});
  const Sequencer seq;
  SequencerOptions nn_only;
  nn_only.two_opt_passes = 0;
  const auto order = seq.order_heuristic(p);
  ASSERT_TRUE(is_permutation_of_n(order, n));
  const double bhh = 0.7124 * std::sqrt(static_cast<double>(n));
  const double nn = Sequencer(nn_only).cost(p, Sequencer(nn_only).order_heuristic(p));
  const double improved = seq.cost(p, order);
  std::cout << "NN " << nn / bhh << " x BHH, NN + 2-opt " << improved / bhh << " x BHH\n";
  EXPECT_LT(improved, 0.95 * nn);
  EXPECT_LT(improved, 1.15 * bhh);  // measured 1.12 with seed 14
}

// 2000 nodes of two tools, started with the gripper, next wave screwdriver only: the fewest tool
// changes is 1 (gripper group, then screwdriver group, ending with the next wave's tool).
TEST(Sequencer, LargeSetsUseTheFewestToolChanges) {
  std::mt19937 rng(15);
  SequenceProblem p = random_problem(rng, 2000, true, false);
  p.start_tool = ToolKind::kGripper;
  p.next = {{Vector3::Zero(), ToolKind::kScrewdriver}};
  const Sequencer seq;
  const auto order = seq.order(p);
  EXPECT_EQ(Sequencer::tool_changes(p, order), 1u);
  EXPECT_EQ(p.nodes[order.back()].tool, ToolKind::kScrewdriver);
}

TEST(Sequencer, EmptyAndSingle) {
  const Sequencer seq;
  EXPECT_TRUE(seq.order(SequenceProblem{}).empty());
  SequenceProblem one;
  one.nodes = {{Vector3::Zero(), ToolKind::kGripper}};
  EXPECT_EQ(seq.order(one), std::vector<std::size_t>{0});
  EXPECT_EQ(seq.order_heuristic(one), std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace maintbot::planning
