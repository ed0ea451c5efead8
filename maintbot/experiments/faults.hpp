// Fault injection per run (issue 9): which faults a trial runs with, from the command line
// (`maintbot run ... --faults <list>`) or from the scenario (`faults:` in assembly.yaml), and how
// each injected fault ended: what saw it, how it was classified, what was done about it.
//
// A fault class and what injects it (docs/faults.md has the full table):
//   stuck_screw         the first twisted component's thread needs 1.5 × the tool's maximum torque
//   cam_out             the screwdriver bit slips off the head part-way through the first turn
//   grasp_slip          the first gripper grasp lets go while the part is being pulled out
//   ft_spikes           the wrist F/T reports 150 N single-sample spikes, 2 per second
//   frame_drops         30 % of the camera frames are dropped and the first fine positioning
//                       sees no marker for 2.5 s (feature loss)
//   localization_error  the perceived work piece is 60 mm and 10° off (outside the IBVS basin)
//   missing_part        a part is not there (missing_part variant)
//   stale_sensor        joint state and wrench freeze for 0.5 s at a random moment (not in "all")
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maintbot/core/error.hpp"
#include "maintbot/model/assembly.hpp"

namespace maintbot::experiments {

enum class FaultKind {
  kStuckScrew,
  kCamOut,
  kGraspSlip,
  kForceTorqueSpikes,
  kFrameDrops,
  kLocalizationError,
  kMissingPart,
  kStaleSensor,
};

// The classes `--faults all` runs, each in its own trials (the list).
inline constexpr std::array<FaultKind, 7> kCampaignFaults{
    FaultKind::kStuckScrew,        FaultKind::kCamOut,     FaultKind::kGraspSlip,
    FaultKind::kForceTorqueSpikes, FaultKind::kFrameDrops, FaultKind::kLocalizationError,
    FaultKind::kMissingPart};

[[nodiscard]] std::string_view to_string(FaultKind kind);
[[nodiscard]] std::optional<FaultKind> fault_from_string(std::string_view name);
// The failure class of the paper a fault belongs to: planning | sense_and_control | device.
[[nodiscard]] std::string_view fault_class(FaultKind kind);

struct FaultSpec {
  FaultKind kind = FaultKind::kStuckScrew;
  std::string component;  // the component to inject it on; empty: chosen from the plan
  SourceLocation where;   // where it was asked for (a scenario file), for error messages
};

// The classes of `--faults`: "all" (none, then every class of kCampaignFaults), "none", or a
// comma-separated list of class names, "none" among them for the fault-free baseline. Each class
// runs in its own trials. Throws InputError naming the bad entry and the valid names.
[[nodiscard]] std::vector<std::optional<FaultKind>> parse_fault_classes(std::string_view list);

// The `faults:` section of a scenario's assembly.yaml: a list whose entries are a class name or
// a mapping {kind: <class>, component: <name>}. Absent: none. Throws InputError with
// file:line:col for a malformed section, an unknown class or a component the scenario lacks.
[[nodiscard]] std::vector<FaultSpec> load_scenario_faults(const std::filesystem::path& file,
                                                          const model::Assembly& assembly);
[[nodiscard]] std::vector<FaultSpec> parse_scenario_faults(std::string_view yaml,
                                                           const std::string& file_label,
                                                           const model::Assembly& assembly);

// "stuck_screw+grasp_slip" for a trial's faults; "none" when there are none.
[[nodiscard]] std::string fault_label(const std::vector<FaultSpec>& faults);

}  // namespace maintbot::experiments
