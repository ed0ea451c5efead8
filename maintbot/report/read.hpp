// report.json read back into the campaign it was written from (issue 23: a merge reads its
// shards' reports). Doubles round-trip exactly (nlohmann writes the shortest form that reads back
// to the same bits), so a campaign read back and written again gives the same document.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "maintbot/experiments/campaign_result.hpp"

namespace maintbot::report {

// Throws InputError naming `origin` and the JSON path of what is missing or of the wrong type (the
// trials through experiments/record_json.hpp).
[[nodiscard]] experiments::CampaignResult campaign_from_json(const nlohmann::json& report,
                                                             const std::string& origin = {});

// Reads DIR/report.json (or the file itself when given a .json); InputError naming the file when it
// is missing, not JSON or not a maintbot report.
[[nodiscard]] experiments::CampaignResult read_report(const std::filesystem::path& path);

// The fields of a report that are wall-clock measurements or describe the machine, and so differ
// between two runs of the same trials: trial and campaign wall times, planning, perception and
// path-query compute times, the machine. `without_wall_times` removes them everywhere and takes
// each trial's t_compute out of its t_exe and t_n (the scenario's means of them made anew), so
// that reports of the same trials compare equal (a merge against the one-process run, a resume).
[[nodiscard]] nlohmann::json without_wall_times(nlohmann::json report);

}  // namespace maintbot::report
