// What the subcommands of the command line share (commands.cpp parses and dispatches; each
// subcommand that runs or reports a campaign has a file of its own).
#pragma once

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "maintbot/experiments/campaign_result.hpp"
#include "maintbot/model/assembly.hpp"
#include "maintbot/model/geometry_check.hpp"

namespace maintbot::cli::internal {

// A scenario named by its folder ("valve", looked up in ./scenarios, $MAINTBOT_SCENARIOS and the
// source tree) or given as a path; throws InputError when there is none.
[[nodiscard]] std::filesystem::path resolve_scenario(const std::string& argument);
// The scenario's model, loaded and validated (InputError with file:line:col).
[[nodiscard]] model::Assembly load_scenario(const std::string& argument);
// The same; with `lenient` (--lenient) its geometric errors (model/geometry_check.hpp) are
// warnings instead, each printed on `err` as "file:line:col: warning: ...".
[[nodiscard]] model::Assembly load_scenario(const std::string& argument, bool lenient,
                                            std::ostream& err);
[[nodiscard]] model::Assembly load_assembly_file(const std::filesystem::path& file, bool lenient,
                                                 std::ostream& err);
// "file:line:col: warning: message".
[[nodiscard]] std::string warning_text(const model::GeometryIssue& issue);
// An error's place and text as JSON: {file, line, col, message}.
[[nodiscard]] nlohmann::json issue_json(const SourceLocation& where, const std::string& message);
// The geometric warnings of a model loaded leniently, as a JSON list (empty when strict).
[[nodiscard]] nlohmann::json geometry_warnings_json(const model::Assembly& assembly, bool lenient);

// [x, y, z] as JSON.
[[nodiscard]] inline nlohmann::json vec_json(const Vector3& v) { return {v.x(), v.y(), v.z()}; }

// `maintbot validate`, `maintbot plan`, `maintbot program`: exit codes as run_cli's.
// `lenient`: --lenient, geometric errors are warnings.
[[nodiscard]] int validate_command(const std::string& file, bool json, bool lenient,
                                   std::ostream& out, std::ostream& err);
[[nodiscard]] int plan_command(const std::string& file, bool json, bool lenient, std::ostream& out,
                               std::ostream& err);
[[nodiscard]] int program_command(const std::string& file, bool json, bool lenient,
                                  std::ostream& out, std::ostream& err);

// Shape-checks, writes (DIR/report.json, DIR/report.html) and prints a campaign's report; the
// exit code says whether every trial succeeded.
[[nodiscard]] int report_campaign(const experiments::CampaignResult& campaign,
                                  const std::string& out_dir, bool json, std::ostream& out,
                                  std::ostream& err);

// `maintbot run`.
struct RunRequest {
  std::string target;  // a scenario, or "all"
  int trials = 5;
  std::uint64_t seed = 1;
  std::string profile = "fast";
  std::string out_dir = "out";
  std::string journal_path;
  bool json = false;
  bool lenient = false;  // --lenient: the scenarios' geometric errors are warnings
  std::string perception = "rendered";
  std::string path_planner = "rrt_connect";
  std::string variant = "none";
  std::string faults;   // --faults: empty, none, all or a list of fault classes
  std::string shard;    // --shard i/N; empty: the whole campaign
  bool resume = false;  // --resume: keep the trials an earlier run of this campaign finished
  std::string progress = "auto";
  std::string video_dir;  // --video DIR: MP4s of the trials --video-trials chooses
  std::string video_trials = "failed";
  double video_speed = 1.0;
  std::string robot;  // --robot: empty (the embedded LWA4p), an arm (robots/NAME, a .urdf or
                      // .xml file) or ros2:<namespace>
  std::string ros2_interface;  // --ros2-interface: the address DDS binds to (loopback if empty)
};
[[nodiscard]] int run_command(const RunRequest& request, std::ostream& out, std::ostream& err);

// `maintbot serve-cell`: one trial's simulated cell served over ROS 2 (docs/ros2.md).
struct ServeCellRequest {
  std::string scenario;
  std::string ns = "maintbot";
  std::uint64_t seed = 1;
  int trial = 0;
  std::string profile = "fast";
  std::string variant = "none";
  std::string robot;  // the arm (sim::resolve_arm_file); empty: the LWA4p
  std::string interface_address;
  double wait_s = 0.0;  // for the run to connect; 0: for ever
  bool json = false;
};
[[nodiscard]] int serve_cell_command(const ServeCellRequest& request, std::ostream& out,
                                     std::ostream& err);

// The DDS domain of ROS 2: $ROS_DOMAIN_ID, else 0 (InputError when it is not 0..232).
[[nodiscard]] int ros2_domain_id();

// `maintbot resume <journal>`.
[[nodiscard]] int resume_command(const std::string& path, const std::string& out_dir, bool json,
                                 std::ostream& out, std::ostream& err);

// `maintbot import <file> [--out DIR] [--density KG_M3] [--units mm|m|in] [--json]`.
struct ImportRequest {
  std::string file;
  std::string out_dir;  // "": out/<file stem>
  std::optional<double> density_kg_m3;
  std::string units;  // "": the file's own
  bool json = false;
};
[[nodiscard]] int import_command(const ImportRequest& request, std::ostream& out,
                                 std::ostream& err);

// `maintbot merge DIR... --out DIR`.
[[nodiscard]] int merge_command(const std::vector<std::string>& shard_dirs,
                                const std::string& out_dir, bool json, std::ostream& out,
                                std::ostream& err);

}  // namespace maintbot::cli::internal
