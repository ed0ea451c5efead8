// An import written as a scenario folder: DIR/assembly.yaml in the format of
// docs/assembly-format.md, DIR/import-report.json and .txt, and DIR/import-overrides.yaml (a
// commented template, written only when the user has none yet).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "maintbot/cad/import.hpp"

namespace maintbot::cad {

[[nodiscard]] std::string assembly_yaml(const model::AssemblyData& data);
[[nodiscard]] nlohmann::json report_json(const ImportResult& result);
[[nodiscard]] std::string report_text(const ImportResult& result);

struct ScenarioFiles {
  std::filesystem::path assembly, report_json, report_text, overrides;
  bool overrides_created = false;
};

// Throws InputError naming the folder when it cannot be written.
ScenarioFiles write_scenario(const ImportResult& result, const std::filesystem::path& dir);

}  // namespace maintbot::cad
