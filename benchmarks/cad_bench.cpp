// CAD import speed (issue 19 target: a generated 100-solid STEP assembly imported in < 2 s):
// reading the file through OCCT's XCAF, every solid's B-rep analysed, contacts and fasteners
// extracted, the model built and checked. The file is cad's own grid sample (plates on a base,
// each held by one screw in a real hole), written once before the timing.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "maintbot/cad/import.hpp"
#include "maintbot/cad/samples.hpp"

namespace {

using namespace maintbot;

std::filesystem::path grid_file(int solids) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("maintbot_bench_grid_" + std::to_string(solids) + ".step");
  if (!std::filesystem::exists(file)) cad::write_sample_step(cad::Sample::kGrid, file, solids);
  return file;
}

void BM_ImportStep(benchmark::State& state) {
  const std::filesystem::path file = grid_file(static_cast<int>(state.range(0)));
  std::size_t components = 0, contacts = 0;
  for (auto _ : state) {
    const cad::ImportResult result = cad::import_cad(file);
    components = result.data.components.size();
    contacts = result.report.contacts.size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["components"] = static_cast<double>(components);
  state.counters["contacts"] = static_cast<double>(contacts);
}
BENCHMARK(BM_ImportStep)->Arg(25)->Arg(101)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
