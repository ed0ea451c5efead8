// A trial's record as JSON, the shape of report.json's trials (README, "Report"): written into
// report.json, kept as each trial's record beside it (trials/) and in the execution journal, and
// read back by merge, resume and the journal. The record's module owns its format; the report
// and the journal both use it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "maintbot/experiments/json_reader.hpp"
#include "maintbot/experiments/metrics.hpp"

namespace maintbot::experiments {

[[nodiscard]] nlohmann::json trial_to_json(const TrialRecord& trial);
// Throw InputError naming `origin` and the JSON path of what is missing or of the wrong type.
[[nodiscard]] TrialRecord trial_from_json(const nlohmann::json& trial,
                                          const std::string& origin = {});
[[nodiscard]] TrialRecord trial_from_json(const JsonReader& trial);

}  // namespace maintbot::experiments
