#include "maintbot/cli/progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/core/error.hpp"
#include "maintbot/experiments/shard.hpp"

namespace maintbot::cli {
namespace {

// Time left, from the trials run in this process (reused ones cost nothing): their mean wall
// time per finished trial times the trials still to come.
double eta_s(const experiments::TrialDone& d) {
  const int ran = d.done - d.reused_count;
  if (ran <= 0) return 0.0;
  return d.elapsed_s / ran * (d.total - d.done);
}

std::string outcome(const experiments::TrialRecord& r) {
  return r.success ? "succeeded" : fmt::format("failed ({})", r.failure_cause);
}

}  // namespace

ProgressMode parse_progress_mode(std::string_view name, bool err_is_tty) {
  if (name == "auto") return err_is_tty ? ProgressMode::kBar : ProgressMode::kLines;
  if (name == "bar") return ProgressMode::kBar;
  if (name == "lines") return ProgressMode::kLines;
  if (name == "json") return ProgressMode::kJson;
  if (name == "none") return ProgressMode::kNone;
  throw InputError({},
                   fmt::format("--progress '{}': expected auto, bar, lines, json or none", name));
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(seconds, 0.0));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} m {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} m", s / 3600, (s % 3600) / 60);
}

std::function<void(const experiments::TrialDone&)> progress_printer(ProgressMode mode,
                                                                    std::ostream& err) {
  switch (mode) {
    case ProgressMode::kNone:
      return nullptr;
    case ProgressMode::kBar:
      return [&err](const experiments::TrialDone& d) {
        constexpr int kWidth = 30;
        const int filled = kWidth * d.done / std::max(d.total, 1);
        err << fmt::format("\r[{}{}] {}/{} trials  S {:.2f}  ETA {}   ",
                           std::string(static_cast<std::size_t>(filled), '#'),
                           std::string(static_cast<std::size_t>(kWidth - filled), ' '), d.done,
                           d.total, static_cast<double>(d.successes) / d.done,
                           format_duration(eta_s(d)))
            << (d.done == d.total ? "\n" : "") << std::flush;
      };
    case ProgressMode::kLines:
      return [&err](const experiments::TrialDone& d) {
        err << fmt::format(
                   "trial {}/{}: {} (seed {}) {}{}, t_exe {:.1f} s, {:.1f} s wall; S so far "
                   "{:.2f}, ETA {}\n",
                   d.done, d.total, experiments::trial_name(d.group, d.record.index), d.record.seed,
                   outcome(d.record), d.reused ? " (from the earlier run)" : "", d.record.t_exe,
                   d.record.wall_time_s, static_cast<double>(d.successes) / d.done,
                   format_duration(eta_s(d)))
            << std::flush;
      };
    case ProgressMode::kJson:
      return [&err](const experiments::TrialDone& d) {
        const nlohmann::json line = {{"done", d.done},
                                     {"total", d.total},
                                     {"scenario", d.group.scenario},
                                     {"fault", d.group.fault},
                                     {"index", d.record.index},
                                     {"seed", d.record.seed},
                                     {"success", d.record.success},
                                     {"failure_cause", d.record.failure_cause},
                                     {"t_exe", d.record.t_exe},
                                     {"wall_time_s", d.record.wall_time_s},
                                     {"reused", d.reused},
                                     {"success_rate", static_cast<double>(d.successes) / d.done},
                                     {"elapsed_s", d.elapsed_s},
                                     {"eta_s", eta_s(d)}};
        err << line.dump() << "\n" << std::flush;
      };
  }
  return nullptr;
}

}  // namespace maintbot::cli
