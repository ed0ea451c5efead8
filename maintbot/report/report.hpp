// JSON out: report.json (all metrics and per-trial records) and report.html (one self-contained
// page with SVG plots: Table II beside the paper's, time by control mode (Fig. 10), the
// admittance response (Fig. 7) and the IBVS runs (Fig. 8)). The JSON shape is documented in
// README.md and checked by report_test.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "maintbot/experiments/campaign_result.hpp"

namespace maintbot::report {

[[nodiscard]] nlohmann::json to_json(const experiments::CampaignResult& campaign);
[[nodiscard]] std::string to_html(const experiments::CampaignResult& campaign);

// Writes DIR/report.json and DIR/report.html (creating DIR); throws InputError naming the path
// when it cannot.
void write_report(const experiments::CampaignResult& campaign, const std::filesystem::path& dir);

// Checks a report document against the documented shape; returns "" when it conforms, else what
// is wrong (used by the tests and by `maintbot run` before it writes).
[[nodiscard]] std::string check_shape(const nlohmann::json& report);

}  // namespace maintbot::report
