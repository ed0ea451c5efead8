// `maintbot serve-cell`: the simulated cell of one trial in a process of its own, on ROS 2 topics
// (docs/ros2.md). The world is drawn from the seed as `maintbot run` draws that trial's; the cell
// keeps the truth and answers the run's score request with its part of the record.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <ostream>
#include <string>

#include "maintbot/cli/commands.hpp"
#include "maintbot/cli/internal.hpp"
#include "maintbot/core/data_dir.hpp"
#include "maintbot/core/error.hpp"
#include "maintbot/experiments/record_json.hpp"
#include "maintbot/experiments/remote_trial.hpp"
#include "maintbot/ros2/cell_server.hpp"
#include "maintbot/sim/arm_kinematics.hpp"

namespace maintbot::cli::internal {

int ros2_domain_id() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long id = std::strtol(env, &end, 10);
  if (*end != '\0' || id < 0 || id > 232) {
    throw InputError({}, fmt::format("ROS_DOMAIN_ID '{}': expected 0..232", env), "ROS_DOMAIN_ID");
  }
  return static_cast<int>(id);
}

int serve_cell_command(const ServeCellRequest& request, std::ostream& out, std::ostream& err) {
  const model::Assembly prior = load_scenario(request.scenario);
  // The trial's options as `maintbot run <scenario> --seed S` gives its trial K (campaign.cpp).
  experiments::TrialOptions options;
  options.profile = request.profile;
  options.index = request.trial;
  options.seed = request.seed + static_cast<std::uint64_t>(request.trial);
  options.arm_mjcf =
      request.robot.empty() ? default_arm_file().string() : sim::resolve_arm_file(request.robot);
  options.perception = experiments::PerceptionMode::kNoiseModel;
  options.variant = request.variant == "none" ? "" : request.variant;
  ros2::WireOptions wire;
  wire.ns = request.ns;
  wire.domain_id = ros2_domain_id();
  wire.interface_address = request.interface_address;

  experiments::CellTrial cell(prior, options);
  ros2::CellInfo info = ros2::describe_cell(cell.robot());
  info.scenario = prior.name();
  info.seed = options.seed;
  info.trial = options.index;
  info.profile = options.profile;
  info.perception = std::string(experiments::to_string(options.perception));
  info.tool_offsets_X_KT = cell.tool_offsets();
  ros2::CellServer server(cell.robot(), info, wire);
  err << fmt::format("serve-cell: '{}' trial {} (seed {}) on rt/{}/ (domain {}, {})\n",
                     prior.name(), options.index, options.seed, wire.ns, wire.domain_id,
                     wire.interface_address.empty() ? "loopback" : wire.interface_address);
  err.flush();
  nlohmann::json scored;
  server.serve(
      [&](const nlohmann::json&) {
        scored = experiments::trial_to_json(cell.score());
        return scored;
      },
      request.wait_s);
  const experiments::TrialRecord record = cell.score();
  bool all_back = !record.final_state.empty();
  for (const experiments::ComponentCheck& c : record.final_state) {
    all_back = all_back && c.within_tolerance;
  }
  if (request.json) {
    out << nlohmann::json{{"scenario", prior.name()},
                          {"trial", options.index},
                          {"seed", options.seed},
                          {"steps", server.steps()},
                          {"sim_time_s", cell.robot().time_s()},
                          {"all_back", all_back},
                          {"score", scored}}
               .dump(2)
        << "\n";
  } else {
    out << fmt::format("served '{}' trial {}: {} steps, {:.3f} s simulated; components {}\n",
                       prior.name(), options.index, server.steps(), cell.robot().time_s(),
                       all_back ? "all back within tolerance" : "NOT all back");
  }
  return kSuccess;
}

}  // namespace maintbot::cli::internal
