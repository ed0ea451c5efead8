// `maintbot merge`, and the report that run, resume and merge all print and write.
#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/experiments/metrics.hpp"
#include "maintbot/experiments/shard.hpp"
#include "maintbot/report/read.hpp"
#include "maintbot/report/report.hpp"

namespace maintbot::cli::internal {

// Shape-checks, writes and prints a campaign's report; the exit code says whether every trial
// succeeded.
int report_campaign(const experiments::CampaignResult& campaign, const std::string& out_dir,
                    bool json, std::ostream& out, std::ostream& err) {
  const nlohmann::json document = report::to_json(campaign);
  if (const std::string shape = report::check_shape(document); !shape.empty()) {
    err << "maintbot: internal error: the report does not have its documented shape: " << shape
        << "\n";
    return kTaskFailed;
  }
  report::write_report(campaign, out_dir);
  bool all_succeeded = true;
  for (const experiments::ScenarioMetrics& m : campaign.scenarios) {
    all_succeeded = all_succeeded && m.success_rate >= 1.0;
  }
  if (json) {
    out << document.dump(2) << "\n";
  } else {
    out << fmt::format("{:<18} {:>9} {:>8} {:>8} {:>8} {:>8} {:>5} {:>5} {:>8} {:>6}\n", "scenario",
                       "t_exe[s]", "t_path", "t_vsc", "t_ftc", "t_n", "|MP|", "S", "bound",
                       "ratio");
    for (const experiments::ScenarioMetrics& m : campaign.scenarios) {
      const double bound = m.t_lower_bound.mean;
      out << fmt::format(
          "{:<18} {:>9.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>8.1f} {:>5} {:>5.2f} {:>8} {:>6}\n",
          m.name, m.t_exe.mean, m.t_path.mean, m.t_vsc.mean, m.t_ftc.mean, m.t_n.mean, m.mp_count,
          m.success_rate, bound > 0.0 ? fmt::format("{:.1f}", bound) : "-",
          bound > 0.0 ? fmt::format("{:.2f}", m.t_exe.mean / bound) : "-");
    }
    const std::vector<experiments::FaultSummary> faults =
        experiments::summarize_faults(campaign.scenarios);
    if (!faults.empty()) {
      out << fmt::format("\n{:<18} {:<19} {:>6} {:>5} {:>9} {:>8} {:>9} {:>9} {:>9} {:>6} {:>9}\n",
                         "scenario", "fault", "trials", "S", "S(none)", "handled", "recovered",
                         "explained", "tolerated", "failed", "violations");
      for (const experiments::FaultSummary& f : faults) {
        out << fmt::format(
            "{:<18} {:<19} {:>6} {:>5.2f} {:>9} {:>8.2f} {:>9} {:>9} {:>9} {:>6} {:>9}\n",
            f.scenario, f.fault, f.trials, f.success_rate,
            f.baseline_success_rate < 0 ? std::string("-")
                                        : fmt::format("{:.2f}", f.baseline_success_rate),
            f.handled_rate(), f.recovered, f.explained_failures, f.tolerated, f.failed,
            f.safety_violations);
      }
    }
    out << fmt::format("report: {}/report.html ({:.1f} s wall time)\n", out_dir,
                       campaign.wall_time_s);
  }
  return all_succeeded ? kSuccess : kTaskFailed;
}

int merge_command(const std::vector<std::string>& shard_dirs, const std::string& out_dir, bool json,
                  std::ostream& out, std::ostream& err) {
  std::vector<experiments::ShardOutput> shards;
  for (const std::string& dir : shard_dirs) shards.push_back({dir, report::read_report(dir)});
  const experiments::CampaignResult merged = experiments::merge_shards(std::move(shards));
  // The shards' replays go beside the merged report (a shard that recorded none has none).
  for (const std::string& dir : shard_dirs) {
    const std::filesystem::path replays = std::filesystem::path(dir) / "replay";
    if (!std::filesystem::is_directory(replays)) continue;
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(out_dir) / "replay", ec);
    for (const auto& file : std::filesystem::directory_iterator(replays)) {
      if (file.path().extension() != ".js") continue;
      std::filesystem::copy_file(file.path(),
                                 std::filesystem::path(out_dir) / "replay" / file.path().filename(),
                                 std::filesystem::copy_options::overwrite_existing, ec);
      if (ec) {
        throw InputError({file.path().string(), 0, 0},
                         "cannot copy the replay beside the merged report: " + ec.message());
      }
    }
  }
  return report_campaign(merged, out_dir, json, out, err);
}

}  // namespace maintbot::cli::internal
