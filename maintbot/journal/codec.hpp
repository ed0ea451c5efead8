// JSON forms of what the execution journal stores as text: poses, the interpreter's world state,
// an executor's result, the executor's carried state, trial options and the plan. Doubles go
// through nlohmann's shortest round-trip form, so what is read back is the same to the bit (the
// resume checks compare recorded and re-derived values exactly).
#pragma once

#include <nlohmann/json.hpp>

#include "maintbot/execution/robot_executor.hpp"
#include "maintbot/experiments/trial.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/planning/plan.hpp"
#include "maintbot/skills/executor.hpp"
#include "maintbot/skills/world_state.hpp"

namespace maintbot::journal {

// Bad or unexpected JSON throws nlohmann::json::exception or std::invalid_argument; the journal
// turns both into a JournalError naming the file.

// [x, y, z, R00, R01, R02, R10, ..., R22]
[[nodiscard]] nlohmann::json pose_to_json(const Pose& X);
[[nodiscard]] Pose pose_from_json(const nlohmann::json& j);

// Components by index with their names, for reading; written only (resume re-derives the world
// and compares).
[[nodiscard]] nlohmann::json world_to_json(const skills::WorldState& world,
                                           const model::Assembly& assembly);

[[nodiscard]] nlohmann::json result_to_json(const skills::ApResult& r);
[[nodiscard]] skills::ApResult result_from_json(const nlohmann::json& j);

[[nodiscard]] nlohmann::json executor_to_json(const execution::RobotExecutor::CarriedState& s);
[[nodiscard]] execution::RobotExecutor::CarriedState executor_from_json(const nlohmann::json& j);

[[nodiscard]] nlohmann::json options_to_json(const experiments::TrialOptions& o);
[[nodiscard]] experiments::TrialOptions options_from_json(const nlohmann::json& j);

// What perception decided (one observation per prior component) and how it went (the record
// without its per-component errors, which a resume derives again): the run header's, so that a
// resume rebuilds the trial without perceiving again.
[[nodiscard]] nlohmann::json observations_to_json(
    const std::vector<perception::Observation>& observations);
[[nodiscard]] std::vector<perception::Observation> observations_from_json(const nlohmann::json& j);
[[nodiscard]] nlohmann::json perception_to_json(const experiments::PerceptionRecord& r);
[[nodiscard]] experiments::PerceptionRecord perception_from_json(const nlohmann::json& j);

// The transfer path queries so far (a primitive's checkpoint).
[[nodiscard]] nlohmann::json paths_to_json(const std::vector<execution::PathQuery>& queries);
[[nodiscard]] std::vector<execution::PathQuery> paths_from_json(const nlohmann::json& j);

// Written only: a resume plans again and compares.
[[nodiscard]] nlohmann::json plan_to_json(const planning::Plan& plan,
                                          const model::Assembly& assembly);

// Inverse of the to_string() of an enum whose values run from 0 to `last`.
template <class Enum>
[[nodiscard]] Enum enum_from_string(std::string_view name, Enum last) {
  for (int i = 0; i <= static_cast<int>(last); ++i) {
    if (to_string(static_cast<Enum>(i)) == name) return static_cast<Enum>(i);
  }
  throw std::invalid_argument("unknown name '" + std::string(name) + "'");
}

}  // namespace maintbot::journal
