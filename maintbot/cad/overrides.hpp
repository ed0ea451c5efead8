// The user's side of an import: DIR/import-overrides.yaml, read on every re-import, so values a
// user decided (a pitch, the tool, a storage pose, a density, which part is the base) survive
// the geometry being read again. The format is in docs/cad-import.md.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "maintbot/core/pose.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::cad {

struct ComponentOverride {
  std::optional<double> pitch_m;          // of the screwed contacts it turns in
  std::optional<double> thread_length_m;  // engaged thread of those contacts
  std::optional<model::ToolKind> tool;    // screwdriver: a fastener; gripper: a plain part
  std::optional<Pose> storage;            // X_WS
  std::optional<double> density_kg_m3;
  std::optional<bool> base;  // belongs to the machine, never removed
  SourceLocation where;
};

struct Overrides {
  std::map<std::string, ComponentOverride, std::less<>> components;
  std::string source_file;  // "" when there is none
};

// An absent file gives no overrides; a malformed one throws InputError with file:line:col.
[[nodiscard]] Overrides load_overrides(const std::filesystem::path& file);
[[nodiscard]] Overrides parse_overrides(const std::string& yaml, const std::string& file_label);

// A commented template naming every component, for the user to fill in.
[[nodiscard]] std::string overrides_template(const model::AssemblyData& data);

}  // namespace maintbot::cad
