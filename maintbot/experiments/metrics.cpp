#include "maintbot/experiments/metrics.hpp"

#include <cmath>
#include <numeric>
#include <utility>

namespace maintbot::experiments {

MeanStd mean_std(const std::vector<double>& values) {
  MeanStd out;
  if (values.empty()) return out;
  const double n = static_cast<double>(values.size());
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() < 2) return out;
  double ss = 0.0;
  for (double v : values) ss += (v - out.mean) * (v - out.mean);
  out.std = std::sqrt(ss / (n - 1.0));
  return out;
}

ScenarioMetrics aggregate(std::string name, std::vector<TrialRecord> trials) {
  ScenarioMetrics m;
  m.name = std::move(name);
  std::vector<double> exe, path, vsc, ftc, idle;
  int successes = 0;
  for (const TrialRecord& t : trials) {
    exe.push_back(t.t_exe);
    path.push_back(t.times.path);
    vsc.push_back(t.times.vsc);
    ftc.push_back(t.times.ftc);
    idle.push_back(t.times.idle);
    m.mp_count = std::max(m.mp_count, t.mp_count);
    if (t.success) {
      ++successes;
    } else if (t.failure_cause == "planning") {
      ++m.failures_planning;
    } else if (t.failure_cause == "device") {
      ++m.failures_device;
    } else {
      ++m.failures_sense_and_control;
    }
  }
  m.t_exe = mean_std(exe);
  m.t_path = mean_std(path);
  m.t_vsc = mean_std(vsc);
  m.t_ftc = mean_std(ftc);
  m.t_n = mean_std(idle);
  m.success_rate = trials.empty() ? 0.0 : static_cast<double>(successes) / trials.size();
  m.trials = std::move(trials);
  return m;
}

const PaperRow* paper_row(const std::string& scenario) {
  for (const PaperRow& row : kPaperTableII) {
    if (scenario == row.scenario) return &row;
  }
  return nullptr;
}

}  // namespace maintbot::experiments
