// Seeded property tests on generated assemblies (stacks, screwed grids, trees, mixed; 10 to 300
// parts). The number of seeds per shape and size is 4, raised with MAINTBOT_PROPERTY_CASES=N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <string>

#include "maintbot/planning/generator.hpp"
#include "maintbot/planning/task_planner.hpp"

namespace maintbot::planning {
namespace {

std::uint64_t cases() {
  const char* env = std::getenv("MAINTBOT_PROPERTY_CASES");
  return env ? std::max<std::uint64_t>(1, std::strtoull(env, nullptr, 10)) : 4;
}

struct Case {
  GeneratedKind kind;
  std::size_t parts;
  std::uint64_t seed;
  [[nodiscard]] std::string label() const {
    return "kind " + std::to_string(static_cast<int>(kind)) + ", " + std::to_string(parts) +
           " parts, seed " + std::to_string(seed);
  }
};

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const GeneratedKind k : {GeneratedKind::kStacks, GeneratedKind::kScrewedGrid,
                                GeneratedKind::kTree, GeneratedKind::kMixed}) {
    for (const std::size_t n : {10u, 60u, 300u}) {
      for (std::uint64_t seed = 1; seed <= cases(); ++seed) out.push_back({k, n, seed});
    }
  }
  return out;
}

// Every invariant of a disassembly plan, from the state `present` it starts in: each step's
// MP, sdof and tool follow from the space among the parts still there (so no step breaks the
// precedence), every removable part leaves once.
void check_disassembly(const model::Assembly& a, const SphereSamples& samples, const Plan& plan,
                       std::vector<bool> present, const std::string& what) {
  std::vector<Pose> X_WC;
  for (std::size_t i = 0; i < a.components().size(); ++i) X_WC.push_back(a.X_WC(i));
  DisassemblySpaceQuery query(samples);
  std::set<std::size_t> removed;
  const auto& steps = plan.steps;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const PlanStep& s = steps[k];
    if (s.mp == Mp::kPut) {
      ASSERT_GT(k, 0u);
      ASSERT_EQ(steps[k - 1].component, s.component) << what << ": put not after its process MP";
      continue;
    }
    ASSERT_TRUE(present[s.component]) << what << ": step " << k << " on a component not there";
    ASSERT_FALSE(a.component(s.component).is_base()) << what;
    ASSERT_TRUE(removed.insert(s.component).second) << what << ": removed twice";
    // Queried afresh among the parts still present: non-empty, and the MP, tool and sdof of the
    // step follow from it; every contact left admits the step's direction.
    std::vector<ContactConstraint> constraints;
    for (const std::size_t c : a.contacts_of(s.component)) {
      if (present[a.contact(c).other(s.component)]) {
        constraints.push_back(constraint_of(a, X_WC, c, s.component));
      }
    }
    const DisassemblySpace w = query.compute(constraints);
    ASSERT_FALSE(w.directions.empty()) << what << ": step " << k << " has an empty space";
    EXPECT_EQ(w.sdof, s.sdof) << what << ": step " << k;
    EXPECT_EQ(process_primitive(w.sdof), s.mp) << what;
    EXPECT_EQ(infer_tool(a.component(s.component).kind, s.mp), s.tool) << what;
    EXPECT_NEAR(s.direction_W.norm(), 1.0, 1e-9) << what;
    for (const ContactConstraint& c : constraints) {
      EXPECT_TRUE(admits(c, s.direction_W)) << what << ": step " << k << " leaves into a contact";
    }
    present[s.component] = false;
  }
  // Generated assemblies are never interlocked: everything removable leaves.
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    EXPECT_TRUE(!present[i] || a.component(i).is_base()) << what << ": " << a.component(i).name;
  }
}

// The disassembly, and the assembly read backwards as a disassembly: both valid from `present`,
// with the same steps.
void check_plan(const model::Assembly& a, const TaskPlan& p, const std::vector<bool>& present,
                const std::string& what) {
  check_disassembly(a, p.samples, p.disassembly, present, what);
  EXPECT_EQ(p.assembly.sense, PlanSense::kAssembly) << what;
  ASSERT_EQ(p.assembly.steps.size(), p.disassembly.steps.size()) << what;
  check_disassembly(a, p.samples, inverse(p.assembly), present, what + ", assembly backwards");
}

TEST(GeneratedProperty, PlansAreMonotoneCompleteAndInvertible) {
  const TaskPlanner planner;
  for (const Case& c : all_cases()) {
    const model::Assembly a = generate_assembly({c.kind, c.parts, c.seed});
    const TaskPlan p = planner.plan(a);
    ASSERT_TRUE(p.complete()) << c.label();
    EXPECT_EQ(p.disassembly.steps.size(), 2 * c.parts) << c.label();
    check_plan(a, p, std::vector<bool>(a.components().size(), true), c.label());
  }
}

// A component observed absent (chosen by the seed) is omitted, and what remains still plans.
TEST(GeneratedProperty, AbsentComponentIsOmitted) {
  const TaskPlanner planner;
  for (const Case& c : all_cases()) {
    const model::Assembly a = generate_assembly({c.kind, c.parts, c.seed});
    std::mt19937_64 rng(c.seed);
    const std::size_t gone = 1 + rng() % (a.components().size() - 1);  // never the base, 0
    Observations o;
    o.absent = {gone};
    const TaskPlan p = planner.plan(a, o);
    ASSERT_TRUE(p.complete()) << c.label();
    for (const PlanStep& s : p.disassembly.steps) ASSERT_NE(s.component, gone) << c.label();
    EXPECT_EQ(p.disassembly.steps.size(), 2 * (c.parts - 1)) << c.label();
    std::vector<bool> present(a.components().size(), true);
    present[gone] = false;
    check_plan(a, p, present, c.label() + " without " + a.component(gone).name);
  }
}

TEST(Generator, ExactPartCountsAndDeterminism) {
  for (const GeneratedKind k : {GeneratedKind::kStacks, GeneratedKind::kScrewedGrid,
                                GeneratedKind::kTree, GeneratedKind::kMixed}) {
    for (const std::size_t n : {1u, 10u, 1000u}) {
      const model::AssemblyData d = generate_assembly_data({k, n, 3});
      EXPECT_EQ(d.components.size(), n + 1);
      EXPECT_EQ(std::count_if(d.components.begin(), d.components.end(),
                              [](const model::Component& c) { return c.is_base(); }),
                1);
      EXPECT_NO_THROW(model::Assembly{d});
      const model::AssemblyData again = generate_assembly_data({k, n, 3});
      ASSERT_EQ(again.contacts.size(), d.contacts.size());
      for (std::size_t i = 0; i < d.components.size(); ++i) {
        EXPECT_EQ(again.components[i].name, d.components[i].name);
      }
    }
  }
  // Different seeds give different assemblies (the structure is drawn, not fixed).
  EXPECT_NE(generate_assembly_data({GeneratedKind::kMixed, 300, 1}).contacts.size(),
            generate_assembly_data({GeneratedKind::kMixed, 300, 2}).contacts.size());
  EXPECT_THROW((void)generate_assembly_data({GeneratedKind::kTree, 0, 1}), std::invalid_argument);
}

// The components of `plan`'s process steps, in order.
std::vector<std::size_t> worked(const Plan& plan) {
  std::vector<std::size_t> order;
  for (const PlanStep& s : plan.steps) {
    if (s.mp != Mp::kPut) order.push_back(s.component);
  }
  return order;
}

// `order` works the blocks one after the other, each whole before the next.
void expect_blocks_kept(const std::vector<std::size_t>& order,
                        const std::vector<std::vector<std::size_t>>& blocks,
                        const std::string& what) {
  std::size_t at = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    std::vector<std::size_t> got(
        order.begin() + static_cast<std::ptrdiff_t>(at),
        order.begin() + static_cast<std::ptrdiff_t>(std::min(order.size(), at + blocks[b].size())));
    std::vector<std::size_t> want = blocks[b];
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    ASSERT_EQ(got, want) << what << ": block " << b << " not worked whole, in its place";
    at += blocks[b].size();
  }
  EXPECT_EQ(at, order.size()) << what;
}

// The generated hoses held in their ports by the valve's 15 N retention, so they leave ahead of
// the screws that hold their plates down.
model::Assembly with_retained_hoses(model::AssemblyData d) {
  for (model::Contact& k : d.contacts) {
    const bool hose = d.components[k.component_a].kind == model::ComponentKind::kHose ||
                      d.components[k.component_b].kind == model::ComponentKind::kHose;
    if (hose && k.type == model::ContactType::kConcentric) k.retention_force = 15.0;
  }
  return model::Assembly(std::move(d));
}

// Joint sequencing against the per-wave one (each disassembly wave towards the next, the assembly
// its inverse): never more tool fetches over the whole program, the same disassembly precedence
// (the waves, retention parts ahead), and both plans valid step by step.
TEST(GeneratedProperty, JointSequencingNeverFetchesMoreThanPerWave) {
  PlannerOptions per_wave;
  per_wave.joint_sequencing = false;
  const TaskPlanner joint_planner, per_wave_planner(per_wave);
  std::size_t joint_total = 0, per_wave_total = 0;
  for (const Case& c : all_cases()) {
    const model::Assembly a =
        with_retained_hoses(generate_assembly_data({c.kind, c.parts, c.seed}));
    const TaskPlan joint = joint_planner.plan(a);
    const TaskPlan baseline = per_wave_planner.plan(a);
    EXPECT_LE(joint.tool_fetches, baseline.tool_fetches) << c.label();
    EXPECT_EQ(joint.tool_fetches, tool_fetches({&joint.disassembly, &joint.assembly})) << c.label();
    EXPECT_EQ(joint.disassembly_blocks, baseline.disassembly_blocks) << c.label();
    expect_blocks_kept(worked(joint.disassembly), joint.disassembly_blocks, c.label());
    expect_blocks_kept(worked(joint.assembly), joint.assembly_blocks, c.label() + ", assembly");
    check_plan(a, joint, std::vector<bool>(a.components().size(), true), c.label());
    joint_total += joint.tool_fetches;
    per_wave_total += baseline.tool_fetches;
  }
  // The grids' hoses are pulled ahead of their plates' screws; put back among the screws, with
  // the gripper still on from the plates, they save fetches.
  EXPECT_LT(joint_total, per_wave_total);
}

// Contacts removed by a wave are resolved by δ's rules or by new queries of only the touched
// components: far fewer queries than re-querying everything after every step would need.
TEST(GeneratedProperty, DeltaQueriesOnlyTouchedComponents) {
  const model::Assembly a = generate_assembly({GeneratedKind::kMixed, 300, 1});
  const TaskPlan p = TaskPlanner().plan(a);
  EXPECT_LE(p.rule_updates + p.query_updates, 2 * a.contacts().size());
  EXPECT_GT(p.waves, 1u);
}

}  // namespace
}  // namespace maintbot::planning
