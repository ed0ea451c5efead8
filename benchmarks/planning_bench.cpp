// Task planner speed (issue 3 targets, one core): one component's disassembly space with 4096
// samples < 50 µs; a full plan of a 1,000-part generated assembly < 100 ms; 100 → 1,000 parts at
// most 15-fold.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/planning/disassembly_space.hpp"
#include "maintbot/planning/generator.hpp"
#include "maintbot/planning/sequencer.hpp"
#include "maintbot/planning/task_planner.hpp"

namespace {

using namespace maintbot;

// The valve block under its two screws and the hose: seven contacts, the most any scenario
// component has (the space is empty: fix).
void BM_DisassemblySpace(benchmark::State& state) {
  const model::Assembly valve = model::load_assembly(data_dir() / "scenarios/valve/assembly.yaml");
  std::vector<Pose> X_WC;
  for (std::size_t i = 0; i < valve.components().size(); ++i) X_WC.push_back(valve.X_WC(i));
  const planning::SphereSamples samples(static_cast<std::size_t>(state.range(0)),
                                        planning::contact_directions(valve, X_WC));
  const std::size_t block = *valve.find_component("valve");
  std::vector<planning::ContactConstraint> constraints;
  for (const std::size_t k : valve.contacts_of(block)) {
    constraints.push_back(planning::constraint_of(valve, X_WC, k, block));
  }
  planning::DisassemblySpaceQuery query(samples);
  for (auto _ : state) {
    planning::DisassemblySpace space = query.compute(constraints);
    benchmark::DoNotOptimize(space);
  }
  state.counters["contacts"] = static_cast<double>(constraints.size());
}
BENCHMARK(BM_DisassemblySpace)->Arg(1024)->Arg(4096)->Arg(16384)->Unit(benchmark::kMicrosecond);

// A free screw (one plane contact left after its thread is gone): the hemisphere is the largest
// set eq. (1) ever carries.
void BM_DisassemblySpaceHemisphere(benchmark::State& state) {
  const planning::SphereSamples samples(static_cast<std::size_t>(state.range(0)),
                                        std::vector<Vector3>{Vector3::UnitZ(), -Vector3::UnitZ()});
  planning::ContactConstraint plane;
  plane.direction_W = Vector3::UnitZ();
  planning::ContactConstraint tilted = plane;
  tilted.direction_W = Vector3(0.3, 0.0, 1.0).normalized();
  const std::vector<planning::ContactConstraint> constraints{plane, tilted};
  planning::DisassemblySpaceQuery query(samples);
  for (auto _ : state) {
    planning::DisassemblySpace space = query.compute(constraints);
    benchmark::DoNotOptimize(space);
  }
}
BENCHMARK(BM_DisassemblySpaceHemisphere)->Arg(4096)->Unit(benchmark::kMicrosecond);

// Full plan (spaces, waves, δ, sequencing, steps, inverse) of a mixed generated assembly.
void BM_Plan(benchmark::State& state) {
  const model::Assembly assembly = planning::generate_assembly(
      {planning::GeneratedKind::kMixed, static_cast<std::size_t>(state.range(0)), 1});
  const planning::TaskPlanner planner;
  std::size_t steps = 0;
  for (auto _ : state) {
    planning::TaskPlan plan = planner.plan(assembly);
    steps = plan.disassembly.steps.size();
    benchmark::DoNotOptimize(plan);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["contacts"] = static_cast<double>(assembly.contacts().size());
}
BENCHMARK(BM_Plan)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

// The sequencer alone on one wave of n screws (heuristic beyond 10).
void BM_Sequence(benchmark::State& state) {
  planning::SequenceProblem problem;
  const auto n = static_cast<std::size_t>(state.range(0));
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>((i * 7919) % 1000) * 1e-3;
    const double y = static_cast<double>((i * 104729) % 997) * 1e-3;
    problem.nodes.push_back({Vector3(x, y, 0.0), i % 3 == 0 ? model::ToolKind::kGripper
                                                            : model::ToolKind::kScrewdriver});
  }
  const planning::Sequencer sequencer;
  for (auto _ : state) benchmark::DoNotOptimize(sequencer.order(problem));
}
BENCHMARK(BM_Sequence)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
