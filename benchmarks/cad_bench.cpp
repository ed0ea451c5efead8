// CAD import speed (issue 19 goal: a generated 100-solid assembly imported in < 2 s): the whole
// import_cad of cad's grid sample (a base, plates each held by one M5 screw), file reading,
// mass properties, contact and fastener extraction and the model's validation included.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "maintbot/cad/import.hpp"
#include "maintbot/cad/samples.hpp"

namespace {

using namespace maintbot;

void BM_ImportStep(benchmark::State& state) {
  const int solids = static_cast<int>(state.range(0));
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("maintbot_bench_grid_" + std::to_string(solids) +
                                                "_" + std::to_string(::getpid()) + ".step");
  cad::write_sample_step(cad::Sample::kGrid, file, solids);
  std::size_t contacts = 0, components = 0;
  for (auto _ : state) {
    const cad::ImportResult r = cad::import_cad(file);
    contacts = r.data.contacts.size();
    components = r.data.components.size();
    benchmark::DoNotOptimize(contacts);
  }
  std::filesystem::remove(file);
  state.counters["solids"] = static_cast<double>(components);
  state.counters["contacts"] = static_cast<double>(contacts);
}
BENCHMARK(BM_ImportStep)->Arg(11)->Arg(101)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
