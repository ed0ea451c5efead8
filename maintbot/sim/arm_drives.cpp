#include "maintbot/sim/arm_drives.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "maintbot/model/detail/yaml_reader.hpp"
#include "maintbot/sim/detail/mujoco_support.hpp"

namespace maintbot::sim {
namespace {

namespace fs = std::filesystem;
using Reader = model::internal::YamlReader;

robot::VectorX positive_list(const Reader& r, const YAML::Node& node, std::string_view what,
                             int dof) {
  r.expect_sequence(node, what);
  if (node.size() != static_cast<std::size_t>(dof)) {
    r.fail(node, fmt::format("{}: {} values for an arm of {} joints", what, node.size(), dof));
  }
  robot::VectorX v(dof);
  for (int i = 0; i < dof; ++i) {
    v[i] = r.positive(node[static_cast<std::size_t>(i)], fmt::format("{}[{}]", what, i));
  }
  return v;
}

}  // namespace

ArmDrives read_arm_drives(const std::string& arm_path, int dof) {
  const fs::path arm(arm_path);
  const fs::path side = arm.parent_path() / (arm.stem().string() + ".drives.yaml");
  ArmDrives drives;
  if (!fs::exists(side)) return drives;
  drives.file = side.string();
  const Reader r(drives.file);
  const YAML::Node doc = r.parse(read_text_file(drives.file));
  r.expect_map(doc, "drives");
  r.check_keys(doc, {"velocity_bandwidth", "max_acceleration", "gains"}, "drives");
  if (doc["velocity_bandwidth"]) {
    drives.velocity_bandwidth = r.positive(doc["velocity_bandwidth"], "velocity_bandwidth");
  }
  if (doc["max_acceleration"]) {
    drives.max_acceleration = r.positive(doc["max_acceleration"], "max_acceleration");
  }
  if (const YAML::Node g = doc["gains"]) {
    r.expect_map(g, "gains");
    r.check_keys(g, {"kp_position", "ki_position", "kp_velocity", "ki_velocity"}, "gains");
    CascadeGains gains;
    gains.kp_position =
        positive_list(r, r.require(g, "kp_position", "gains"), "gains.kp_position", dof);
    gains.ki_position =
        positive_list(r, r.require(g, "ki_position", "gains"), "gains.ki_position", dof);
    gains.kp_velocity =
        positive_list(r, r.require(g, "kp_velocity", "gains"), "gains.kp_velocity", dof);
    gains.ki_velocity =
        positive_list(r, r.require(g, "ki_velocity", "gains"), "gains.ki_velocity", dof);
    drives.gains = std::move(gains);
  }
  return drives;
}

void apply_arm_drives(const ArmDrives& drives, SimConfig& config) {
  if (drives.velocity_bandwidth) config.velocity_bandwidth = *drives.velocity_bandwidth;
  if (drives.max_acceleration) {
    config.max_acceleration = *drives.max_acceleration;
    config.acceleration_stated = true;
  }
  if (drives.gains) config.cascade_gains = drives.gains;
}

}  // namespace maintbot::sim
