#include "maintbot/skills/primitive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "maintbot/core/enum_names.hpp"

namespace maintbot::skills {

std::string_view to_string(ControlMode mode) {
  static constexpr std::array<std::string_view, 4> kNames{"-", "pos", "ftc", "vsc"};
  return name_of(mode, kNames);
}

std::string_view to_string(ToolCmd cmd) {
  static constexpr std::array<std::string_view, 10> kNames{
      "/",       "attach", "detach",   "open",    "close",
      "unscrew", "screw",  "turn_out", "turn_in", "calibrate"};
  return name_of(cmd, kNames);
}

std::string_view to_string(ApKind kind) {
  static constexpr std::array<std::string_view, 8> kNames{
      "getTool", "putTool", "getObj", "roughPos", "finePos", "putObj", "release", "process"};
  return name_of(kind, kNames);
}

namespace {
constexpr const char* kAxisNames[] = {"x", "y", "z", "a", "b", "c"};
}

std::string describe(const Predicate& p) {
  switch (p.kind) {
    case PredicateKind::kPoseReached:
      return fmt::format("pose_reached({:.4f} m, {:.4f} rad)", p.tolerance, p.angle_tolerance);
    case PredicateKind::kFeatureError:
      return fmt::format("feature_error<{:.2f} px", p.tolerance);
    case PredicateKind::kForceAbove:
      return fmt::format("|F_{}|>{:.1f}", kAxisNames[p.axis], p.threshold);
    case PredicateKind::kForceBelow:
      return fmt::format("|F_{}|<{:.1f}", kAxisNames[p.axis], p.threshold);
    case PredicateKind::kForceDrop:
      return fmt::format("force_drop(F_{}, {:.1f})", kAxisNames[p.axis], p.threshold);
    case PredicateKind::kTravelled:
      return fmt::format("travelled>{:.4f} m", p.tolerance);
    case PredicateKind::kToolDone:
      return "tool_done";
    case PredicateKind::kToolFault:
      return "tool_fault";
  }
  return "?";
}

std::string describe(const StopCondition& stop) {
  std::string out;
  const char* join = stop.all_of ? " & " : " | ";
  for (const Predicate& p : stop.success) out += (out.empty() ? "" : join) + describe(p);
  if (out.empty()) out = "none";
  if (!stop.failure.empty()) {
    std::string fail;
    for (const Predicate& p : stop.failure) fail += (fail.empty() ? "" : " | ") + describe(p);
    out += " ; fail: " + fail;
  }
  return out + fmt::format(" ; timeout {:.0f} s", stop.timeout);
}

std::string describe(const AxisModes& modes) {
  std::string out = "(";
  for (std::size_t i = 0; i < modes.size(); ++i) {
    out += fmt::format("{}{}", i == 0 ? "" : " ", to_string(modes[i]));
  }
  return out + ")";
}

bool uses_mode(const AxisModes& modes, ControlMode mode) {
  return std::find(modes.begin(), modes.end(), mode) != modes.end();
}

bool moves(const AxisModes& modes) {
  return std::any_of(modes.begin(), modes.end(),
                     [](ControlMode m) { return m != ControlMode::kNone; });
}

double turn_angle(const HybridMove& hm, const Pose& X_WT) {
  return hm.turn != 0.0 ? std::abs(hm.turn) : rotation_angle(X_WT, hm.X_WG);
}

}  // namespace maintbot::skills
