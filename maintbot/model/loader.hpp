// YAML in: reads a scenario's assembly.yaml into a validated Assembly. Every problem throws one
// InputError whose text starts with "file:line:col:" and names the offending key or entity.
// The schema is documented in docs/assembly-format.md. The geometric checks (geometry_check.hpp)
// are errors unless the policy is lenient; then check_geometry() lists them for warnings.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/model/assembly.hpp"
#include "maintbot/model/geometry_check.hpp"

namespace maintbot::model {

[[nodiscard]] Assembly load_assembly(const std::filesystem::path& file,
                                     GeometryPolicy geometry = GeometryPolicy::kStrict);
// `file_label` is used in error locations.
[[nodiscard]] Assembly load_assembly_from_string(std::string_view yaml, std::string file_label,
                                                 GeometryPolicy geometry = GeometryPolicy::kStrict);

// Resolves a scenario argument as the CLI takes it: a path to an assembly.yaml, a path to a
// scenario folder holding one, or a folder name looked up in each of `search_dirs` in order.
// Throws InputError naming the argument and the places looked at.
[[nodiscard]] std::filesystem::path resolve_scenario(
    std::string_view argument, const std::vector<std::filesystem::path>& search_dirs);

}  // namespace maintbot::model
