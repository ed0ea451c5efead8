// Real-time factor of a whole trial (issue 21): simulated seconds per wall second of one
// peg_in_hole trial in the fast profile, perception by rendered depth frames, transfers planned
// on the voxel map, as `maintbot run peg_in_hole --profile fast` runs it. The wall time is split
// into RGB-D rendering (the CPU renderer: 22-35 ms a 640x480 frame here), the rest of perception
// and planning (voxel map, views, ICP, task and path planning) and what is left, physics and
// control; the goal is >= 20 simulated seconds per wall second of physics and control.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "maintbot/core/data_dir.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/loader.hpp"

namespace {

namespace experiments = maintbot::experiments;

void BM_TrialRealTimeFactor_PegFast(benchmark::State& state) {
  const maintbot::model::Assembly prior =
      maintbot::model::load_assembly(maintbot::data_dir() / "scenarios/peg_in_hole/assembly.yaml");
  experiments::TrialOptions options;
  options.profile = "fast";
  options.arm_mjcf = maintbot::default_arm_file().string();
  double sim_s = 0.0, wall_s = 0.0, render_s = 0.0, compute_s = 0.0, frames = 0.0;
  int successes = 0;
  int trials = 0;
  for (auto _ : state) {
    options.seed = static_cast<std::uint64_t>(1 + trials);
    const experiments::TrialRecord r = experiments::run_trial(prior, options);
    ++trials;
    successes += r.success ? 1 : 0;
    sim_s += r.sim_time_s;
    wall_s += r.wall_time_s;
    render_s += r.render_wall_s;
    frames += r.frames_rendered;
    // The survey's wall time holds its rendering (a nominal trial renders only there);
    // planning is the task plan and the transfers' paths.
    compute_s +=
        std::max(0.0, 1e-3 * (r.perception.compute_ms + r.planning_time_ms + r.paths.t_plan_ms) -
                          r.render_wall_s);
  }
  const double physics_control_s = wall_s - render_s - compute_s;
  state.counters["sim_s"] = sim_s / trials;
  state.counters["wall_s"] = wall_s / trials;
  state.counters["render_s"] = render_s / trials;
  state.counters["frames"] = frames / trials;
  state.counters["ms_per_frame"] = frames > 0 ? 1e3 * render_s / frames : 0.0;
  state.counters["perception_planning_s"] = compute_s / trials;
  state.counters["rtf_trial"] = sim_s / wall_s;
  state.counters["rtf_physics_control"] = sim_s / physics_control_s;
  state.counters["success"] = static_cast<double>(successes) / trials;
}
// Seeds 1, 2, 3: one trial each, timed as a whole.
BENCHMARK(BM_TrialRealTimeFactor_PegFast)->Iterations(3)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
