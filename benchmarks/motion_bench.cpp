// BM_PathQuery_Valve: one RRT-Connect query (and one global-search query) in the valve cell, from
// above the tool rack to above the valve block, the cell given as a voxel map of its surfaces.
// Target (issue 8): under 50 ms median.
#include <benchmark/benchmark.h>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/model/loader.hpp"
#include "maintbot/motion/path_planner.hpp"
#include "maintbot/perception/shape_surface.hpp"
#include "maintbot/robot/test/facing_ik.hpp"

namespace {

using namespace maintbot;

Pose frame(const Vector3& p, double rx) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(rx, Vector3::UnitX()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// The LWA4p chain of robots/lwa4p/lwa4p.xml (the benchmark links the motion module only, not
// the sim module that reads the file).
robot::SerialChain lwa4p() {
  const double h = M_PI / 2.0;
  std::vector<robot::ChainJoint> joints{
      {"j1", frame(Vector3(0, 0, 0.11), 0.0)},     {"j2", frame(Vector3::Zero(), h)},
      {"j3", frame(Vector3(0, 0.350, 0), 0.0)},    {"j4", frame(Vector3::Zero(), -h)},
      {"j5", frame(Vector3(0, 0.0053, 0.305), h)}, {"j6", frame(Vector3::Zero(), -h)}};
  const double pi2 = 2.0 * M_PI;
  robot::JointLimits limits{
      (robot::VectorX(6) << -pi2, -2.094, -pi2, -2.094, -pi2, -2.094).finished(),
      (robot::VectorX(6) << pi2, 2.094, pi2, 2.094, pi2, 2.094).finished(),
      robot::VectorX::Constant(6, 2.0),
      (robot::VectorX(6) << 370, 370, 176, 176, 41.6, 20.1).finished()};
  const Pose flange = frame(Vector3(0, 0, 0.115), 0.0);
  return robot::SerialChain(Pose::Identity(), std::move(joints), std::move(limits), flange, flange,
                            frame(Vector3(0, 0, 0.095), 0.0));
}

robot::VectorX tool_ik(const robot::SerialChain& kin, const Pose& X_LT, const Vector3& p) {
  return robot::test::facing_ik(kin, X_LT, p).q;
}

// The valve cell's surfaces (table, assembly, the tools in the rack, and a 10 x 10 x 32 cm box
// between rack and work piece) as one cloud seen from above.
std::shared_ptr<perception::VoxelMap> valve_map() {
  const model::Assembly valve =
      model::load_assembly(data_dir() / "scenarios/valve/assembly.yaml");
  perception::PointCloud cloud;
  cloud.p_WO = Vector3(0.3, 0.1, 0.9);
  auto add = [&](const model::Shape& shape, const Pose& X_WC) {
    const perception::SurfaceSamples s = perception::sample_surface(shape, 0.008);
    for (const Vector3& p : s.points_C) cloud.points_W.push_back(X_WC * p);
  };
  for (std::size_t i = 0; i < valve.components().size(); ++i) {
    add(valve.component(i).shape, valve.X_WC(i));
  }
  model::Shape table{model::ShapeType::kBox, Vector3(1.2, 1.2, 0.01), 0.0, 0.0};
  add(table, frame(Vector3(0.3, 0.0, -0.005), 0.0));
  for (const model::Tool& tool : valve.tools()) {
    model::Shape housing{model::ShapeType::kBox, Vector3(0.08, 0.06, 0.14), 0.0, 0.0};
    add(housing, frame(tool.X_WR.translation() + Vector3(0, 0, 0.07), 0.0));
  }
  model::Shape box{model::ShapeType::kBox, Vector3(0.10, 0.10, 0.32), 0.0, 0.0};
  add(box, frame(Vector3(0.33, 0.24, 0.16), 0.0));
  cloud.normals_W.assign(cloud.points_W.size(), Vector3::Zero());
  auto map = std::make_shared<perception::VoxelMap>();
  map->insert(cloud);
  return map;
}

void run_query(benchmark::State& state, motion::PathMethod method) {
  const robot::SerialChain chain = lwa4p();
  Pose X_LT = chain.frame_on_last_link(robot::ArmFrame::kFlange);
  X_LT.translation() += Vector3(0, 0, 0.105);
  const auto map = valve_map();
  std::vector<motion::LinkShape> shapes = motion::lwa4p_link_shapes(0.01);
  shapes.push_back(motion::held_box(chain, Vector3(0.08, 0.06, 0.105), 0.0, 0.01, 6));
  const motion::CollisionChecker checker(chain, shapes, map->octree());
  motion::PathPlannerOptions options;
  options.X_LT = X_LT;
  const motion::PathPlanner planner(checker, map->octree(), options);
  const robot::VectorX q_rack = tool_ik(chain, X_LT, Vector3(0.22, 0.42, 0.30));
  const robot::VectorX q_valve = tool_ik(chain, X_LT, Vector3(0.45, 0.0, 0.24));
  std::size_t failures = 0;
  double planning_ms = 0.0;
  for (auto _ : state) {
    const motion::PathResult r = planner.plan(q_rack, q_valve, method);
    if (!r.success) {
      ++failures;
      state.SetLabel(r.reason);
    }
    planning_ms = r.planning_time_ms;
    benchmark::DoNotOptimize(r.path.duration());
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["last_ms"] = planning_ms;
}

void BM_PathQuery_Valve(benchmark::State& state) {
  run_query(state, motion::PathMethod::kSampling);
}
BENCHMARK(BM_PathQuery_Valve)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

void BM_PathQuery_Valve_GlobalSearch(benchmark::State& state) {
  run_query(state, motion::PathMethod::kGlobalSearch);
}
BENCHMARK(BM_PathQuery_Valve_GlobalSearch)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

}  // namespace

BENCHMARK_MAIN();
