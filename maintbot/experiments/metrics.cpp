#include "maintbot/experiments/metrics.hpp"

#include <algorithm>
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
  std::vector<double> exe, path, vsc, ftc, idle, compute, bound;
  int successes = 0;
  for (const TrialRecord& t : trials) {
    exe.push_back(t.t_exe);
    if (t.lower_bound.t > 0.0) bound.push_back(t.lower_bound.t);
    path.push_back(t.times.path);
    vsc.push_back(t.times.vsc);
    ftc.push_back(t.times.ftc);
    idle.push_back(t.times.idle);
    compute.push_back(t.t_compute);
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
  m.t_compute = mean_std(compute);
  m.t_lower_bound = mean_std(bound);
  m.success_rate = trials.empty() ? 0.0 : static_cast<double>(successes) / trials.size();
  m.trials = std::move(trials);
  return m;
}

std::vector<FaultSummary> summarize_faults(const std::vector<ScenarioMetrics>& runs) {
  std::vector<FaultSummary> out;
  for (const ScenarioMetrics& m : runs) {
    if (m.fault == "none") continue;
    FaultSummary f;
    f.scenario = m.name;
    f.fault = m.fault;
    f.trials = static_cast<int>(m.trials.size());
    f.success_rate = m.success_rate;
    for (const ScenarioMetrics& b : runs) {
      if (b.name == m.name && b.fault == "none") f.baseline_success_rate = b.success_rate;
    }
    double latency = 0.0;
    for (const TrialRecord& t : m.trials) {
      f.safety_violations += t.safety.violations();
      // The trial's outcome is its worst fault's (a scenario file may add more than one).
      const auto rank = [](const std::string& o) {
        if (o == "failed") return 5;
        if (o == "explained_failure") return 4;
        if (o == "recovered") return 3;
        if (o == "tolerated") return 2;
        if (o == "not_triggered") return 1;
        return 0;
      };
      std::string worst = "not_applicable";
      for (const FaultRecord& r : t.faults) {
        if (f.expected_class.empty()) f.expected_class = r.expected_class;
        if (rank(r.outcome) > rank(worst)) worst = r.outcome;
        if (r.detected) {
          ++f.detected;
          latency += std::max(0.0, r.t_detected - std::max(0.0, r.t_injected));
        }
      }
      int* bucket = worst == "failed"              ? &f.failed
                    : worst == "explained_failure" ? &f.explained_failures
                    : worst == "recovered"         ? &f.recovered
                    : worst == "tolerated"         ? &f.tolerated
                    : worst == "not_triggered"     ? &f.not_triggered
                                                   : &f.not_applicable;
      ++*bucket;
    }
    if (f.detected > 0) f.mean_detection_latency_s = latency / f.detected;
    out.push_back(f);
  }
  return out;
}

const PaperRow* paper_row(const std::string& scenario) {
  for (const PaperRow& row : kPaperTableII) {
    if (scenario == row.scenario) return &row;
  }
  return nullptr;
}

}  // namespace maintbot::experiments
