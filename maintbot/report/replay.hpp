// A trial's replay beside the report (issue 22): DIR/replay/<stem>.js, a classic script that the
// viewer in report.html loads with <script src> (file:// allows neither fetch() nor modules). It
// holds the cell's visual geometry, every moving body's pose per frame (30 Hz of simulated time,
// quantized to 0.1 mm and 1e-5 of a unit quaternion, delta- and run-length-coded: docs/replay.md),
// the timeline of primitives and control modes, the events and the final state.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "maintbot/experiments/campaign_result.hpp"
#include "maintbot/experiments/trial_replay.hpp"

namespace maintbot::report {

inline constexpr double kPositionQuantum = 1e-4;    // m
inline constexpr double kQuaternionQuantum = 1e-5;  // of a unit quaternion's components
inline constexpr double kTimeQuantum = 1e-4;        // s

// The replay document of one trial (`key` its file stem; the record gives its outcome).
[[nodiscard]] nlohmann::json replay_json(const experiments::TrialReplay& replay,
                                         const experiments::TrialRecord& record,
                                         const std::string& key, const std::string& title);

// Writes DIR/replay/<key>.js from the record's replay (nothing when it has none); throws
// InputError naming the file when it cannot.
void write_replay(const std::filesystem::path& dir, const experiments::TrialRecord& record,
                  const experiments::TrialGroup& group);

// The frames of a replay document decoded again (tests, and the documentation of the format):
// per frame the time and each moving body's x y z qw qx qy qz, dequantized.
struct DecodedFrames {
  std::vector<double> t;
  std::vector<int> moving;                 // body indices
  std::vector<std::vector<double>> poses;  // per frame: 7 × moving.size()
};
[[nodiscard]] DecodedFrames decode_frames(const nlohmann::json& replay);

// The viewer (three.js and its code, bundled at build time) as one classic script.
[[nodiscard]] std::string_view viewer_script();

}  // namespace maintbot::report
